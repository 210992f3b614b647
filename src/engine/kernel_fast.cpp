// The `fast` kernel: the reference's visiting order (a fresh uniformly random permutation of the
// rows per sweep, drawn from State::rng exactly as solver.cpp draws it) over the compact rows of
// fast_rows.h, with the rows and bodies of the visits a few places ahead prefetched (the order is
// random, so the hardware cannot guess it).
#include "fast_rows.h"

namespace qs::detail {
namespace {

constexpr std::size_t prefetch_rows_ahead = 8;
constexpr std::size_t prefetch_bodies_ahead = 4;

template <bool kRolling, bool kCorrection>
SolveResult sweep_fast(Workspace& ws, const SolverSettings& settings, double friction, Rng& rng) {
  SolveResult result;
  const std::size_t n = ws.rows.size();
  FastRow* rows = ws.rows.data();
  RollingRow* roll = kRolling ? ws.rolling.data() : nullptr;
  FastBody* body = ws.bodies.data();
  const double omega = settings.relaxation;
  ws.order.resize(n + prefetch_rows_ahead);
  std::uint32_t* order = ws.order.data();
  for (std::uint32_t k = 0; k < n; ++k)
    order[k] = k;
  // Padding past the end so that the prefetches need no bounds test.
  for (std::size_t k = n; k < n + prefetch_rows_ahead; ++k)
    order[k] = order[n - 1];
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    shuffle(std::span<std::uint32_t>(order, n), rng);
    SweepSums sums;
    for (std::size_t k = 0; k < n; ++k) {
      __builtin_prefetch(&rows[order[k + prefetch_rows_ahead]]);
      __builtin_prefetch(reinterpret_cast<const char*>(&rows[order[k + prefetch_rows_ahead]]) + 64);
      const FastRow& ahead = rows[order[k + prefetch_bodies_ahead]];
      __builtin_prefetch(&body[ahead.a]);
      __builtin_prefetch(&body[ahead.b]);
      const std::uint32_t r = order[k];
      visit<kRolling, kCorrection>(rows[r], kRolling ? roll + r : nullptr, body, friction, omega,
                                   sums);
    }
    if (converged(settings, sweep, sums, result)) return result;
  }
  result.hit_cap = true;
  return result;
}

}  // namespace

SolveResult solve_rows_fast(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                            const SolverSettings& settings, double friction, bool rolling,
                            Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  return solve_packed(rows, velocity, {}, settings, rolling, ws, [&]<bool kR, bool kC>() {
    return sweep_fast<kR, kC>(ws, settings, friction, rng);
  });
}

}  // namespace qs::detail
