// Shared tools of the living-quicksand experiments (include/qs/experiments/living.h).
#include "qs/experiments/living.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace qs::experiments {

double choose_time_step(const World& world, const TimeStepParams& p, double acceleration,
                        int driven) {
  const Model& model = world.model();
  const State& state = world.state();
  double speed = driven >= 0 ? length(state.velocity[driven]) : 0.0;
  for (const ContactMemory& c : state.contacts) {
    if (!c.bonded) continue;
    speed = std::max(speed, length(state.velocity[c.a]));
    if (!c.with_wall()) speed = std::max(speed, length(state.velocity[c.b]));
  }
  const double accel = acceleration + length(model.def.gravity);
  const double reach = p.step_fraction * model.def.material.cohesion_range;
  if (reach <= 0.0) return p.dt_max;
  // (speed + accel dt) dt = reach, solved in the form that stays exact when accel -> 0.
  const double dt = 2.0 * reach / (speed + std::sqrt(speed * speed + 4.0 * accel * reach));
  return std::clamp(dt, p.dt_min, p.dt_max);
}

void set_time_step(World& world, double dt, double base_velocity_tolerance,
                   double displacement_tolerance) {
  SolverSettings& s = world.mutable_def().solver;
  s.dt = dt;
  if (base_velocity_tolerance > 0.0) {
    s.velocity_tolerance = std::max(base_velocity_tolerance, displacement_tolerance / dt);
  }
}

GrainStats grain_stats(const World& world, int skip) {
  const Model& m = world.model();
  GrainStats s;
  s.gravity = length(m.def.gravity);
  for (std::size_t i = 0; i < m.disc_count(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    s.mean_radius += m.radius[i];
    s.mean_density += m.density[i];
    s.mean_gravity_scale += m.gravity_scale[i];
    s.total_weight += m.mass[i] * s.gravity * m.gravity_scale[i];
    ++s.grains;
  }
  if (s.grains > 0) {
    s.mean_radius /= s.grains;
    s.mean_density /= s.grains;
    s.mean_gravity_scale /= s.grains;
    s.mean_weight = s.total_weight / s.grains;
  }
  return s;
}

std::vector<double> disc_weights(const World& world) {
  const Model& m = world.model();
  std::vector<double> w(m.disc_count());
  const double g = length(m.def.gravity);
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = m.mass[i] * g * m.gravity_scale[i];
  return w;
}

double floor_height(const World& world) {
  for (const WallDef& w : world.model().walls) {
    if (w.shape == WallShape::half_plane && w.normal.y > 0.9) return w.point.y;
  }
  return 0.0;
}

int clear_bonds(World& world) {
  const auto cleared = static_cast<int>(count_bonds(world.state()));
  for (ContactMemory& c : world.mutable_state().contacts) {
    c.bonded = 0;
    c.closed_time = 0.0;
  }
  return cleared;
}

double field_terminal_velocity(const FluidScaling& f) {
  // Stokes: v_t = (2/9) (rho_s - rho_f) g r^2 / eta, and g_eff = g (rho_s - rho_f) / rho_s.
  const double v_t = 2.0 / 9.0 * (f.solid_density - f.fluid_density) * f.gravity * f.grain_radius *
                     f.grain_radius / f.viscosity;
  const double g_eff = f.gravity * (f.solid_density - f.fluid_density) / f.solid_density;
  return v_t / std::sqrt(g_eff * f.grain_radius);
}

double scaled_viscosity(const World& world, const FluidScaling& fluid) {
  // A disc of the mean radius r and mean mass m falls at v_t = m g_eff / (6 pi eta r); setting
  // v_t = V sqrt(g_eff r) with V the field value gives eta.
  const GrainStats s = grain_stats(world);
  const double g_eff = s.gravity * s.mean_gravity_scale;
  const double mass = s.mean_density * std::numbers::pi * s.mean_radius * s.mean_radius;
  const double v_t = field_terminal_velocity(fluid) * std::sqrt(g_eff * s.mean_radius);
  return mass * g_eff / (6.0 * std::numbers::pi * s.mean_radius * v_t);
}

}  // namespace qs::experiments
