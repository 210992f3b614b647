// The analysis of a penetration study (docs/analysis.md): averages over samples with the
// paper's probable error, the depth curves of [QS11] Fig. 2 and their collapse, the parabolic
// force-velocity fits of Fig. 3 and the power law with a best threshold of Fig. 4. Pure functions
// on plain numbers: no files, no World. Each throws AnalysisError on inputs it cannot analyse
// (too few points, no plateau runs, no overlap) instead of returning NaN.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace qs::analysis {

class AnalysisError : public std::runtime_error {
 public:
  explicit AnalysisError(const std::string& message) : std::runtime_error(message) {}
};

// ---------------------------------------------------------------------------------------------
// Averages (docs/analysis.md eq. A1-A3)

// The mean of n values with the "probable error" of [QS11] (Gould & Tobochnik §11.4):
// sigma / sqrt(n - 1) with sigma^2 = <x^2> - <x>^2 (eq. A2). `error` is empty for n = 1.
struct MeanWithError {
  double mean = 0.0;
  std::optional<double> error;
  std::size_t count = 0;
};

// Throws AnalysisError for no values or a non-finite value.
MeanWithError average_with_probable_error(std::span<const double> values);

// What the analysis needs of one penetration run (a row of runs.csv, runs_table.h).
struct RunResult {
  std::string density_label;
  double volume_fraction = 0.0;        // initial nu of the sample the run used
  double force_over_cohesion = 0.0;    // F_d / F_c
  double depth_weight_fraction = 0.0;  // w / w_T after the run
  bool has_plateau = false;
  double average_velocity = 0.0;  // v_avg (length / time; only read when has_plateau)
  bool reached_floor = false;
};

// All runs of one density at one force, averaged over samples (and intruder positions).
struct ForceGroup {
  std::string density_label;
  double force_over_cohesion = 0.0;
  MeanWithError volume_fraction;  // over all runs of the group
  MeanWithError depth;            // w / w_T over all runs of the group
  std::size_t runs = 0;
  std::size_t plateau_runs = 0;
  std::size_t floor_runs = 0;
  // The speed |v_avg| over the runs with a plateau; empty when none had one. The magnitude is
  // used so that either sign convention of the experiment (y up, sinking negative) works.
  std::optional<MeanWithError> speed;
};

// Groups by (density_label, force): forces closer than `force_tolerance` (relative) are one
// force. Sorted by label, then force. Throws for no runs or a non-finite number.
std::vector<ForceGroup> group_runs(std::span<const RunResult> runs, double force_tolerance = 1e-9);

// ---------------------------------------------------------------------------------------------
// Depth curves and their collapse (Fig. 2, eq. A4-A6)

struct CurvePoint {
  double x = 0.0;
  double y = 0.0;
  std::optional<double> y_error;
};

// One density's curve y(x), x strictly increasing.
struct Curve {
  std::string label;
  double volume_fraction = 0.0;  // mean initial nu of the density
  std::vector<CurvePoint> points;
};

// w / w_T against F_d / F_c per density label, sorted by label; each curve's volume fraction is
// the mean over all its runs.
std::vector<Curve> depth_curves(std::span<const ForceGroup> groups);

// The curve with x divided by nu^power (power 1: the inset of Fig. 2; power 2: the nu^2 scaling).
Curve scale_force_by_volume_fraction(const Curve& curve, int power);

// y of the piecewise-linear interpolant at x; throws when x lies outside the curve.
double interpolate(const Curve& curve, double x);

// The x range every curve covers: [max of first x, min of last x]. Throws when there are fewer
// than 2 curves, a curve has fewer than 2 points, or the ranges do not overlap.
struct Range {
  double lower = 0.0;
  double upper = 0.0;
};
Range common_range(std::span<const Curve> curves);

// Collapse quality over [range.lower, range.upper] (eq. A6): the mean over `samples` evenly
// spaced x of the variance between curves, divided by the mean of the squared curve mean. 0 is a
// perfect collapse; sqrt(quality) is the relative RMS spread.
struct CollapseQuality {
  double quality = 0.0;
  double relative_rms_spread = 0.0;
  Range range;
};
CollapseQuality measure_collapse(std::span<const Curve> curves, Range range,
                                 std::size_t samples = 201);

// The collapse over the whole common range and over its lower and upper halves (small and large
// forces), for curves already scaled. The halves are normalised by the whole range's mean squared
// curve (eq. A6'), so that their qualities compare absolute spreads.
struct CollapseSummary {
  CollapseQuality all;
  CollapseQuality small_forces;
  CollapseQuality large_forces;
};
CollapseSummary summarize_collapse(std::span<const Curve> scaled_curves, std::size_t samples = 201);

// The force at which the interpolated depth curve first reaches `level` (w / w_T), an estimate of
// the penetration threshold from Fig. 2 (eq. A7). Empty when the curve never reaches it; when
// the first point is already above it, the first x.
std::optional<double> depth_threshold(const Curve& curve, double level);

// ---------------------------------------------------------------------------------------------
// Force against velocity (Fig. 3, eq. F1-F4)

struct ForceSpeed {
  double force = 0.0;  // F_d / F_c
  double speed = 0.0;  // |v_avg|
};

// The plateau groups of one density: a force enters when at least `min_plateau_fraction` of its
// runs had a plateau. Sorted by force. Throws when none qualifies.
std::vector<ForceSpeed> plateau_points(std::span<const ForceGroup> groups,
                                       const std::string& density_label,
                                       double min_plateau_fraction = 0.5);

// F = F_thr + a v^2 + b v (vertex free, eq. F1) or F = F_thr + a v^2 (vertex at v = 0, eq. F2),
// unweighted least squares; errors from the covariance s^2 (X^T X)^-1 (eq. F3). The free fit
// needs 4 points, the fixed one 3 (one more than parameters, for s^2).
struct ParabolaFit {
  bool vertex_fixed = false;
  std::size_t points = 0;
  double threshold = 0.0;  // F_thr / F_c
  double threshold_error = 0.0;
  double a = 0.0;
  double a_error = 0.0;
  double b = 0.0;  // 0 when the vertex is fixed
  double b_error = 0.0;
  double vertex_speed = 0.0;  // -b / 2a (eq. F4); 0 when fixed
  double vertex_speed_error = 0.0;
  double vertex_force = 0.0;  // F at the vertex
  double residual_rms = 0.0;  // sqrt(RSS / n)
};
ParabolaFit fit_parabola(std::span<const ForceSpeed> points, bool vertex_fixed);

// ---------------------------------------------------------------------------------------------
// Power law with a best threshold (Fig. 4, eq. P1-P6)

// ln v = ln C + theta ln(F - F_thr) fitted at one F_thr (eq. P2). Throws when F_thr is not below
// every force, or for fewer than 3 points.
struct PowerLawFit {
  double threshold = 0.0;
  double exponent = 0.0;
  double exponent_error = 0.0;           // regression standard error at this fixed threshold
  double log_prefactor = 0.0;            // ln C
  double residual_sum_of_squares = 0.0;  // in ln v
  std::size_t points = 0;
};
PowerLawFit fit_power_law_at_threshold(std::span<const ForceSpeed> points, double threshold);

struct PowerLawOptions {
  double scan_lower = 0.0;            // smallest F_thr tried (F_thr / F_c)
  std::size_t scan_points = 400;      // grid points before the golden-section refinement
  double threshold_variation = 0.05;  // the paper's +-5 %
};

// F_thr scanned over [scan_lower, F_min) for the smallest residual of the log-log fit (eq. P3),
// then theta with the paper's error (eq. P5-P6). Needs 4 points (3 parameters plus one for s^2).
struct PowerLawResult {
  PowerLawFit best;
  // Standard errors of the joint nonlinear least-squares fit (F_thr, ln C, theta) from its
  // Jacobian at the optimum (eq. P4).
  double threshold_error = 0.0;
  double exponent_statistical_error = 0.0;
  // theta refitted with F_thr (1 -/+ variation); `exponent_upper` is empty when
  // (1 + variation) F_thr reaches the smallest force.
  double exponent_lower = 0.0;
  std::optional<double> exponent_upper;
  double exponent_variation_spread = 0.0;  // max |theta(varied) - theta| (eq. P5)
  // The error stated for theta: the spread, or the statistical error where that is larger (P6).
  double exponent_error = 0.0;
  bool threshold_at_scan_edge = false;  // the optimum sits on an end of the scan
  Range scan;
};
PowerLawResult fit_power_law(std::span<const ForceSpeed> points,
                             const PowerLawOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Linear least squares, shared by the fits (eq. F3)

struct LinearFit {
  std::vector<double> parameters;  // (p)
  std::vector<double> covariance;  // (p x p), row-major, s^2 (X^T X)^-1 with s^2 = RSS / (n - p)
  double residual_sum_of_squares = 0.0;
  std::size_t points = 0;
};

// Minimises |X c - y|^2 for X (n x p, row-major). Needs n > p and X of full column rank.
LinearFit fit_linear_least_squares(std::span<const double> design, std::size_t parameters,
                                   std::span<const double> y);

}  // namespace qs::analysis
