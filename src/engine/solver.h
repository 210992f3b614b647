// Nonlinear Gauss-Seidel over the contact rows (docs/theory.md section 4).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "contact_row.h"
#include "qs/rng.h"
#include "qs/types.h"

namespace qs::detail {

struct SolveResult {
  int sweeps = 0;
  double residual = 0.0;
  double max_velocity_correction = 0.0;
  bool hit_cap = false;
};

// Adds the rows' current forces to the body velocities (warm start, eq. 13).
void apply_row_forces(std::span<const ContactRow> rows, std::span<BodyVelocity> velocity);

// Sweeps the rows in a fresh random order each sweep until eq. (14) holds or max_sweeps.
SolveResult solve_rows(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                       const SolverSettings& settings, double friction, bool rolling, Rng& rng,
                       std::vector<std::uint32_t>& order);

// The optimised kernels of SolverSettings::kernel (`fast`, `colored`, `domains`; kernel_fast.cpp,
// kernel_coloured.cpp, kernel_domains.cpp over the rows of fast_rows.h). They read and write the
// same rows and velocities as solve_rows and solve eqs. (8)-(14) to the same tolerance;
// `relaxation`, `threads`, `anderson` and `domains` come from the settings.
SolveResult solve_rows_fast(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                            const SolverSettings& settings, double friction, bool rolling,
                            Rng& rng);
SolveResult solve_rows_colored(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng);
SolveResult solve_rows_domains(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng);

// Fisher-Yates shuffle of `order` with the project's generator.
void shuffle(std::span<std::uint32_t> order, Rng& rng);

}  // namespace qs::detail
