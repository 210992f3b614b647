// The fits on synthetic data of known parameters (docs/analysis.md sections 3-4): exact data are
// recovered to rounding, noisy data within the stated errors as often as the errors claim.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/analysis.h"
#include "synthetic.h"

namespace qs::analysis {
namespace {

using testing::evenly_spaced;
using testing::Noise;
using testing::power_law_points;

// The paper's values: F_thr / F_c = 0.42, theta = 1/2 [QS11].
constexpr double paper_threshold = 0.42;
constexpr double paper_exponent = 0.5;

TEST(LeastSquares, RecoversALineAndItsTextbookErrors) {
  // y = 1 + 2 x + e with residuals (+1, -1, -1, +1) at x = 0..3: RSS = 4, s^2 = 2,
  // var(slope) = s^2 / Sxx = 2 / 5, var(intercept) = s^2 (1/n + xbar^2 / Sxx) = 2 (0.25 + 0.45).
  const std::vector<double> design = {1, 0, 1, 1, 1, 2, 1, 3};
  const std::vector<double> y = {2, 2, 4, 8};
  const LinearFit fit = fit_linear_least_squares(design, 2, y);
  EXPECT_NEAR(fit.parameters[0], 1.0, 1e-13);
  EXPECT_NEAR(fit.parameters[1], 2.0, 1e-13);
  EXPECT_NEAR(fit.residual_sum_of_squares, 4.0, 1e-12);
  EXPECT_NEAR(fit.covariance[3], 2.0 / 5.0, 1e-13);
  EXPECT_NEAR(fit.covariance[0], 2.0 * (0.25 + 0.45), 1e-13);
  EXPECT_NEAR(fit.covariance[1], fit.covariance[2], 1e-15);
}

TEST(LeastSquares, RefusesTooFewPointsAndDependentColumns) {
  EXPECT_THROW(
      fit_linear_least_squares(std::vector<double>{1, 0, 1, 1}, 2, std::vector<double>{1, 2}),
      AnalysisError);
  EXPECT_THROW(fit_linear_least_squares(std::vector<double>{1, 2, 1, 2, 1, 2}, 2,
                                        std::vector<double>{1, 2, 3}),
               AnalysisError);
}

std::vector<ForceSpeed> parabola_points(const std::vector<double>& speeds, double threshold,
                                        double a, double b, double noise, Noise& rng) {
  std::vector<ForceSpeed> p;
  for (double v : speeds)
    p.push_back({threshold + a * v * v + b * v + noise * rng.normal(), v});
  return p;
}

TEST(Parabola, ExactDataAreRecovered) {
  Noise rng(1);
  const auto v = evenly_spaced(0.1, 2.0, 12);
  const ParabolaFit free_fit = fit_parabola(parabola_points(v, 0.42, 0.6, 0.05, 0.0, rng), false);
  EXPECT_NEAR(free_fit.threshold, 0.42, 1e-12);
  EXPECT_NEAR(free_fit.a, 0.6, 1e-12);
  EXPECT_NEAR(free_fit.b, 0.05, 1e-12);
  EXPECT_NEAR(free_fit.vertex_speed, -0.05 / 1.2, 1e-12);
  EXPECT_NEAR(free_fit.vertex_force, 0.42 - 0.05 * 0.05 / 2.4, 1e-12);
  EXPECT_LT(free_fit.threshold_error, 1e-12);
  const ParabolaFit fixed = fit_parabola(parabola_points(v, 0.42, 0.6, 0.0, 0.0, rng), true);
  EXPECT_NEAR(fixed.threshold, 0.42, 1e-12);
  EXPECT_NEAR(fixed.a, 0.6, 1e-12);
  EXPECT_EQ(fixed.b, 0.0);
  EXPECT_EQ(fixed.vertex_speed, 0.0);
}

TEST(Parabola, NoisyDataFallWithinTheStatedErrorsAsOftenAsClaimed) {
  // 68 % of realisations within one standard error; 400 realisations give +-2.3 % binomial spread.
  Noise rng(2024);
  const auto v = evenly_spaced(0.2, 2.0, 10);
  int threshold_in = 0, a_in = 0, vertex_in = 0, fixed_in = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const auto points = parabola_points(v, paper_threshold, 0.6, 0.0, 0.03, rng);
    const ParabolaFit f = fit_parabola(points, false);
    const ParabolaFit g = fit_parabola(points, true);
    threshold_in += std::abs(f.threshold - paper_threshold) < f.threshold_error;
    a_in += std::abs(f.a - 0.6) < f.a_error;
    vertex_in += std::abs(f.vertex_speed) < f.vertex_speed_error;
    fixed_in += std::abs(g.threshold - paper_threshold) < g.threshold_error;
  }
  // With n - p = 7 degrees of freedom, |t| < 1 holds with probability 0.65.
  for (int in : {threshold_in, a_in, vertex_in, fixed_in}) {
    EXPECT_GT(in, 0.57 * trials);
    EXPECT_LT(in, 0.74 * trials);
  }
}

TEST(Parabola, TooFewPointsThrow) {
  Noise rng(3);
  const auto three = parabola_points({0.5, 1.0, 1.5}, 0.4, 1.0, 0.0, 0.0, rng);
  EXPECT_THROW(fit_parabola(three, false), AnalysisError);
  EXPECT_NO_THROW(fit_parabola(three, true));
  EXPECT_THROW(fit_parabola(std::vector<ForceSpeed>(three.begin(), three.begin() + 2), true),
               AnalysisError);
}

TEST(PowerLaw, AtAGivenThresholdExactDataAreRecovered) {
  Noise rng(4);
  const auto points = power_law_points(evenly_spaced(0.5, 3.0, 8), 0.42, 0.5, 2.0, 0.0, rng);
  const PowerLawFit fit = fit_power_law_at_threshold(points, 0.42);
  EXPECT_NEAR(fit.exponent, 0.5, 1e-12);
  EXPECT_NEAR(fit.log_prefactor, std::log(2.0), 1e-12);
  EXPECT_LT(fit.residual_sum_of_squares, 1e-24);
  EXPECT_THROW(fit_power_law_at_threshold(points, 0.5), AnalysisError);  // not below F_min
}

// The log-log slope at a given threshold, written out in closed form (cov / var), independently
// of the library's least squares.
double closed_form_slope(const std::vector<ForceSpeed>& points, double threshold) {
  double mx = 0.0, my = 0.0;
  for (const ForceSpeed& p : points) {
    mx += std::log(p.force - threshold);
    my += std::log(p.speed);
  }
  mx /= static_cast<double>(points.size());
  my /= static_cast<double>(points.size());
  double sxy = 0.0, sxx = 0.0;
  for (const ForceSpeed& p : points) {
    const double dx = std::log(p.force - threshold) - mx;
    sxy += dx * (std::log(p.speed) - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

TEST(PowerLaw, BestThresholdOfAnExactPowerLawIsTheTrueOne) {
  Noise rng(5);
  const auto points =
      power_law_points(evenly_spaced(0.5, 3.0, 12), paper_threshold, paper_exponent, 1.7, 0.0, rng);
  const PowerLawResult r = fit_power_law(points);
  EXPECT_NEAR(r.best.threshold, paper_threshold, 1e-6);
  EXPECT_NEAR(r.best.exponent, paper_exponent, 1e-6);
  EXPECT_FALSE(r.threshold_at_scan_edge);
  EXPECT_DOUBLE_EQ(r.scan.lower, 0.0);
  EXPECT_LT(r.scan.upper, 0.5);
}

TEST(PowerLaw, FivePercentProcedureGivesTheExpectedSpreadOnAnExactPowerLaw) {
  Noise rng(6);
  const auto points =
      power_law_points(evenly_spaced(0.5, 3.0, 12), paper_threshold, paper_exponent, 1.7, 0.0, rng);
  const PowerLawResult r = fit_power_law(points);
  const double lower = closed_form_slope(points, 0.95 * paper_threshold);
  const double upper = closed_form_slope(points, 1.05 * paper_threshold);
  EXPECT_NEAR(r.exponent_lower, lower, 1e-6);
  ASSERT_TRUE(r.exponent_upper);
  EXPECT_NEAR(*r.exponent_upper, upper, 1e-6);
  // A lower threshold stretches the small-force end of the log axis less: the slope rises.
  EXPECT_GT(lower, paper_exponent);
  EXPECT_LT(upper, paper_exponent);
  EXPECT_NEAR(r.exponent_variation_spread, std::max(lower - paper_exponent, paper_exponent - upper),
              1e-6);
  // How far theta moves depends on how close the smallest force is to F_thr: from F_min = 0.5
  // (0.08 above F_thr) it moves by 7 %, more than the "< 5 %" the paper saw on its data; from
  // F_min = 0.6 it would move by 3.7 % (docs/analysis.md section 4).
  EXPECT_NEAR(r.exponent_variation_spread, 0.0347, 1e-4);
  // Exact data: the statistical error vanishes, so the stated error is the spread.
  EXPECT_LT(r.exponent_statistical_error, 1e-6);
  EXPECT_DOUBLE_EQ(r.exponent_error, r.exponent_variation_spread);
}

TEST(PowerLaw, FivePercentUpperSideIsDroppedWhenItReachesTheSmallestForce) {
  Noise rng(7);
  // F_min = 0.43 < 1.05 x 0.42: only the lower variation exists.
  const auto points = power_law_points({0.43, 0.6, 0.9, 1.4, 2.0, 3.0}, paper_threshold,
                                       paper_exponent, 1.0, 0.0, rng);
  const PowerLawResult r = fit_power_law(points);
  EXPECT_NEAR(r.best.threshold, paper_threshold, 1e-6);
  EXPECT_FALSE(r.exponent_upper);
  EXPECT_NEAR(r.exponent_variation_spread, r.exponent_lower - r.best.exponent, 1e-12);
}

TEST(PowerLaw, NoisyDataRecoverThetaAndThresholdWithinTheirStatedErrors) {
  // 3 % log-normal noise on v, 12 forces from 0.5 to 3 F_c: over 300 realisations the truth lies
  // within one statistical error about 68 % of the time, and within the stated theta error
  // (the larger of the +-5 % spread and the statistical error) more often than that.
  Noise rng(2011);
  const auto forces = evenly_spaced(0.5, 3.0, 12);
  const int trials = 300;
  int theta_in = 0, theta_stated_in = 0, threshold_in = 0;
  for (int t = 0; t < trials; ++t) {
    const auto points = power_law_points(forces, paper_threshold, paper_exponent, 1.7, 0.03, rng);
    const PowerLawResult r = fit_power_law(points);
    theta_in += std::abs(r.best.exponent - paper_exponent) < r.exponent_statistical_error;
    theta_stated_in += std::abs(r.best.exponent - paper_exponent) < r.exponent_error;
    threshold_in += std::abs(r.best.threshold - paper_threshold) < r.threshold_error;
  }
  EXPECT_GT(theta_in, 0.55 * trials);
  EXPECT_LT(theta_in, 0.80 * trials);
  EXPECT_GT(threshold_in, 0.55 * trials);
  EXPECT_LT(threshold_in, 0.80 * trials);
  // The stated error is what the report prints: at least a one-sigma interval (the statistical
  // error alone covers 64 % here, 191 of 300), and not so wide that it always holds the truth
  // (268 of 300 measured; both bounds lie at least 5 binomial standard deviations from it).
  EXPECT_GT(theta_stated_in, 0.68 * trials);
  EXPECT_LT(theta_stated_in, 0.99 * trials);

  // And one realisation, as the report would see it: within two stated errors.
  const auto points = power_law_points(forces, paper_threshold, paper_exponent, 1.7, 0.03, rng);
  const PowerLawResult r = fit_power_law(points);
  EXPECT_NEAR(r.best.exponent, paper_exponent, 2.0 * r.exponent_error);
  EXPECT_NEAR(r.best.threshold, paper_threshold, 2.0 * r.threshold_error);
}

TEST(PowerLaw, OptimumOnTheScanEdgeIsFlagged) {
  Noise rng(8);
  // True threshold -0.3, below the scan's lower end 0: the best threshold sits on the edge.
  const auto points = power_law_points(evenly_spaced(0.5, 3.0, 10), -0.3, 0.5, 1.0, 0.0, rng);
  const PowerLawResult r = fit_power_law(points);
  EXPECT_TRUE(r.threshold_at_scan_edge);
  EXPECT_DOUBLE_EQ(r.best.threshold, 0.0);
}

TEST(PowerLaw, DegenerateInputsThrow) {
  Noise rng(9);
  const auto three = power_law_points({0.5, 1.0, 2.0}, 0.4, 0.5, 1.0, 0.0, rng);
  EXPECT_THROW(fit_power_law(three), AnalysisError);
  auto with_zero = power_law_points({0.5, 1.0, 2.0, 3.0}, 0.4, 0.5, 1.0, 0.0, rng);
  with_zero[1].speed = 0.0;
  EXPECT_THROW(fit_power_law(with_zero), AnalysisError);
  PowerLawOptions o;
  o.scan_lower = 0.6;  // above F_min
  EXPECT_THROW(fit_power_law(power_law_points({0.5, 1.0, 2.0, 3.0}, 0.4, 0.5, 1.0, 0.0, rng), o),
               AnalysisError);
}

TEST(PlateauPoints, KeepForcesWhereEnoughRunsHadAPlateau) {
  std::vector<ForceGroup> groups(3);
  for (int i = 0; i < 3; ++i) {
    groups[i].density_label = "a";
    groups[i].force_over_cohesion = 0.5 * (i + 1);
    groups[i].runs = 4;
    groups[i].plateau_runs = static_cast<std::size_t>(i + 1);  // 1/4, 2/4, 3/4
    groups[i].speed = MeanWithError{1.0 + i, {}, groups[i].plateau_runs};
  }
  const std::vector<ForceSpeed> p = plateau_points(groups, "a", 0.5);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[0].force, 1.0);
  EXPECT_DOUBLE_EQ(p[1].speed, 3.0);
  EXPECT_EQ(plateau_points(groups, "a", 0.0).size(), 3u);
  EXPECT_THROW(plateau_points(groups, "a", 0.9), AnalysisError);  // none qualifies
  EXPECT_THROW(plateau_points(groups, "b", 0.5), AnalysisError);  // no such density
}

}  // namespace
}  // namespace qs::analysis
