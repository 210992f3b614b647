// Running the independent tasks of a study (samples, penetration runs) on local cores and across
// MPI ranks, resumable: a task is complete exactly when its folder holds the marker file, written
// atomically after the task returned, with the marker's text, and the task's outputs pass its own
// check; any other folder (no marker, a damaged marker, damaged outputs) is redone from nothing.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace qs::study {

struct Task {
  std::string id;                // unique, also the folder name under the phase's root
  std::filesystem::path folder;  // where the task writes its outputs
  // Does the work into `folder` (which exists and is empty). Throws on failure.
  std::function<void(const std::filesystem::path& folder)> run;
  // Optional: true when the outputs of a task marked complete are intact (they read back). A
  // task whose outputs fail it is redone.
  std::function<bool(const std::filesystem::path& folder)> intact;
};

struct SweepProgress {
  int done = 0;  // complete tasks (including those found complete at the start)
  int total = 0;
  double eta_seconds = 0.0;  // estimate for the rest, from the mean time per task run so far
};

struct SweepOptions {
  int jobs = 1;  // worker threads on this process
  int rank = 0;  // this process takes the tasks i with i % ranks == rank
  int ranks = 1;
  std::function<void(const SweepProgress&)> progress;  // called after each task (serialised)
  // Testing: the process kills itself (SIGKILL) once this many tasks completed in it (<= 0: never),
  // on every rank or only on rank `kill_rank` (>= 0).
  int kill_after_tasks = -1;
  int kill_rank = -1;
};

struct SweepOutcome {
  int found_complete = 0;             // tasks already complete at the start (resume)
  int ran = 0;                        // tasks run now
  std::vector<std::string> failures;  // "id: message"
};

inline constexpr const char* task_marker = "COMPLETE";
inline constexpr const char* task_marker_text = "complete\n";

// True for the marker's text exactly (a torn or damaged marker is no marker).
bool is_task_marker(std::string_view text);
// The marker is there, a small regular file, and holds the marker's text.
bool task_complete(const std::filesystem::path& folder);
// task_complete and, when the task has its check, intact outputs.
bool task_done(const Task& task);

// Runs this rank's share of `tasks`. Tasks already complete are skipped; incomplete folders are
// cleared first. Each task's outputs must not depend on which worker runs it.
SweepOutcome run_tasks(const std::vector<Task>& tasks, const SweepOptions& options);

}  // namespace qs::study
