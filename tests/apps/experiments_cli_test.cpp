// The experiment commands turn every bad input away with one line, exit status 2 and nothing
// written (docs/experiment-runs.md), and each has its help. Their runs: experiments_runs_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_fixture.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;

TEST(Penetrate, BadInputIsOneLineAndWritesNothing) {
  const fs::path dir = scratch("penetrate_bad");
  const fs::path sample = make_sample(dir);
  const std::string s = sample.string();
  fs::create_directories(dir / "empty");
  expect_rejected(dir, "penetrate " + (dir / "empty").string() + " --force 1",
                  "not a sample folder: no sample.qsc");
  expect_rejected(dir, "penetrate " + (dir / "nowhere").string() + " --force 1", "no such folder");
  expect_rejected(dir, "penetrate " + s + "/summary.json --force 1", "not a folder");
  expect_rejected(dir, "penetrate " + s + " --force -1",
                  "--force expects the drive force over F_c, a finite number > 0, got '-1'");
  expect_rejected(dir, "penetrate " + s + " --force 0", "got '0'");
  expect_rejected(dir, "penetrate " + s + " --force nan", "got 'nan'");
  expect_rejected(dir, "penetrate " + s + " --force inf", "got 'inf'");
  expect_rejected(dir, "penetrate " + s + " --force lots", "got 'lots'");
  expect_rejected(dir, "penetrate " + s,
                  "missing required key 'penetration.force_over_cohesion' (the drive force over "
                  "F_c, given by --force F)");
  expect_rejected(dir, "penetrate " + s + " --force 1 --set penetration.max_tim=5",
                  "unknown key 'penetration.max_tim' (did you mean 'max_time'?)");
  expect_rejected(dir, "penetrate " + s + " --force 1 --set shear.depths=[0.5]",
                  "unknown key 'shear'");
  expect_rejected(dir, "penetrate " + s + " --force 1 --set penetration.intruder_x=1.5",
                  "penetration.intruder_x: expected a finite number in [0, 1)");
  expect_rejected(dir, "penetrate " + s + " --force 1 --set output.frame_interval=-1",
                  "output.frame_interval: expected a finite number >= 0");
  expect_rejected(dir, "penetrate " + s + " " + s + " --force 1", "expected one sample folder");
  // A truncated and a corrupted sample.
  for (const char* kind : {"truncated", "corrupted"}) {
    const fs::path bad = dir / kind;
    fs::create_directories(bad);
    fs::copy_file(sample / "summary.json", bad / "summary.json");
    std::string bytes = read_file(sample / "sample.qsc");
    if (std::string(kind) == "truncated") {
      bytes.resize(bytes.size() / 2);
    } else {
      bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x10);
    }
    std::ofstream(bad / "sample.qsc", std::ios::binary) << bytes;
    expect_rejected(dir, "penetrate " + bad.string() + " --force 1",
                    (bad / "sample.qsc").string() + ": not a valid checkpoint: ");
  }
}
TEST(ExperimentCommands, HaveHelp) {
  const fs::path dir = scratch("experiment_help");
  for (const char* command : {"penetrate", "pullout", "shear", "view"}) {
    const Result r = run_quicksand(std::string(command) + " --help", dir);
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_EQ(r.out.rfind(std::string("usage: quicksand ") + command, 0), 0u) << r.out;
  }
  const Result r = run_quicksand("--help", dir);
  for (const char* command : {"penetrate DIR", "pullout DIR", "shear DIR", "view DIR"})
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
}

}  // namespace
}  // namespace quicksand::test
