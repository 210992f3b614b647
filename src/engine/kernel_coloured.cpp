// The `colored` kernel: graph-coloured Gauss-Seidel. Each step the rows are coloured greedily in
// a random order (colouring.cpp), so that rows of one colour share no movable body; each sweep
// visits the colours in a fresh random order and each colour's rows in memory order, split
// between `threads` workers. With `anderson` > 0 the sweeps are Anderson-mixed on one thread
// (anderson.cpp).
#include <algorithm>

#include "coloured.h"

namespace qs::detail {
namespace {

// The sweep loop of one worker. Every worker holds a copy of the generator and draws the same
// colour orders, so they agree without talking; each decides convergence from the same block
// sums in the same (block) order, so they stop together. A colour's rows share no movable body,
// so splitting a colour between threads cannot change any number: the result is the same for
// every thread count, and the residual is summed per fixed block, in block order.
template <bool kRolling, bool kCorrection>
SolveResult run_coloured(const ColouredRun& run, int thread, Barrier* barrier, Rng rng,
                         Rng* rng_out) {
  const SolverSettings& settings = *run.settings;
  std::vector<std::uint32_t> colour_order;
  SolveResult result;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    const SweepSums total =
        coloured_sweep<kRolling, kCorrection>(run, thread, barrier, sweep, true, colour_order, rng);
    if (converged(settings, sweep, total, result)) {
      if (rng_out != nullptr) *rng_out = rng;
      return result;
    }
  }
  result.hit_cap = true;
  if (rng_out != nullptr) *rng_out = rng;
  return result;
}

template <bool kRolling, bool kCorrection>
SolveResult solve_coloured(Workspace& ws, const SolverSettings& settings, double friction,
                           Rng& rng) {
  ColouredRun run;
  run.ws = &ws;
  run.settings = &settings;
  run.friction = friction;
  run.threads = std::max(1, settings.threads);
  if (settings.anderson > 0) {
    run.threads = 1;
    return solve_coloured_anderson<kRolling, kCorrection>(run, rng);
  }
  // Every worker starts from the same generator; thread 0 hands its end state back.
  const Rng start = rng;
  return run_on_threads(run.threads, [&](int thread, Barrier* barrier) {
    return run_coloured<kRolling, kCorrection>(run, thread, barrier, start,
                                               thread == 0 ? &rng : nullptr);
  });
}

}  // namespace

SolveResult solve_rows_colored(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  colour_rows(rows, velocity.size(), rng, ws);
  const std::vector<std::uint32_t> map = ws.order;
  return solve_packed(rows, velocity, map, settings, rolling, ws, [&]<bool kR, bool kC>() {
    return solve_coloured<kR, kC>(ws, settings, friction, rng);
  });
}

}  // namespace qs::detail
