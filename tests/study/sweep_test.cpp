#include "qs/study/sweep.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>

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
  o.progress = [&](const SweepProgress& p) { last_done = p.done; };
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
  tasks[0] = {"ok", root / "ok", [](const fs::path&) {}, {}};
  tasks[1] = {"bad", root / "bad", [](const fs::path&) { throw std::runtime_error("boom"); }, {}};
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

}  // namespace
}  // namespace qs::study
