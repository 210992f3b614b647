// The command line as a user meets it: help, version, bad input (one line, exit 2, nothing
// written), the examples, and the output folder rules.
#include <gtest/gtest.h>

#include "run_quicksand.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;

TEST(Cli, HelpAndVersion) {
  const fs::path dir = scratch("help");
  Result r = run_quicksand("--help", dir);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("run SCENE.toml"), std::string::npos);
  EXPECT_NE(r.out.find("resume DIR"), std::string::npos);
  for (const char* command :
       {"run --help", "resume --help", "check -h", "help run", "help", "help --help"}) {
    r = run_quicksand(command, dir);
    EXPECT_EQ(r.status, 0) << command;
    EXPECT_NE(r.out.find("usage: quicksand"), std::string::npos) << command;
  }
  r = run_quicksand("--version", dir);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("quicksand 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("git "), std::string::npos);
  r = run_quicksand("", dir);
  EXPECT_EQ(r.status, 2);
  r = run_quicksand("rnu x.toml", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("quicksand: error: unknown command 'rnu' (expected run, resume, check", 0),
            0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  r = run_quicksand("run " + example("settling_pile.toml") + " --ot x", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "quicksand: error: quicksand run: unknown option '--ot' (did you mean '--out'?)\n");
}

// Each class of bad input: exit status 2, one line on stderr naming the place, no output folder.
void expect_rejected(const std::string& args, const std::string& expected_part) {
  // A folder of its own: ctest runs tests in parallel processes.
  static int calls = 0;
  const fs::path dir =
      scratch(std::string("bad_") + testing::UnitTest::GetInstance()->current_test_info()->name() +
              "_" + std::to_string(calls++));
  const fs::path out = dir / "out";
  const Result r = run_quicksand(args + " --out " + out.string(), dir);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_EQ(r.err.rfind("quicksand: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(expected_part), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << args;
}

TEST(Cli, BadInputIsOneLineAndWritesNothing) {
  const std::string pile = example("settling_pile.toml");
  expect_rejected("run " + pile + " --set solver.dtt=0.1",
                  "--set solver.dtt=0.1: unknown key 'solver.dtt' (did you mean 'dt'?)");
  expect_rejected("run " + pile + " --set solver.dt=-0.01",
                  "solver.dt: expected a finite number > 0, got -0.01");
  expect_rejected("run " + pile + " --set material.friction=-1",
                  "material.friction: expected a finite number >= 0, got -1");
  expect_rejected("run " + pile + " --set particles.0.radius=-1",
                  "particles[0].radius: expected a finite number > 0, got -1");
  expect_rejected("run " + pile + " --set particles.0.count=many",
                  "particles[0].count: expected an integer");
  expect_rejected(
      "run " + pile + " --set particles.0.spacing=0.5",
      "settling_pile.toml:19:1 [particles[0]] 'pile' disc 278: initial overlap of 0.698711 "
      "with disc 279 of the same block");
  expect_rejected("run " + pile + " --set particles.0.kind=file",
                  "missing required key 'particles[0].path'");
  expect_rejected("run /no/such/scene.toml", "/no/such/scene.toml: cannot read");
  expect_rejected("run " + pile + " --set stop={}", "missing required key 'stop.time'");
}

TEST(Cli, MalformedSceneAndParticleFiles) {
  const fs::path dir = scratch("malformed");
  std::ofstream(dir / "broken.toml") << "[solver]\ndt = 0.01\n[[particles]\n";
  expect_rejected("run " + (dir / "broken.toml").string(), "broken.toml:3:");
  std::ofstream(dir / "grains.txt") << "1 1 0.5\n3 1 0.5\n5 1 oops\n";
  std::ofstream(dir / "import.toml")
      << "[[particles]]\nkind = 'file'\npath = 'grains.txt'\n[stop]\nsteps = 5\n";
  expect_rejected("run " + (dir / "import.toml").string(),
                  "grains.txt:3:5: expected a finite number (r), got 'oops'");
  std::ofstream(dir / "missing.toml")
      << "[[particles]]\nkind = 'file'\npath = 'nonexistent.txt'\n[stop]\nsteps = 5\n";
  expect_rejected("run " + (dir / "missing.toml").string(),
                  "particles[0].path: " + (dir / "nonexistent.txt").string() +
                      ": cannot read: No such file or directory");
}

TEST(Cli, CheckValidatesWithoutWriting) {
  const fs::path dir = scratch("check");
  const Result r = run_quicksand("check " + example("cohesive_box_fill.toml"), dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("OK: 221 discs, 3 walls, 1 bodies"), std::string::npos) << r.out;
}

// Every example runs (shortened) and writes the outputs its schedule asks for.
void run_example(const std::string& name, const std::string& sets) {
  const fs::path dir = scratch("example_" + name);
  const fs::path out = dir / "run";
  const Result r =
      run_quicksand("run " + example(name) + " " + sets + " --out " + out.string(), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* file : {"series.csv", "series.pvd", "manifest.json", "checkpoint.qsc",
                           "scene.toml", "scene.resolved.toml", "frames/particles_000000.vtp",
                           "frames/contacts_000001.vtp", "images/image_000000.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << name << ": " << file;
  }
  const std::string manifest = read_file(out / "manifest.json");
  EXPECT_NE(manifest.find("\"status\": \"complete\""), std::string::npos);
  EXPECT_NE(manifest.find("\"state_hash\""), std::string::npos);
  // Not a terminal: plain log lines, and the summary on stdout.
  EXPECT_NE(r.err.find("quicksand: 100%"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("after "), std::string::npos);
}

TEST(Examples, SettlingPile) {
  run_example("settling_pile.toml", "--set stop.time=0.5");
}
TEST(Examples, CohesiveBoxFill) {
  run_example("cohesive_box_fill.toml", "--set stop.time=0.5");
}
TEST(Examples, Settle2dJitterImport) {
  run_example("settle2d_jitter_1000.toml", "--set stop.steps=20 --set output.frame_interval=0.1");
}

TEST(Cli, QuietPrintsNothing) {
  const fs::path dir = scratch("quiet");
  const Result r = run_quicksand("run " + example("settling_pile.toml") +
                                     " --set stop.steps=5 --quiet --out " + (dir / "run").string(),
                                 dir);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
}

TEST(Cli, OutputFolderIsNeverMixedWithOtherFiles) {
  const fs::path dir = scratch("folder");
  const std::string run = "run " + example("settling_pile.toml") + " --set stop.steps=5 -q --out ";
  fs::create_directories(dir / "other");
  std::ofstream(dir / "other" / "notes.txt") << "mine\n";
  Result r = run_quicksand(run + (dir / "other").string(), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("holds no quicksand run"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "other" / "notes.txt"));
  ASSERT_EQ(run_quicksand(run + (dir / "run").string(), dir).status, 0);
  r = run_quicksand(run + (dir / "run").string(), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("add --replace"), std::string::npos) << r.err;
  EXPECT_EQ(run_quicksand(run + (dir / "run").string() + " --force", dir).status, 0);
}

}  // namespace
}  // namespace quicksand::test
