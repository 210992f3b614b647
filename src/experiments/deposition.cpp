// Geometric ballistic deposition (docs/model.md section 3 (a)): each grain falls vertically at a
// uniform random x and sticks where it first touches the deposit or the floor, without rolling.
#include <algorithm>
#include <cmath>

#include "qs/experiments/sample.h"
#include "qs/rng.h"

namespace qs::prep {

std::vector<DiscDef> draw_grains(const DepositionParams& p) {
  Rng rng(derive_seed(p.seed, 0x6465706f73697431ULL));  // "deposit1"
  std::vector<DiscDef> grains(static_cast<std::size_t>(p.grains));
  for (DiscDef& d : grains) {
    d.radius = rng.uniform(p.radius_min, p.radius_max);
    d.density = p.density;
    d.position = {rng.uniform(0.0, p.width), 0.0};
  }
  return grains;
}

void land_grains(std::span<const Vec2> deposit, std::span<const double> radii, double width,
                 std::span<DiscDef> grains) {
  double r_max = 0.0;
  for (double r : radii)
    r_max = std::max(r_max, r);
  for (const DiscDef& d : grains)
    r_max = std::max(r_max, d.radius);
  const int bins = std::max(1, static_cast<int>(std::floor(width / (2.0 * r_max))));
  const double bin_width = width / bins;
  auto bin_of = [&](double x) {
    const double u = x - width * std::floor(x / width);
    return std::min(static_cast<int>(u / bin_width), bins - 1);
  };
  struct Top {
    Vec2 position;
    double radius;
  };
  std::vector<std::vector<Top>> in_bin(bins);
  for (std::size_t j = 0; j < deposit.size(); ++j)
    in_bin[bin_of(deposit[j].x)].push_back({deposit[j], radii[j]});
  for (DiscDef& d : grains) {
    const double x = d.position.x;
    double y = d.radius;  // resting on the floor
    const int k = bin_of(x);
    int visited[3];
    int visited_count = 0;
    for (int dk = -1; dk <= 1; ++dk) {
      const int b = ((k + dk) % bins + bins) % bins;
      if (std::find(visited, visited + visited_count, b) != visited + visited_count) continue;
      visited[visited_count++] = b;
      for (const Top& t : in_bin[b]) {
        double dx = t.position.x - x;
        dx -= width * std::round(dx / width);
        const double reach = d.radius + t.radius;
        if (std::abs(dx) >= reach) continue;
        y = std::max(y, t.position.y + std::sqrt(reach * reach - dx * dx));
      }
    }
    d.position = {x, y};
    in_bin[k].push_back({d.position, d.radius});
  }
}

std::vector<DiscDef> deposit_ballistic(const DepositionParams& p) {
  std::vector<DiscDef> discs = draw_grains(p);
  land_grains({}, {}, p.width, discs);
  return discs;
}

}  // namespace qs::prep
