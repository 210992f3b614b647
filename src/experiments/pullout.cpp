// Pull-out with restored cohesion (docs/experiments.md section 3). [QS11], citing [PG09]: "in the
// worst condition, when the cohesive force is completely restored, one could need a force up to
// three times one's weight to get out". The protocol is docs/model.md section 5's proposal: after
// the penetration, bond every closed contact, relax, then ramp an upward force slowly.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "qs/experiments/penetration.h"
#include "qs/experiments/sample.h"

namespace qs::experiments {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

PulloutResult run_pullout(const PenetrationResult& pen, const PulloutParams& p) {
  const auto wall_start = Clock::now();
  PulloutResult r;
  const int intruder = pen.intruder;
  const auto k = static_cast<std::size_t>(intruder);
  World world = pen.world;
  if (p.restore_cohesion && p.bond_intruder) world.set_can_bond(intruder, true);
  const GrainStats grains = grain_stats(world, intruder);
  const Model& model = world.model();

  // Release the push; the intruder keeps its own buoyant weight. Restore cohesion (unless this is
  // the control), then relax.
  world.mutable_state().force[k] = {};
  if (p.restore_cohesion) r.bonds_restored = world.bond_closed_contacts();
  prep::RelaxParams relax;
  relax.max_time = p.relax_time;
  relax.window = std::min(1.0, p.relax_time);
  relax.displacement_tolerance = 0.0;  // run the whole relaxation time
  relax.energy_tolerance = 0.0;
  const prep::RelaxResult relaxed = prep::relax(world, relax);
  r.bonds_broken += relaxed.bonds_broken;
  r.relax_displacement = relaxed.max_displacement;

  // The ramp (eq. E7): F(t) = F_0 2^(t / T_2), F_0 = start_over_weight W_I.
  const double y_rest = world.state().position[k].y;
  const double escape = p.escape_distance * 2.0 * grains.mean_radius;
  const double f_max = p.max_force_over_cohesion * pen.cohesion_force;
  const double f0 = p.start_over_weight * pen.intruder_weight;
  const SolverSettings base = world.model().def.solver;
  const double t0 = world.state().time;
  double next_record = t0;
  double force = f0;
  while (true) {
    const double t = world.state().time - t0;
    force = f0 * std::exp2(t / p.doubling_time);
    world.mutable_state().force[k] = {0.0, force};
    set_time_step(world, choose_time_step(world, p.time_step, force / model.mass[k], intruder),
                  base.velocity_tolerance);
    world.step();
    ++r.steps;
    r.bonds_broken += world.last_stats().bonds_broken;
    const double rise = world.state().position[k].y - y_rest;
    if (world.state().time >= next_record) {
      r.series.push_back({world.state().time - t0, force, rise});
      next_record += p.record_interval;
    }
    if (rise >= escape) {
      r.escaped = true;
      break;
    }
    if (force > f_max) break;
  }
  r.series.push_back({world.state().time - t0, force, world.state().position[k].y - y_rest});
  world.mutable_state().force[k] = {};
  world.mutable_def().solver = base;
  r.pull_force = force;
  r.pull_force_over_drive = pen.drive_force > 0.0 ? force / pen.drive_force : 0.0;
  r.pull_force_over_weight = pen.intruder_weight > 0.0 ? force / pen.intruder_weight : 0.0;
  r.pull_force_over_cohesion = pen.cohesion_force > 0.0 ? force / pen.cohesion_force : 0.0;
  r.time = world.state().time - t0;
  r.world = std::move(world);
  r.seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return r;
}

text::Json summary_json(const PulloutResult& r) {
  return {{"escaped", r.escaped},
          {"pull_force", r.pull_force},
          {"pull_force_over_drive", r.pull_force_over_drive},
          {"pull_force_over_weight", r.pull_force_over_weight},
          {"pull_force_over_cohesion", r.pull_force_over_cohesion},
          {"bonds_restored", r.bonds_restored},
          {"bonds_broken", r.bonds_broken},
          {"relax_displacement", r.relax_displacement},
          {"time", r.time},
          {"steps", r.steps},
          {"seconds", r.seconds}};
}

}  // namespace qs::experiments
