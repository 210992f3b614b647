#include "qs/study/sweep.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <mutex>
#include <thread>

#include "text/files.h"

namespace qs::study {
namespace fs = std::filesystem;

bool is_task_marker(std::string_view text) {
  return text == task_marker_text;
}

bool task_complete(const fs::path& folder) {
  const fs::path marker = folder / task_marker;
  std::error_code ec;
  // Anything but a small regular file is not a marker (a folder, a huge file, a device).
  if (!fs::is_regular_file(marker, ec) || fs::file_size(marker, ec) > 64 || ec) return false;
  try {
    return is_task_marker(text::read_file(marker));
  } catch (const std::runtime_error&) {
    return false;
  }
}

bool task_done(const Task& task) {
  return task_complete(task.folder) && (!task.intact || task.intact(task.folder));
}

SweepOutcome run_tasks(const std::vector<Task>& tasks, const SweepOptions& options) {
  SweepOutcome outcome;
  std::vector<const Task*> todo;
  int mine = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.ranks)) != options.rank) continue;
    ++mine;
    if (task_done(tasks[i])) {
      ++outcome.found_complete;
    } else {
      todo.push_back(&tasks[i]);
    }
  }
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  const auto start = std::chrono::steady_clock::now();
  SweepProgress progress;
  progress.total = mine;
  progress.done = outcome.found_complete;
  if (options.progress) options.progress(progress);
  auto worker = [&] {
    for (std::size_t k = next++; k < todo.size(); k = next++) {
      const Task& task = *todo[k];
      std::string failure;
      try {
        std::error_code ec;
        fs::remove_all(task.folder, ec);  // a half-written task is redone from nothing
        fs::create_directories(task.folder);
        task.run(task.folder);
        text::write_file_atomic(task.folder / task_marker, task_marker_text);
      } catch (const std::exception& e) {
        failure = task.id + ": " + e.what();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++outcome.ran;
      if (!failure.empty()) outcome.failures.push_back(failure);
      ++progress.done;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int remaining = progress.total - progress.done;
      // Wall time per completed task already reflects the parallel workers.
      progress.eta_seconds = elapsed / outcome.ran * remaining;
      if (options.progress) options.progress(progress);
      if (options.kill_after_tasks > 0 && outcome.ran >= options.kill_after_tasks &&
          (options.kill_rank < 0 || options.kill_rank == options.rank)) {
        std::raise(SIGKILL);  // a hard kill, as an out-of-memory killer or a lost node would
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j)
    threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads)
    t.join();
  return outcome;
}

}  // namespace qs::study
