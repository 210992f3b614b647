#include <algorithm>
#include <cmath>
#include <numbers>

#include "qs/experiments/sample.h"

namespace qs::prep {
namespace {

// Area of the disc x^2 + y^2 <= r^2 below the line y = h (a circular segment).
double area_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return std::numbers::pi * r * r;
  return r * r * std::acos(-h / r) + h * std::sqrt(r * r - h * h);
}

}  // namespace

double disc_area_in_band(double y, double r, double lo, double hi) {
  if (hi <= lo) return 0.0;
  return area_below(hi - y, r) - area_below(lo - y, r);
}

VolumeFraction measure_volume_fraction(std::span<const Vec2> position,
                                       std::span<const double> radius, double width, double bin,
                                       double margin) {
  VolumeFraction vf;
  if (position.empty() || width <= 0.0) return vf;
  const int bins = std::max(1, static_cast<int>(std::floor(width / bin)));
  const double bin_width = width / bins;
  std::vector<double> top(bins, 0.0);
  double area = 0.0;
  for (std::size_t i = 0; i < position.size(); ++i) {
    double x = position[i].x - width * std::floor(position[i].x / width);
    const int k = std::clamp(static_cast<int>(x / bin_width), 0, bins - 1);
    top[k] = std::max(top[k], position[i].y + radius[i]);
    area += std::numbers::pi * radius[i] * radius[i];
  }
  double h = 0.0;
  for (double t : top)
    h += t;
  vf.surface_height = h / bins;
  vf.whole = vf.surface_height > 0.0 ? area / (width * vf.surface_height) : 0.0;
  vf.band_low = margin;
  vf.band_high = vf.surface_height - margin;
  if (vf.band_high > vf.band_low) {
    double band_area = 0.0;
    for (std::size_t i = 0; i < position.size(); ++i) {
      band_area += disc_area_in_band(position[i].y, radius[i], vf.band_low, vf.band_high);
    }
    vf.bulk = band_area / (width * (vf.band_high - vf.band_low));
  }
  return vf;
}

}  // namespace qs::prep
