// Geometric ballistic deposition (docs/model.md section 3 (a)): each grain falls vertically at a
// uniform random x and sticks where it first touches the deposit or the floor, without rolling.
#include <algorithm>
#include <cmath>

#include "qs/experiments/sample.h"
#include "qs/rng.h"

namespace qs::prep {

std::vector<DiscDef> deposit_ballistic(const DepositionParams& p) {
  Rng rng(derive_seed(p.seed, 0x6465706f73697431ULL));  // "deposit1"
  const double width = p.width;
  const int bins = std::max(1, static_cast<int>(std::floor(width / (2.0 * p.radius_max))));
  const double bin_width = width / bins;
  std::vector<std::vector<int>> in_bin(bins);
  std::vector<DiscDef> discs;
  discs.reserve(p.grains);
  for (int i = 0; i < p.grains; ++i) {
    DiscDef d;
    d.radius = rng.uniform(p.radius_min, p.radius_max);
    d.density = p.density;
    const double x = rng.uniform(0.0, width);
    double y = d.radius;  // resting on the floor
    const int k = std::min(static_cast<int>(x / bin_width), bins - 1);
    int visited[3];
    int visited_count = 0;
    for (int dk = -1; dk <= 1; ++dk) {
      const int b = ((k + dk) % bins + bins) % bins;
      if (std::find(visited, visited + visited_count, b) != visited + visited_count) continue;
      visited[visited_count++] = b;
      for (int j : in_bin[b]) {
        double dx = discs[j].position.x - x;
        dx -= width * std::round(dx / width);
        const double reach = d.radius + discs[j].radius;
        if (std::abs(dx) >= reach) continue;
        y = std::max(y, discs[j].position.y + std::sqrt(reach * reach - dx * dx));
      }
    }
    d.position = {x, y};
    in_bin[k].push_back(i);
    discs.push_back(d);
  }
  return discs;
}

}  // namespace qs::prep
