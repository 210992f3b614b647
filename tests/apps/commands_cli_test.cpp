// The commands that prepare and study, as a user meets them: prepare (one sample, --seeds,
// replacing an earlier preparation), study (every kind of error in a study file is one line,
// exit 2 and nothing written) and reproduce (a preset made tiny with --set, and its errors).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

#include "cli_fixture.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;
using qs::text::Json;

TEST(Prepare, OneSampleAndItsSummary) {
  const fs::path dir = scratch("prepare_one");
  const fs::path out = dir / "sample";
  const Result r = run_quicksand("prepare " + example("prepare.toml") + tiny_sample +
                                     " --set settling.bond_number=1234.5 --out " + out.string(),
                                 dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("prepare: seed 1: 60 grains"), std::string::npos) << r.err;
  for (const char* file : {"sample.qsc", "summary.json", "fig1a.png", "fig1b.png"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const Json s = json_of(out / "summary.json");
  EXPECT_EQ(s.at("particles").get<int>(), 60);
  EXPECT_EQ(s.at("removed").get<int>(), 0);
  // Without tuning F_c is the settling value: Bo = F_c / (m g) = settling.bond_number.
  EXPECT_EQ(s.at("bond_number").get<double>(), 1234.5);
  EXPECT_NEAR(s.at("cohesive_force").get<double>() / s.at("mean_grain_weight").get<double>(),
              1234.5, 1e-9);
  const double nu = s.at("volume_fraction").get<double>();
  EXPECT_GT(nu, 0.0);
  EXPECT_LT(nu, 0.9069);  // below the densest packing of discs, pi / (2 sqrt 3)
  expect_rejected(dir, "prepare " + example("prepare.toml") + " --set deposition.grain=5",
                  "unknown key 'deposition.grain' (did you mean 'grains'?)");
  expect_rejected(dir, "prepare " + example("prepare.toml") + " --set deposition.radius_max=0.3",
                  "deposition.radius_max: expected a number >= radius_min");
  expect_rejected(dir, "prepare " + example("prepare.toml") + " --set deposition.layers=601",
                  "deposition.layers: expected at most grains (600)");
  expect_rejected(dir, "prepare " + example("prepare.toml") + " --set deposition.layers=0",
                  "deposition.layers: expected an integer in [1, 10000000], got 0");
  expect_rejected(dir, "prepare " + example("prepare.toml") + " --seeds 0",
                  "--seeds expects an integer in [1, 100000], got '0'");
}

TEST(Prepare, SeedsWriteTheRangesOverTheSeeds) {
  const fs::path dir = scratch("prepare_seeds");
  const fs::path out = dir / "seeds";
  const Result r = run_quicksand("prepare " + example("prepare.toml") + tiny_sample +
                                     " --seeds 2 --jobs 2 -q --out " + out.string(),
                                 dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = qs::text::read_csv(read_file(out / "seeds.csv"));
  ASSERT_EQ(rows.size(), 3u);  // header and seeds 1, 2
  EXPECT_EQ(rows[1].fields[0], "1");
  EXPECT_EQ(rows[2].fields[0], "2");
  const Json ranges = json_of(out / "seeds.json");
  EXPECT_EQ(ranges.at("samples").get<int>(), 2);
  // The ranges are those of the seeds' own summaries: the maximal density (before any removal)
  // and the minimal one (every loose end removed).
  for (const auto& [key, range] : {std::pair{"volume_fraction_before_removal", "max"},
                                   std::pair{"volume_fraction_minimal", "min"}}) {
    double lo = 1, hi = 0;
    for (const char* seed : {"seed_1", "seed_2"}) {
      const double nu = json_of(out / seed / "summary.json").at(key).get<double>();
      lo = std::min(lo, nu);
      hi = std::max(hi, nu);
    }
    const std::string name = std::string("volume_fraction_") + range;
    EXPECT_EQ(ranges.at(name + "_low").get<double>(), lo) << key;
    EXPECT_EQ(ranges.at(name + "_high").get<double>(), hi) << key;
  }
}

TEST(Prepare, ReplacesAnEarlierPreparationOnlyWhenAsked) {
  const fs::path dir = scratch("prepare_replace");
  const std::string prepare = "prepare " + example("prepare.toml") + tiny_sample + " -q --out ";
  const fs::path out = dir / "sample";
  ASSERT_EQ(run_quicksand(prepare + out.string(), dir).status, 0);
  Result r = run_quicksand(prepare + out.string(), dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("it holds an earlier run: add --replace"), std::string::npos) << r.err;
  EXPECT_EQ(run_quicksand(prepare + out.string() + " --force", dir).status, 0);
  EXPECT_EQ(run_quicksand(prepare + out.string() + " --replace", dir).status, 0);
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "mine\n";
  r = run_quicksand(prepare + (dir / "mine").string() + " --force", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("holds no quicksand run"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "mine" / "notes.txt"));
}

TEST(Study, ErrorsInTheStudyFile) {
  const fs::path dir = scratch("study_errors");
  auto study = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return "study " + (dir / name).string();
  };
  expect_rejected(dir, study("typo.toml", "[study]\nseed = 2\n"),
                  "unknown key 'study.seed' (did you mean 'seeds'?)");
  expect_rejected(dir, study("twice.toml", "[study]\ndensities = [\"max\", \"max\"]\n"),
                  "study.densities: lists 'max' twice");
  expect_rejected(dir, study("force.toml", "[study]\nforces = [0.5, -1]\n"),
                  "study.forces: expected every entry to be a finite number > 0");
  // Each force names its run folder by four decimals: two that share them are refused, two that
  // differ in the fourth are not (the next error is the later key's).
  expect_rejected(dir, study("same.toml", "[study]\nforces = [0.5, 0.50004]\n"),
                  "study.forces: expected forces that differ in their first four decimals, got "
                  "0.5 and 0.50004 (both F0.5000)");
  expect_rejected(dir,
                  study("fourth.toml",
                        "[study]\nforces = [0.5, 0.5001]\n[penetration]\n"
                        "max_time = 0\n"),
                  "penetration.max_time: expected a finite number > 0, got 0");
  expect_rejected(dir, study("drag.toml", "[drag]\nforces = [1, 1.00001]\n"),
                  "drag.forces: expected forces that differ in their first four decimals");
  expect_rejected(
      dir, study("density.toml", "[study]\ndensities = [\"dense\"]\n"),
      "study.densities: expected \"max\", \"min\" or a number in (0, 1), got \"dense\"");
  expect_rejected(dir, study("syntax.toml", "[study]\nseeds = \n"), "syntax.toml:2:");
  expect_rejected(dir, study("pen.toml", "[penetration]\nmax_time = 0\n"),
                  "penetration.max_time: expected a finite number > 0, got 0");
  // The study reads the penetrate command's keys (floor_margin too), with the same ranges.
  expect_rejected(dir, study("floor.toml", "[penetration]\nfloor_margin = -1\n"),
                  "penetration.floor_margin: expected a finite number >= 0, got -1");
  expect_rejected(dir, study("depth.toml", "[shear]\ndepths = [0.5, 1.0]\n"),
                  "shear.depths: expected every entry to be a finite number in (0, 1)");
  expect_rejected(dir, study("ok.toml", "") + " --set study.seeds=0",
                  "study.seeds: expected an integer in [1, 100000], got 0");
  expect_rejected(dir, "study " + (dir / "missing.toml").string(), "missing.toml: cannot read");
}

TEST(Reproduce, ATinyPresetFromNothingToTheReport) {
  const fs::path dir = scratch("reproduce");
  const fs::path out = dir / "quick";
  const Result r = run_quicksand(
      "reproduce --preset quick" + tiny_sample +
          " --set study.seeds=1 --set study.forces=[3.0] --set study.densities=['max']"
          " --set penetration.max_time=1 --set pullout.enabled=false --set shear.enabled=false"
          " --set drag.enabled=false --jobs 2 -q --out " +
          out.string(),
      dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto runs = qs::text::read_csv(read_file(out / "runs.csv"));
  ASSERT_EQ(runs.size(), 2u);  // header and the one run
  const Json run = json_of(out / "runs/max/seed_1_x0/F3.0000/summary.json");
  EXPECT_EQ(run.at("force_over_cohesion").get<double>(), 3.0);
  EXPECT_EQ(run.at("density_label"), "max");
  EXPECT_TRUE(fs::exists(out / "report" / "index.html"));
  // One penetration per density animated: the run's frames and page, copied into the report and
  // embedded in index.html.
  EXPECT_TRUE(fs::exists(out / "runs/max/seed_1_x0/F3.0000/frames/particles_000000.vtp"));
  const std::string view = read_file(out / "report" / "view_max.html");
  EXPECT_EQ(view, read_file(out / "runs/max/seed_1_x0/F3.0000/view.html"));
  const std::string index = read_file(out / "report" / "index.html");
  EXPECT_NE(index.find("One penetration per density"), std::string::npos);
  EXPECT_NE(index.find("<iframe title=\"density max\""), std::string::npos);
  EXPECT_EQ(json_of(out / "report" / "parameters.json").at("grains").get<int>(), 60);
  expect_rejected(dir, "reproduce --preset slow",
                  "--preset: expected 'quick', 'standard' or 'paper', got 'slow'");
  expect_rejected(dir, "reproduce " + example("study_quick.toml"),
                  "quicksand reproduce: takes no file (use --preset quick|standard|paper)");
  expect_rejected(dir, "reproduce --set study.forces=[]",
                  "study.forces: expected a non-empty array of numbers");
}

}  // namespace
}  // namespace quicksand::test
