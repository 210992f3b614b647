// The experiments' runs (docs/experiment-runs.md): penetrate, pullout and shear write their run
// folders with the values their specifications give, a killed run resumes to the same files bit
// for bit, and view writes the page of a run. Tiny samples and short runs; labelled slow, since
// under the sanitizers each run costs ten times as much.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli_fixture.h"
#include "io/vtk.h"
#include "text/files.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;
using qs::text::Json;

// Short: the intruder moves for half a time unit; frames every 0.05.
const std::string short_push =
    " --force 3 --set penetration.max_time=0.5 --set output.frame_interval=0.05"
    " --set output.image_interval=0.25 --set output.checkpoint_interval=0.15";

// Wall-clock seconds, wherever they are, differ from run to run.
void erase_seconds(Json& j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [key, value] : j.items())
      erase_seconds(value);
  } else if (j.is_array()) {
    for (Json& item : j)
      erase_seconds(item);
  }
}

void expect_same_tree(const fs::path& a, const fs::path& b) {
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    const std::string name = rel.string();
    if (name == "manifest.json" || name == "checkpoint.qsc" || name == "summary.json" ||
        name == "view.html") {
      continue;  // wall-clock times and the session differ
    }
    EXPECT_TRUE(read_file(e.path()) == read_file(b / rel)) << name << " differs";
  }
  Json sa = json_of(a / "summary.json"), sb = json_of(b / "summary.json");
  erase_seconds(sa);
  erase_seconds(sb);
  EXPECT_EQ(sa, sb);
}

TEST(Penetrate, WritesARunFolderWhoseValuesAgree) {
  const fs::path dir = scratch("penetrate");
  const fs::path sample = make_sample(dir);
  const fs::path run = dir / "run";
  const Result r =
      run_quicksand("penetrate " + sample.string() + short_push + " --out " + run.string(), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("F_d/F_c = 3: w/w_T = "), std::string::npos) << r.out;
  for (const char* file :
       {"summary.json", "series.csv", "series.pvd", "manifest.json", "checkpoint.qsc",
        "experiment.toml", "frames/particles_000000.vtp", "frames/contacts_000009.vtp",
        "images/image_000000.png", "images/image_000002.png"}) {
    EXPECT_TRUE(fs::exists(run / file)) << file;
  }
  const Json s = json_of(run / "summary.json");
  const Json prepared = json_of(sample / "summary.json");
  EXPECT_EQ(s.at("force_over_cohesion").get<double>(), 3.0);
  // The same measurement of the same sample: the same bits.
  EXPECT_EQ(s.at("volume_fraction").get<double>(), prepared.at("volume_fraction").get<double>());
  EXPECT_EQ(s.at("cohesion_force").get<double>(), prepared.at("cohesive_force").get<double>());
  EXPECT_EQ(s.at("drive_force").get<double>(), 3.0 * prepared.at("cohesive_force").get<double>());
  EXPECT_TRUE(s.at("has_plateau").is_boolean());
  EXPECT_TRUE(s.at("reached_floor").is_boolean());
  EXPECT_EQ(s.at("average_velocity").is_null(), !s.at("has_plateau").get<bool>());
  EXPECT_EQ(s.at("stop"), "max_time");
  const long broken = s.at("bonds_broken").get<long>();
  EXPECT_GE(broken, 0);
  EXPECT_LE(broken, s.at("bonds_initial").get<long>());
  // The series ends at the final state: its last row is the summary's depth and bonds, and the
  // run lasted from its first row to its last.
  const auto series = csv_of(run / "series.csv");
  const std::size_t last = series.size() - 1;
  ASSERT_GT(last, 45u);  // a sample every 0.01 for half a time unit
  EXPECT_EQ(column(series, last, "depth_weight_fraction"),
            s.at("depth_weight_fraction").get<double>());
  EXPECT_EQ(column(series, last, "bonds_broken"), static_cast<double>(broken));
  EXPECT_EQ(column(series, last, "time") - column(series, 1, "time"), s.at("time").get<double>());
  EXPECT_GE(s.at("time").get<double>(), 0.5);
  // The energy budget (docs/experiments.md eqs. E11-E12) came through the command's steps: it
  // closes to round-off, as run_penetration's does (tests/experiments/penetration_test.cpp), and
  // series.csv's last row holds the summary's.
  const Json& e = s.at("energy");
  const double input = e.at("drive").get<double>() + e.at("grain_gravity").get<double>();
  EXPECT_GT(e.at("drive").get<double>(), 0.0);  // the intruder moved down under F_d
  EXPECT_LT(std::abs(e.at("residual").get<double>()), 1e-9 * input);
  EXPECT_EQ(column(series, last, "energy_drive"), e.at("drive").get<double>());
  const double w = s.at("depth_weight_fraction").get<double>();
  EXPECT_GE(w, 0.0);
  EXPECT_LE(w, 1.0);
  const Json m = json_of(run / "manifest.json");
  EXPECT_EQ(m.at("status"), "complete");
  EXPECT_EQ(m.at("experiment"), "penetration");
  EXPECT_EQ(m.at("intruder").get<int>(), 60);  // the intruder is the disc added last
  // A cohesive sample with rolling friction: the default kernel runs `fast`.
  EXPECT_EQ(m.at("solver_kernel").at("setting"), "auto");
  EXPECT_EQ(m.at("solver_kernel").at("in_use"), "fast");
  EXPECT_EQ(m.at("parameters").at("penetration").at("max_time").get<double>(), 0.5);
  EXPECT_EQ(m.at("outputs").at("frames").get<int>(), 11);  // every 0.05 and the end

  // view: the page of the run, with every frame.
  const Result v = run_quicksand("view " + run.string(), dir);
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_NE(v.out.find("11 frames, 61 discs"), std::string::npos) << v.out;
  const std::string page = read_file(run / "view.html");
  EXPECT_EQ(page.find("/*QS_VIEWER_DATA*/"), std::string::npos);
  EXPECT_NE(page.find("\"intruder\":60"), std::string::npos);
  const Result none = run_quicksand("view " + sample.string(), dir);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no series.pvd here"), std::string::npos) << none.err;
  // A series.pvd that names a frame outside the run folder (a device that never ends, a file
  // elsewhere) is refused with one line; nothing outside the folder is read.
  for (const std::string frame : {"/dev/zero", "../sample/summary.json"}) {
    const fs::path copy = dir / "outside";
    fs::remove_all(copy);
    fs::copy(run, copy, fs::copy_options::recursive);
    qs::text::write_file_atomic(copy / "series.pvd",
                                "<DataSet timestep=\"0\" part=\"0\" file=\"" + frame + "\"/>\n");
    const Result outside = run_quicksand("view " + copy.string(), dir);
    EXPECT_EQ(outside.status, 2) << frame;
    EXPECT_NE(outside.err.find("is outside the run folder"), std::string::npos) << outside.err;
  }

  // The default folder: out/<sample folder name>_F<force>, below the current folder.
  const Result d = run_quicksand("penetrate " + sample.string() + short_push + " -q", dir);
  EXPECT_EQ(d.status, 0) << d.err;
  EXPECT_TRUE(fs::exists(fs::path(QS_SOURCE_DIR) / "out" / "sample_F3" / "summary.json"));
  fs::remove_all(fs::path(QS_SOURCE_DIR) / "out" / "sample_F3");
}
TEST(Penetrate, KilledAndResumedEqualsTheUninterruptedRun) {
  const fs::path dir = scratch("penetrate_resume");
  const fs::path sample = make_sample(dir);
  // With a solver tolerance of the run's own, which the resumed run must keep too.
  const std::string push =
      "penetrate " + sample.string() + short_push + " --set penetration.tolerance=3e-5 -q --out ";
  ASSERT_EQ(run_quicksand(push + (dir / "full").string(), dir).status, 0);
  const Result killed =
      run_quicksand(push + (dir / "cut").string() + " --kill-after-step 700", dir);
  ASSERT_EQ(killed.status, 137) << killed.err;
  EXPECT_EQ(json_of(dir / "cut" / "manifest.json").at("status"), "running");
  EXPECT_FALSE(fs::exists(dir / "cut" / "summary.json"));
  const Result resumed = run_quicksand("resume " + (dir / "cut").string() + " -q", dir);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  expect_same_tree(dir / "full", dir / "cut");
  EXPECT_TRUE(json_of(dir / "cut" / "manifest.json").at("resumed_from_step").is_number());
  const Result again = run_quicksand("resume " + (dir / "cut").string(), dir);
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("nothing to resume"), std::string::npos) << again.out;
  // An earlier run is replaced only when asked (prepare's test replaces one).
  const Result refused = run_quicksand(push + (dir / "full").string(), dir);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("add --replace"), std::string::npos) << refused.err;
}
TEST(Pullout, FromAPenetrationRunAndResumed) {
  const fs::path dir = scratch("pullout");
  const fs::path sample = make_sample(dir);
  const fs::path run = dir / "run";
  ASSERT_EQ(
      run_quicksand("penetrate " + sample.string() + short_push + " -q --out " + run.string(), dir)
          .status,
      0);
  // A short relaxation and a quick ramp from 20 W_I, doubling every time unit.
  const std::string pull = "pullout " + run.string() +
                           " --set pullout.relax_time=1 --set pullout.start_over_weight=20"
                           " --set pullout.doubling_time=1 -q --out ";
  const Result r = run_quicksand(pull + (dir / "pull").string(), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const Json pen = json_of(run / "summary.json");
  const Json s = json_of(dir / "pull" / "summary.json");
  EXPECT_EQ(s.at("force_over_cohesion").get<double>(), 3.0);
  const double f = s.at("pull_force").get<double>();
  EXPECT_EQ(s.at("pull_force_over_drive").get<double>(), f / pen.at("drive_force").get<double>());
  EXPECT_EQ(s.at("pull_force_over_weight").get<double>(),
            f / pen.at("intruder_weight").get<double>());
  EXPECT_EQ(s.at("pull_force_over_cohesion").get<double>(),
            f / pen.at("cohesion_force").get<double>());
  // The ramp F(t) = F_0 2^(t / T_2), F_0 = 20 W_I (eq. E7), and the escape at a rise of one mean
  // grain diameter (escape_distance = 1): the last row is past it, every earlier one short of it.
  const auto series = csv_of(dir / "pull" / "series.csv");
  const std::size_t last = series.size() - 1;
  ASSERT_GT(last, 2u);
  const double w = pen.at("intruder_weight").get<double>();
  // A row is written after its step: its force is F(t) of that step's start, at most one step
  // (dt_max = 0.002) before the row's time.
  for (const std::size_t row : {std::size_t{1}, last}) {
    const double t = column(series, row, "time");
    EXPECT_LE(column(series, row, "force"), 20 * w * std::exp2(t) * (1 + 1e-12)) << row;
    EXPECT_GE(column(series, row, "force"), 20 * w * std::exp2(t - 0.002)) << row;
  }
  ASSERT_TRUE(s.at("escaped").get<bool>());
  const auto frame =
      qs::io::read_vtp_arrays(read_file(dir / "pull" / "frames" / "particles_000000.vtp"), "frame");
  const std::vector<double>& radius = frame.at("radius");
  double mean = 0.0;
  for (std::size_t i = 0; i + 1 < radius.size(); ++i)  // the grains: every disc but the intruder
    mean += radius[i] / static_cast<double>(radius.size() - 1);
  const double escape = 2.0 * mean;
  EXPECT_GE(column(series, last, "rise"), escape);
  for (std::size_t row = 1; row < last; ++row) {
    if (column(series, row, "time") == column(series, last, "time")) continue;
    EXPECT_LT(column(series, row, "rise"), escape) << row;
  }
  EXPECT_EQ(json_of(dir / "pull" / "manifest.json").at("experiment"), "pullout");

  const Result killed =
      run_quicksand(pull + (dir / "cut").string() + " --kill-after-step 100", dir);
  ASSERT_EQ(killed.status, 137) << killed.err;
  ASSERT_EQ(run_quicksand("resume " + (dir / "cut").string() + " -q", dir).status, 0);
  expect_same_tree(dir / "pull", dir / "cut");

  expect_rejected(dir, "pullout " + sample.string(), "no checkpoint.qsc here");
  expect_rejected(dir, "pullout " + run.string() + " --set pullout.doubling_time=0",
                  "pullout.doubling_time: expected a finite number > 0, got 0");
  expect_rejected(dir, "pullout " + run.string() + " --set penetration.max_time=1",
                  "unknown key 'penetration'");
  expect_rejected(dir, "pullout " + (dir / "pull").string(), "a pullout run, not a penetration");
}
TEST(Shear, IntactAndCollapsedProfilesAndResume) {
  const fs::path dir = scratch("shear");
  const fs::path sample = make_sample(dir);
  // A ramp doubling every half time unit fails the bands sooner.
  const std::string shear =
      "shear " + sample.string() + " --depths 0.3,0.7 --set shear.doubling_time=0.5 -q --out ";
  ASSERT_EQ(run_quicksand(shear + (dir / "full").string(), dir).status, 0);
  const Json s = json_of(dir / "full" / "summary.json");
  ASSERT_EQ(s.at("intact").size(), 2u);
  ASSERT_EQ(s.at("collapsed").size(), 2u);
  for (const char* state : {"intact", "collapsed"}) {
    const Json& p = s.at(state);
    EXPECT_EQ(p[0].at("depth_fraction").get<double>(), 0.3);
    EXPECT_EQ(p[1].at("depth_fraction").get<double>(), 0.7);
    // More overburden deeper down (sigma_v = weight above / width).
    EXPECT_GT(p[1].at("normal_stress").get<double>(), p[0].at("normal_stress").get<double>());
    EXPECT_TRUE(p[0].at("failed").get<bool>());
  }
  // docs/experiments.md section 4: the bonded network is stronger than the collapsed sample.
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(s["intact"][k]["shear_strength"].get<double>(),
              s["collapsed"][k]["shear_strength"].get<double>());
  }
  EXPECT_EQ(csv_of(dir / "full" / "series.csv").size(), 5u);  // header, 2 depths x 2 states
  EXPECT_EQ(json_of(dir / "full" / "manifest.json").at("outputs").at("frames").get<int>(), 2);
  ASSERT_EQ(run_quicksand(shear + (dir / "cut").string() + " --kill-after-step 3", dir).status,
            137);
  ASSERT_EQ(run_quicksand("resume " + (dir / "cut").string() + " -q", dir).status, 0);
  expect_same_tree(dir / "full", dir / "cut");
  expect_rejected(dir, "shear " + sample.string() + " --depths 0.3,1.2",
                  "--depths expects depth fractions in (0, 1) separated by commas, got '1.2'");
  expect_rejected(dir, "shear " + sample.string() + " --depths 0.3,,0.5", "got ''");
  expect_rejected(dir, "shear " + sample.string() + " --set shear.depths=[]",
                  "shear.depths: expected a non-empty array");
  expect_rejected(dir, "shear " + sample.string() + " --force 1", "unknown option '--force'");
}
}  // namespace
}  // namespace quicksand::test
