// Averages, grouping, depth curves and the collapse measure (docs/analysis.md sections 1-2).
#include "analysis/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace qs::analysis {
namespace {

TEST(ProbableError, IsThePopulationSigmaOverRootNMinusOne) {
  // sigma^2 = <x^2> - <x>^2 = 7.5 - 6.25 = 1.25, so the error is sqrt(1.25 / 3) (eq. A2).
  const std::vector<double> x = {1.0, 2.0, 3.0, 4.0};
  const MeanWithError m = average_with_probable_error(x);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  ASSERT_TRUE(m.error);
  EXPECT_DOUBLE_EQ(*m.error, std::sqrt(1.25 / 3.0));
  EXPECT_EQ(m.count, 4u);
  // ... which is the sample standard deviation over sqrt(n), the usual standard error.
  EXPECT_NEAR(*m.error, std::sqrt((2.25 + 0.25 + 0.25 + 2.25) / 3.0) / 2.0, 1e-15);
}

TEST(ProbableError, OneValueHasNoErrorAndBadInputsThrow) {
  const std::vector<double> one = {0.7};
  const MeanWithError m = average_with_probable_error(one);
  EXPECT_DOUBLE_EQ(m.mean, 0.7);
  EXPECT_FALSE(m.error);
  EXPECT_THROW(average_with_probable_error(std::vector<double>{}), AnalysisError);
  EXPECT_THROW(average_with_probable_error(std::vector<double>{1.0, NAN}), AnalysisError);
}

RunResult run(const std::string& label, double nu, double force, double depth,
              std::optional<double> velocity, bool floor = false) {
  RunResult r;
  r.density_label = label;
  r.volume_fraction = nu;
  r.force_over_cohesion = force;
  r.depth_weight_fraction = depth;
  r.has_plateau = velocity.has_value();
  r.average_velocity = velocity.value_or(0.0);
  r.reached_floor = floor;
  return r;
}

TEST(GroupRuns, AveragesPerDensityAndForce) {
  const std::vector<RunResult> runs = {
      run("b", 0.40, 1.0, 0.2, -2.0),         run("a", 0.43, 1.0, 0.1, std::nullopt),
      run("a", 0.44, 1.0 + 1e-12, 0.3, -1.0), run("a", 0.42, 2.0, 0.5, -3.0, true),
      run("a", 0.43, 1.0, 0.2, std::nullopt),
  };
  const std::vector<ForceGroup> g = group_runs(runs);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].density_label, "a");
  EXPECT_DOUBLE_EQ(g[0].force_over_cohesion, 1.0);
  EXPECT_EQ(g[0].runs, 3u);
  EXPECT_EQ(g[0].plateau_runs, 1u);
  EXPECT_NEAR(g[0].depth.mean, 0.2, 1e-15);
  EXPECT_NEAR(g[0].volume_fraction.mean, (0.43 + 0.44 + 0.43) / 3.0, 1e-15);
  ASSERT_TRUE(g[0].speed);
  EXPECT_DOUBLE_EQ(g[0].speed->mean, 1.0);  // the magnitude of v_avg
  EXPECT_DOUBLE_EQ(g[1].force_over_cohesion, 2.0);
  EXPECT_EQ(g[1].floor_runs, 1u);
  EXPECT_EQ(g[2].density_label, "b");
  EXPECT_THROW(group_runs(std::vector<RunResult>{}), AnalysisError);
}

// w / w_T = f(F / nu^power) for nu in {0.35, 0.40, 0.43}: a perfect collapse under that scaling.
std::vector<Curve> scaled_family(int power) {
  const auto f = [](double x) { return x <= 1.0 ? 0.0 : 1.0 - std::exp(-(x - 1.0) / 3.0); };
  std::vector<ForceGroup> groups;
  for (double nu : {0.35, 0.40, 0.43}) {
    for (int i = 0; i <= 60; ++i) {
      ForceGroup g;
      g.density_label = "nu" + std::to_string(nu);
      g.force_over_cohesion = 0.05 * i;
      g.volume_fraction.mean = nu;
      g.runs = 1;
      g.depth.mean = f(g.force_over_cohesion / std::pow(nu, power));
      groups.push_back(g);
    }
  }
  return depth_curves(groups);
}

std::vector<Curve> scaled(const std::vector<Curve>& curves, int power) {
  std::vector<Curve> out;
  for (const Curve& c : curves)
    out.push_back(scale_force_by_volume_fraction(c, power));
  return out;
}

TEST(Collapse, TheRightScalingCollapsesAndTheOtherDoesNot) {
  for (int truth : {1, 2}) {
    const std::vector<Curve> curves = scaled_family(truth);
    ASSERT_EQ(curves.size(), 3u);
    EXPECT_NEAR(curves[0].volume_fraction, 0.35, 1e-15);
    const CollapseSummary right = summarize_collapse(scaled(curves, truth));
    const CollapseSummary wrong = summarize_collapse(scaled(curves, 3 - truth));
    // Only the piecewise-linear interpolation between force steps of 0.05 spoils the collapse.
    EXPECT_LT(right.all.quality, 1e-4) << "power " << truth;
    EXPECT_GT(wrong.all.quality, 100.0 * right.all.quality) << "power " << truth;
    EXPECT_GT(wrong.all.quality, 3e-4);
  }
}

TEST(Collapse, HalvesSplitTheCommonRange) {
  const std::vector<Curve> curves = scaled(scaled_family(1), 1);
  const Range r = common_range(curves);
  // Every curve ends at F = 3; divided by nu, the common range is [0, 3 / 0.43].
  EXPECT_DOUBLE_EQ(r.lower, 0.0);
  EXPECT_NEAR(r.upper, 3.0 / 0.43, 1e-12);
  const CollapseSummary s = summarize_collapse(curves);
  EXPECT_DOUBLE_EQ(s.small_forces.range.upper, s.large_forces.range.lower);
  EXPECT_NEAR(s.small_forces.range.upper, 0.5 * r.upper, 1e-12);
}

TEST(Collapse, SpreadOfShiftedLinesIsKnown) {
  // Two lines y = x and y = x + d over [1, 3]: variance between them d^2 / 4 everywhere; the
  // squared mean (x + d/2)^2 averaged over 3 evenly spaced samples 1, 2, 3 with d = 0.2.
  Curve a{"a", 1.0, {{0.0, 0.0, {}}, {4.0, 4.0, {}}}};
  Curve b{"b", 1.0, {{0.0, 0.2, {}}, {4.0, 4.2, {}}}};
  const std::vector<Curve> curves = {a, b};
  const CollapseQuality q = measure_collapse(curves, {1.0, 3.0}, 3);
  const double expected = 0.01 / ((1.1 * 1.1 + 2.1 * 2.1 + 3.1 * 3.1) / 3.0);
  EXPECT_NEAR(q.quality, expected, 1e-14);
}

TEST(Collapse, HalvesShareTheWholeRangeScale) {
  // A constant offset d: the same spread d^2 / 4 in both halves, so equal qualities, each the
  // spread over the whole range's mean of (x + d/2)^2.
  Curve a{"a", 1.0, {{0.0, 0.0, {}}, {4.0, 4.0, {}}}};
  Curve b{"b", 1.0, {{0.0, 0.2, {}}, {4.0, 4.2, {}}}};
  const std::vector<Curve> curves = {a, b};
  const CollapseSummary s = summarize_collapse(curves, 5);  // x = 0, 1, 2, 3, 4
  const double scale = (0.01 + 1.21 + 4.41 + 9.61 + 16.81) / 5.0;
  EXPECT_NEAR(s.all.quality, 0.01 / scale, 1e-14);
  EXPECT_NEAR(s.small_forces.quality, 0.01 / scale, 1e-14);
  EXPECT_NEAR(s.large_forces.quality, 0.01 / scale, 1e-14);
}

TEST(Collapse, DegenerateInputsThrow) {
  Curve a{"a", 0.4, {{0.0, 0.0, {}}, {1.0, 1.0, {}}}};
  Curve b{"b", 0.4, {{2.0, 0.0, {}}, {3.0, 1.0, {}}}};
  Curve single{"s", 0.4, {{0.5, 0.0, {}}}};
  EXPECT_THROW(common_range(std::vector<Curve>{a}), AnalysisError);
  EXPECT_THROW(common_range(std::vector<Curve>{a, b}), AnalysisError);
  EXPECT_THROW(common_range(std::vector<Curve>{a, single}), AnalysisError);
  EXPECT_THROW(interpolate(a, 1.5), AnalysisError);
  Curve zero_nu = a;
  zero_nu.volume_fraction = 0.0;
  EXPECT_THROW(scale_force_by_volume_fraction(zero_nu, 1), AnalysisError);
  // All curves zero: a trivial perfect collapse, not 0 / 0.
  Curve z1{"z1", 0.4, {{0.0, 0.0, {}}, {1.0, 0.0, {}}}};
  Curve z2{"z2", 0.3, {{0.0, 0.0, {}}, {1.0, 0.0, {}}}};
  EXPECT_EQ(measure_collapse(std::vector<Curve>{z1, z2}, {0.0, 1.0}).quality, 0.0);
}

TEST(Curves, InterpolateAndDepthThreshold) {
  Curve c{"c", 0.4, {{0.2, 0.0, {}}, {0.4, 0.0, {}}, {0.6, 0.1, {}}, {1.0, 0.5, {}}}};
  EXPECT_DOUBLE_EQ(interpolate(c, 0.2), 0.0);
  EXPECT_NEAR(interpolate(c, 0.8), 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(interpolate(c, 1.0), 0.5);
  // Reaches 0.02 a fifth of the way from 0.4 to 0.6.
  const std::optional<double> t = depth_threshold(c, 0.02);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.44, 1e-12);
  EXPECT_FALSE(depth_threshold(c, 0.9));
  EXPECT_DOUBLE_EQ(*depth_threshold(c, 0.0), 0.2);
}

}  // namespace
}  // namespace qs::analysis
