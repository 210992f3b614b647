// Synthetic data for the analysis tests: a local splitmix64 generator and Box-Muller normals
// (no <random> distributions, whose output differs between standard libraries).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "analysis/analysis.h"

namespace qs::analysis::testing {

class Noise {
 public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // (0, 1)
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  }
  double normal() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::uint64_t state_;
};

// Forces first, last, evenly spaced.
inline std::vector<double> evenly_spaced(double first, double last, int count) {
  std::vector<double> x;
  for (int i = 0; i < count; ++i)
    x.push_back(first + (last - first) * i / (count - 1));
  return x;
}

// v = c (F - threshold)^theta with multiplicative log-normal noise of relative size `noise`.
inline std::vector<ForceSpeed> power_law_points(const std::vector<double>& forces, double threshold,
                                                double theta, double c, double noise, Noise& rng) {
  std::vector<ForceSpeed> points;
  for (double f : forces) {
    const double v = c * std::pow(f - threshold, theta) * std::exp(noise * rng.normal());
    points.push_back({f, v});
  }
  return points;
}

}  // namespace qs::analysis::testing
