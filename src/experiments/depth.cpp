// Penetration depth w / w_T (docs/experiments.md eq. E1).
#include <cstddef>

#include "qs/experiments/analysis.h"

namespace qs::experiments {

double depth_weight_fraction(std::span<const Vec2> position, std::span<const double> weight,
                             double level, int skip) {
  double above = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < position.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    total += weight[i];
    if (position[i].y > level) above += weight[i];
  }
  return total > 0.0 ? above / total : 0.0;
}

}  // namespace qs::experiments
