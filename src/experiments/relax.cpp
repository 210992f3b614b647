#include <algorithm>
#include <cmath>

#include "qs/experiments/sample.h"

namespace qs::prep {
namespace {

double max_distance(std::span<const Vec2> a, std::span<const Vec2> b, double width) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double dx = b[i].x - a[i].x;
    if (width > 0.0) dx -= width * std::round(dx / width);
    const double dy = b[i].y - a[i].y;
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return std::sqrt(worst);
}

}  // namespace

RelaxResult relax(World& world, const RelaxParams& params) {
  RelaxResult r;
  const Model& model = world.model();
  const std::size_t n = model.disc_count();
  if (n == 0) {
    r.settled = true;
    return r;
  }
  const WorldDef& def = model.def;
  const double width = def.periodic_x ? def.x_max - def.x_min : 0.0;
  double mass = 0.0, radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mass += model.mass[i];
    radius += model.radius[i];
  }
  const double energy_unit = mass * std::abs(model.gravity_scale[0]) * length(def.gravity) *
                             (radius / static_cast<double>(n));
  const std::vector<Vec2> start = world.state().position;
  std::vector<Vec2> window_start = start;
  const double dt = def.solver.dt;
  const long window_steps = std::max(1L, std::lround(params.window / dt));
  const long max_steps = std::lround(params.max_time / dt);
  double sweeps = 0.0;
  while (r.steps < max_steps) {
    world.step();
    ++r.steps;
    const StepStats& st = world.last_stats();
    sweeps += st.sweeps;
    r.steps_capped += st.hit_cap ? 1 : 0;
    r.bonds_broken += st.bonds_broken;
    if (params.avalanche_displacement > 0.0 && r.bonds_broken > 0) {
      r.avalanche = true;
      break;
    }
    if (r.steps % window_steps != 0) continue;
    const std::span<const Vec2> now = world.state().position;
    r.max_displacement = max_distance(start, now, width);
    if (params.avalanche_displacement > 0.0 && r.max_displacement > params.avalanche_displacement) {
      r.avalanche = true;
      break;
    }
    const double moved = max_distance(window_start, now, width);
    window_start.assign(now.begin(), now.end());
    if (moved < params.displacement_tolerance &&
        st.kinetic_energy < params.energy_tolerance * energy_unit) {
      r.settled = true;
      break;
    }
  }
  r.time = static_cast<double>(r.steps) * dt;
  r.mean_sweeps = r.steps > 0 ? sweeps / static_cast<double>(r.steps) : 0.0;
  r.max_displacement = max_distance(start, world.state().position, width);
  return r;
}

}  // namespace qs::prep
