// The pull-out ramp of eq. E7 (docs/experiments.md) on a free body: the answer the pull-out
// tests compare a run without cohesion against.
#pragma once

#include <cmath>

namespace qs::experiments {

// The pull F(t) = W 2^(t/T) of eq. E7 (start_over_weight 1) on a free body of buoyant weight W:
// it lifts from t = 0 with acceleration g_eff (2^(t/T) - 1), so the rise is
//   g_eff [k^2 (2^(t/T) - 1) - k t - t^2 / 2],  k = T / ln 2,
// and the body has escaped (risen by `escape`) at the t* where that equals it: F*/W = 2^(t*/T).
inline double free_body_escape_over_weight(double doubling_time, double g_eff, double escape) {
  const double k = doubling_time / std::log(2.0);
  auto rise = [&](double t) {
    return g_eff * (k * k * (std::exp2(t / doubling_time) - 1.0) - k * t - 0.5 * t * t);
  };
  double lo = 0.0, hi = 1.0;
  while (rise(hi) < escape)
    hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (rise(mid) < escape ? lo : hi) = mid;
  }
  return std::exp2(lo / doubling_time);
}

}  // namespace qs::experiments
