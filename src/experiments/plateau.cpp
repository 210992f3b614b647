// The plateau (constant-velocity phase) of an intruder's trajectory, docs/experiments.md
// section 2.4 (eqs. E2-E4). [QS11] describes three phases: acceleration, a velocity fluctuating
// around a constant v_avg, and deceleration to rest; at small forces there is no constant phase.
// Its figure files (ypos_fit_*) suggest that v_avg is the slope of a fit to y(t)
// [docs/model.md section 4].
//
// Method: cut the trailing rest, resample y on a uniform grid of `bins` intervals, take the bin
// velocities, and search every run of consecutive bins for the longest one in which (a) every
// velocity lies within +-tolerance of the run mean, (b) a quadratic fitted to the velocities
// changes by at most trend_tolerance x the mean across the run, in its linear and in its
// quadratic part, and (c) the run is long enough. Tried and rejected: a window where the velocity
// stays within +-tolerance alone (the first idea of docs/model.md section 4) accepts the last part
// of a steadily accelerating curve, and a linear trend test alone accepts the top of an
// acceleration that turns straight into deceleration (the small-force case); condition (b) rules
// out both.
#include <algorithm>
#include <cmath>
#include <vector>

#include "qs/experiments/analysis.h"

namespace qs::experiments {
namespace {

// Linear interpolation of y at time s (t increasing, s within [t.front(), t.back()]).
double interpolate(std::span<const double> t, std::span<const double> y, double s) {
  const auto it = std::lower_bound(t.begin(), t.end(), s);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double span = t[k] - t[k - 1];
  if (span <= 0.0) return y[k];
  const double f = (s - t[k - 1]) / span;
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

// Least-squares slope of y against x.
double fit_slope(std::span<const double> x, std::span<const double> y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

// Condition (b): a quadratic fitted to the run's velocities (abscissa centred on the run) may
// change by at most `allowed` across it, in its linear part (a steady acceleration) and in its
// quadratic part (a hump: acceleration turning into deceleration).
bool is_flat(std::span<const double> v, double allowed) {
  const double n = static_cast<double>(v.size());
  const double centre = 0.5 * (n - 1.0);
  double s2 = 0.0, s4 = 0.0, sv = 0.0, sxv = 0.0, sx2v = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double x = static_cast<double>(k) - centre;
    s2 += x * x;
    s4 += x * x * x * x;
    sv += v[k];
    sxv += x * v[k];
    sx2v += x * x * v[k];
  }
  // With a centred abscissa the odd moments vanish: c1 decouples, (c0, c2) solve a 2x2 system.
  const double c1 = s2 > 0.0 ? sxv / s2 : 0.0;
  const double det = n * s4 - s2 * s2;
  const double c2 = det > 0.0 ? (n * sx2v - s2 * sv) / det : 0.0;
  const double half = centre;
  return std::abs(c1) * 2.0 * half <= allowed && std::abs(c2) * half * half <= allowed;
}

}  // namespace

Plateau find_plateau(std::span<const double> t, std::span<const double> y, const PlateauParams& p) {
  Plateau result;
  const std::size_t n = std::min(t.size(), y.size());
  if (n < 3 || p.bins < 2) return result;
  const double displacement = y[n - 1] - y[0];
  if (displacement == 0.0) return result;

  // The moving phase ends after the last sample farther than rest_fraction |D| from the end.
  std::size_t last = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(y[k] - y[n - 1]) > p.rest_fraction * std::abs(displacement)) last = k;
  }
  const double t0 = t[0];
  const double t1 = t[std::min(last + 1, n - 1)];
  if (t1 <= t0) return result;
  result.moving_time = t1 - t0;

  // Eq. (E2): bin velocities on a uniform grid.
  const int bins = p.bins;
  const double width = (t1 - t0) / bins;
  std::vector<double> node(bins + 1);
  for (int k = 0; k <= bins; ++k)
    node[k] = interpolate(t.first(n), y.first(n), t0 + k * width);
  std::vector<double> v(bins);
  for (int k = 0; k < bins; ++k)
    v[k] = (node[k + 1] - node[k]) / width;

  // Eq. (E3): the longest admissible run; among equally long ones the least fluctuating.
  const int min_length =
      std::max({p.min_bins, 2, static_cast<int>(std::ceil(p.min_fraction * bins))});
  int best_a = -1, best_b = -1;
  double best_fluctuation = 0.0;
  for (int a = 0; a < bins; ++a) {
    for (int b = a + min_length; b <= bins; ++b) {
      const std::span<const double> run(v.data() + a, static_cast<std::size_t>(b - a));
      double mean = 0.0;
      for (double x : run)
        mean += x;
      mean /= static_cast<double>(run.size());
      const double scale = std::abs(mean);
      if (scale <= p.min_speed || scale == 0.0) continue;
      if (scale * static_cast<double>(b - a) * width < p.min_displacement) continue;
      bool flat = true;
      double var = 0.0;
      for (double x : run) {
        flat = flat && std::abs(x - mean) <= p.tolerance * scale;
        var += (x - mean) * (x - mean);
      }
      if (!flat) continue;
      if (!is_flat(run, p.trend_tolerance * scale)) continue;
      const double fluctuation = std::sqrt(var / static_cast<double>(run.size())) / scale;
      const bool longer = b - a > best_b - best_a;
      const bool as_long_and_calmer = b - a == best_b - best_a && fluctuation < best_fluctuation;
      if (best_a < 0 || longer || as_long_and_calmer) {
        best_a = a;
        best_b = b;
        best_fluctuation = fluctuation;
      }
    }
  }
  if (best_a < 0) return result;

  // Eq. (E4): slope of the raw samples in the window; the stated error is the probable error of
  // the bin velocities, std / sqrt(L - 1) [QS11 comments, Gould & Tobochnik 11.4], or the fit's
  // standard error if larger.
  result.found = true;
  result.t_begin = t0 + best_a * width;
  result.t_end = t0 + best_b * width;
  result.bins = best_b - best_a;
  std::vector<double> wt, wy;
  for (std::size_t k = 0; k < n; ++k) {
    if (t[k] >= result.t_begin && t[k] <= result.t_end) {
      wt.push_back(t[k]);
      wy.push_back(y[k]);
    }
  }
  double mean = 0.0;
  for (int k = best_a; k < best_b; ++k)
    mean += v[k];
  mean /= result.bins;
  result.velocity = wt.size() >= 2 ? fit_slope(wt, wy) : mean;
  double var = 0.0;
  for (int k = best_a; k < best_b; ++k)
    var += (v[k] - mean) * (v[k] - mean);
  const double std_bins = std::sqrt(var / result.bins);
  double fit_error = 0.0;
  if (wt.size() > 2) {
    double mt = 0.0;
    for (double x : wt)
      mt += x;
    mt /= static_cast<double>(wt.size());
    double my = 0.0;
    for (double x : wy)
      my += x;
    my /= static_cast<double>(wy.size());
    double sxx = 0.0, res = 0.0;
    for (std::size_t k = 0; k < wt.size(); ++k) {
      sxx += (wt[k] - mt) * (wt[k] - mt);
      const double r = wy[k] - my - result.velocity * (wt[k] - mt);
      res += r * r;
    }
    if (sxx > 0.0) fit_error = std::sqrt(res / static_cast<double>(wt.size() - 2) / sxx);
  }
  result.error = std::max(std_bins / std::sqrt(static_cast<double>(result.bins - 1)), fit_error);
  result.fluctuation = best_fluctuation;
  return result;
}

}  // namespace qs::experiments
