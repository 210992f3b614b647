// Stage: solve. Warm start from the previous step's forces (eq. 13), then sweeps with the kernel
// kernel_in_use names until eq. (14) holds (docs/decisions/0006-solver-performance.md, 0014), then
// the count of contacts at their bounds.
#include <cmath>

#include "solver.h"
#include "stages.h"

namespace qs::detail {
namespace {

SolveResult solve_with_kernel(const Model& model, State& state, StepScratch& scratch) {
  const SolverSettings& settings = model.def.solver;
  const Material& material = model.def.material;
  const bool rolling = material.rolling_friction > 0.0;
  switch (kernel_in_use(settings, material)) {
    case SolverKernel::reference:
      return solve_rows(scratch.rows, scratch.velocity, settings, material.friction, rolling,
                        state.rng, scratch.order);
    case SolverKernel::colored:
      return solve_rows_colored(scratch.rows, scratch.velocity, settings, material.friction,
                                rolling, state.rng);
    case SolverKernel::domains:
      return solve_rows_domains(scratch.rows, scratch.velocity, settings, material.friction,
                                rolling, state.rng);
    case SolverKernel::fast:
    case SolverKernel::automatic:  // kernel_in_use never returns it
    default:
      return solve_rows_fast(scratch.rows, scratch.velocity, settings, material.friction, rolling,
                             state.rng);
  }
}

// Active rows, and those of them at the Coulomb or the rolling threshold.
void count_contact_states(std::span<const ContactRow> rows, const Material& material,
                          StepStats& stats) {
  for (const ContactRow& row : rows) {
    if (!is_active(row)) continue;
    ++stats.closed;
    const double limit = material.friction * (row.rn + row.shift);
    if (limit > 0.0 && std::abs(row.rt) >= limit * (1.0 - 1e-12)) ++stats.sliding;
    const double rolling_limit = row.rolling_arm * (row.rn + row.rolling_shift);
    if (rolling_limit > 0.0 && std::abs(row.m) >= rolling_limit * (1.0 - 1e-12)) ++stats.rolling;
  }
}

}  // namespace

void solve_contacts(const Model& model, State& state, StepScratch& scratch, StepStats& stats) {
  apply_row_forces(scratch.rows, scratch.velocity);
  const SolveResult solve = solve_with_kernel(model, state, scratch);
  stats.sweeps = solve.sweeps;
  stats.residual = solve.residual;
  stats.max_velocity_correction = solve.max_velocity_correction;
  stats.hit_cap = solve.hit_cap;
  count_contact_states(scratch.rows, model.def.material, stats);
}

}  // namespace qs::detail
