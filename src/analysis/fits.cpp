// The fits of docs/analysis.md sections 3-4: linear least squares with its covariance, the
// parabolic force-velocity fits (Fig. 3 of [QS11]) and the power law with a best threshold (Fig.
// 4).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/analysis.h"

namespace qs::analysis {

namespace {

// A column of the normal matrix whose pivot falls below this, relative to its diagonal, is taken
// as linearly dependent on the others (e.g. all speeds equal).
constexpr double rank_tolerance = 1e-12;

// Golden-section steps refining the best grid threshold: the bracket shrinks by 0.618 per step,
// 60 steps reach the double resolution from any bracket.
constexpr int golden_steps = 60;

// The smallest gap F_min - F_thr the scan tries, relative to max(F_min, F_max - F_min).
constexpr double smallest_relative_gap = 1e-6;

std::string format(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Inverts the symmetric positive definite p x p matrix `a` in place (Gauss-Jordan, no pivoting
// needed for SPD); throws when a pivot shows a column dependent on the others.
void invert_spd(std::vector<double>& a, std::size_t p) {
  std::vector<double> inverse(p * p, 0.0);
  for (std::size_t i = 0; i < p; ++i)
    inverse[i * p + i] = 1.0;
  std::vector<double> diagonal(p);
  for (std::size_t i = 0; i < p; ++i)
    diagonal[i] = a[i * p + i];
  for (std::size_t k = 0; k < p; ++k) {
    const double pivot = a[k * p + k];
    if (!(pivot > rank_tolerance * diagonal[k])) {
      throw AnalysisError("least squares: the fit's parameters are not determined by the data");
    }
    for (std::size_t j = 0; j < p; ++j) {
      a[k * p + j] /= pivot;
      inverse[k * p + j] /= pivot;
    }
    for (std::size_t i = 0; i < p; ++i) {
      if (i == k) continue;
      const double f = a[i * p + k];
      for (std::size_t j = 0; j < p; ++j) {
        a[i * p + j] -= f * a[k * p + j];
        inverse[i * p + j] -= f * inverse[k * p + j];
      }
    }
  }
  a = std::move(inverse);
}

void require_points(std::span<const ForceSpeed> points, std::size_t needed, const char* fit) {
  if (points.size() < needed) {
    throw AnalysisError(std::string(fit) + " needs at least " + std::to_string(needed) +
                        " forces with a plateau, got " + std::to_string(points.size()));
  }
  for (const ForceSpeed& p : points) {
    if (!std::isfinite(p.force) || !std::isfinite(p.speed)) {
      throw AnalysisError(std::string(fit) + ": non-finite force or speed");
    }
  }
}

double smallest_force(std::span<const ForceSpeed> points) {
  double f = INFINITY;
  for (const ForceSpeed& p : points)
    f = std::min(f, p.force);
  return f;
}

double largest_force(std::span<const ForceSpeed> points) {
  double f = -INFINITY;
  for (const ForceSpeed& p : points)
    f = std::max(f, p.force);
  return f;
}

}  // namespace

LinearFit fit_linear_least_squares(std::span<const double> design, std::size_t parameters,
                                   std::span<const double> y) {
  const std::size_t p = parameters;
  const std::size_t n = y.size();
  if (p == 0 || design.size() != n * p) throw AnalysisError("least squares: bad design shape");
  if (n <= p) {
    throw AnalysisError("least squares: " + std::to_string(n) + " points for " + std::to_string(p) +
                        " parameters (need more points than parameters)");
  }
  // Columns scaled to unit RMS so that v and v^2 columns of very different size keep the normal
  // matrix well conditioned; the scale is undone on the parameters and covariance.
  std::vector<double> scale(p, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j)
      scale[j] += design[i * p + j] * design[i * p + j];
  }
  for (std::size_t j = 0; j < p; ++j) {
    if (!std::isfinite(scale[j])) throw AnalysisError("least squares: non-finite design");
    if (scale[j] == 0.0) throw AnalysisError("least squares: a design column is zero");
    scale[j] = std::sqrt(scale[j] / static_cast<double>(n));
  }
  std::vector<double> normal(p * p, 0.0), rhs(p, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j) {
      const double xj = design[i * p + j] / scale[j];
      rhs[j] += xj * y[i];
      for (std::size_t k = 0; k < p; ++k)
        normal[j * p + k] += xj * design[i * p + k] / scale[k];
    }
  }
  invert_spd(normal, p);
  LinearFit fit;
  fit.points = n;
  fit.parameters.assign(p, 0.0);
  for (std::size_t j = 0; j < p; ++j) {
    double c = 0.0;
    for (std::size_t k = 0; k < p; ++k)
      c += normal[j * p + k] * rhs[k];
    fit.parameters[j] = c / scale[j];
  }
  for (std::size_t i = 0; i < n; ++i) {
    double model = 0.0;
    for (std::size_t j = 0; j < p; ++j)
      model += design[i * p + j] * fit.parameters[j];
    fit.residual_sum_of_squares += (y[i] - model) * (y[i] - model);
  }
  const double s2 = fit.residual_sum_of_squares / static_cast<double>(n - p);
  fit.covariance.assign(p * p, 0.0);
  for (std::size_t j = 0; j < p; ++j) {
    for (std::size_t k = 0; k < p; ++k) {
      fit.covariance[j * p + k] = s2 * normal[j * p + k] / (scale[j] * scale[k]);
    }
  }
  return fit;
}

ParabolaFit fit_parabola(std::span<const ForceSpeed> points, bool vertex_fixed) {
  const std::size_t p = vertex_fixed ? 2 : 3;
  require_points(
      points, p + 1,
      vertex_fixed ? "the parabola with its vertex at v = 0" : "the parabola with a free vertex");
  // Columns: 1, v^2 [, v] (eq. F1, F2).
  std::vector<double> design, force;
  for (const ForceSpeed& q : points) {
    design.push_back(1.0);
    design.push_back(q.speed * q.speed);
    if (!vertex_fixed) design.push_back(q.speed);
    force.push_back(q.force);
  }
  const LinearFit lin = fit_linear_least_squares(design, p, force);
  const auto cov = [&](std::size_t i, std::size_t j) { return lin.covariance[i * p + j]; };
  ParabolaFit fit;
  fit.vertex_fixed = vertex_fixed;
  fit.points = points.size();
  fit.threshold = lin.parameters[0];
  fit.threshold_error = std::sqrt(cov(0, 0));
  fit.a = lin.parameters[1];
  fit.a_error = std::sqrt(cov(1, 1));
  fit.residual_rms = std::sqrt(lin.residual_sum_of_squares / static_cast<double>(points.size()));
  fit.vertex_force = fit.threshold;
  if (!vertex_fixed) {
    fit.b = lin.parameters[2];
    fit.b_error = std::sqrt(cov(2, 2));
    if (fit.a == 0.0) throw AnalysisError("the free parabola has no curvature (a = 0)");
    // v* = -b / 2a; its variance by propagation, J = (dv*/da, dv*/db) = (b / 2a^2, -1 / 2a).
    fit.vertex_speed = -fit.b / (2.0 * fit.a);
    const double ja = fit.b / (2.0 * fit.a * fit.a);
    const double jb = -1.0 / (2.0 * fit.a);
    const double variance = ja * ja * cov(1, 1) + 2.0 * ja * jb * cov(1, 2) + jb * jb * cov(2, 2);
    fit.vertex_speed_error = std::sqrt(std::max(0.0, variance));
    fit.vertex_force = fit.threshold - fit.b * fit.b / (4.0 * fit.a);
  }
  return fit;
}

PowerLawFit fit_power_law_at_threshold(std::span<const ForceSpeed> points, double threshold) {
  require_points(points, 3, "a power-law fit");
  std::vector<double> design, log_speed;
  for (const ForceSpeed& q : points) {
    if (!(q.force > threshold)) {
      throw AnalysisError("power law: threshold " + format(threshold) + " is not below the force " +
                          format(q.force));
    }
    if (!(q.speed > 0.0)) {
      throw AnalysisError("power law: speed " + format(q.speed) + " at force " + format(q.force) +
                          " is not positive");
    }
    design.push_back(1.0);
    design.push_back(std::log(q.force - threshold));
    log_speed.push_back(std::log(q.speed));
  }
  const LinearFit lin = fit_linear_least_squares(design, 2, log_speed);
  PowerLawFit fit;
  fit.threshold = threshold;
  fit.log_prefactor = lin.parameters[0];
  fit.exponent = lin.parameters[1];
  fit.exponent_error = std::sqrt(lin.covariance[3]);
  fit.residual_sum_of_squares = lin.residual_sum_of_squares;
  fit.points = points.size();
  return fit;
}

PowerLawResult fit_power_law(std::span<const ForceSpeed> points, const PowerLawOptions& options) {
  require_points(points, 4, "the power law with a fitted threshold");
  if (options.scan_points < 3) throw AnalysisError("power law: the scan needs 3 grid points");
  const double f_min = smallest_force(points);
  const double f_max = largest_force(points);
  const double widest_gap = f_min - options.scan_lower;
  const double narrowest_gap = smallest_relative_gap * std::max(f_min, f_max - f_min);
  if (!(widest_gap > narrowest_gap)) {
    throw AnalysisError("power law: no room to scan the threshold below the smallest force " +
                        format(f_min) + " (scan_lower " + format(options.scan_lower) + ")");
  }
  // The residual in ln v at threshold F_min - gap; the y values are fixed, so residuals of
  // different thresholds compare directly (eq. P3).
  const auto residual = [&](double log_gap) {
    return fit_power_law_at_threshold(points, f_min - std::exp(log_gap)).residual_sum_of_squares;
  };
  // The gap on a log grid: the residual changes fastest as F_thr approaches F_min.
  const double lo = std::log(narrowest_gap);
  const double hi = std::log(widest_gap);
  const std::size_t m = options.scan_points;
  std::vector<double> grid(m), value(m);
  for (std::size_t i = 0; i < m; ++i) {
    grid[i] =
        i + 1 == m ? hi : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(m - 1);
    value[i] = residual(grid[i]);
  }
  const std::size_t best =
      static_cast<std::size_t>(std::min_element(value.begin(), value.end()) - value.begin());
  double a = grid[best == 0 ? 0 : best - 1];
  double b = grid[best + 1 == m ? m - 1 : best + 1];
  // Golden-section search on [a, b] for the minimum of the residual.
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = residual(c), fd = residual(d);
  for (int step = 0; step < golden_steps; ++step) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = residual(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = residual(d);
    }
  }
  double log_gap = fc < fd ? c : d;
  if (value[best] < std::min(fc, fd)) log_gap = grid[best];

  PowerLawResult result;
  result.scan = {f_min - widest_gap, f_min - narrowest_gap};
  result.threshold_at_scan_edge = best == 0 || best + 1 == m;
  // Clamped so that rounding in exp(log(F_min - scan_lower)) cannot leave the scan.
  const double threshold = std::max(options.scan_lower, f_min - std::exp(log_gap));
  result.best = fit_power_law_at_threshold(points, threshold);

  // Standard errors of the joint fit (eq. P4): regress the residuals on the Jacobian of the model
  // ln C + theta ln(F - F_thr) with respect to (ln C, theta, F_thr); at the optimum the residuals
  // are orthogonal to it, so the covariance is s^2 (J^T J)^-1 with s^2 = RSS / (n - 3).
  std::vector<double> jacobian, residuals;
  for (const ForceSpeed& q : points) {
    const double x = q.force - threshold;
    jacobian.push_back(1.0);
    jacobian.push_back(std::log(x));
    jacobian.push_back(-result.best.exponent / x);
    residuals.push_back(std::log(q.speed) - result.best.log_prefactor -
                        result.best.exponent * std::log(x));
  }
  const LinearFit joint = fit_linear_least_squares(jacobian, 3, residuals);
  result.exponent_statistical_error = std::sqrt(joint.covariance[1 * 3 + 1]);
  result.threshold_error = std::sqrt(joint.covariance[2 * 3 + 2]);

  // The paper's error: theta refitted with F_thr varied by +-5 % (eq. P5).
  const double v = options.threshold_variation;
  result.exponent_lower = fit_power_law_at_threshold(points, threshold * (1.0 - v)).exponent;
  result.exponent_variation_spread = std::abs(result.exponent_lower - result.best.exponent);
  if (threshold * (1.0 + v) < f_min) {
    result.exponent_upper = fit_power_law_at_threshold(points, threshold * (1.0 + v)).exponent;
    result.exponent_variation_spread = std::max(
        result.exponent_variation_spread, std::abs(*result.exponent_upper - result.best.exponent));
  }
  result.exponent_error =
      std::max(result.exponent_variation_spread, result.exponent_statistical_error);
  return result;
}

std::vector<ForceSpeed> plateau_points(std::span<const ForceGroup> groups,
                                       const std::string& density_label,
                                       double min_plateau_fraction) {
  std::vector<ForceSpeed> points;
  bool any_group = false;
  for (const ForceGroup& g : groups) {
    if (g.density_label != density_label) continue;
    any_group = true;
    if (!g.speed) continue;
    const double fraction = static_cast<double>(g.plateau_runs) / static_cast<double>(g.runs);
    if (fraction + 1e-12 < min_plateau_fraction) continue;
    points.push_back({g.force_over_cohesion, g.speed->mean});
  }
  if (!any_group) throw AnalysisError("no runs of density '" + density_label + "'");
  if (points.empty()) {
    throw AnalysisError("density '" + density_label + "' has no force at which " +
                        format(100.0 * min_plateau_fraction) + " % of the runs had a plateau");
  }
  std::sort(points.begin(), points.end(),
            [](const ForceSpeed& a, const ForceSpeed& b) { return a.force < b.force; });
  return points;
}

}  // namespace qs::analysis
