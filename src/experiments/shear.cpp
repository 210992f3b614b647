// Direct shear at several depths (docs/experiments.md section 4). docs/model.md section 5 proposes
// a velocity-driven band with free vertical motion; the engine's prescribed motion fixes both
// components, and a prescribed band would carry the overburden itself instead of passing it to
// the shear plane, so the band is force-driven instead: a horizontal force, spread over its grains
// by mass, doubles every T_2 until the band slides. The doubling ramp covers in a few tens of time
// units both the bonded strength (of order bonds x F_c) and the frictional one (of order
// mu x overburden), which differ by two orders of magnitude.
#include "qs/experiments/shear.h"

#include <chrono>
#include <cmath>

#include "qs/experiments/prepare.h"
#include "qs/experiments/sample.h"
#include "text/csv.h"

namespace qs::experiments {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

ShearPoint measure_shear_at(const World& sample, const ShearParams& p, double depth_fraction,
                            int skip) {
  const auto wall_start = Clock::now();
  ShearPoint point;
  const GrainStats grains = grain_stats(sample, skip);
  const double d = 2.0 * grains.mean_radius;
  const double floor = floor_height(sample);
  const double surface = prep::measure_volume_fraction(sample).surface_height;
  const double h = floor + (1.0 - depth_fraction) * (surface - floor);
  const double band = p.band_thickness * d;
  const Model& m0 = sample.model();
  const double width = m0.def.x_max - m0.def.x_min;
  point.depth_fraction = depth_fraction;
  point.level = h;
  point.depth = surface - h;

  const std::size_t n = m0.disc_count();
  std::vector<Motion> motion(m0.motion);
  std::vector<std::uint8_t> driven(n, 0);
  const std::vector<double> weights = disc_weights(sample);
  double above = 0.0, band_mass = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = sample.state().position[i].y;
    if (static_cast<int>(i) == skip || m0.motion[i] != Motion::dynamic) continue;
    if (y >= h) above += weights[i];
    if (y >= h && y < h + band) {
      driven[i] = 1;
      band_mass += m0.mass[i];
      ++point.driven;
    } else if (y < h && y >= h - band) {
      motion[i] = Motion::prescribed;
      ++point.fixed;
    }
  }
  for (const ContactMemory& c : sample.state().contacts) {
    if (!c.bonded || c.with_wall()) continue;
    const bool a_up = sample.state().position[c.a].y >= h;
    const bool b_up = sample.state().position[c.b].y >= h;
    point.bonds_across += a_up != b_up ? 1 : 0;
  }
  point.normal_stress = above / width;
  if (point.driven == 0 || band_mass <= 0.0) return point;

  // The fixed band (and any disc prescribed already) is held at rest.
  World world = sample;
  for (std::size_t i = 0; i < n; ++i) {
    if (motion[i] != Motion::prescribed) continue;
    world.set_motion(static_cast<int>(i), Motion::prescribed);
    world.mutable_state().velocity[i] = {};
    world.mutable_state().angular_velocity[i] = 0.0;
  }
  const SolverSettings base = m0.def.solver;
  const double f0 = p.start_over_weight * above;
  const double limit = p.failure_displacement * d;
  const double t0 = world.state().time;
  double shift = 0.0;  // mean x displacement of the driven band (unwrapped)
  double force = f0;
  while (world.state().time - t0 < p.max_time) {
    force = f0 * std::exp2((world.state().time - t0) / p.doubling_time);
    State& s = world.mutable_state();
    for (std::size_t i = 0; i < n; ++i) {
      if (driven[i]) s.force[i] = {force * world.model().mass[i] / band_mass, 0.0};
    }
    set_time_step(world, choose_time_step(world, p.time_step, force / band_mass),
                  base.velocity_tolerance);
    world.step();
    ++point.steps;
    point.bonds_broken += world.last_stats().bonds_broken;
    double vx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (driven[i]) vx += world.state().velocity[i].x;
    }
    shift += world.model().def.solver.dt * vx / point.driven;
    if (shift > limit) {
      point.failed = true;
      break;
    }
  }
  point.shear_strength = force / width;
  point.time = world.state().time - t0;
  point.seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return point;
}

ShearProfile measure_shear_profile(const World& sample, const ShearParams& p, int skip) {
  ShearProfile profile;
  profile.surface = prep::measure_volume_fraction(sample).surface_height;
  for (double f : p.depth_fractions)
    profile.points.push_back(measure_shear_at(sample, p, f, skip));
  return profile;
}

CollapseResult collapse_sample(World& world, double max_time) {
  CollapseResult r;
  r.surface_before = prep::measure_volume_fraction(world).surface_height;
  r.bonds_cleared = clear_bonds(world);
  prep::RelaxParams relax;
  relax.max_time = max_time;
  relax.window = 1.0;
  relax.displacement_tolerance = 1e-3;
  relax.energy_tolerance = 1e-7;
  const prep::RelaxResult res = prep::relax(world, relax);
  r.time = res.time;
  r.settled = res.settled;
  r.surface_after = prep::measure_volume_fraction(world).surface_height;
  return r;
}

std::string shear_csv_header() {
  return text::csv_header({"sample", "depth", "depth_fraction", "level", "normal_stress",
                           "shear_strength", "bonds_across", "driven", "fixed", "failed", "time",
                           "steps", "bonds_broken"});
}

std::string shear_csv_row(const std::string& sample, const ShearPoint& p) {
  return text::CsvRow()
      .text(sample)
      .number(p.depth)
      .number(p.depth_fraction)
      .number(p.level)
      .number(p.normal_stress)
      .number(p.shear_strength)
      .number(p.bonds_across)
      .number(p.driven)
      .number(p.fixed)
      .number(p.failed ? 1 : 0)
      .number(p.time)
      .number(p.steps)
      .number(p.bonds_broken)
      .line();
}

text::Json summary_json(const ShearPoint& p) {
  return {{"depth_fraction", p.depth_fraction},
          {"depth", p.depth},
          {"level", p.level},
          {"normal_stress", p.normal_stress},
          {"shear_strength", p.shear_strength},
          {"failed", p.failed},
          {"bonds_across", p.bonds_across},
          {"driven", p.driven},
          {"fixed", p.fixed},
          {"bonds_broken", p.bonds_broken},
          {"time", p.time},
          {"steps", p.steps},
          {"seconds", p.seconds}};
}

}  // namespace qs::experiments
