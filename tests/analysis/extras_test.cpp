// The analysis of the extras (docs/analysis.md section 4b) on records of known answers, and their
// tables written and read back.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/extras.h"

namespace qs::analysis {
namespace {

TEST(Extras, PulloutMeansOverTheEscapedRuns) {
  const std::vector<PulloutRecord> p = {{.sample_seed = 1,
                                         .density_label = "max",
                                         .force_over_cohesion = 1.0,
                                         .escaped = true,
                                         .pull_force_over_drive = 2.0,
                                         .pull_force_over_weight = 20.0,
                                         .pull_force_over_cohesion = 2.0,
                                         .bonds_restored = 10},
                                        {.sample_seed = 2,
                                         .density_label = "max",
                                         .force_over_cohesion = 1.0,
                                         .escaped = true,
                                         .pull_force_over_drive = 4.0,
                                         .pull_force_over_weight = 40.0,
                                         .pull_force_over_cohesion = 4.0,
                                         .bonds_restored = 12},
                                        {.sample_seed = 3,
                                         .density_label = "max",
                                         .force_over_cohesion = 1.0,
                                         .escaped = false,
                                         .pull_force_over_drive = 100.0,
                                         .pull_force_over_weight = 1000.0,
                                         .pull_force_over_cohesion = 100.0,
                                         .bonds_restored = 9}};
  const ExtrasReport r = analyze_extras(p, {}, {});
  EXPECT_EQ(r.pullouts, 3u);
  EXPECT_EQ(r.escaped, 2u);
  ASSERT_TRUE(r.pull_over_drive);
  EXPECT_DOUBLE_EQ(r.pull_over_drive->mean, 3.0);
  // Probable error sigma / sqrt(n - 1) with sigma = 1.
  EXPECT_DOUBLE_EQ(*r.pull_over_drive->error, 1.0);
  EXPECT_EQ(r.notes.size(), 1u);  // the one that never escaped
}

TEST(Extras, ShearLinesRecoverInterceptAndSlope) {
  std::vector<ShearRecord> s;
  for (double sigma : {1.0, 2.0, 3.0, 4.0}) {
    s.push_back({.sample_seed = 1,
                 .state = "collapsed",
                 .depth_fraction = sigma / 5,
                 .depth = sigma,
                 .normal_stress = sigma,
                 .shear_strength = 0.6 * sigma,
                 .failed = true,
                 .bonds_across = 0});
    s.push_back({.sample_seed = 1,
                 .state = "intact",
                 .depth_fraction = sigma / 5,
                 .depth = sigma,
                 .normal_stress = sigma,
                 .shear_strength = 50.0 + 0.1 * sigma,
                 .failed = true,
                 .bonds_across = 5});
  }
  // A test that did not fail carries no strength and stays out of the line.
  s.push_back({.sample_seed = 1,
               .state = "intact",
               .depth_fraction = 0.9,
               .depth = 9.0,
               .normal_stress = 9.0,
               .shear_strength = 1e6,
               .failed = false,
               .bonds_across = 5});
  const ExtrasReport r = analyze_extras({}, s, {});
  ASSERT_TRUE(r.shear_collapsed);
  EXPECT_NEAR(r.shear_collapsed->slope, 0.6, 1e-12);
  EXPECT_NEAR(r.shear_collapsed->intercept, 0.0, 1e-12);
  EXPECT_NEAR(*r.shear_collapsed->slope_error, 0.0, 1e-12);
  EXPECT_NEAR(r.shear_collapsed->ratio.mean, 0.6, 1e-12);
  ASSERT_TRUE(r.shear_intact);
  EXPECT_EQ(r.shear_intact->points, 4u);
  EXPECT_NEAR(r.shear_intact->intercept, 50.0, 1e-9);
  EXPECT_NEAR(r.shear_intact->slope, 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(r.shear_intact->normal_stress_max, 4.0);
}

TEST(Extras, DragComparesTheSameForceWithAndWithout) {
  std::vector<DragRecord> d;
  for (std::uint64_t seed : {1u, 2u}) {
    for (bool drag : {false, true}) {
      DragRecord x{
          .sample_seed = seed,
          .density_label = "max",
          .force_over_cohesion = 1.0,
          .drag = drag,
          .viscosity = drag ? 0.2 : 0.0,
          .depth_weight_fraction = 0.5 + (drag ? 0.01 : 0.0) + 0.1 * static_cast<double>(seed),
          .average_velocity = {},
          .bonds_broken = 3};
      if (!drag) x.average_velocity = 8.0;
      d.push_back(x);
    }
  }
  d.push_back({.sample_seed = 1,
               .density_label = "max",
               .force_over_cohesion = 2.0,
               .drag = true,
               .viscosity = 0.2,
               .depth_weight_fraction = 0.7,
               .average_velocity = {},
               .bonds_broken = 1});
  const ExtrasReport r = analyze_extras({}, {}, d);
  ASSERT_EQ(r.drag.size(), 1u);  // F = 2 has no run without drag
  EXPECT_EQ(r.notes.size(), 1u);
  EXPECT_NEAR(r.drag[0].depth_without.mean, 0.65, 1e-12);
  EXPECT_NEAR(r.drag[0].depth_with.mean, 0.66, 1e-12);
  ASSERT_TRUE(r.drag[0].speed_without);
  EXPECT_FALSE(r.drag[0].speed_with);  // no plateau with drag
}

TEST(Extras, TablesReadBackWhatTheStudyWrote) {
  const PulloutRecord p{.sample_seed = 7,
                        .density_label = "0.400",
                        .force_over_cohesion = 0.6,
                        .escaped = true,
                        .pull_force_over_drive = 2.5,
                        .pull_force_over_weight = 31.25,
                        .pull_force_over_cohesion = 1.5,
                        .bonds_restored = 42};
  const auto back = parse_pullout_csv(pullout_csv_header() + format_pullout_row(p), "p.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].sample_seed, 7u);
  EXPECT_EQ(back[0].density_label, "0.400");
  EXPECT_EQ(back[0].pull_force_over_weight, 31.25);
  EXPECT_EQ(back[0].bonds_restored, 42);
  const ShearRecord s{.sample_seed = 3,
                      .state = "intact",
                      .depth_fraction = 0.2,
                      .depth = 9.5,
                      .normal_stress = 4.0,
                      .shear_strength = 100.0,
                      .failed = true,
                      .bonds_across = 11};
  const auto shear = parse_shear_csv(shear_csv_header() + format_shear_row(s), "s.csv");
  ASSERT_EQ(shear.size(), 1u);
  EXPECT_EQ(shear[0].state, "intact");
  EXPECT_EQ(shear[0].shear_strength, 100.0);
  EXPECT_THROW(parse_shear_csv(shear_csv_header() + "3,melted,0.2,9.5,4,100,1,11\n", "s.csv"),
               TableError);
  DragRecord g{.sample_seed = 2,
               .density_label = "max",
               .force_over_cohesion = 1.0,
               .drag = true,
               .viscosity = 0.23,
               .depth_weight_fraction = 0.4,
               .average_velocity = {},
               .bonds_broken = 5};
  auto drag = parse_drag_csv(drag_csv_header() + format_drag_row(g), "d.csv");
  ASSERT_EQ(drag.size(), 1u);
  EXPECT_FALSE(drag[0].average_velocity);
  EXPECT_TRUE(drag[0].drag);
  g.average_velocity = 3.5;
  drag = parse_drag_csv(drag_csv_header() + format_drag_row(g), "d.csv");
  EXPECT_EQ(*drag[0].average_velocity, 3.5);
}

}  // namespace
}  // namespace qs::analysis
