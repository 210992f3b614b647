// What an experiment command keeps in its checkpoint besides the world (io::Checkpoint's run
// data): the experiment's own state between two steps, so that `quicksand resume` continues it
// bit for bit (docs/experiment-runs.md, "Resume"), and how far the run folder's outputs had got.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/vtk.h"
#include "qs/experiments/penetration.h"
#include "qs/experiments/shear.h"

namespace quicksand {

// The run folder's outputs when the checkpoint was written: what resume keeps, and when the next
// of each is due (simulated time; the shear's "time" is the number of profile points done).
struct OutputProgress {
  std::vector<qs::io::FrameRecord> frames;  // VTP frames written, in order
  std::uint64_t images = 0;                 // PNG snapshots written
  std::array<double, 4> view{};             // the PNG view, fixed at the start
  double next_frame = 0.0;
  double next_image = 0.0;
  double next_checkpoint = 0.0;
  double wall_seconds = 0.0;  // before this checkpoint, every session
  friend bool operator==(const OutputProgress&, const OutputProgress&) = default;
};

// The shear profile so far: the points measured, intact then collapsed.
struct ShearProgress {
  std::vector<qs::experiments::ShearPoint> intact;
  std::vector<qs::experiments::ShearPoint> collapsed;
  bool is_collapsed = false;  // the checkpoint's world is the collapsed sample
  qs::experiments::CollapseResult collapse;
  double surface = 0.0;  // the intact sample's surface height
};

// Every field but the world (which the checkpoint holds) and what is derived from it. `world`
// and the run's parameters are given back by the caller on decode. The result's `seconds` is
// saved as it is: bank the wall clock into it first (bank_seconds). Decoders throw InputError
// naming `name` when the bytes are not a valid record.
template <class Run>
void bank_seconds(Run& run) {
  run.result.seconds = qs::experiments::run_seconds(run);
  run.clock_start = std::chrono::steady_clock::now();
}
std::string encode_output_progress(const OutputProgress& p);
std::string encode_penetration_run(const qs::experiments::PenetrationRun& run);
std::string encode_pullout_run(const qs::experiments::PulloutRun& run);
std::string encode_shear_progress(const ShearProgress& p);

// The run data of a checkpoint: the output progress, then the experiment's record.
std::string join_run_data(const OutputProgress& outputs, std::string_view experiment);
struct RunData {
  OutputProgress outputs;
  std::string experiment;
};
RunData split_run_data(std::string_view bytes, const std::string& name);

// `run.result.world` and `run.params` must be set; fills the rest.
void decode_penetration_run(std::string_view bytes, const std::string& name,
                            qs::experiments::PenetrationRun& run);
void decode_pullout_run(std::string_view bytes, const std::string& name,
                        qs::experiments::PulloutRun& run);
ShearProgress decode_shear_progress(std::string_view bytes, const std::string& name);

}  // namespace quicksand
