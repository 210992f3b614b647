// Stage: free velocities, eq. (5): what each disc would move with without contacts over the step,
// gravity with buoyancy, the external loads and the implicit Stokes drag. Prescribed discs keep
// the velocity their State holds; the walls' static slot is at rest.
#include "stages.h"

namespace qs::detail {

void compute_free_velocities(const Model& model, const State& state, StepScratch& scratch) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const auto count = static_cast<std::uint32_t>(model.disc_count());
  std::vector<BodyVelocity>& velocity = scratch.velocity;
  velocity.resize(count + 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    BodyVelocity& v = velocity[i];
    if (model.motion[i] == Motion::dynamic) {
      const double m = model.mass[i];
      const Vec2 load = state.force[i] + (m * model.gravity_scale[i]) * def.gravity;
      v.v = (1.0 / (m + dt * model.drag[i])) * (m * state.velocity[i] + dt * load);
      const double inertia = model.inertia[i];
      v.w = (inertia * state.angular_velocity[i] + dt * state.torque[i]) /
            (inertia + dt * model.rotational_drag[i]);
    } else {
      v.v = state.velocity[i];
      v.w = state.angular_velocity[i];
    }
  }
  velocity[count] = BodyVelocity{};
}

}  // namespace qs::detail
