// World: the time step of docs/theory.md section 2 as a list of stages.
#include "qs/world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "geometry.h"
#include "solver.h"

namespace qs {

std::optional<SolverKernel> parse_solver_kernel(std::string_view name) {
  for (std::size_t k = 0; k < std::size(solver_kernel_names); ++k) {
    if (name == solver_kernel_names[k]) return static_cast<SolverKernel>(k);
  }
  return std::nullopt;
}
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <class T>
void erase_indices(std::vector<T>& v, std::span<const std::uint8_t> removed) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!removed[i]) v[out++] = v[i];
  }
  v.resize(out);
}

}  // namespace

World::World(const WorldDef& def) {
  model_.def = def;
  state_.rng = Rng(def.solver.seed);
}

int World::add_disc(const DiscDef& disc) {
  const double area = std::numbers::pi * disc.radius * disc.radius;
  const double mass = disc.density * area;
  const double eta = model_.def.fluid_viscosity;
  model_.radius.push_back(disc.radius);
  model_.density.push_back(disc.density);
  model_.mass.push_back(mass);
  model_.inertia.push_back(0.5 * mass * disc.radius * disc.radius);
  model_.gravity_scale.push_back(1.0 - model_.def.fluid_density / disc.density);
  model_.drag.push_back(6.0 * std::numbers::pi * eta * disc.radius);
  model_.rotational_drag.push_back(8.0 * std::numbers::pi * eta * disc.radius * disc.radius *
                                   disc.radius);
  model_.motion.push_back(disc.motion);
  model_.can_bond.push_back(disc.can_bond ? 1 : 0);
  state_.position.push_back(disc.position);
  state_.angle.push_back(disc.angle);
  state_.velocity.push_back(disc.velocity);
  state_.angular_velocity.push_back(disc.angular_velocity);
  state_.force.push_back({});
  state_.torque.push_back(0.0);
  return static_cast<int>(model_.radius.size() - 1);
}

int World::add_wall(const WallDef& wall) {
  model_.walls.push_back(wall);
  return static_cast<int>(model_.walls.size() - 1);
}

void World::remove_discs(std::span<const int> indices) {
  const std::size_t count = model_.disc_count();
  std::vector<std::uint8_t> removed(count, 0);
  for (int i : indices) {
    if (i >= 0 && static_cast<std::size_t>(i) < count) removed[i] = 1;
  }
  std::vector<std::uint32_t> new_index(count, 0);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < count; ++i)
    new_index[i] = removed[i] ? 0xffffffffu : next++;

  erase_indices(model_.radius, removed);
  erase_indices(model_.density, removed);
  erase_indices(model_.mass, removed);
  erase_indices(model_.inertia, removed);
  erase_indices(model_.gravity_scale, removed);
  erase_indices(model_.drag, removed);
  erase_indices(model_.rotational_drag, removed);
  erase_indices(model_.motion, removed);
  erase_indices(model_.can_bond, removed);
  erase_indices(state_.position, removed);
  erase_indices(state_.angle, removed);
  erase_indices(state_.velocity, removed);
  erase_indices(state_.angular_velocity, removed);
  erase_indices(state_.force, removed);
  erase_indices(state_.torque, removed);

  // The renumbering is monotonic, so the memory stays sorted by key.
  std::size_t out = 0;
  for (const ContactMemory& c : state_.contacts) {
    if (removed[c.a]) continue;
    if (!c.with_wall() && removed[c.b]) continue;
    ContactMemory kept = c;
    kept.a = new_index[c.a];
    if (!c.with_wall()) kept.b = new_index[c.b];
    state_.contacts[out++] = kept;
  }
  state_.contacts.resize(out);
  rows_.clear();
}

void World::step() {
  const WorldDef& def = model_.def;
  const SolverSettings& settings = def.solver;
  const double dt = settings.dt;
  const auto count = static_cast<std::uint32_t>(model_.disc_count());
  const std::uint32_t static_slot = count;
  const Material& material = def.material;
  const bool cohesion_on = material.cohesion_force > 0.0 && material.cohesion_range > 0.0;
  const double width = detail::periodic_width(def);
  stats_ = StepStats{};

  // 1. Candidate pairs, eq. (15): gap below d_c plus what can close within the step.
  auto start = Clock::now();
  double speed_bound = 0.0;
  for (std::uint32_t i = 0; i < count; ++i) {
    double s = length(state_.velocity[i]);
    if (model_.motion[i] == Motion::dynamic) {
      s += dt * (length(def.gravity) * std::abs(model_.gravity_scale[i]) +
                 length(state_.force[i]) / model_.mass[i]);
    }
    speed_bound = std::max(speed_bound, s);
  }
  const double cutoff =
      (cohesion_on ? material.cohesion_range : 0.0) + 4.0 * speed_bound * dt + settings.skin;
  candidates_.clear();
  find_candidates(model_, state_.position, cutoff, cells_, candidates_);
  stats_.seconds_broad_phase = seconds_since(start);

  // 2. Contact rows: geometry, effective masses, bounds; memory carried over by key.
  start = Clock::now();
  auto inverse_mass = [&](std::uint32_t i) {
    return model_.motion[i] == Motion::dynamic ? dt / (model_.mass[i] + dt * model_.drag[i]) : 0.0;
  };
  auto inverse_inertia = [&](std::uint32_t i) {
    return model_.motion[i] == Motion::dynamic
               ? dt / (model_.inertia[i] + dt * model_.rotational_drag[i])
               : 0.0;
  };
  rows_.clear();
  next_memory_.clear();
  std::size_t old = 0;
  const std::vector<ContactMemory>& memory = state_.contacts;
  double overlap_sum = 0.0;
  int overlap_count = 0;
  for (const CandidatePair& pair : candidates_) {
    ContactMemory mem;
    mem.a = pair.a;
    mem.b = pair.b;
    const std::uint64_t key = mem.key();
    while (old < memory.size() && memory[old].key() < key)
      ++old;
    if (old < memory.size() && memory[old].key() == key) mem = memory[old];

    ContactRow row;
    const bool wall = mem.with_wall();
    row.a = pair.a;
    row.b = wall ? static_slot : pair.b;
    row.gap = contact_gap(model_, state_.position, pair.a, pair.b, &row.n);
    row.ra = model_.radius[pair.a];
    row.rb = wall ? 0.0 : model_.radius[pair.b];
    row.wa = inverse_mass(row.a);
    row.ia = inverse_inertia(row.a);
    row.wb = wall ? 0.0 : inverse_mass(row.b);
    row.ib = wall ? 0.0 : inverse_inertia(row.b);
    if (row.wa + row.wb <= 0.0) continue;  // two bodies of infinite mass: nothing to solve
    row.bias = std::max(row.gap, 0.0) / dt;
    row.kn = 1.0 / (row.wa + row.wb);
    row.kt = 1.0 / (row.wa + row.wb + row.ra * row.ra * row.ia + row.rb * row.rb * row.ib);
    row.kr = row.ia + row.ib > 0.0 ? 1.0 / (row.ia + row.ib) : 0.0;
    const bool can_bond = model_.can_bond[pair.a] && (wall || model_.can_bond[pair.b]);
    const bool cohesive = cohesion_on && can_bond && row.gap < material.cohesion_range &&
                          (def.cohesion == CohesionMode::all_in_range || mem.bonded);
    row.shift = cohesive ? material.cohesion_force : 0.0;
    row.lower = -row.shift;
    const double r_red = wall ? row.ra : row.ra * row.rb / (row.ra + row.rb);
    row.rolling_arm = material.rolling_friction * r_red;
    row.rn = mem.normal_force;
    row.rt = mem.tangential_force;
    row.m = mem.rolling_torque;
    if (row.gap < 0.0) {
      stats_.max_overlap = std::max(stats_.max_overlap, -row.gap);
      overlap_sum -= row.gap;
      ++overlap_count;
    }
    stats_.cohesive += cohesive ? 1 : 0;
    rows_.push_back(row);
    next_memory_.push_back(mem);
  }
  stats_.mean_overlap = overlap_count > 0 ? overlap_sum / overlap_count : 0.0;
  stats_.candidates = static_cast<int>(rows_.size());
  stats_.seconds_contacts = seconds_since(start);

  // 3. Free velocities, eq. (5): gravity with buoyancy, external loads, implicit drag.
  start = Clock::now();
  solver_velocity_.resize(count + 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    BodyVelocity& v = solver_velocity_[i];
    if (model_.motion[i] == Motion::dynamic) {
      const double m = model_.mass[i];
      const Vec2 load = state_.force[i] + (m * model_.gravity_scale[i]) * def.gravity;
      v.v = (1.0 / (m + dt * model_.drag[i])) * (m * state_.velocity[i] + dt * load);
      const double inertia = model_.inertia[i];
      v.w = (inertia * state_.angular_velocity[i] + dt * state_.torque[i]) /
            (inertia + dt * model_.rotational_drag[i]);
    } else {
      v.v = state_.velocity[i];
      v.w = state_.angular_velocity[i];
    }
  }
  solver_velocity_[static_slot] = BodyVelocity{};

  // 4-5. Warm start from the previous step's forces, then sweep.
  start = Clock::now();
  detail::apply_row_forces(rows_, solver_velocity_);
  const bool rolling = material.rolling_friction > 0.0;
  detail::SolveResult solve;
  switch (settings.kernel) {
    case SolverKernel::reference:
      solve = detail::solve_rows(rows_, solver_velocity_, settings, material.friction, rolling,
                                 state_.rng, order_);
      break;
    case SolverKernel::colored:
      solve = detail::solve_rows_colored(rows_, solver_velocity_, settings, material.friction,
                                         rolling, state_.rng);
      break;
    case SolverKernel::domains:
      solve = detail::solve_rows_domains(rows_, solver_velocity_, settings, material.friction,
                                         rolling, state_.rng);
      break;
    case SolverKernel::fast:
    default:
      solve = detail::solve_rows_fast(rows_, solver_velocity_, settings, material.friction, rolling,
                                      state_.rng);
      break;
  }
  stats_.sweeps = solve.sweeps;
  stats_.residual = solve.residual;
  stats_.max_velocity_correction = solve.max_velocity_correction;
  stats_.hit_cap = solve.hit_cap;
  stats_.seconds_solve = seconds_since(start);

  // 6. Contact memory and bonds, from the end-of-step gap predicted in the frozen frame.
  start = Clock::now();
  const bool bonded_mode = def.cohesion == CohesionMode::bonded;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const ContactRow& row = rows_[k];
    ContactMemory& mem = next_memory_[k];
    mem.normal_force = row.rn;
    mem.tangential_force = row.rt;
    mem.rolling_torque = row.m;
    const BodyVelocity& va = solver_velocity_[row.a];
    const BodyVelocity& vb = solver_velocity_[row.b];
    const double gap_end = row.gap + dt * dot(vb.v - va.v, row.n);
    const bool closed = row.rn > row.lower || gap_end <= 0.0;
    if (row.rn > row.lower) {
      ++stats_.closed;
      const double limit = material.friction * (row.rn + row.shift);
      if (limit > 0.0 && std::abs(row.rt) >= limit * (1.0 - 1e-12)) ++stats_.sliding;
      const double rolling_limit = row.rolling_arm * (row.rn + row.shift);
      if (rolling_limit > 0.0 && std::abs(row.m) >= rolling_limit * (1.0 - 1e-12)) {
        ++stats_.rolling;
      }
    }
    mem.closed_time = closed ? mem.closed_time + dt : 0.0;
    if (bonded_mode) {
      if (mem.bonded && gap_end > material.cohesion_range) {
        mem.bonded = 0;
        mem.closed_time = 0.0;
        ++stats_.bonds_broken;
      }
      const bool can_bond = model_.can_bond[mem.a] && (mem.with_wall() || model_.can_bond[mem.b]);
      if (!mem.bonded && can_bond && closed && mem.closed_time >= def.bond_time) {
        mem.bonded = 1;
        ++stats_.bonds_formed;
      }
    }
  }
  state_.contacts.swap(next_memory_);

  // 7. Implicit Euler positions from the new velocities, eq. (7).
  for (std::uint32_t i = 0; i < count; ++i) {
    const BodyVelocity& v = solver_velocity_[i];
    state_.velocity[i] = v.v;
    state_.angular_velocity[i] = v.w;
    Vec2& x = state_.position[i];
    x += dt * v.v;
    state_.angle[i] += dt * v.w;
    if (width > 0.0 && (x.x < def.x_min || x.x >= def.x_max)) {
      x.x -= width * std::floor((x.x - def.x_min) / width);
      if (x.x >= def.x_max) x.x = def.x_min;  // rounding guard
    }
  }
  state_.time += dt;
  ++state_.step;
  stats_.kinetic_energy = kinetic_energy(model_, state_);
  stats_.seconds_integrate = seconds_since(start);
}

std::vector<WallLoad> World::wall_loads() const {
  std::vector<WallLoad> loads(model_.walls.size());
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const ContactMemory& mem = state_.contacts[k];
    if (!mem.with_wall()) continue;
    const ContactRow& row = rows_[k];
    loads[mem.b & ~ContactMemory::wall_flag].force += row.rn * row.n + row.rt * rot90(row.n);
  }
  return loads;
}

int World::bond_closed_contacts() {
  int made = 0;
  for (std::size_t k = 0; k < state_.contacts.size(); ++k) {
    ContactMemory& mem = state_.contacts[k];
    const bool can_bond = model_.can_bond[mem.a] && (mem.with_wall() || model_.can_bond[mem.b]);
    if (!mem.bonded && can_bond && mem.closed_time > 0.0) {
      mem.bonded = 1;
      ++made;
    }
  }
  return made;
}

double kinetic_energy(const Model& model, const State& state) {
  double e = 0.0;
  for (std::size_t i = 0; i < model.disc_count(); ++i) {
    if (model.motion[i] != Motion::dynamic) continue;
    e += 0.5 * model.mass[i] * dot(state.velocity[i], state.velocity[i]) +
         0.5 * model.inertia[i] * state.angular_velocity[i] * state.angular_velocity[i];
  }
  return e;
}

double max_overlap(const Model& model, const State& state) {
  std::vector<CandidatePair> pairs;
  CellList cells;
  find_candidates(model, state.position, 0.0, cells, pairs);
  double worst = 0.0;
  for (const CandidatePair& p : pairs) {
    Vec2 n;
    worst = std::max(worst, -contact_gap(model, state.position, p.a, p.b, &n));
  }
  return worst;
}

}  // namespace qs
