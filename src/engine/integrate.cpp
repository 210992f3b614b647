// Stage: integrate. Implicit Euler positions and angles from the new velocities, eq. (7), with
// the periodic wrap in x; then the clock and the kinetic energy after the step.
#include <cmath>

#include "geometry.h"
#include "qs/diagnostics.h"
#include "stages.h"

namespace qs::detail {

void integrate(const Model& model, State& state, const StepScratch& scratch, StepStats& stats) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const double width = periodic_width(def);
  for (std::uint32_t i = 0; i < model.disc_count(); ++i) {
    const BodyVelocity& v = scratch.velocity[i];
    state.velocity[i] = v.v;
    state.angular_velocity[i] = v.w;
    Vec2& x = state.position[i];
    x += dt * v.v;
    state.angle[i] += dt * v.w;
    if (width > 0.0 && (x.x < def.x_min || x.x >= def.x_max)) {
      x.x -= width * std::floor((x.x - def.x_min) / width);
      if (x.x >= def.x_max) x.x = def.x_min;  // rounding guard
    }
  }
  state.time += dt;
  ++state.step;
  stats.kinetic_energy = kinetic_energy(model, state);
}

}  // namespace qs::detail
