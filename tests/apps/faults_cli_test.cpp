// What `quicksand run` does when a step goes wrong numerically, and how it counts the steps that
// hit the sweep cap (docs/reliability.md, "Numerical faults").
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "run_quicksand.h"
#include "text/csv.h"
#include "text/json.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;

// A grain (radius 0.5) touching a wall at x = 2, and a prescribed ram (radius 0.5) driven into it
// at speed 1 from x = 0.003: they touch at t = 0.497 and the grain cannot give way, so the two
// overlaps (ram-grain, grain-wall) together grow by dt |v| = 0.01 a step: after step k they sum
// to 0.01 k - 0.497. The larger passes half the grain's radius, 0.25, no sooner than when the sum
// does (step 75) and no later than when the sum passes 0.5 (step 100); which pair it is, and
// when, is the solver's split of the infeasible pair of constraints. Checkpoints every 0.2 (20
// steps): the last good one is the last multiple of 20 before the faulty step.
const char* squeeze_scene = R"([world]
gravity = [0, 0]
[solver]
dt = 0.01
[[bodies]]
name = "ram"
position = [0.003, 0]
velocity = [1, 0]
motion = "prescribed"
[[bodies]]
name = "grain"
position = [1.5, 0]
[[walls]]
kind = "half_plane"
point = [2, 0]
normal = [-1, 0]
[stop]
steps = 200
[output]
checkpoint_interval = 0.2
frame_interval = 0
image_interval = 0
)";

// The number after `label` in `text` (0 when absent, which the checks below then fail).
double number_after(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  return at == std::string::npos ? 0.0 : std::stod(text.substr(at + label.size()));
}

TEST(NumericalFault, ARunawayOverlapStopsTheRunNamingTheStepAndTheDiscs) {
  const fs::path dir = scratch("fault_overlap");
  const fs::path scene = dir / "squeeze.toml";
  std::ofstream(scene) << squeeze_scene;
  const fs::path out = dir / "run";
  const Result r = run_quicksand("run " + scene.string() + " -q --out " + out.string(), dir);
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("quicksand: error: numerical fault at step ", 0), 0u) << r.err;
  const auto step = static_cast<int>(number_after(r.err, "numerical fault at step "));
  EXPECT_GE(step, 75) << r.err;
  EXPECT_LE(step, 100) << r.err;
  EXPECT_NEAR(number_after(r.err, "(t = "), 0.01 * step, 1e-9) << r.err;
  const bool ram =
      r.err.find("body 'ram' (disc 0) and body 'grain' (disc 1) overlap by ") != std::string::npos;
  const bool wall =
      r.err.find("body 'grain' (disc 1) and walls[0] overlap by ") != std::string::npos;
  EXPECT_TRUE(ram || wall) << r.err;
  const double overlap = number_after(r.err, " overlap by ");
  EXPECT_GT(overlap, 0.25) << r.err;
  EXPECT_LE(overlap, 0.01 * step - 0.497 + 1e-3) << r.err;  // printed to 3 digits
  const int kept = (step - 1) / 20 * 20;
  EXPECT_NE(r.err.find("its last good checkpoint (step " + std::to_string(kept) + ") is kept in " +
                       (out / "checkpoint.qsc").string()),
            std::string::npos)
      << r.err;
  const qs::text::Json manifest =
      qs::text::parse_json(read_file(out / "manifest.json"), "manifest.json");
  EXPECT_EQ(manifest.at("status"), "failed");
  EXPECT_NE(manifest.at("error").get<std::string>().find("numerical fault at step " +
                                                         std::to_string(step)),
            std::string::npos);
  // The checkpoint kept is the good one: resumed, the run meets the same fault at the same step.
  const Result again = run_quicksand("resume " + out.string() + " -q", dir);
  EXPECT_EQ(again.status, 1);
  EXPECT_EQ(again.err, r.err);
}

// One row of series.csv a step: the steps whose solve used every sweep and stayed above the
// tolerance are the ones at the cap, counted in the manifest and on the terminal alike.
TEST(SweepCap, StepsAtTheCapAreCountedInTheManifestAndOnTheTerminal) {
  const fs::path dir = scratch("sweep_cap");
  const fs::path out = dir / "run";
  const Result r =
      run_quicksand("run " + example("settling_pile.toml") +
                        " --set stop.steps=120 --set solver.min_sweeps=1 --set solver.max_sweeps=5"
                        " --set output.series_interval=0.01 --set output.frame_interval=0"
                        " --set output.image_interval=0 --out " +
                        out.string(),
                    dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<qs::text::CsvRecord> rows = qs::text::read_csv(read_file(out / "series.csv"));
  ASSERT_EQ(rows.size(), 122u);  // the header, step 0, steps 1-120
  const std::vector<std::string>& head = rows.front().fields;
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  std::uint64_t capped = 0;
  for (std::size_t k = 2; k < rows.size(); ++k) {
    const int sweeps = std::stoi(rows[k].fields.at(col("sweeps")));
    const double residual = std::stod(rows[k].fields.at(col("residual")));
    if (sweeps == 5 && residual > 1e-4) ++capped;  // settling_pile.toml: tolerance 1e-4
  }
  // The pile lands within the run: some steps are at the cap, and not all (the free fall before
  // the first contact needs no sweep).
  EXPECT_GT(capped, 0u);
  EXPECT_LT(capped, 120u);
  const qs::text::Json manifest =
      qs::text::parse_json(read_file(out / "manifest.json"), "manifest.json");
  EXPECT_EQ(manifest.at("steps_at_sweep_cap").get<std::uint64_t>(), capped);
  EXPECT_EQ(manifest.at("final").at("steps_at_sweep_cap").get<std::uint64_t>(), capped);
  EXPECT_NE(r.out.find("; " + std::to_string(capped) +
                       " of 120 steps at the sweep cap (solver.max_sweeps = 5)"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace quicksand::test
