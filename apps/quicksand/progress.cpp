#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace quicksand {
namespace {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lld:%02lld", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace

ProgressMode detect_progress_mode(bool quiet) {
  if (quiet) return ProgressMode::quiet;
  return ::isatty(STDERR_FILENO) ? ProgressMode::terminal : ProgressMode::log;
}

Progress::Progress(ProgressMode mode, std::uint64_t first_step, std::uint64_t last_step, double dt)
    : mode_(mode),
      first_step_(first_step),
      last_step_(std::max(last_step, first_step + 1)),
      dt_(dt),
      start_(Clock::now()),
      last_print_(start_),
      window_start_(start_),
      window_step_(first_step) {
  const double done = static_cast<double>(first_step) / static_cast<double>(last_step_);
  next_decile_ = static_cast<int>(std::floor(done * 10.0)) + 1;
}

double Progress::steps_per_second(std::uint64_t step) {
  const Clock::time_point now = Clock::now();
  const double window = std::chrono::duration<double>(now - window_start_).count();
  if (window >= 3.0) {
    const double rate = static_cast<double>(step - window_step_) / window;
    recent_rate_ = recent_rate_ > 0.0 ? 0.5 * (recent_rate_ + rate) : rate;
    window_start_ = now;
    window_step_ = step;
  }
  if (recent_rate_ > 0.0) return recent_rate_;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  return seconds > 0 ? static_cast<double>(step - first_step_) / seconds : 0.0;
}

void Progress::update(std::uint64_t step, double time, double kinetic_energy_per_grain) {
  if (mode_ == ProgressMode::quiet) return;
  const Clock::time_point now = Clock::now();
  const double fraction =
      std::min(1.0, static_cast<double>(step) / static_cast<double>(last_step_));
  const double rate = steps_per_second(step);
  const double eta =
      rate > 0 ? static_cast<double>(last_step_ - std::min(step, last_step_)) / rate : std::nan("");
  const double end_time = static_cast<double>(last_step_) * dt_;
  if (mode_ == ProgressMode::terminal) {
    if (now - last_print_ < std::chrono::milliseconds(100) && step < last_step_) return;
    constexpr int width = 24;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    std::fprintf(stderr, "\r[%s] %3.0f%%  t = %.4g / %.4g  %.0f steps/s  ETA %s\x1b[K", bar.c_str(),
                 100.0 * fraction, time, end_time, rate, format_duration(eta).c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_print_ = now;
    return;
  }
  const bool decile = fraction * 10.0 >= next_decile_;
  if (!decile && now - last_print_ < std::chrono::seconds(30)) return;
  while (fraction * 10.0 >= next_decile_)
    ++next_decile_;
  std::fprintf(stderr,
               "quicksand: %3.0f%%  step %llu / %llu  t = %.6g  kinetic energy per grain %.3g  "
               "%.0f steps/s  ETA %s\n",
               100.0 * fraction, static_cast<unsigned long long>(step),
               static_cast<unsigned long long>(last_step_), time, kinetic_energy_per_grain, rate,
               format_duration(eta).c_str());
  last_print_ = now;
}

void Progress::finish() {
  if (mode_ == ProgressMode::terminal && drawn_) std::fputs("\n", stderr);
  drawn_ = false;
}

void StatusLine::update(const std::string& text) {
  if (mode_ == ProgressMode::quiet) return;
  const Clock::time_point now = Clock::now();
  if (mode_ == ProgressMode::terminal) {
    if (drawn_ && now - last_print_ < std::chrono::milliseconds(100)) return;
    std::fprintf(stderr, "\r%s\x1b[K", text.c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else {
    if (now - last_print_ < std::chrono::seconds(30)) return;
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  last_print_ = now;
}

void StatusLine::finish() {
  if (mode_ == ProgressMode::terminal && drawn_) std::fputs("\n", stderr);
  drawn_ = false;
}

}  // namespace quicksand
