// Intruder penetration (docs/experiments.md section 2): a large unbondable disc placed on the
// surface of a bonded sample and driven down by a constant force F_d
// [QS11; docs/model.md section 4].
#include "qs/experiments/penetration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "qs/experiments/prepare.h"
#include "text/csv.h"

namespace qs::experiments {
namespace {

using Clock = std::chrono::steady_clock;

// Bonded pairs of the state with the midpoint of each pair (minimum image in x).
std::vector<BondSite> bond_sites(const World& world) {
  const Model& m = world.model();
  const State& s = world.state();
  const double width = m.def.periodic_x ? m.def.x_max - m.def.x_min : 0.0;
  std::vector<BondSite> sites;
  for (const ContactMemory& c : s.contacts) {
    if (!c.bonded) continue;
    Vec2 p = s.position[c.a];
    if (!c.with_wall()) {
      Vec2 d = s.position[c.b] - p;
      if (width > 0.0) d.x -= width * std::round(d.x / width);
      p += 0.5 * d;
    }
    sites.push_back({c.key(), p});
  }
  return sites;
}

// The initial bonds that are gone from `world` (contacts are sorted by key, and so are sites).
std::vector<Vec2> broken_sites(const std::vector<BondSite>& initial, const World& world) {
  std::vector<Vec2> broken;
  const std::vector<ContactMemory>& now = world.state().contacts;
  std::size_t k = 0;
  for (const BondSite& b : initial) {
    while (k < now.size() && now[k].key() < b.key)
      ++k;
    const bool kept = k < now.size() && now[k].key() == b.key && now[k].bonded;
    if (!kept) broken.push_back(b.site);
  }
  return broken;
}

// Kinetic energy of one disc, and of all dynamic discs but `skip`.
double disc_kinetic_energy(const Model& m, const State& s, std::size_t i) {
  return 0.5 * m.mass[i] * dot(s.velocity[i], s.velocity[i]) +
         0.5 * m.inertia[i] * s.angular_velocity[i] * s.angular_velocity[i];
}

}  // namespace

BudgetAccumulator::BudgetAccumulator(const World& world, int intruder_disc)
    : intruder(intruder_disc) {
  const Model& m = world.model();
  const State& s = world.state();
  const double fc = m.def.material.cohesion_force, dc = m.def.material.cohesion_range;
  bond_energy = fc * dc;
  kinetic_intruder = disc_kinetic_energy(m, s, static_cast<std::size_t>(intruder));
  kinetic_grains = kinetic_energy(m, s) - kinetic_intruder;
}

void BudgetAccumulator::before_step(const World& world) {
  const auto k = static_cast<std::size_t>(intruder);
  velocity = world.state().velocity[k];
  spin = world.state().angular_velocity[k];
}

void BudgetAccumulator::after_step(const World& world) {
  const Model& m = world.model();
  const State& s = world.state();
  const auto k = static_cast<std::size_t>(intruder);
  const StepWork& w = world.last_stats().work;
  const double dt = m.def.solver.dt;
  const Vec2 load = s.force[k] + (m.mass[k] * m.gravity_scale[k]) * m.def.gravity;
  const double drive = dt * (dot(load, 0.5 * (velocity + s.velocity[k])) +
                             s.torque[k] * 0.5 * (spin + s.angular_velocity[k]));
  sum.drive += drive;
  sum.grain_gravity += w.external - drive;
  cohesion -= w.cohesion;
  sum.rolling -= w.rolling;
  sum.sliding -= w.tangential;
  sum.impact -= w.normal;
  sum.drag -= w.drag;
  broken += world.last_stats().bonds_broken;
}

EnergyBudget BudgetAccumulator::budget(const World& world) const {
  EnergyBudget b = sum;
  const Model& m = world.model();
  const State& s = world.state();
  const double now = disc_kinetic_energy(m, s, static_cast<std::size_t>(intruder));
  b.kinetic_intruder = now - kinetic_intruder;
  b.kinetic_grains = kinetic_energy(m, s) - now - kinetic_grains;
  b.bond_breaking = static_cast<double>(broken) * bond_energy;
  b.cohesion_other = cohesion - b.bond_breaking;
  return b;
}

namespace {

// A sample of the series at the current state; `stats` is the last step's (null at the start).
void record_sample(PenetrationRun& run, const StepStats* stats) {
  PenetrationResult& r = run.result;
  const State& s = r.world.state();
  const auto k = static_cast<std::size_t>(r.intruder);
  PenetrationSample x;
  x.time = s.time;
  x.y = s.position[k].y;
  x.vy = s.velocity[k].y;
  x.depth_weight_fraction = depth_weight_fraction(s.position, run.weights, x.y, r.intruder);
  x.bonds_broken = r.bonds_broken;
  x.dt = r.world.model().def.solver.dt;
  x.sweeps = stats ? stats->sweeps : 0;
  x.energy = run.budget.budget(r.world);
  r.series.push_back(x);
}

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::at_rest:
      return "at_rest";
    case StopReason::reached_floor:
      return "reached_floor";
    case StopReason::max_time:
      return "max_time";
  }
  return "unknown";
}

int add_intruder(World& world, const IntruderParams& p) {
  const GrainStats grains = grain_stats(world);
  const Model& m = world.model();
  const State& s = world.state();
  const double radius = p.radius_factor * grains.mean_radius;
  const double width = m.def.x_max - m.def.x_min;
  const double x = m.def.x_min + p.x_fraction * width;
  // Lowest height at which the disc touches nothing: above every grain within reach of x.
  double y = floor_height(world) + radius;
  for (std::size_t i = 0; i < m.disc_count(); ++i) {
    double dx = s.position[i].x - x;
    if (m.def.periodic_x) dx -= width * std::round(dx / width);
    const double reach = radius + m.radius[i];
    if (std::abs(dx) >= reach) continue;
    y = std::max(y, s.position[i].y + std::sqrt(reach * reach - dx * dx));
  }
  DiscDef d;
  d.position = {x, y};
  d.radius = radius;
  d.density = p.density_factor * grains.mean_density;
  d.can_bond = false;
  return world.add_disc(d);
}

PenetrationRun start_penetration(const World& sample, const PenetrationParams& p) {
  PenetrationRun run;
  run.params = p;
  PenetrationResult& r = run.result;
  const prep::VolumeFraction vf = prep::measure_volume_fraction(sample);
  r.volume_fraction = vf.bulk;
  r.volume_fraction_whole = vf.whole;
  const GrainStats grains = grain_stats(sample);

  r.world = sample;
  World& world = r.world;
  if (p.fluid_viscosity != sample.model().def.fluid_viscosity) {
    world.set_fluid_viscosity(p.fluid_viscosity);
  }
  if (std::isfinite(p.bond_time)) world.mutable_def().bond_time = p.bond_time;
  run.initial_bonds = bond_sites(world);
  r.bonds_initial = static_cast<int>(run.initial_bonds.size());
  const int intruder = add_intruder(world, p.intruder);
  const auto k = static_cast<std::size_t>(intruder);
  const Model& model = world.model();
  const double g = length(model.def.gravity);
  r.intruder = intruder;
  r.intruder_radius = model.radius[k];
  r.intruder_weight = model.mass[k] * g * model.gravity_scale[k];
  r.cohesion_force = model.def.material.cohesion_force;
  r.force_over_cohesion = p.force_over_cohesion;
  r.drive_force = p.force_over_cohesion * r.cohesion_force;
  run.push = p.force_includes_weight ? r.drive_force - r.intruder_weight : r.drive_force;
  r.x_start = world.state().position[k].x;
  r.y_start = world.state().position[k].y;

  // Units of eq. (E6): <r> and g_eff of the grains.
  const double g_eff = g * grains.mean_gravity_scale;
  run.rest_speed = p.rest_speed * std::sqrt(g_eff * grains.mean_radius);
  run.rest_time = p.rest_time * std::sqrt(grains.mean_radius / g_eff);
  run.floor_level =
      floor_height(world) + r.intruder_radius + p.floor_margin * 2.0 * grains.mean_radius;
  run.weights = disc_weights(world);
  run.sample_solver = sample.model().def.solver;
  run.start_time = world.state().time;
  run.budget = BudgetAccumulator(world, intruder);
  record_sample(run, nullptr);
  run.next_record = run.start_time + p.record_interval;
  run.rest_since = run.start_time;
  return run;
}

bool step_penetration(PenetrationRun& run) {
  if (run.ended) return true;
  const PenetrationParams& p = run.params;
  PenetrationResult& r = run.result;
  World& world = r.world;
  const int intruder = r.intruder;
  const auto k = static_cast<std::size_t>(intruder);
  const Model& model = world.model();
  world.mutable_state().force[k] = {0.0, -run.push};
  set_time_step(world,
                choose_time_step(world, p.time_step, std::abs(run.push) / model.mass[k], intruder),
                run.sample_solver.velocity_tolerance);
  if (p.tolerance > 0.0) world.mutable_def().solver.tolerance = p.tolerance;
  run.budget.before_step(world);
  world.step();
  run.budget.after_step(world);
  const StepStats& st = world.last_stats();
  ++r.steps;
  run.sweeps += st.sweeps;
  r.steps_capped += st.hit_cap ? 1 : 0;
  r.bonds_broken += st.bonds_broken;
  r.bonds_formed += st.bonds_formed;
  const State& s = world.state();
  if (s.time >= run.next_record) {
    record_sample(run, &st);
    run.next_record += p.record_interval;
  }
  if (length(s.velocity[k]) >= run.rest_speed) run.rest_since = s.time;
  if (s.position[k].y <= run.floor_level) {
    r.stop = StopReason::reached_floor;
    run.ended = true;
  } else if (s.time - run.rest_since >= run.rest_time) {
    r.stop = StopReason::at_rest;
    run.ended = true;
  } else if (s.time - run.start_time >= p.max_time) {
    r.stop = StopReason::max_time;
    run.ended = true;
  }
  return run.ended;
}

double run_seconds(const PenetrationRun& run) {
  return run.result.seconds + std::chrono::duration<double>(Clock::now() - run.clock_start).count();
}

PenetrationResult finish_penetration(PenetrationRun&& run) {
  PenetrationResult& r = run.result;
  World& world = r.world;
  const auto k = static_cast<std::size_t>(r.intruder);
  if (r.series.back().time < world.state().time) record_sample(run, &world.last_stats());
  world.mutable_state().force[k] = {};
  world.mutable_def().solver = run.sample_solver;

  const State& s = world.state();
  r.reached_floor = r.stop == StopReason::reached_floor;
  r.depth_weight_fraction =
      depth_weight_fraction(s.position, run.weights, s.position[k].y, r.intruder);
  r.depth = r.y_start - s.position[k].y;
  std::vector<double> ts, ys;
  for (const PenetrationSample& x : r.series) {
    ts.push_back(x.time);
    ys.push_back(x.y);
  }
  r.plateau = find_plateau(ts, ys, run.params.plateau);
  r.has_plateau = r.plateau.found && r.plateau.velocity < 0.0;
  r.average_velocity = r.has_plateau ? -r.plateau.velocity : 0.0;
  r.average_velocity_error = r.has_plateau ? r.plateau.error : 0.0;
  r.broken_bond_sites = broken_sites(run.initial_bonds, world);
  r.energy = run.budget.budget(world);
  r.time = s.time - run.start_time;
  r.mean_sweeps = r.steps > 0 ? run.sweeps / static_cast<double>(r.steps) : 0.0;
  r.seconds = run_seconds(run);
  return std::move(r);
}

PenetrationResult run_penetration(const World& sample, const PenetrationParams& p) {
  PenetrationRun run = start_penetration(sample, p);
  while (!step_penetration(run)) {
  }
  return finish_penetration(std::move(run));
}

std::string series_csv(const PenetrationResult& result) {
  std::string csv = text::csv_header(
      {"time", "y", "vy", "depth_weight_fraction", "bonds_broken", "dt", "sweeps", "energy_drive",
       "energy_grain_gravity", "energy_kinetic", "energy_bond_breaking", "energy_cohesion_other",
       "energy_rolling", "energy_sliding", "energy_impact", "energy_drag"});
  for (const PenetrationSample& s : result.series) {
    const EnergyBudget& e = s.energy;
    csv += text::CsvRow()
               .number(s.time)
               .number(s.y)
               .number(s.vy)
               .number(s.depth_weight_fraction)
               .number(s.bonds_broken)
               .number(s.dt)
               .number(s.sweeps)
               .number(e.drive)
               .number(e.grain_gravity)
               .number(e.kinetic_intruder + e.kinetic_grains)
               .number(e.bond_breaking)
               .number(e.cohesion_other)
               .number(e.rolling)
               .number(e.sliding)
               .number(e.impact)
               .number(e.drag)
               .line();
  }
  return csv;
}

text::Json summary_json(const PenetrationResult& r) {
  const EnergyBudget& e = r.energy;
  const double input = e.input();
  const auto share = [&](double x) { return input > 0.0 ? x / input : 0.0; };
  text::Json plateau = text::Json::object();
  if (r.has_plateau) {
    plateau = {{"t_begin", r.plateau.t_begin},
               {"t_end", r.plateau.t_end},
               {"bins", r.plateau.bins},
               {"moving_time", r.plateau.moving_time},
               {"fluctuation", r.plateau.fluctuation}};
  }
  const auto if_plateau = [&](double v) { return r.has_plateau ? text::Json(v) : text::Json(); };
  return {{"force_over_cohesion", r.force_over_cohesion},
          {"depth_weight_fraction", r.depth_weight_fraction},
          {"average_velocity", if_plateau(r.average_velocity)},
          {"average_velocity_error", if_plateau(r.average_velocity_error)},
          {"has_plateau", r.has_plateau},
          {"plateau", plateau},
          {"reached_floor", r.reached_floor},
          {"stop", to_string(r.stop)},
          {"bonds_broken", r.bonds_broken},
          {"bonds_formed", r.bonds_formed},
          {"bonds_initial", r.bonds_initial},
          {"volume_fraction", r.volume_fraction},
          {"volume_fraction_whole", r.volume_fraction_whole},
          {"drive_force", r.drive_force},
          {"cohesion_force", r.cohesion_force},
          {"intruder_weight", r.intruder_weight},
          {"intruder_radius", r.intruder_radius},
          {"depth", r.depth},
          {"energy",
           {{"drive", e.drive},
            {"grain_gravity", e.grain_gravity},
            {"kinetic_intruder", e.kinetic_intruder},
            {"kinetic_grains", e.kinetic_grains},
            {"bond_breaking", e.bond_breaking},
            {"cohesion_other", e.cohesion_other},
            {"rolling", e.rolling},
            {"sliding", e.sliding},
            {"impact", e.impact},
            {"drag", e.drag},
            {"residual", e.residual()},
            {"closure", share(e.residual())},
            {"shares",
             {{"kinetic", share(e.kinetic_intruder + e.kinetic_grains)},
              {"bond_breaking", share(e.bond_breaking)},
              {"cohesion_other", share(e.cohesion_other)},
              {"rolling", share(e.rolling)},
              {"sliding", share(e.sliding)},
              {"impact", share(e.impact)},
              {"drag", share(e.drag)}}}}},
          {"time", r.time},
          {"steps", r.steps},
          {"steps_capped", r.steps_capped},
          {"mean_sweeps", r.mean_sweeps},
          {"seconds", r.seconds}};
}

}  // namespace qs::experiments
