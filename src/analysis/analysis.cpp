// Averages, grouping, depth curves and their collapse (docs/analysis.md sections 1-2). The fits
// are in fits.cpp.
#include "analysis/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

namespace qs::analysis {

namespace {

void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) throw AnalysisError(std::string("non-finite ") + what);
}

std::string describe_force(double f) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", f);
  return buffer;
}

}  // namespace

MeanWithError average_with_probable_error(std::span<const double> values) {
  if (values.empty()) throw AnalysisError("average of no values");
  double sum = 0.0;
  for (double x : values) {
    require_finite(x, "value in an average");
    sum += x;
  }
  const double n = static_cast<double>(values.size());
  MeanWithError result;
  result.count = values.size();
  result.mean = sum / n;
  if (values.size() < 2) return result;
  // sigma^2 = <x^2> - <x>^2 summed as squared deviations (eq. A2), which does not cancel.
  double squares = 0.0;
  for (double x : values)
    squares += (x - result.mean) * (x - result.mean);
  const double sigma = std::sqrt(squares / n);
  result.error = sigma / std::sqrt(n - 1.0);
  return result;
}

std::vector<ForceGroup> group_runs(std::span<const RunResult> runs, double force_tolerance) {
  if (runs.empty()) throw AnalysisError("no runs to group");
  // Per label, the runs sorted by force; then consecutive forces within the tolerance join.
  std::map<std::string, std::vector<const RunResult*>> by_label;
  for (const RunResult& r : runs) {
    require_finite(r.force_over_cohesion, "force_over_cohesion");
    require_finite(r.depth_weight_fraction, "depth_weight_fraction");
    require_finite(r.volume_fraction, "volume_fraction");
    if (r.has_plateau) require_finite(r.average_velocity, "average_velocity");
    by_label[r.density_label].push_back(&r);
  }
  std::vector<ForceGroup> groups;
  for (auto& [label, list] : by_label) {
    std::stable_sort(list.begin(), list.end(), [](const RunResult* a, const RunResult* b) {
      return a->force_over_cohesion < b->force_over_cohesion;
    });
    std::size_t begin = 0;
    while (begin < list.size()) {
      const double f0 = list[begin]->force_over_cohesion;
      std::size_t end = begin + 1;
      while (end < list.size() && std::abs(list[end]->force_over_cohesion - f0) <=
                                      force_tolerance * std::max(1.0, std::abs(f0))) {
        ++end;
      }
      std::vector<double> nu, depth, speed;
      ForceGroup g;
      g.density_label = label;
      g.force_over_cohesion = f0;
      for (std::size_t i = begin; i < end; ++i) {
        const RunResult& r = *list[i];
        nu.push_back(r.volume_fraction);
        depth.push_back(r.depth_weight_fraction);
        if (r.has_plateau) speed.push_back(std::abs(r.average_velocity));
        if (r.reached_floor) ++g.floor_runs;
      }
      g.runs = end - begin;
      g.plateau_runs = speed.size();
      g.volume_fraction = average_with_probable_error(nu);
      g.depth = average_with_probable_error(depth);
      if (!speed.empty()) g.speed = average_with_probable_error(speed);
      groups.push_back(std::move(g));
      begin = end;
    }
  }
  return groups;
}

std::vector<Curve> depth_curves(std::span<const ForceGroup> groups) {
  std::map<std::string, std::pair<Curve, std::pair<double, std::size_t>>> by_label;
  for (const ForceGroup& g : groups) {
    auto& [curve, nu_sum] = by_label[g.density_label];
    curve.label = g.density_label;
    CurvePoint p;
    p.x = g.force_over_cohesion;
    p.y = g.depth.mean;
    p.y_error = g.depth.error;
    curve.points.push_back(p);
    nu_sum.first += g.volume_fraction.mean * static_cast<double>(g.runs);
    nu_sum.second += g.runs;
  }
  std::vector<Curve> curves;
  for (auto& [label, entry] : by_label) {
    Curve& c = entry.first;
    std::sort(c.points.begin(), c.points.end(),
              [](const CurvePoint& a, const CurvePoint& b) { return a.x < b.x; });
    for (std::size_t i = 1; i < c.points.size(); ++i) {
      if (!(c.points[i].x > c.points[i - 1].x)) {
        throw AnalysisError("density '" + label + "' has force " + describe_force(c.points[i].x) +
                            " twice; group the runs first");
      }
    }
    c.volume_fraction = entry.second.first / static_cast<double>(entry.second.second);
    curves.push_back(std::move(c));
  }
  return curves;
}

Curve scale_force_by_volume_fraction(const Curve& curve, int power) {
  if (!(curve.volume_fraction > 0.0)) {
    throw AnalysisError("curve '" + curve.label + "' has no positive volume fraction to scale by");
  }
  const double divisor = std::pow(curve.volume_fraction, power);
  Curve scaled = curve;
  for (CurvePoint& p : scaled.points)
    p.x /= divisor;
  return scaled;
}

double interpolate(const Curve& curve, double x) {
  const auto& p = curve.points;
  if (p.empty()) throw AnalysisError("curve '" + curve.label + "' has no points");
  if (x < p.front().x || x > p.back().x) {
    throw AnalysisError("x = " + describe_force(x) + " outside curve '" + curve.label + "'");
  }
  // First point with x_i >= x; x == p.front().x gives i = 0.
  const auto it = std::lower_bound(p.begin(), p.end(), x,
                                   [](const CurvePoint& a, double value) { return a.x < value; });
  const std::size_t i = static_cast<std::size_t>(it - p.begin());
  if (i == 0) return p[0].y;
  const CurvePoint& a = p[i - 1];
  const CurvePoint& b = p[i];
  const double t = (x - a.x) / (b.x - a.x);
  return a.y + t * (b.y - a.y);
}

Range common_range(std::span<const Curve> curves) {
  if (curves.size() < 2) throw AnalysisError("a collapse needs at least 2 curves");
  Range r{-INFINITY, INFINITY};
  for (const Curve& c : curves) {
    if (c.points.size() < 2) {
      throw AnalysisError("curve '" + c.label + "' has fewer than 2 points");
    }
    r.lower = std::max(r.lower, c.points.front().x);
    r.upper = std::min(r.upper, c.points.back().x);
  }
  if (!(r.upper > r.lower)) throw AnalysisError("the curves share no force range");
  return r;
}

namespace {

// The two sums of eq. (A5)-(A6) over `samples` evenly spaced x in `range`, divided by `samples`.
struct CollapseSums {
  double spread = 0.0;  // mean over x of the variance between curves
  double scale = 0.0;   // mean over x of the squared mean curve
};

CollapseSums collapse_sums(std::span<const Curve> curves, Range range, std::size_t samples) {
  const Range common = common_range(curves);
  if (!(range.upper > range.lower) || range.lower < common.lower || range.upper > common.upper) {
    throw AnalysisError("collapse range is empty or outside the curves' common range");
  }
  if (samples < 2) throw AnalysisError("a collapse measure needs at least 2 sample points");
  const double k = static_cast<double>(curves.size());
  CollapseSums sums;
  for (std::size_t m = 0; m < samples; ++m) {
    const double t = static_cast<double>(m) / static_cast<double>(samples - 1);
    // The last sample is the upper end exactly, so rounding cannot put it outside a curve.
    const double x = m + 1 == samples ? range.upper : range.lower + t * (range.upper - range.lower);
    double sum = 0.0;
    for (const Curve& c : curves)
      sum += interpolate(c, x);
    const double mean = sum / k;
    double variance = 0.0;
    for (const Curve& c : curves) {
      const double d = interpolate(c, x) - mean;
      variance += d * d;
    }
    sums.spread += variance / k;
    sums.scale += mean * mean;
  }
  sums.spread /= static_cast<double>(samples);
  sums.scale /= static_cast<double>(samples);
  return sums;
}

CollapseQuality quality_of(double spread, double scale, Range range) {
  CollapseQuality q;
  q.range = range;
  // All curves zero over the range is a perfect (if trivial) collapse, not 0/0.
  q.quality = spread == 0.0 ? 0.0 : spread / scale;
  q.relative_rms_spread = std::sqrt(q.quality);
  return q;
}

}  // namespace

CollapseQuality measure_collapse(std::span<const Curve> curves, Range range, std::size_t samples) {
  const CollapseSums s = collapse_sums(curves, range, samples);
  return quality_of(s.spread, s.scale, range);
}

CollapseSummary summarize_collapse(std::span<const Curve> scaled_curves, std::size_t samples) {
  const Range r = common_range(scaled_curves);
  const double middle = 0.5 * (r.lower + r.upper);
  const CollapseSums all = collapse_sums(scaled_curves, r, samples);
  const Range small{r.lower, middle};
  const Range large{middle, r.upper};
  // The halves share the whole range's scale, so that they compare absolute spreads: a half's own
  // mean would inflate the small-force half, where w / w_T is small.
  CollapseSummary s;
  s.all = quality_of(all.spread, all.scale, r);
  s.small_forces =
      quality_of(collapse_sums(scaled_curves, small, samples).spread, all.scale, small);
  s.large_forces =
      quality_of(collapse_sums(scaled_curves, large, samples).spread, all.scale, large);
  return s;
}

std::optional<double> depth_threshold(const Curve& curve, double level) {
  const auto& p = curve.points;
  if (p.empty()) throw AnalysisError("curve '" + curve.label + "' has no points");
  if (p.front().y >= level) return p.front().x;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].y >= level) {
      const double t = (level - p[i - 1].y) / (p[i].y - p[i - 1].y);
      return p[i - 1].x + t * (p[i].x - p[i - 1].x);
    }
  }
  return std::nullopt;
}

}  // namespace qs::analysis
