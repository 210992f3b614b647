// Stage: the work of every force over the step (docs/theory.md section 2.1, eqs. 7a-7c). Runs after
// the solve, while the State still holds the velocities v at the start of the step and the scratch
// the end-of-step velocities v+. Each force does the work F . (v + v+)/2 dt; with implicit Euler
// the kinetic energy of the dynamic discs changes by exactly the sum of these terms (to round-off),
// whether or not the solve converged, because v+ is v_free plus the applied contact impulses.
#include "stages.h"

namespace qs::detail {
namespace {

// The relative velocities a row constrains, eq. (3), for body velocities (va, wa) and (vb, wb).
struct Relative {
  double normal = 0.0;
  double tangential = 0.0;
  double spin = 0.0;
};

Relative relative(const ContactRow& row, const BodyVelocity& a, const BodyVelocity& b) {
  const Vec2 dv = b.v - a.v;
  return {dot(dv, row.n), dot(dv, rot90(row.n)) - row.ra * a.w - row.rb * b.w, b.w - a.w};
}

}  // namespace

void account_work(const Model& model, const State& state, const StepScratch& scratch,
                  StepStats& stats) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const auto count = static_cast<std::uint32_t>(model.disc_count());
  const std::vector<BodyVelocity>& after = scratch.velocity;
  auto before = [&](std::uint32_t i) {
    return i < count ? BodyVelocity{state.velocity[i], state.angular_velocity[i]} : BodyVelocity{};
  };
  StepWork w;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (model.motion[i] != Motion::dynamic) continue;
    const Vec2 v_mid = 0.5 * (state.velocity[i] + after[i].v);
    const double w_mid = 0.5 * (state.angular_velocity[i] + after[i].w);
    const double m = model.mass[i];
    const Vec2 load = state.force[i] + (m * model.gravity_scale[i]) * def.gravity;
    w.external += dt * (dot(load, v_mid) + state.torque[i] * w_mid);
    // eq. (5): (m + dt gamma) v+ = m v + dt (F + sum R), so the drag force is -gamma v+.
    w.drag -= dt * (model.drag[i] * dot(after[i].v, v_mid) +
                    model.rotational_drag[i] * after[i].w * w_mid);
    w.kinetic_before +=
        0.5 * m * dot(state.velocity[i], state.velocity[i]) +
        0.5 * model.inertia[i] * state.angular_velocity[i] * state.angular_velocity[i];
  }
  for (const ContactRow& row : scratch.rows) {
    const Relative r0 = relative(row, before(row.a), before(row.b));
    const Relative r1 = relative(row, after[row.a], after[row.b]);
    const double normal = dt * row.rn * 0.5 * (r0.normal + r1.normal);
    // A cohesive row held at its bound -b F_c works against (or is pulled in by) the cohesive
    // barrier; every other normal force is a contact or an impact.
    if (row.shift > 0.0 && row.rn <= lower_bound(row)) {
      w.cohesion += normal;
    } else {
      w.normal += normal;
    }
    w.tangential += dt * row.rt * 0.5 * (r0.tangential + r1.tangential);
    w.rolling += dt * row.m * 0.5 * (r0.spin + r1.spin);
    // A prescribed disc takes the row's force without a change of its velocity: the work it does
    // on the others is minus the power of the force it receives (-R on a, +R on b).
    const Vec2 force = row.rn * row.n + row.rt * rot90(row.n);
    if (row.a < count && model.motion[row.a] != Motion::dynamic) {
      const BodyVelocity& p = after[row.a];
      w.prescribed += dt * (dot(force, p.v) + (row.ra * row.rt + row.m) * p.w);
    }
    if (row.b < count && model.motion[row.b] != Motion::dynamic) {
      const BodyVelocity& p = after[row.b];
      w.prescribed -= dt * (dot(force, p.v) + (-row.rb * row.rt + row.m) * p.w);
    }
  }
  stats.work = w;
}

}  // namespace qs::detail
