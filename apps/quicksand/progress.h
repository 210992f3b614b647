// Run progress on stderr: on a terminal one live line (bar, simulated time, steps/s, ETA); when
// stderr is a file or pipe, a plain log line every 10 % of the run (and at least every 30 s).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace quicksand {

enum class ProgressMode { terminal, log, quiet };

// terminal when stderr is a terminal, else log; quiet when asked.
ProgressMode detect_progress_mode(bool quiet);

class Progress {
 public:
  Progress(ProgressMode mode, std::uint64_t first_step, std::uint64_t last_step, double dt);
  void update(std::uint64_t step, double time, double kinetic_energy_per_grain);
  // Ends the live line.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  // Steps per second over the last few seconds (the whole run until then), so that the ETA
  // follows a run that slows down or speeds up.
  double steps_per_second(std::uint64_t step);
  ProgressMode mode_;
  std::uint64_t first_step_;
  std::uint64_t last_step_;
  double dt_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  Clock::time_point window_start_;
  std::uint64_t window_step_ = 0;
  double recent_rate_ = 0.0;
  int next_decile_ = 1;
  bool drawn_ = false;
};

// Progress of a run whose length is not known in advance (an experiment stops at rest, on the
// floor or at a time cap): on a terminal one live line of the caller's text, redrawn at most ten
// times a second; in log mode the text as a plain line every 30 s; nothing when quiet.
class StatusLine {
 public:
  explicit StatusLine(ProgressMode mode) : mode_(mode) {}
  void update(const std::string& text);
  // Ends the live line.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  ProgressMode mode_;
  Clock::time_point last_print_ = Clock::now();
  bool drawn_ = false;
};

}  // namespace quicksand
