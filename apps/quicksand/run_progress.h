// How far a run's outputs had got when its checkpoint was written. The command keeps it in the
// checkpoint (io::Checkpoint::run_data) so that `quicksand resume` cuts the outputs back to it and
// writes the rest again, identically (docs/scene-format.md, "checkpoint.qsc").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/vtk.h"

namespace quicksand {

struct RunProgress {
  std::uint64_t settled_steps = 0;          // consecutive steps below the settled threshold
  std::uint64_t series_bytes = 0;           // length of series.csv (rows after this are dropped)
  std::vector<qs::io::FrameRecord> frames;  // VTP frames written, in order
  std::uint64_t images = 0;                 // PNG snapshots written
  // Totals over the run, for the manifest.
  std::uint64_t sweeps_total = 0;
  std::uint64_t capped_steps = 0;
  std::int64_t sweeps_max = 0;
  double max_overlap = 0.0;
  std::uint64_t bonds_formed = 0;
  std::uint64_t bonds_broken = 0;
  double wall_seconds = 0.0;     // wall time spent before this checkpoint (all sessions)
  std::array<double, 4> view{};  // the PNG view, fixed at the start so every image matches
  // The last step's statistics, for the manifest of a run whose last checkpoint is its end (a
  // kill between that checkpoint and the final manifest): absent from records written before
  // they were added (read as 0).
  std::uint64_t last_contacts = 0;
  double last_max_overlap = 0.0;
  friend bool operator==(const RunProgress&, const RunProgress&) = default;
};

std::string encode_run_progress(const RunProgress& progress);
// Throws InputError naming `name` (the checkpoint) when the bytes are not a valid record.
RunProgress decode_run_progress(std::string_view bytes, const std::string& name);

}  // namespace quicksand
