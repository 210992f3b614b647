// Stage: check. After the step is integrated, it looks for a step gone wrong numerically
// (docs/reliability.md, "Numerical faults") and reports the first it finds in StepStats; it
// changes nothing, so a result is the same bit for bit with or without it. The caller decides what
// to do: `quicksand run` stops and keeps its last good checkpoint.
//   non-finite: a disc's position, angle or velocity (or the kinetic energy) is NaN or infinite;
//   overlap: a pair is predicted to end the step overlapping by more than half the smaller radius;
//   energy growth: in an undriven world the kinetic energy grew by more than gravity and cohesion
//     could have given it, and by more than the energy already in play.
#include <cmath>

#include "qs/diagnostics.h"
#include "stages.h"

namespace qs::detail {
namespace {

// A pair overlapping by more than this fraction of its smaller radius breaks volume exclusion
// beyond anything the method produces: the velocity-level Signorini condition (eq. 8) leaves
// overlaps of the order of the linearised gap's error, (dt |u|)^2 / r, far below this.
constexpr double runaway_overlap_fraction = 0.5;
// Energy growth: by the discrete energy identity of the implicit Euler step (docs/theory.md 2.1),
// an exact solve of an undriven step gains no more kinetic energy than the work of gravity and of
// cohesion pulling approaching pairs. A solve stopped at its tolerance does gain some (a fraction
// of the energy in play). A gain beyond the bound by more than the energy in play (a doubling in
// one step) is a fault ...
constexpr double energy_growth_fraction = 1.0;
// ... that is also more than this fraction of the energy to lift every disc by its radius (the
// floor that keeps a world all but at rest, with next to no energy in play, from tripping).
constexpr double energy_floor_fraction = 1e-5;

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

// Undriven: every disc dynamic, no external force or torque (gravity is the only load).
bool undriven(const Model& model, const State& state) {
  for (std::size_t i = 0; i < model.disc_count(); ++i) {
    if (model.motion[i] != Motion::dynamic || state.force[i] != Vec2{} || state.torque[i] != 0.0) {
      return false;
    }
  }
  return true;
}

void report(StepStats& stats, StepFault fault, std::uint32_t disc, std::uint32_t other,
            double value) {
  stats.fault = fault;
  stats.fault_disc = disc;
  stats.fault_other = other;
  stats.fault_value = value;
}

// The disc with the largest kinetic energy: the one to name for a fault of the whole world.
std::uint32_t most_energetic(const Model& model, const State& state) {
  std::uint32_t best = 0;
  double best_energy = -1.0;
  for (std::uint32_t i = 0; i < model.disc_count(); ++i) {
    const double e = model.mass[i] * dot(state.velocity[i], state.velocity[i]) +
                     model.inertia[i] * state.angular_velocity[i] * state.angular_velocity[i];
    if (!(e <= best_energy)) {  // NaN and infinity win
      best = i;
      best_energy = std::isnan(e) ? INFINITY : e;
    }
  }
  return best;
}

bool check_finite(const Model& model, const State& state, StepStats& stats) {
  for (std::uint32_t i = 0; i < model.disc_count(); ++i) {
    if (!finite(state.position[i]) || !std::isfinite(state.angle[i]) ||
        !finite(state.velocity[i]) || !std::isfinite(state.angular_velocity[i])) {
      report(stats, StepFault::non_finite, i, i, NAN);
      return false;
    }
  }
  if (!std::isfinite(stats.kinetic_energy)) {
    report(stats, StepFault::non_finite, most_energetic(model, state), 0, stats.kinetic_energy);
    return false;
  }
  return true;
}

// Relative normal velocity of a row after the solve (> 0 separating), eq. (8)'s u_n.
double normal_velocity(const ContactRow& row, std::span<const BodyVelocity> velocity) {
  return dot(velocity[row.b].v - velocity[row.a].v, row.n);
}

bool check_overlaps(const Model& model, const StepScratch& scratch, const State& state,
                    StepStats& stats) {
  const double dt = model.def.solver.dt;
  const std::span<const BodyVelocity> velocity = scratch.velocity;
  for (std::size_t k = 0; k < scratch.rows.size(); ++k) {
    const ContactRow& row = scratch.rows[k];
    const double overlap = -(row.gap + dt * normal_velocity(row, velocity));
    const double smaller = row.rb > 0.0 ? std::min(row.ra, row.rb) : row.ra;
    if (overlap > runaway_overlap_fraction * smaller) {
      const ContactMemory& pair = state.contacts[k];
      report(stats, StepFault::overlap, pair.a, pair.b, overlap);
      return false;
    }
  }
  return true;
}

void check_energy(const Model& model, const State& state, const StepScratch& scratch,
                  double kinetic_before, StepStats& stats) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const double g = length(def.gravity);
  double gravity_work = 0.0;  // sum m s g . dx, dx = dt v+ (eq. 7)
  double lift = 0.0;          // sum m s |g| r
  for (std::size_t i = 0; i < model.disc_count(); ++i) {
    const double weight = model.mass[i] * model.gravity_scale[i];
    gravity_work += weight * dt * dot(def.gravity, state.velocity[i]);
    lift += std::abs(weight) * g * model.radius[i];
  }
  double cohesion_work = 0.0;  // sum dt (b F_c) max(0, -u_n): the pull on approaching pairs
  for (const ContactRow& row : scratch.rows) {
    if (lower_bound(row) < 0.0) {
      cohesion_work += dt * row.shift * std::max(0.0, -normal_velocity(row, scratch.velocity));
    }
  }
  // Gravity's work counts where it is a gain (discs falling); discs lifted by their contacts are
  // not held against the step: only the kinetic energy's growth is (a solve stopped at its
  // tolerance lifts a pile by a little, and its potential energy then grows a little).
  const double in_play = kinetic_before + std::max(0.0, gravity_work) + cohesion_work;
  const double excess = stats.kinetic_energy - in_play;  // > 0: a gain beyond the bound
  if (excess > energy_growth_fraction * in_play + energy_floor_fraction * lift) {
    report(stats, StepFault::energy_growth, most_energetic(model, state), 0, excess);
  }
}

}  // namespace

void check_step(const Model& model, const State& state, const StepScratch& scratch,
                double kinetic_before, StepStats& stats) {
  if (!check_finite(model, state, stats)) return;
  if (!check_overlaps(model, scratch, state, stats)) return;
  if (undriven(model, state)) check_energy(model, state, scratch, kinetic_before, stats);
}

}  // namespace qs::detail
