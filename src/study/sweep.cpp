#include "qs/study/sweep.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <mutex>
#include <thread>

namespace qs::study {
namespace fs = std::filesystem;

bool task_complete(const fs::path& folder) {
  std::error_code ec;
  return fs::exists(folder / task_marker, ec);
}

namespace {

void mark_complete(const fs::path& folder) {
  const fs::path tmp = folder / (std::string(task_marker) + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << "complete\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, folder / task_marker);
}

}  // namespace

SweepOutcome run_tasks(const std::vector<Task>& tasks, const SweepOptions& options) {
  SweepOutcome outcome;
  std::vector<const Task*> todo;
  int mine = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.ranks)) != options.rank) continue;
    ++mine;
    if (task_complete(tasks[i].folder)) {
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
        mark_complete(task.folder);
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
      if (options.kill_after_tasks > 0 && outcome.ran >= options.kill_after_tasks) {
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
