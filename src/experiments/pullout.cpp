// Pull-out with restored cohesion (docs/experiments.md section 3). [QS11], citing [PG09]: "in the
// worst condition, when the cohesive force is completely restored, one could need a force up to
// three times one's weight to get out". The protocol is docs/model.md section 5's proposal: after
// the penetration, bond every closed contact, relax, then ramp an upward force slowly.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "qs/experiments/penetration.h"
#include "qs/experiments/sample.h"
#include "text/csv.h"

namespace qs::experiments {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

PulloutRun start_pullout(const PenetrationResult& pen, const PulloutParams& p) {
  PulloutRun run;
  run.params = p;
  run.intruder = pen.intruder;
  run.force_over_cohesion = pen.force_over_cohesion;
  run.drive_force = pen.drive_force;
  run.intruder_weight = pen.intruder_weight;
  run.cohesion_force = pen.cohesion_force;
  PulloutResult& r = run.result;
  const auto k = static_cast<std::size_t>(run.intruder);
  r.world = pen.world;
  World& world = r.world;
  if (p.restore_cohesion && p.bond_intruder) world.set_can_bond(run.intruder, true);
  const GrainStats grains = grain_stats(world, run.intruder);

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
  run.y_rest = world.state().position[k].y;
  run.escape = p.escape_distance * 2.0 * grains.mean_radius;
  run.max_force = p.max_force_over_cohesion * pen.cohesion_force;
  run.start_force = p.start_over_weight * pen.intruder_weight;
  run.base_solver = world.model().def.solver;
  run.start_time = world.state().time;
  run.next_record = run.start_time;
  run.force = run.start_force;
  return run;
}

bool step_pullout(PulloutRun& run) {
  if (run.ended) return true;
  const PulloutParams& p = run.params;
  PulloutResult& r = run.result;
  World& world = r.world;
  const auto k = static_cast<std::size_t>(run.intruder);
  const double t = world.state().time - run.start_time;
  run.force = run.start_force * std::exp2(t / p.doubling_time);
  world.mutable_state().force[k] = {0.0, run.force};
  set_time_step(
      world, choose_time_step(world, p.time_step, run.force / world.model().mass[k], run.intruder),
      run.base_solver.velocity_tolerance);
  world.step();
  ++r.steps;
  r.bonds_broken += world.last_stats().bonds_broken;
  const double rise = world.state().position[k].y - run.y_rest;
  if (world.state().time >= run.next_record) {
    r.series.push_back({world.state().time - run.start_time, run.force, rise});
    run.next_record += p.record_interval;
  }
  if (rise >= run.escape) {
    r.escaped = true;
    run.ended = true;
  } else if (run.force > run.max_force) {
    run.ended = true;
  }
  return run.ended;
}

double run_seconds(const PulloutRun& run) {
  return run.result.seconds + std::chrono::duration<double>(Clock::now() - run.clock_start).count();
}

PulloutResult finish_pullout(PulloutRun&& run) {
  PulloutResult& r = run.result;
  World& world = r.world;
  const auto k = static_cast<std::size_t>(run.intruder);
  const double force = run.force;
  r.series.push_back(
      {world.state().time - run.start_time, force, world.state().position[k].y - run.y_rest});
  world.mutable_state().force[k] = {};
  world.mutable_def().solver = run.base_solver;
  r.pull_force = force;
  r.pull_force_over_drive = run.drive_force > 0.0 ? force / run.drive_force : 0.0;
  r.pull_force_over_weight = run.intruder_weight > 0.0 ? force / run.intruder_weight : 0.0;
  r.pull_force_over_cohesion = run.cohesion_force > 0.0 ? force / run.cohesion_force : 0.0;
  r.time = world.state().time - run.start_time;
  r.seconds = run_seconds(run);
  return std::move(r);
}

PulloutResult run_pullout(const PenetrationResult& pen, const PulloutParams& p) {
  PulloutRun run = start_pullout(pen, p);
  while (!step_pullout(run)) {
  }
  return finish_pullout(std::move(run));
}

std::string series_csv(const PulloutResult& result) {
  std::string csv = text::csv_header({"time", "force", "rise"});
  for (const PulloutSample& s : result.series)
    csv += text::CsvRow().number(s.time).number(s.force).number(s.rise).line();
  return csv;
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
