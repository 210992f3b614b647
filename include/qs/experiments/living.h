// Tools shared by the living-quicksand experiments (docs/experiments.md section 1): the time-step
// control that keeps the cohesive range resolved, grain statistics, clearing the bonds, and the
// Stokes-drag scaling of docs/model.md section 6. Experiments use the engine's public API only
// and never print.
#pragma once

#include <cstdint>
#include <vector>

#include "qs/world.h"

namespace qs::experiments {

// Adaptive time step (docs/experiments.md eq. E5): before each step dt is chosen so that the
// fastest disc, accelerated for one step by the largest external acceleration, moves at most
// `step_fraction` d_c, then clamped to [dt_min, dt_max]. docs/model.md section 1.4: v dt <~ d_c /
// 5, or a pair jumps out of the cohesive range within one step and the barrier F_c d_c becomes an
// impulse.
struct TimeStepParams {
  double dt_max = 0.002;       // time; the preparation's step
  double dt_min = 1e-6;        // time
  double step_fraction = 0.2;  // v dt <= step_fraction d_c
};

// The step eq. (E5) gives for `world`: the speed is the largest over the discs that carry a bond
// and over `driven` (the intruder, whose bonds are never made but which breaks them), the
// acceleration `acceleration` (length / time^2, the driven disc's external load) plus gravity.
// Unbonded debris may move faster: its contacts have no cohesive range to resolve.
double choose_time_step(const World& world, const TimeStepParams& params, double acceleration,
                        int driven = -1);

// The local solver criterion (eq. 14b) held at a fixed correction per step: velocity_tolerance =
// max(base, displacement / dt). The preparation's 1e-5 at dt = 0.002 is a displacement of 2e-8
// per step; at the 1e-4 steps of a fast intruder the same velocity bound would cost thousands of
// sweeps for a precision nothing needs.
void set_time_step(World& world, double dt, double base_velocity_tolerance,
                   double displacement_tolerance = 2e-8);

// Mean grain radius, density and weight (buoyant: m g (1 - rho_f / rho)) over the discs that
// are not `skip`.
struct GrainStats {
  double mean_radius = 0.0;   // length
  double mean_density = 0.0;  // mass / area
  double mean_weight = 0.0;   // force
  double total_weight = 0.0;  // force
  double gravity = 0.0;       // |g| (length / time^2)
  double mean_gravity_scale = 0.0;
  int grains = 0;
};
GrainStats grain_stats(const World& world, int skip = -1);

// Buoyant weight of every disc (force): m_i |g| (1 - rho_f / rho_i).
std::vector<double> disc_weights(const World& world);

// Height of the floor: the first half-plane wall facing up (0 when there is none).
double floor_height(const World& world);

// Clears every bond (the idealised perturbation of docs/experiments.md section 4: the whole
// network collapses). Returns the number cleared.
int clear_bonds(World& world);

// Stokes drag scaled to a field grain (docs/experiments.md section 5, eq. E9): the viscosity in
// simulation units for which the mean grain's terminal velocity under its buoyant weight, over
// sqrt(g_eff <r>), equals that of a quartz sphere of radius `grain_radius` in water.
struct FluidScaling {
  double grain_radius = 50e-6;    // m: fine sand (docs/model.md section 6 proposes 50-100 um)
  double solid_density = 2650.0;  // kg / m^3, quartz
  double fluid_density = 1000.0;  // kg / m^3, water
  double viscosity = 1.0e-3;      // Pa s, water at 20 C
  double gravity = 9.81;          // m / s^2
};
// The dimensionless terminal velocity v_t / sqrt(g_eff r) of the field grain (eq. E8).
double field_terminal_velocity(const FluidScaling& fluid);
// The simulation viscosity that reproduces it for the mean grain of `world` (eq. E9).
double scaled_viscosity(const World& world, const FluidScaling& fluid);

}  // namespace qs::experiments
