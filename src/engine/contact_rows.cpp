// Stage: contact rows. The broad phase finds the candidate pairs of eq. (15); each becomes a row
// with its geometry, effective masses and bounds (docs/theory.md sections 3 and 4), and takes the
// memory of its pair (warm-start forces, closed time, bond) from the last step, merged by key.
#include <algorithm>
#include <cmath>

#include "geometry.h"
#include "qs/diagnostics.h"
#include "stages.h"

namespace qs::detail {

namespace {

// The pair list's margin beyond the step's cutoff, in mean disc radii: wider keeps it more steps,
// narrower filters fewer pairs every step.
constexpr double pair_list_margin = 0.5;

bool same_walls(std::span<const WallDef> a, std::span<const WallDef> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const WallDef& u, const WallDef& v) {
    return u.shape == v.shape && u.point.x == v.point.x && u.point.y == v.point.y &&
           u.normal.x == v.normal.x && u.normal.y == v.normal.y && u.end.x == v.end.x &&
           u.end.y == v.end.y;
  });
}

// Whether the list still holds every pair whose gap is below `cutoff`: the same discs, radii,
// walls and box, and no two discs moved, together, by more than the list's cutoff exceeds
// `cutoff`. A gap changes by at most the sum of its discs' displacements (a disc-wall gap by at
// most the disc's), so a pair outside the list, whose gap was at least list.cutoff, is still at
// least `cutoff` away (docs/theory.md section 5). The last term absorbs the rounding of the gaps.
bool pair_list_holds(const PairList& list, const Model& model, std::span<const Vec2> position,
                     double cutoff) {
  if (list.cutoff < 0.0 || list.radius != model.radius || !same_walls(list.walls, model.walls) ||
      list.width != periodic_width(model.def) || list.x_min != model.def.x_min) {
    return false;
  }
  double first = 0.0, second = 0.0, scale = 0.0;  // the two largest squared displacements
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec2 d = position[i] - list.position[i];
    const double d2 = dot(d, d);
    if (std::isnan(d2)) return false;
    if (d2 > first) {
      second = first;
      first = d2;
    } else if (d2 > second) {
      second = d2;
    }
    scale = std::max({scale, std::abs(position[i].x), std::abs(position[i].y)});
  }
  const double rounding = 1e-12 * (scale + list.cutoff + 1.0);
  return cutoff + std::sqrt(first) + std::sqrt(second) + rounding <= list.cutoff;
}

}  // namespace

// Candidate pairs, eq. (15): gap below d_c plus what can close within the step; taken from the
// pair list, searched again (with the margin) when it no longer holds them all.
void find_candidate_pairs(const Model& model, const State& state, StepScratch& scratch) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const Material& material = def.material;
  const bool cohesion_on = material.cohesion_force > 0.0 && material.cohesion_range > 0.0;
  double speed_bound = 0.0;
  for (std::uint32_t i = 0; i < model.disc_count(); ++i) {
    double s = length(state.velocity[i]);
    if (model.motion[i] == Motion::dynamic) {
      s += dt * (length(def.gravity) * std::abs(model.gravity_scale[i]) +
                 length(state.force[i]) / model.mass[i]);
    }
    speed_bound = std::max(speed_bound, s);
  }
  scratch.cutoff =
      (cohesion_on ? material.cohesion_range : 0.0) + 4.0 * speed_bound * dt + def.solver.skin;
  PairList& list = scratch.pair_list;
  if (pair_list_holds(list, model, state.position, scratch.cutoff)) return;
  double mean_radius = 0.0;
  for (const double r : model.radius)
    mean_radius += r / static_cast<double>(model.disc_count());
  list.cutoff = scratch.cutoff + pair_list_margin * mean_radius;
  list.position = state.position;
  list.radius = model.radius;
  list.walls = model.walls;
  list.width = periodic_width(def);
  list.x_min = def.x_min;
  ++list.builds;
  scratch.candidates.clear();
  find_candidates(model, state.position, list.cutoff, scratch.cells, scratch.candidates);
}

// Contact rows: geometry, effective masses, bounds; memory carried over by key.
void build_contact_rows(const Model& model, State& state, StepScratch& scratch, StepStats& stats) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const auto static_slot = static_cast<std::uint32_t>(model.disc_count());
  const Material& material = def.material;
  const bool cohesion_on = material.cohesion_force > 0.0 && material.cohesion_range > 0.0;
  auto inverse_mass = [&](std::uint32_t i) {
    return model.motion[i] == Motion::dynamic ? dt / (model.mass[i] + dt * model.drag[i]) : 0.0;
  };
  auto inverse_inertia = [&](std::uint32_t i) {
    return model.motion[i] == Motion::dynamic
               ? dt / (model.inertia[i] + dt * model.rotational_drag[i])
               : 0.0;
  };
  std::vector<ContactRow>& rows = scratch.rows;
  clear_for(rows, scratch.candidates.size());
  std::size_t old = 0;
  // The last step's memory, merged into the rows by key and then released: the rows hold it
  // until update_contact_memory writes the new one (docs/reliability.md, "Memory").
  std::vector<ContactMemory> memory;
  memory.swap(state.contacts);
  double overlap_sum = 0.0;
  int overlap_count = 0;
  for (const CandidatePair& pair : scratch.candidates) {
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
    row.gap = contact_gap(model, state.position, pair.a, pair.b, &row.n);
    if (!(row.gap < scratch.cutoff)) continue;  // in the pair list's margin only
    row.ra = model.radius[pair.a];
    row.rb = wall ? 0.0 : model.radius[pair.b];
    row.wa = inverse_mass(row.a);
    row.ia = inverse_inertia(row.a);
    row.wb = wall ? 0.0 : inverse_mass(row.b);
    row.ib = wall ? 0.0 : inverse_inertia(row.b);
    if (row.wa + row.wb <= 0.0) continue;  // two bodies of infinite mass: nothing to solve
    row.bias = std::max(row.gap, 0.0) / dt;
    row.kn = 1.0 / (row.wa + row.wb);
    row.kt = 1.0 / (row.wa + row.wb + row.ra * row.ra * row.ia + row.rb * row.rb * row.ib);
    row.kr = row.ia + row.ib > 0.0 ? 1.0 / (row.ia + row.ib) : 0.0;
    const bool cohesive = cohesion_on && can_bond(model, pair.a, pair.b) &&
                          row.gap < material.cohesion_range &&
                          (def.cohesion == CohesionMode::all_in_range || mem.bonded);
    row.shift = cohesive ? material.cohesion_force : 0.0;
    const double r_red = wall ? row.ra : row.ra * row.rb / (row.ra + row.rb);
    const double arm = material.rolling_length > 0.0 ? material.rolling_length : r_red;
    row.rolling_arm = material.rolling_friction * arm;
    row.rolling_shift =
        row.shift * (1.0 + (cohesive && mem.bonded ? material.bond_moment : 0.0));  // eq. (11b)
    row.rn = mem.normal_force;
    row.rt = mem.tangential_force;
    row.m = mem.rolling_torque;
    row.closed_time = mem.closed_time;
    row.pair_b = mem.b;
    row.bonded = mem.bonded;
    if (row.gap < 0.0) {
      stats.max_overlap = std::max(stats.max_overlap, -row.gap);
      overlap_sum -= row.gap;
      ++overlap_count;
    }
    stats.cohesive += cohesive ? 1 : 0;
    rows.push_back(row);
  }
  stats.mean_overlap = overlap_count > 0 ? overlap_sum / overlap_count : 0.0;
  stats.candidates = static_cast<int>(rows.size());
}

}  // namespace qs::detail
