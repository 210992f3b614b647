// Running the tasks of a study (samples, penetration runs, extras) on local cores and across MPI
// ranks, resumable: a task is complete exactly when its folder holds the marker file, written
// atomically after the task returned, with the marker's text, and the task's outputs pass its own
// check; any other folder (no marker, a damaged marker, damaged outputs) is redone from nothing. A
// task may need earlier tasks of the list (a run needs its seed's sample): a worker takes the first
// task whose needs are complete, so no core waits for a whole phase to end.
#pragma once

#include <cstdint>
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
  // Optional: the tasks, by their place in the same list and each before this one, that must be
  // complete before this one starts. A task whose needs failed (or lie with another rank and are
  // not complete) is dropped.
  std::vector<std::size_t> needs;
  // Optional: asked once the needs are complete; false drops the task (neither run nor counted).
  std::function<bool()> wanted;
  std::string phase;  // the progress display's name for its kind ("samples", "runs", "extras")
};

struct SweepProgress {
  int done = 0;   // complete tasks of the phase (including those found complete at the start)
  int total = 0;  // this rank's tasks of the phase, less those dropped so far
  double eta_seconds = 0.0;  // for every task left, at the mean time of its kind so far
};

struct SweepOptions {
  int jobs = 1;  // worker threads on this process
  int rank = 0;  // this process takes the tasks i with i % ranks == rank
  int ranks = 1;
  // Called at the start for each phase and after each task, with the task's phase (serialised).
  std::function<void(const std::string& phase, const SweepProgress&)> progress;
  // Testing: the process kills itself (SIGKILL) once this many tasks completed in it (<= 0: never),
  // on every rank or only on rank `kill_rank` (>= 0).
  int kill_after_tasks = -1;
  int kill_rank = -1;
};

// What became of each task in this process.
enum class TaskState : std::uint8_t { other_rank, found_complete, ran, failed, dropped };

struct SweepOutcome {
  int found_complete = 0;             // tasks already complete at the start (resume)
  int ran = 0;                        // tasks run now
  std::vector<std::string> failures;  // "id: message"
  std::vector<TaskState> states;      // one per task, in the list's order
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
// cleared first. Each task's outputs must not depend on which worker runs it, nor on when. Throws
// std::invalid_argument when a task needs itself or a later task.
SweepOutcome run_tasks(const std::vector<Task>& tasks, const SweepOptions& options);

}  // namespace qs::study
