#include "qs/study/sweep.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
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
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    for (const std::size_t need : tasks[i].needs) {
      if (need >= i) {
        throw std::invalid_argument("task " + tasks[i].id + " needs a task that is not before it");
      }
    }
  }
  SweepOutcome outcome;
  outcome.states.assign(tasks.size(), TaskState::other_rank);
  // Per phase: its progress, and the seconds its tasks took, how many ran and how many run now
  // (for the estimate of the time left).
  struct Phase {
    SweepProgress progress;
    double seconds = 0.0;
    int ran = 0;
    int running = 0;
  };
  // The tasks of this rank left to do, in the list's order.
  std::vector<std::size_t> pending;
  std::map<std::string, Phase> phases;
  std::vector<std::string> phase_order;  // as they first appear
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.ranks)) != options.rank) continue;
    if (phases.count(tasks[i].phase) == 0) phase_order.push_back(tasks[i].phase);
    SweepProgress& phase = phases[tasks[i].phase].progress;
    ++phase.total;
    if (task_done(tasks[i])) {
      outcome.states[i] = TaskState::found_complete;
      ++outcome.found_complete;
      ++phase.done;
    } else {
      pending.push_back(i);
    }
  }
  std::mutex mutex;
  std::condition_variable changed;
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(pending.size())));
  // Under the lock from here on, but for the tasks' own work.
  auto report = [&](const std::string& name) {
    if (!options.progress) return;
    SweepProgress p = phases[name].progress;
    // Every task left at the mean time of its phase's tasks so far (of all tasks, for a phase
    // none of whose tasks ran yet), shared by the workers; unknown before a task ran.
    double seconds = 0.0;
    int ran = 0;
    for (const auto& [key, phase] : phases) {
      seconds += phase.seconds;
      ran += phase.ran;
    }
    auto mean = [&](const Phase& phase) {
      return phase.ran > 0 ? phase.seconds / phase.ran : seconds / ran;
    };
    if (ran > 0) {
      double left = 0.0;
      for (const std::size_t i : pending)
        left += mean(phases[tasks[i].phase]);
      for (const auto& [key, phase] : phases)
        left += phase.running * mean(phase);
      p.eta_seconds = left / jobs;
    }
    options.progress(name, p);
  };
  for (const std::string& name : phase_order)
    report(name);
  // A need of this rank's is met once it is complete; another rank's, if it was at the start.
  std::vector<signed char> elsewhere_complete(tasks.size(), -1);
  auto need_state = [&](std::size_t need) {  // 1: met, 0: not yet, -1: never
    switch (outcome.states[need]) {
      case TaskState::found_complete:
      case TaskState::ran:
        return 1;
      case TaskState::failed:
      case TaskState::dropped:
        return -1;
      case TaskState::other_rank:
        break;
    }
    if (static_cast<int>(need % static_cast<std::size_t>(options.ranks)) == options.rank) return 0;
    if (elsewhere_complete[need] < 0) elsewhere_complete[need] = task_complete(tasks[need].folder);
    return elsewhere_complete[need] ? 1 : -1;
  };
  // A task ends: complete, or failed with `failure`. Either way its phase counts it done.
  auto finish = [&](std::size_t i, const std::string& failure) {
    outcome.states[i] = failure.empty() ? TaskState::ran : TaskState::failed;
    if (!failure.empty()) outcome.failures.push_back(failure);
    ++phases[tasks[i].phase].progress.done;
    report(tasks[i].phase);
    changed.notify_all();
  };
  auto drop = [&](std::size_t i) {
    outcome.states[i] = TaskState::dropped;
    --phases[tasks[i].phase].progress.total;
    report(tasks[i].phase);
  };
  // The first pending task whose needs are met and that is wanted, taken off the list; tasks that
  // can never start, or are not wanted, are dropped on the way. None: every pending task waits.
  auto take_ready = [&]() -> std::optional<std::size_t> {
    for (auto it = pending.begin(); it != pending.end();) {
      const Task& task = tasks[*it];
      int met = 1;
      for (const std::size_t need : task.needs)
        met = std::min(met, need_state(need));
      if (met == 0) {
        ++it;
        continue;
      }
      const std::size_t i = *it;
      it = pending.erase(it);
      if (met < 0) {
        // A need that failed here has said so; one that another rank left undone has not.
        for (const std::size_t need : task.needs) {
          if (outcome.states[need] == TaskState::other_rank && need_state(need) < 0)
            outcome.failures.push_back(task.id + ": needs " + tasks[need].id +
                                       ", which another rank did not complete");
        }
        drop(i);
        continue;
      }
      try {
        if (task.wanted && !task.wanted()) {
          drop(i);
          continue;
        }
      } catch (const std::exception& e) {
        finish(i, task.id + ": " + e.what());
        continue;
      }
      return i;
    }
    return std::nullopt;
  };
  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      const std::optional<std::size_t> next = take_ready();
      if (!next) {
        if (pending.empty()) break;
        changed.wait(lock);  // a running task's end may make one ready
        continue;
      }
      const Task& task = tasks[*next];
      ++phases[task.phase].running;
      lock.unlock();
      const auto begun = std::chrono::steady_clock::now();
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
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
      lock.lock();
      Phase& phase = phases[task.phase];
      --phase.running;
      phase.seconds += seconds;
      ++phase.ran;
      ++outcome.ran;
      finish(*next, failure);
      if (options.kill_after_tasks > 0 && outcome.ran >= options.kill_after_tasks &&
          (options.kill_rank < 0 || options.kill_rank == options.rank)) {
        std::raise(SIGKILL);  // a hard kill, as an out-of-memory killer or a lost node would
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j)
    threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads)
    t.join();
  return outcome;
}

}  // namespace qs::study
