// The restart guarantee: run 2N steps; run N, kill, resume to 2N; the states (hash)
// and every output (series.csv, series.pvd, each frame and image) are identical.
#include <gtest/gtest.h>

#include "run_quicksand.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;

std::string state_hash(const fs::path& run) {
  const std::string manifest = read_file(run / "manifest.json");
  const std::size_t at = manifest.find("\"state_hash\": \"");
  if (at == std::string::npos) return "none";
  return manifest.substr(at + 15, 16);
}

// The manifest's "final" object as text ("none" before the run is complete): the end state's
// statistics, the last step's included.
std::string final_block(const fs::path& run) {
  const std::string manifest = read_file(run / "manifest.json");
  const std::size_t at = manifest.find("\"final\": {");
  if (at == std::string::npos) return "none";
  return manifest.substr(at, manifest.find('}', at) - at);
}

void expect_same_file(const fs::path& a, const fs::path& b) {
  ASSERT_TRUE(fs::exists(a)) << a;
  ASSERT_TRUE(fs::exists(b)) << b;
  EXPECT_TRUE(read_file(a) == read_file(b)) << a << " differs from " << b;
}

void expect_same_folder(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a))
    names_a.push_back(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b))
    names_b.push_back(e.path().filename().string());
  std::sort(names_a.begin(), names_a.end());
  std::sort(names_b.begin(), names_b.end());
  EXPECT_EQ(names_a, names_b) << a;
  for (const std::string& name : names_a)
    expect_same_file(a / name, b / name);
}

// Cohesive, bonding, with a pushed body: every part of the state matters. 2N = 240 steps;
// checkpoints every 50 steps, frames every 20, so the kill at N = 120 loses 20 steps of
// outputs that resume must write again, exactly once.
const std::string schedule =
    " --set stop.steps=240 --set output.checkpoint_interval=0.25 --set output.frame_interval=0.1"
    " --set output.series_interval=0.02 --set output.image_interval=0.3 -q";

TEST(Resume, KilledAndResumedRunEqualsTheUninterruptedRun) {
  const fs::path dir = scratch("resume");
  const std::string scene = example("cohesive_box_fill.toml");
  const fs::path full = dir / "full";
  const fs::path cut = dir / "cut";
  ASSERT_EQ(run_quicksand("run " + scene + schedule + " --out " + full.string(), dir).status, 0);

  // A real SIGKILL of the process right after step 120.
  const Result killed = run_quicksand(
      "run " + scene + schedule + " --kill-after-step 120 --out " + cut.string(), dir);
  ASSERT_EQ(killed.status, 128 + 9) << killed.err;
  EXPECT_NE(read_file(cut / "manifest.json").find("\"status\": \"running\""), std::string::npos);
  EXPECT_TRUE(
      fs::exists(cut / "frames" / "particles_000006.vtp"));  // step 120, past the checkpoint

  const Result resumed = run_quicksand("resume " + cut.string() + " -q", dir);
  ASSERT_EQ(resumed.status, 0) << resumed.err;

  EXPECT_EQ(state_hash(cut), state_hash(full));
  EXPECT_NE(state_hash(full), "none");
  expect_same_file(full / "series.csv", cut / "series.csv");
  expect_same_file(full / "series.pvd", cut / "series.pvd");
  expect_same_folder(full / "frames", cut / "frames");
  expect_same_folder(full / "images", cut / "images");
  // Frames at steps 0, 20, ..., 240: 13, each listed once.
  const std::string pvd = read_file(cut / "series.pvd");
  EXPECT_EQ(std::count(pvd.begin(), pvd.end(), '\n'), 5 + 2 * 13);
  const std::string series = read_file(cut / "series.csv");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 1 + 61);  // header, steps 0..240 by 4
  EXPECT_NE(read_file(cut / "manifest.json").find("\"resumed_from_step\": 100"), std::string::npos);

  // A finished run has nothing to resume.
  const Result again = run_quicksand("resume " + cut.string(), dir);
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("nothing to resume"), std::string::npos);
}

// A kill after the last step's checkpoint and before the final manifest: the folder holds every
// output and a "running" manifest; resume writes the complete manifest, the last step's
// statistics (contacts, overlap) as the uninterrupted run gave them, and only then says there is
// nothing left to resume.
TEST(Resume, KilledAfterTheLastCheckpointCompletesTheManifest) {
  const fs::path dir = scratch("resume_last");
  const std::string scene = example("cohesive_box_fill.toml");
  const fs::path full = dir / "full";
  const fs::path cut = dir / "cut";
  ASSERT_EQ(run_quicksand("run " + scene + schedule + " --out " + full.string(), dir).status, 0);
  ASSERT_EQ(
      run_quicksand("run " + scene + schedule + " --kill-after-step 240 --out " + cut.string(), dir)
          .status,
      137);
  EXPECT_NE(read_file(cut / "manifest.json").find("\"status\": \"running\""), std::string::npos);
  EXPECT_EQ(final_block(cut), "none");

  const Result resumed = run_quicksand("resume " + cut.string() + " -q", dir);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(resumed.out.find("nothing to resume"), std::string::npos) << resumed.out;
  EXPECT_NE(read_file(cut / "manifest.json").find("\"status\": \"complete\""), std::string::npos);
  // The fill has load-bearing contacts at its last step, so the comparison below holds a value.
  EXPECT_EQ(final_block(full).find("\"contacts\": 0,"), std::string::npos) << final_block(full);
  EXPECT_EQ(final_block(cut), final_block(full));
  expect_same_file(full / "series.csv", cut / "series.csv");
  expect_same_folder(full / "frames", cut / "frames");
  expect_same_folder(full / "images", cut / "images");

  const Result again = run_quicksand("resume " + cut.string(), dir);
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("nothing to resume"), std::string::npos);
}

TEST(Resume, KilledTwiceStillEqualsTheUninterruptedRun) {
  const fs::path dir = scratch("resume_twice");
  const std::string scene = example("settling_pile.toml");
  const std::string sets =
      " --set stop.steps=120 --set output.checkpoint_interval=0.3"
      " --set output.frame_interval=0.2 --set output.image_interval=0 -q";
  const fs::path full = dir / "full";
  const fs::path cut = dir / "cut";
  ASSERT_EQ(run_quicksand("run " + scene + sets + " --out " + full.string(), dir).status, 0);
  ASSERT_EQ(
      run_quicksand("run " + scene + sets + " --kill-after-step 45 --out " + cut.string(), dir)
          .status,
      137);
  ASSERT_EQ(run_quicksand("resume " + cut.string() + " -q --kill-after-step 95", dir).status, 137);
  ASSERT_EQ(run_quicksand("resume " + cut.string() + " -q", dir).status, 0);
  EXPECT_EQ(state_hash(cut), state_hash(full));
  expect_same_file(full / "series.csv", cut / "series.csv");
  expect_same_file(full / "series.pvd", cut / "series.pvd");
  expect_same_folder(full / "frames", cut / "frames");
}

// Ctrl-C (SIGINT) at a chosen step: the run checkpoints the step it is on and exits 130; resuming
// gives the uninterrupted result whichever the step was. The signal is raised by the process
// itself after that step (--interrupt-after-step, for tests), so the test does not depend on the
// machine's speed: the first step, one between checkpoints, one on a checkpoint, the one before
// the last.
TEST(Resume, InterruptedAtAChosenStepResumesExactly) {
  const fs::path dir = scratch("resume_interrupt");
  const std::string scene = example("settling_pile.toml");
  const std::string sets =
      " --set stop.steps=400 --set output.image_interval=0 --set output.checkpoint_interval=1 -q";
  const fs::path full = dir / "full";
  ASSERT_EQ(run_quicksand("run " + scene + sets + " --out " + full.string(), dir).status, 0);
  // The last step too: its checkpoint is the run's end, and the resume only completes the
  // manifest.
  for (const int step : {1, 137, 200, 399, 400}) {
    const fs::path cut = dir / ("cut_" + std::to_string(step));
    const Result interrupted = run_quicksand("run " + scene + sets + " --interrupt-after-step " +
                                                 std::to_string(step) + " --out " + cut.string(),
                                             dir);
    ASSERT_EQ(interrupted.status, 130) << step << ": " << interrupted.err;
    EXPECT_NE(interrupted.err.find("interrupted at step " + std::to_string(step) + ";"),
              std::string::npos)
        << interrupted.err;
    EXPECT_NE(read_file(cut / "manifest.json").find("\"status\": \"interrupted\""),
              std::string::npos);
    ASSERT_EQ(run_quicksand("resume " + cut.string() + " -q", dir).status, 0) << step;
    EXPECT_EQ(state_hash(cut), state_hash(full)) << step;
    EXPECT_EQ(final_block(cut), final_block(full)) << step;
    expect_same_file(full / "series.csv", cut / "series.csv");
    expect_same_file(full / "series.pvd", cut / "series.pvd");
    expect_same_folder(full / "frames", cut / "frames");
  }
}

TEST(Resume, DamagedCheckpointIsRefused) {
  const fs::path dir = scratch("resume_damaged");
  const fs::path run = dir / "run";
  ASSERT_EQ(run_quicksand("run " + example("settling_pile.toml") +
                              " --set stop.steps=20 -q --kill-after-step 15 --out " + run.string(),
                          dir)
                .status,
            137);
  std::string bytes = read_file(run / "checkpoint.qsc");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  std::ofstream(run / "checkpoint.qsc", std::ios::binary) << bytes;
  const Result r = run_quicksand("resume " + run.string(), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("checksum mismatch"), std::string::npos) << r.err;
  const Result none = run_quicksand("resume " + dir.string(), dir);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no checkpoint.qsc here"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace quicksand::test
