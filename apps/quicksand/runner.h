// One run of a scene into its folder: the stepping loop with the output schedule, checkpoints
// and progress, shared by `quicksand run` (fresh) and `quicksand resume` (from a checkpoint).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/checkpoint.h"
#include "io/particles.h"
#include "io/scene.h"
#include "progress.h"
#include "qs/world.h"
#include "run_progress.h"
#include "text/json.h"

namespace quicksand {

struct RunOptions {
  ProgressMode progress = ProgressMode::log;
  // Testing: after this step's outputs and checkpoint, the process kills itself with SIGKILL,
  // as an outside kill would (no final output, no manifest update).
  std::optional<std::uint64_t> kill_after_step;
  // Testing: after this step the process sends itself SIGINT, as a Ctrl-C would at that moment
  // (the run checkpoints and stops as interrupted).
  std::optional<std::uint64_t> interrupt_after_step;
  std::vector<std::string> command_line;  // for the manifest
};

// Everything a run needs, built and validated before anything is written.
struct RunSetup {
  qs::io::Scene scene;
  qs::World world;
  std::vector<int> body_index;
  std::filesystem::path folder;
  std::string scene_text;
  std::vector<std::string> overrides;
  RunProgress progress;  // empty for a fresh run
  bool resumed = false;
};

// What every command that steps a world shares.
std::string utc_now();  // "2026-01-31T12:00:00Z"
// The manifest's "solver_kernel": {"setting": the scene's solver.kernel, "in_use": the kernel its
// solves run (qs::kernel_in_use; they differ for "auto")}.
qs::text::Json solver_kernel_json(const qs::WorldDef& def);
// From now on SIGINT and SIGTERM only set a flag, which the stepping loop reads after each step
// (caught_interrupt: the signal, 0 for none) to checkpoint and exit.
void catch_interrupts();
int caught_interrupt();
// Testing (--kill-after-step): the process kills itself with SIGKILL, as an outside kill would.
void kill_self();

// Fresh run: reads and checks the scene, makes the discs, builds the world. Throws InputError.
RunSetup prepare_run(const std::filesystem::path& scene_file,
                     const std::vector<std::string>& overrides,
                     const std::optional<std::filesystem::path>& out);
// Resumed run from folder/checkpoint.qsc. Throws InputError.
RunSetup prepare_resume(const std::filesystem::path& folder);

// True when the run's stop condition holds at the current state.
bool run_finished(const RunSetup& setup);

// Creates the folder and its first outputs (fresh) or trims outputs back to the checkpoint
// (resumed), then steps to the end. Returns the exit status: 0 done, 1 a write failed or a step
// went wrong numerically (one line on stderr; the last checkpoint is kept), 128 + signal when
// interrupted.
int execute_run(RunSetup& setup, const RunOptions& options);

}  // namespace quicksand
