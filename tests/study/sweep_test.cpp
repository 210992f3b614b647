#include "qs/study/sweep.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <thread>

#include "fresh_dir.h"

namespace qs::study {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("qs_sweep_test_", name);
}

std::vector<Task> counting_tasks(const fs::path& root, int n, std::atomic<int>& runs) {
  std::vector<Task> tasks;
  for (int i = 0; i < n; ++i) {
    Task t;
    t.id = "t" + std::to_string(i);
    t.folder = root / t.id;
    t.run = [&runs, i](const fs::path& folder) {
      ++runs;
      std::ofstream(folder / "out.txt") << i * i << "\n";
    };
    tasks.push_back(t);
  }
  return tasks;
}

TEST(Sweep, RunsEveryTaskOnceOnSeveralWorkers) {
  const fs::path root = fresh_dir("all");
  std::atomic<int> runs{0};
  const auto tasks = counting_tasks(root, 17, runs);
  SweepOptions o;
  o.jobs = 3;
  int last_done = 0;
  o.progress = [&](const std::string&, const SweepProgress& p) { last_done = p.done; };
  const SweepOutcome r = run_tasks(tasks, o);
  EXPECT_EQ(runs.load(), 17);
  EXPECT_EQ(r.ran, 17);
  EXPECT_EQ(r.found_complete, 0);
  EXPECT_TRUE(r.failures.empty());
  EXPECT_EQ(last_done, 17);
  for (const Task& t : tasks)
    EXPECT_TRUE(task_complete(t.folder));
}

TEST(Sweep, ResumeKeepsFinishedTasksAndRedoesHalfWrittenOnes) {
  const fs::path root = fresh_dir("resume");
  std::atomic<int> runs{0};
  const auto tasks = counting_tasks(root, 6, runs);
  run_tasks(tasks, {});
  ASSERT_EQ(runs.load(), 6);
  // Task 2 was "killed" half-way: its marker is missing and a stray file is there.
  fs::remove(tasks[2].folder / task_marker);
  std::ofstream(tasks[2].folder / "partial.tmp") << "x";
  runs = 0;
  const SweepOutcome r = run_tasks(tasks, {});
  EXPECT_EQ(runs.load(), 1);
  EXPECT_EQ(r.found_complete, 5);
  EXPECT_EQ(r.ran, 1);
  EXPECT_FALSE(fs::exists(tasks[2].folder / "partial.tmp"));
  EXPECT_TRUE(task_complete(tasks[2].folder));
}

TEST(Sweep, RanksSplitTheTasksWithoutOverlap) {
  const fs::path root = fresh_dir("ranks");
  std::atomic<int> runs{0};
  const auto tasks = counting_tasks(root, 7, runs);
  // Rank k of 3 takes tasks k, k + 3, ...: 3, 2 and 2 of the 7. Each rank runs its own share and
  // none of the others' (a rank that ignored the split would run all 7, or find them complete).
  const int share[3] = {3, 2, 2};
  for (int rank = 0; rank < 3; ++rank) {
    SweepOptions o;
    o.rank = rank;
    o.ranks = 3;
    const SweepOutcome r = run_tasks(tasks, o);
    EXPECT_EQ(r.ran, share[rank]) << rank;
    EXPECT_EQ(r.found_complete, 0) << rank;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      EXPECT_EQ(task_complete(tasks[i].folder), static_cast<int>(i % 3) <= rank)
          << rank << " " << i;
  }
  EXPECT_EQ(runs.load(), 7);
}

TEST(Sweep, AFailingTaskIsReportedAndLeftIncomplete) {
  const fs::path root = fresh_dir("fail");
  std::vector<Task> tasks(2);
  tasks[0].id = "ok";
  tasks[0].folder = root / "ok";
  tasks[0].run = [](const fs::path&) {};
  tasks[1].id = "bad";
  tasks[1].folder = root / "bad";
  tasks[1].run = [](const fs::path&) { throw std::runtime_error("boom"); };
  const SweepOutcome r = run_tasks(tasks, {});
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "bad: boom");
  EXPECT_TRUE(task_complete(root / "ok"));
  EXPECT_FALSE(task_complete(root / "bad"));
}

// A marker is the marker's exact text; anything else (torn, garbled, a folder in its place) leaves
// the task to be redone, as does a task whose own check finds its outputs damaged.
TEST(Sweep, DamagedMarkersAndOutputsAreRedone) {
  const fs::path root = fresh_dir("damaged");
  std::atomic<int> runs{0};
  auto tasks = counting_tasks(root, 5, runs);
  for (Task& t : tasks) {
    t.intact = [](const fs::path& folder) {
      std::ifstream in(folder / "out.txt");
      int value = -1;
      return static_cast<bool>(in >> value) && value >= 0;
    };
  }
  run_tasks(tasks, {});
  ASSERT_EQ(runs.load(), 5);
  std::ofstream(tasks[0].folder / task_marker, std::ios::trunc) << "complet";
  std::ofstream(tasks[1].folder / task_marker, std::ios::trunc) << "complete\nmore";
  fs::remove(tasks[2].folder / task_marker);
  fs::create_directory(tasks[2].folder / task_marker);
  std::ofstream(tasks[3].folder / "out.txt", std::ios::trunc) << "garbage";
  for (int k = 0; k < 4; ++k)
    EXPECT_FALSE(task_done(tasks[k])) << k;
  EXPECT_TRUE(task_done(tasks[4]));
  runs = 0;
  const SweepOutcome r = run_tasks(tasks, {});
  EXPECT_EQ(runs.load(), 4);
  EXPECT_EQ(r.found_complete, 1);
  for (const Task& t : tasks)
    EXPECT_TRUE(task_done(t)) << t.id;
}

// A task starts only once the tasks it needs are complete, whichever worker runs them, and a task
// that needs nothing does not wait for them: on two workers the slow need (task 0) and the
// independent task 1 run at once, and task 2 (it needs 0) starts after 0 ends.
TEST(Sweep, ATaskStartsOnlyAfterTheTasksItNeeds) {
  const fs::path root = fresh_dir("needs");
  std::atomic<int> runs{0};
  auto tasks = counting_tasks(root, 4, runs);
  std::atomic<bool> first_done{false};
  std::atomic<bool> second_saw_first_running{false};
  std::atomic<bool> dependent_saw_first_done{false};
  tasks[0].run = [&](const fs::path&) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    first_done = true;
  };
  tasks[1].run = [&](const fs::path&) { second_saw_first_running = !first_done; };
  tasks[2].needs = {0};
  tasks[2].run = [&](const fs::path&) { dependent_saw_first_done = first_done.load(); };
  tasks[3].needs = {0, 2};
  SweepOptions o;
  o.jobs = 2;
  const SweepOutcome r = run_tasks(tasks, o);
  EXPECT_EQ(r.ran, 4);
  EXPECT_TRUE(second_saw_first_running);
  EXPECT_TRUE(dependent_saw_first_done);
  ASSERT_EQ(r.states.size(), 4u);
  for (TaskState s : r.states)
    EXPECT_EQ(s, TaskState::ran);
}

// The time left is each task's kind's mean so far: after the first of two slow tasks (300 ms), the
// ten quick tasks after them count as slow ones (no quick one ran yet), about 3.3 s; after the
// first quick one, nine quick ones (well under 0.9 s even if each took 0.1 s, a slow disk's
// marker included), where the mean over all tasks would say about 1.8 s.
TEST(Sweep, TheTimeLeftCountsEachTaskAtTheMeanOfItsKind) {
  const fs::path root = fresh_dir("eta");
  std::atomic<int> runs{0};
  auto tasks = counting_tasks(root, 12, runs);
  for (int i = 0; i < 12; ++i)
    tasks[i].phase = i < 2 ? "slow" : "quick";
  for (int i = 0; i < 2; ++i)
    tasks[i].run = [](const fs::path&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    };
  std::map<std::string, std::vector<SweepProgress>> seen;
  SweepOptions o;
  o.progress = [&](const std::string& phase, const SweepProgress& p) { seen[phase].push_back(p); };
  run_tasks(tasks, o);
  // Each kind: its report at the start, then one per task.
  ASSERT_EQ(seen["slow"].size(), 3u);
  ASSERT_EQ(seen["quick"].size(), 11u);
  EXPECT_EQ(seen["slow"][0].eta_seconds, 0.0);  // nothing ran yet
  EXPECT_GT(seen["slow"][1].eta_seconds, 2.4);
  EXPECT_LT(seen["quick"][1].eta_seconds, 0.9);
  EXPECT_EQ(seen["quick"][10].eta_seconds, 0.0);  // nothing left
}

// A task whose need failed is dropped, not run, and the failure is the need's alone; a task not
// wanted once its needs are met is dropped too; the others run.
TEST(Sweep, TasksWhoseNeedFailedOrThatAreNotWantedAreDropped) {
  const fs::path root = fresh_dir("dropped");
  std::atomic<int> runs{0};
  auto tasks = counting_tasks(root, 5, runs);
  tasks[0].run = [](const fs::path&) { throw std::runtime_error("boom"); };
  tasks[2].needs = {0};
  tasks[3].needs = {1};
  tasks[3].wanted = [] { return false; };
  tasks[4].needs = {1};
  tasks[4].wanted = [] { return true; };
  std::map<std::string, SweepProgress> last;
  SweepOptions o;
  o.jobs = 2;
  for (Task& t : tasks)
    t.phase = "runs";
  o.progress = [&](const std::string& phase, const SweepProgress& p) { last[phase] = p; };
  const SweepOutcome r = run_tasks(tasks, o);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "t0: boom");
  EXPECT_EQ(runs.load(), 2);  // tasks 1 and 4
  const std::vector<TaskState> expected = {TaskState::failed, TaskState::ran, TaskState::dropped,
                                           TaskState::dropped, TaskState::ran};
  EXPECT_EQ(r.states, expected);
  EXPECT_FALSE(fs::exists(tasks[2].folder));
  EXPECT_FALSE(fs::exists(tasks[3].folder));
  // The dropped tasks leave the phase's total: 3 done (the failure included) of 3.
  EXPECT_EQ(last["runs"].done, 3);
  EXPECT_EQ(last["runs"].total, 3);
}

// A need on another rank counts when it is complete there; one that is not is a failure of the
// task that needs it. A need that is not before the task is refused.
TEST(Sweep, NeedsOnOtherRanksAndOutOfOrderNeeds) {
  const fs::path root = fresh_dir("needs_ranks");
  std::atomic<int> runs{0};
  auto tasks = counting_tasks(root, 4, runs);
  tasks[1].needs = {0};
  tasks[3].needs = {2};
  SweepOptions o;
  o.ranks = 2;
  o.rank = 0;
  run_tasks({tasks[0]}, o);  // task 0 done, as rank 0 would have before a barrier
  runs = 0;
  o.rank = 1;  // takes 1 (needs 0: complete) and 3 (needs 2: rank 0's, not complete)
  const SweepOutcome r = run_tasks(tasks, o);
  EXPECT_EQ(runs.load(), 1);
  EXPECT_EQ(r.states[1], TaskState::ran);
  EXPECT_EQ(r.states[3], TaskState::dropped);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "t3: needs t2, which another rank did not complete");
  tasks[0].needs = {0};
  EXPECT_THROW(run_tasks(tasks, {}), std::invalid_argument);
}

}  // namespace
}  // namespace qs::study
