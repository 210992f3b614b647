// Optimised NSGS kernels (docs/decisions/0006-solver-performance.md). The single-row update is
// that of solver.cpp, eqs. (8)-(11), with the same floating-point operations in the same order
// (so with omega = 1 and the reference's order it gives the reference's numbers); what differs:
//  - a 128-byte row (two cache lines, aligned) instead of the 160-byte ContactRow, with the
//    rolling data in a side array touched only when mu_r > 0;
//  - 32-byte aligned body slots, so one body is one cache line;
//  - rows and bodies of the visit a few places ahead are prefetched (the order is random);
//  - a row whose forces are zero, that is not cohesive and whose predicted gap stays open
//    (bias + V_n >= 0) is skipped after reading V_n: its update would give exactly zero;
//  - the largest velocity correction (eq. 14b, two divisions a row) is computed only when the
//    velocity criterion is on;
//  - bodies of infinite mass (walls, prescribed discs) get a private read-only slot per row, so
//    that no two rows write one body unless both can move it (needed by the coloured kernel's
//    threads, harmless in the serial one).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <thread>

#include "solver.h"

namespace qs::detail {
namespace {

struct alignas(64) FastRow {
  std::uint32_t a = 0, b = 0;  // body slots
  double nx = 0.0, ny = 0.0;   // unit normal a -> b
  double bias = 0.0;           // max(gap, 0) / dt
  double ra = 0.0, rb = 0.0;   // lever arms
  double wa = 0.0, wb = 0.0;   // dt / m
  double ia = 0.0, ib = 0.0;   // dt / I
  double kn = 0.0, kt = 0.0;   // m_eff / dt
  double shift = 0.0;          // b F_c; the lower bound of R_n is -shift
  double rn = 0.0, rt = 0.0;   // forces
};
static_assert(sizeof(FastRow) == 128);

struct RollingRow {
  double kr = 0.0;   // I_r / dt
  double arm = 0.0;  // mu_r r_red
  double m = 0.0;    // rolling torque
};

struct alignas(32) FastBody {
  double vx = 0.0, vy = 0.0, w = 0.0, pad = 0.0;
};
static_assert(sizeof(FastBody) == 32);

struct SweepSums {
  double change = 0.0;
  double force = 0.0;
  double correction = 0.0;
};

// Per-thread scratch, reused from step to step (its contents never affect a result).
struct Workspace {
  std::vector<FastRow> rows;
  std::vector<RollingRow> rolling;
  std::vector<FastBody> bodies;
  std::vector<std::uint32_t> order;   // fast: visit order; colored: coloured row -> input row
  std::vector<std::uint64_t> masks;   // colored: colours used per body
  std::vector<std::uint8_t> colour;   // colored: colour of each input row
  std::vector<std::uint32_t> begin;   // colored: first coloured row of each colour (+ end)
  std::vector<std::uint32_t> blocks;  // colored: first block of each colour (+ end)
  std::vector<SweepSums> block_sums;  // colored: two buffers (sweep parity)
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

// Packs rows into FastRow order `map` (fast row k <- input row map[k], or identity when empty).
// Bodies 0..discs-1 are copied; every infinite-mass side of a row gets its own slot after them.
void pack(std::span<const ContactRow> rows, std::span<const BodyVelocity> velocity,
          std::span<const std::uint32_t> map, bool rolling, Workspace& ws) {
  const std::size_t discs = velocity.size() - 1;  // the last slot is the shared static one
  ws.rows.resize(rows.size());
  if (rolling) ws.rolling.resize(rows.size());
  ws.bodies.clear();
  ws.bodies.reserve(discs + 2 * rows.size());
  for (std::size_t i = 0; i < discs; ++i)
    ws.bodies.push_back({velocity[i].v.x, velocity[i].v.y, velocity[i].w, 0.0});
  auto slot = [&](std::uint32_t body, double w, double i) -> std::uint32_t {
    if (w != 0.0 || i != 0.0) return body;
    const BodyVelocity& v = velocity[body];
    ws.bodies.push_back({v.v.x, v.v.y, v.w, 0.0});
    return static_cast<std::uint32_t>(ws.bodies.size() - 1);
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow& r = rows[map.empty() ? k : map[k]];
    FastRow& f = ws.rows[k];
    f.a = slot(r.a, r.wa, r.ia);
    f.b = slot(r.b, r.wb, r.ib);
    f.nx = r.n.x;
    f.ny = r.n.y;
    f.bias = r.bias;
    f.ra = r.ra;
    f.rb = r.rb;
    f.wa = r.wa;
    f.wb = r.wb;
    f.ia = r.ia;
    f.ib = r.ib;
    f.kn = r.kn;
    f.kt = r.kt;
    f.shift = r.shift;
    f.rn = r.rn;
    f.rt = r.rt;
    if (rolling) ws.rolling[k] = {r.kr, r.rolling_arm, r.m};
  }
}

void unpack(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
            std::span<const std::uint32_t> map, bool rolling, const Workspace& ws) {
  const std::size_t discs = velocity.size() - 1;
  for (std::size_t i = 0; i < discs; ++i)
    velocity[i] = {{ws.bodies[i].vx, ws.bodies[i].vy}, ws.bodies[i].w};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ContactRow& r = rows[map.empty() ? k : map[k]];
    r.rn = ws.rows[k].rn;
    r.rt = ws.rows[k].rt;
    if (rolling) r.m = ws.rolling[k].m;
  }
}

// One visit of one row: eqs. (8)-(11) with over-relaxation omega (omega = 1: solver.cpp's
// solve_row operation for operation).
template <bool kRolling, bool kCorrection>
inline void visit(FastRow& row, RollingRow* roll, FastBody* body, double friction, double omega,
                  SweepSums& sums) {
  FastBody& va = body[row.a];
  FastBody& vb = body[row.b];
  const double dvx = vb.vx - va.vx;
  const double dvy = vb.vy - va.vy;
  const double vn = dvx * row.nx + dvy * row.ny;
  // An idle row: no force, no cohesion, gap predicted to stay open. Its update is exactly zero
  // (R_n* <= 0 = lower bound, then a zero friction cone), so nothing changes and it adds
  // nothing to eq. (14)'s sums. It is still visited every sweep, so it closes when V_n turns.
  if (row.rn == 0.0 && row.rt == 0.0 && row.shift == 0.0 && row.bias + vn >= 0.0) {
    if constexpr (!kRolling) return;
    if (roll->m == 0.0) return;
  }
  const double rn = std::max(row.rn - (omega * row.kn) * (row.bias + vn), -row.shift);
  const double dn = rn - row.rn;
  const double tx = -row.ny;
  const double ty = row.nx;
  const double vt = (dvx * tx + dvy * ty) - row.ra * va.w - row.rb * vb.w;
  const double limit = friction * (rn + row.shift);
  const double rt = std::clamp(row.rt - (omega * row.kt) * vt, -limit, limit);
  const double dtf = rt - row.rt;
  double dm = 0.0;
  double m = 0.0;
  if constexpr (kRolling) {
    const double wa = va.w - row.ia * row.ra * dtf;
    const double wb = vb.w - row.ib * row.rb * dtf;
    const double rolling_limit = roll->arm * (rn + row.shift);
    m = std::clamp(roll->m - (omega * roll->kr) * (wb - wa), -rolling_limit, rolling_limit);
    dm = m - roll->m;
  }
  const double px = dn * row.nx + dtf * tx;
  const double py = dn * row.ny + dtf * ty;
  va.vx -= row.wa * px;
  va.vy -= row.wa * py;
  vb.vx += row.wb * px;
  vb.vy += row.wb * py;
  va.w += row.ia * (-row.ra * dtf - dm);
  vb.w += row.ib * (-row.rb * dtf + dm);
  row.rn = rn;
  row.rt = rt;
  sums.change += std::abs(dn) + std::abs(dtf);
  sums.force += std::abs(rn) + std::abs(rt);
  if constexpr (kCorrection) {
    sums.correction = std::max(sums.correction, std::abs(dn) / row.kn + std::abs(dtf) / row.kt);
  }
  if constexpr (kRolling) {
    roll->m = m;
    const double arm = row.ra + row.rb;
    sums.change += std::abs(dm) / arm;
    sums.force += std::abs(m) / arm;
  }
}

// Stops when eq. (14) (and 14b, when on) holds after at least min_sweeps.
bool converged(const SolverSettings& s, int sweep, const SweepSums& sums, SolveResult& result) {
  result.sweeps = sweep;
  result.residual = sums.force > 0.0 ? sums.change / sums.force : (sums.change > 0.0 ? 1.0 : 0.0);
  result.max_velocity_correction = sums.correction;
  return sweep >= s.min_sweeps && result.residual <= s.tolerance &&
         (s.velocity_tolerance <= 0.0 || sums.correction <= s.velocity_tolerance);
}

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

template <bool kRolling>
SolveResult dispatch_fast(Workspace& ws, const SolverSettings& s, double friction, Rng& rng) {
  if (s.velocity_tolerance > 0.0) return sweep_fast<kRolling, true>(ws, s, friction, rng);
  return sweep_fast<kRolling, false>(ws, s, friction, rng);
}

// ---- Graph-coloured Gauss-Seidel -------------------------------------------------------------

constexpr std::uint32_t rows_per_block = 256;  // unit of work and of the residual's partial sums
constexpr int max_colours = 64;                // colours tracked in a 64-bit mask per body

// Colours the rows greedily, visiting them in a random order (so the colouring, and with it the
// set of sweep orders, changes from step to step), then sorts them by colour (stable, so that
// each colour keeps the memory order of the input). Rows that find no free colour among the 64
// go to one last colour that a single thread sweeps in order.
void colour_rows(std::span<const ContactRow> rows, std::size_t bodies, Rng& rng, Workspace& ws) {
  const std::size_t n = rows.size();
  ws.masks.assign(bodies, 0);
  ws.colour.resize(n);
  ws.order.resize(n);
  for (std::uint32_t k = 0; k < n; ++k)
    ws.order[k] = k;
  shuffle(ws.order, rng);
  int used = 0;
  const std::size_t statics = bodies - 1;  // the shared static slot carries no conflict
  for (const std::uint32_t k : ws.order) {
    const ContactRow& r = rows[k];
    const bool move_a = r.wa != 0.0 || r.ia != 0.0;
    const bool move_b = r.wb != 0.0 || r.ib != 0.0;
    const std::uint64_t busy =
        (move_a ? ws.masks[r.a] : 0) | (move_b && r.b != statics ? ws.masks[r.b] : 0);
    const int c = busy == ~std::uint64_t{0} ? max_colours : std::countr_one(busy);
    ws.colour[k] = static_cast<std::uint8_t>(c);
    if (c < max_colours) {
      if (move_a) ws.masks[r.a] |= std::uint64_t{1} << c;
      if (move_b && r.b != statics) ws.masks[r.b] |= std::uint64_t{1} << c;
    }
    used = std::max(used, c + 1);
  }
  // Counting sort by colour.
  ws.begin.assign(static_cast<std::size_t>(used) + 1, 0);
  for (std::size_t k = 0; k < n; ++k)
    ++ws.begin[ws.colour[k] + 1u];
  for (int c = 0; c < used; ++c)
    ws.begin[c + 1] += ws.begin[c];
  std::vector<std::uint32_t> next(ws.begin.begin(), ws.begin.end() - 1);
  for (std::uint32_t k = 0; k < n; ++k)
    ws.order[next[ws.colour[k]]++] = k;
  ws.blocks.assign(static_cast<std::size_t>(used) + 1, 0);
  for (int c = 0; c < used; ++c) {
    const std::uint32_t size = ws.begin[c + 1] - ws.begin[c];
    ws.blocks[c + 1] = ws.blocks[c] + (size + rows_per_block - 1) / rows_per_block;
  }
  ws.block_sums.assign(2 * static_cast<std::size_t>(ws.blocks[used]), SweepSums{});
}

// A sense-reversing barrier that spins briefly, then yields (the cores may be shared).
class SpinBarrier {
 public:
  explicit SpinBarrier(int count) : count_(count) {}
  void arrive_and_wait() {
    const int phase = phase_.load(std::memory_order_relaxed);
    if (waiting_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
      waiting_.store(0, std::memory_order_relaxed);
      phase_.store(phase + 1, std::memory_order_release);
      return;
    }
    for (int spin = 0; phase_.load(std::memory_order_acquire) == phase; ++spin) {
      if (spin > 2000) std::this_thread::yield();
    }
  }

 private:
  const int count_;
  std::atomic<int> waiting_{0};
  std::atomic<int> phase_{0};
};

struct ColouredRun {
  Workspace* ws = nullptr;
  const SolverSettings* settings = nullptr;
  double friction = 0.0;
  int threads = 1;
  SpinBarrier* barrier = nullptr;
};

// The sweep loop of one worker. Every worker holds a copy of the generator and draws the same
// colour orders, so they agree without talking; each decides convergence from the same block
// sums in the same (block) order, so they stop together. A colour's rows share no movable body,
// so splitting a colour between threads cannot change any number: the result is the same for
// every thread count, and the residual is summed per fixed block, in block order.
template <bool kRolling, bool kCorrection>
SolveResult run_coloured(const ColouredRun& run, int thread, Rng rng, Rng* rng_out) {
  Workspace& ws = *run.ws;
  const SolverSettings& settings = *run.settings;
  const int colours = static_cast<int>(ws.begin.size()) - 1;
  const std::size_t block_count = ws.blocks.back();
  FastRow* rows = ws.rows.data();
  RollingRow* roll = kRolling ? ws.rolling.data() : nullptr;
  FastBody* body = ws.bodies.data();
  std::vector<std::uint32_t> colour_order(static_cast<std::size_t>(colours));
  SolveResult result;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    for (int c = 0; c < colours; ++c)
      colour_order[c] = static_cast<std::uint32_t>(c);
    // The overflow colour (rows without a free colour), if any, is not independent: keep it
    // last and sweep it by thread 0 alone.
    const bool overflow = colours > max_colours;
    shuffle(std::span<std::uint32_t>(colour_order.data(), colour_order.size() - (overflow ? 1 : 0)),
            rng);
    SweepSums* sums = ws.block_sums.data() + (sweep % 2) * block_count;
    for (const std::uint32_t c : colour_order) {
      const std::uint32_t first_block = ws.blocks[c];
      const std::uint32_t nb = ws.blocks[c + 1] - first_block;
      const bool serial = c == max_colours;
      const int workers = serial ? 1 : run.threads;
      if (thread < workers) {
        const std::uint32_t b0 = first_block + (nb * thread) / workers;
        const std::uint32_t b1 = first_block + (nb * (thread + 1)) / workers;
        for (std::uint32_t b = b0; b < b1; ++b) {
          const std::uint32_t k0 = ws.begin[c] + (b - first_block) * rows_per_block;
          const std::uint32_t k1 = std::min(k0 + rows_per_block, ws.begin[c + 1]);
          SweepSums s;
          for (std::uint32_t k = k0; k < k1; ++k) {
            visit<kRolling, kCorrection>(rows[k], kRolling ? roll + k : nullptr, body, run.friction,
                                         settings.relaxation, s);
          }
          sums[b] = s;
        }
      }
      if (run.threads > 1) run.barrier->arrive_and_wait();
    }
    SweepSums total;
    for (std::size_t b = 0; b < block_count; ++b) {
      total.change += sums[b].change;
      total.force += sums[b].force;
      total.correction = std::max(total.correction, sums[b].correction);
    }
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
  if (run.threads == 1) return run_coloured<kRolling, kCorrection>(run, 0, rng, &rng);
  SpinBarrier barrier(run.threads);
  run.barrier = &barrier;
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(run.threads - 1));
  for (int t = 1; t < run.threads; ++t) {
    workers.emplace_back(
        [&run, t, rng] { run_coloured<kRolling, kCorrection>(run, t, rng, nullptr); });
  }
  const SolveResult result = run_coloured<kRolling, kCorrection>(run, 0, rng, &rng);
  for (std::thread& w : workers)
    w.join();
  return result;
}

}  // namespace

SolveResult solve_rows_fast(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                            const SolverSettings& settings, double friction, bool rolling,
                            Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  pack(rows, velocity, {}, rolling, ws);
  const SolveResult result = rolling ? dispatch_fast<true>(ws, settings, friction, rng)
                                     : dispatch_fast<false>(ws, settings, friction, rng);
  unpack(rows, velocity, {}, rolling, ws);
  return result;
}

SolveResult solve_rows_colored(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  colour_rows(rows, velocity.size(), rng, ws);
  const std::vector<std::uint32_t> map = ws.order;
  pack(rows, velocity, map, rolling, ws);
  const bool correction = settings.velocity_tolerance > 0.0;
  SolveResult result;
  if (rolling) {
    result = correction ? solve_coloured<true, true>(ws, settings, friction, rng)
                        : solve_coloured<true, false>(ws, settings, friction, rng);
  } else {
    result = correction ? solve_coloured<false, true>(ws, settings, friction, rng)
                        : solve_coloured<false, false>(ws, settings, friction, rng);
  }
  unpack(rows, velocity, map, rolling, ws);
  return result;
}

}  // namespace qs::detail
