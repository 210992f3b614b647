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
#include <limits>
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
// True for a side of a row that can move: a disc (index below `discs`; the shared static slot is
// `discs`) of finite mass or inertia (prescribed discs have neither).
inline bool movable(std::uint32_t body, double w, double i, std::size_t discs) {
  return body < discs && (w != 0.0 || i != 0.0);
}

// Colours the rows rows[list[i]] greedily, visiting them in a random order, and appends them to
// `out` grouped by colour, each colour in list order (a stable counting sort); begin gets the
// offset in `out` of each colour's first row, and its end. A row's movable bodies are its discs
// with finite mass; rows without a free colour among the 64 go to one last group (colour 64).
// `masks` (colours used per disc) must be zero on entry and is left zero.
void colour_list(std::span<const ContactRow> rows, std::span<const std::uint32_t> list,
                 std::size_t discs, Rng& rng, std::vector<std::uint64_t>& masks,
                 std::vector<std::uint32_t>& out, std::vector<std::uint32_t>& begin) {
  const std::size_t m = list.size();
  thread_local std::vector<std::uint32_t> order;
  thread_local std::vector<std::uint8_t> colour;
  order.resize(m);
  for (std::uint32_t i = 0; i < m; ++i)
    order[i] = i;
  shuffle(order, rng);
  colour.assign(m, 0);
  int used = 0;
  for (const std::uint32_t i : order) {
    const ContactRow& r = rows[list[i]];
    const bool ma = movable(r.a, r.wa, r.ia, discs), mb = movable(r.b, r.wb, r.ib, discs);
    const std::uint64_t busy = (ma ? masks[r.a] : 0) | (mb ? masks[r.b] : 0);
    const int c = busy == ~std::uint64_t{0} ? max_colours : std::countr_one(busy);
    colour[i] = static_cast<std::uint8_t>(c);
    if (c < max_colours) {
      if (ma) masks[r.a] |= std::uint64_t{1} << c;
      if (mb) masks[r.b] |= std::uint64_t{1} << c;
    }
    used = std::max(used, c + 1);
  }
  for (const std::uint32_t k : list) {
    if (rows[k].a < discs) masks[rows[k].a] = 0;
    if (rows[k].b < discs) masks[rows[k].b] = 0;
  }
  const std::uint32_t base = static_cast<std::uint32_t>(out.size());
  begin.assign(static_cast<std::size_t>(used) + 1, 0);
  for (std::size_t i = 0; i < m; ++i)
    ++begin[colour[i] + 1u];
  for (int c = 0; c < used; ++c)
    begin[c + 1] += begin[c];
  for (std::uint32_t& x : begin)
    x += base;
  std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
  out.resize(base + m);
  for (std::size_t i = 0; i < m; ++i)
    out[next[colour[i]]++] = list[i];
}

// The coloured kernel's plan: all rows coloured (colour_list), then the blocks of each colour.
void colour_rows(std::span<const ContactRow> rows, std::size_t bodies, Rng& rng, Workspace& ws) {
  const std::size_t n = rows.size();
  ws.masks.assign(bodies, 0);
  std::vector<std::uint32_t> all(n);
  for (std::uint32_t k = 0; k < n; ++k)
    all[k] = k;
  ws.order.clear();
  colour_list(rows, all, bodies - 1, rng, ws.masks, ws.order, ws.begin);
  const std::size_t used = ws.begin.size() - 1;
  ws.blocks.assign(used + 1, 0);
  for (std::size_t c = 0; c < used; ++c) {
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
// One coloured sweep by worker `thread`: a fresh random colour order (unless `reorder` is
// false), each colour's blocks split between the workers, one barrier per colour. Returns the
// eq. (14) sums, added per fixed block in block order (the same for every thread count).
template <bool kRolling, bool kCorrection>
SweepSums coloured_sweep(const ColouredRun& run, int thread, int sweep, bool reorder,
                         std::vector<std::uint32_t>& colour_order, Rng& rng) {
  Workspace& ws = *run.ws;
  const SolverSettings& settings = *run.settings;
  const int colours = static_cast<int>(ws.begin.size()) - 1;
  const std::size_t block_count = ws.blocks.back();
  FastRow* rows = ws.rows.data();
  RollingRow* roll = kRolling ? ws.rolling.data() : nullptr;
  FastBody* body = ws.bodies.data();
  if (reorder) {
    colour_order.resize(static_cast<std::size_t>(colours));
    for (int c = 0; c < colours; ++c)
      colour_order[c] = static_cast<std::uint32_t>(c);
    // The overflow colour (rows without a free colour), if any, is not independent: keep it
    // last and sweep it by thread 0 alone.
    const bool overflow = colours > max_colours;
    shuffle(std::span<std::uint32_t>(colour_order.data(), colour_order.size() - (overflow ? 1 : 0)),
            rng);
  }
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
  return total;
}

// The sweep loop of one worker. Every worker holds a copy of the generator and draws the same
// colour orders, so they agree without talking; each decides convergence from the same block
// sums in the same (block) order, so they stop together. A colour's rows share no movable body,
// so splitting a colour between threads cannot change any number: the result is the same for
// every thread count, and the residual is summed per fixed block, in block order.
template <bool kRolling, bool kCorrection>
SolveResult run_coloured(const ColouredRun& run, int thread, Rng rng, Rng* rng_out) {
  const SolverSettings& settings = *run.settings;
  std::vector<std::uint32_t> colour_order;
  SolveResult result;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    const SweepSums total =
        coloured_sweep<kRolling, kCorrection>(run, thread, sweep, true, colour_order, rng);
    if (converged(settings, sweep, total, result)) {
      if (rng_out != nullptr) *rng_out = rng;
      return result;
    }
  }
  result.hit_cap = true;
  if (rng_out != nullptr) *rng_out = rng;
  return result;
}

// ---- Anderson acceleration of the coloured sweeps ---------------------------------------------
// The fixed-point map G is one coloured sweep; the iterate x holds every row's forces (R_n, R_t
// and, with rolling, M / (r_a + r_b), the weights of eq. 14). Type-II Anderson mixing [WN11]:
//   x_{k+1} = G(x_k) - sum_i gamma_i dG_i,  gamma = argmin |f_k - sum_i gamma_i dF_i|_2,
// with f = G(x) - x and dF, dG the differences of successive f and G(x); x_{k+1} is projected
// row by row onto the admissible set (eqs. 9-11) and the body velocities are recomputed from it.
// The solve ends, as without acceleration, on a sweep that meets eq. (14), and returns that
// sweep's forces and velocities.

constexpr int max_anderson_depth = 8;
// Plain sweeps before the mixing starts: a step that converges within them (a structure at rest,
// warm-started) is solved exactly as without acceleration.
constexpr int anderson_start_sweeps = 10;
// Sweeps without a 10 % gain on the best residual after which a solve stops mixing.
constexpr int anderson_stall_sweeps = 50;

// Anderson state of one solve. Per component i of the iterate: x (the current iterate), the last
// f = G(x) - x and G(x); the difference columns are stored interleaved (column j of component i
// at i * kDepth + j), so a pass over the components reads one stream.
struct AndersonPoint {
  double x = 0.0, f = 0.0, g = 0.0;
};

struct Anderson {
  std::vector<AndersonPoint> point;
  std::vector<double> df, dg;
  double gram[max_anderson_depth * max_anderson_depth] = {};
  double rhs[max_anderson_depth] = {};
  double gamma[max_anderson_depth] = {};
};

Anderson& anderson_workspace() {
  thread_local Anderson a;
  return a;
}

// The forces of row k as the iterate's components (R_n, R_t[, M / (r_a + r_b)]).
template <bool kRolling>
inline void row_components(const Workspace& ws, std::size_t k, double* out) {
  out[0] = ws.rows[k].rn;
  out[1] = ws.rows[k].rt;
  if constexpr (kRolling) out[2] = ws.rolling[k].m / (ws.rows[k].ra + ws.rows[k].rb);
}

// Pass 1, after a sweep: f = G(x) - x and, when `differences`, the new columns dF = f - f_prev,
// dG = G(x) - G(x_prev) in slot `head`, their dot products with every column (dots[0..kDepth))
// and dF_new . f (dots[kDepth]). Empty columns are zero, so their products are zero. x <- G(x).
template <bool kRolling, int kDepth>
void anderson_differences(const Workspace& ws, Anderson& a, int head, bool differences,
                          double* dots) {
  constexpr std::size_t width = kRolling ? 3 : 2;
  const std::size_t n = ws.rows.size();
  double acc[kDepth + 1] = {};
  for (std::size_t k = 0; k < n; ++k) {
    double g[3];
    row_components<kRolling>(ws, k, g);
    for (std::size_t c = 0; c < width; ++c) {
      const std::size_t i = width * k + c;
      AndersonPoint& p = a.point[i];
      const double f = g[c] - p.x;
      if (differences) {
        double* dfi = a.df.data() + i * kDepth;
        const double d = f - p.f;
        dfi[head] = d;
        a.dg[i * kDepth + static_cast<std::size_t>(head)] = g[c] - p.g;
        for (int j = 0; j < kDepth; ++j)
          acc[j] += d * dfi[j];
        acc[kDepth] += d * f;
      }
      p = {g[c], f, g[c]};
    }
  }
  std::copy(acc, acc + kDepth + 1, dots);
}

// Pass 2: x = G(x) - sum_j gamma_j dG_j (unused columns are zero), projected row by row onto
// the bounds of eqs. (9)-(11); the bodies take the change of the forces.
template <bool kRolling, int kDepth>
void anderson_mix(Workspace& ws, Anderson& a, double friction) {
  constexpr std::size_t width = kRolling ? 3 : 2;
  const std::size_t n = ws.rows.size();
  FastBody* body = ws.bodies.data();
  for (std::size_t k = 0; k < n; ++k) {
    double x[3];
    for (std::size_t c = 0; c < width; ++c) {
      const std::size_t i = width * k + c;
      const double* dgi = a.dg.data() + i * kDepth;
      double v = a.point[i].x;
      for (int j = 0; j < kDepth; ++j)
        v -= a.gamma[j] * dgi[j];
      x[c] = v;
    }
    FastRow& r = ws.rows[k];
    const double rn = std::max(x[0], -r.shift);
    const double limit = friction * (rn + r.shift);
    const double rt = std::clamp(x[1], -limit, limit);
    const double dn = rn - r.rn;
    const double dtf = rt - r.rt;
    r.rn = rn;
    r.rt = rt;
    a.point[width * k].x = rn;
    a.point[width * k + 1].x = rt;
    double dm = 0.0;
    if constexpr (kRolling) {
      RollingRow& roll = ws.rolling[k];
      const double arm = r.ra + r.rb;
      const double rolling_limit = roll.arm * (rn + r.shift);
      const double m = std::clamp(x[2] * arm, -rolling_limit, rolling_limit);
      dm = m - roll.m;
      roll.m = m;
      a.point[width * k + 2].x = m / arm;
    }
    if (dn == 0.0 && dtf == 0.0 && dm == 0.0) continue;
    const double px = dn * r.nx - dtf * r.ny;
    const double py = dn * r.ny + dtf * r.nx;
    FastBody& va = body[r.a];
    FastBody& vb = body[r.b];
    va.vx -= r.wa * px;
    va.vy -= r.wa * py;
    vb.vx += r.wb * px;
    vb.vy += r.wb * py;
    va.w += r.ia * (-r.ra * dtf - dm);
    vb.w += r.ib * (-r.rb * dtf + dm);
  }
}

// Solves the count x count normal equations (gram + shift) gamma = rhs of the mixing by Gaussian
// elimination with partial pivoting; a relative Tikhonov shift of 1e-12 guards near-dependent
// columns. False if singular.
bool mixing_coefficients(Anderson& a, int count, int depth) {
  const int m = count;
  double A[max_anderson_depth][max_anderson_depth + 1];
  double scale = 0.0;
  for (int i = 0; i < m; ++i)
    scale = std::max(scale, a.gram[i * depth + i]);
  if (!(scale > 0.0)) return false;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j)
      A[i][j] = a.gram[i * depth + j] + (i == j ? 1e-12 * scale : 0.0);
    A[i][m] = a.rhs[i];
  }
  for (int c = 0; c < m; ++c) {
    int p = c;
    for (int i = c + 1; i < m; ++i)
      if (std::abs(A[i][c]) > std::abs(A[p][c])) p = i;
    if (A[p][c] == 0.0) return false;
    for (int j = 0; j <= m; ++j)
      std::swap(A[c][j], A[p][j]);
    for (int i = c + 1; i < m; ++i) {
      const double q = A[i][c] / A[c][c];
      for (int j = c; j <= m; ++j)
        A[i][j] -= q * A[c][j];
    }
  }
  std::fill(a.gamma, a.gamma + max_anderson_depth, 0.0);
  for (int i = m - 1; i >= 0; --i) {
    double v = A[i][m];
    for (int j = i + 1; j < m; ++j)
      v -= A[i][j] * a.gamma[j];
    a.gamma[i] = v / A[i][i];
    if (!std::isfinite(a.gamma[i])) return false;
  }
  return true;
}

template <bool kRolling, bool kCorrection, int kDepth>
SolveResult run_coloured_anderson(const ColouredRun& run, Rng& rng) {
  Workspace& ws = *run.ws;
  const SolverSettings& settings = *run.settings;
  constexpr std::size_t width = kRolling ? 3 : 2;
  Anderson& a = anderson_workspace();
  const std::size_t n = ws.rows.size();
  const std::size_t dim = width * n;
  const int every = std::max(1, settings.anderson_every);
  int count = 0;  // difference columns held
  int head = 0;   // slot of the next one
  bool have_prev = false;
  bool mixing = false;
  double best = std::numeric_limits<double>::infinity();
  int best_sweep = 0;
  std::vector<std::uint32_t> colour_order;
  SolveResult result;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    // Plain coloured sweeps (a fresh colour order each) until anderson_start_sweeps have not
    // converged; then one colour order while mixing, since Anderson mixing extrapolates the
    // iterates of one map G.
    const SweepSums total =
        coloured_sweep<kRolling, kCorrection>(run, 0, sweep, !mixing, colour_order, rng);
    if (converged(settings, sweep, total, result)) return result;
    if (sweep == anderson_start_sweeps) {
      mixing = true;
      a.point.resize(dim);
      a.df.assign(dim * kDepth, 0.0);
      a.dg.assign(dim * kDepth, 0.0);
      std::fill(a.gram, a.gram + kDepth * kDepth, 0.0);
      std::fill(a.rhs, a.rhs + kDepth, 0.0);
      for (std::size_t k = 0; k < n; ++k) {
        double x[3];
        row_components<kRolling>(ws, k, x);
        for (std::size_t c = 0; c < width; ++c)
          a.point[width * k + c].x = x[c];
      }
      best = result.residual;
      best_sweep = sweep;
      continue;
    }
    if (!mixing) continue;
    // Safeguard: on a non-smooth problem the mixing can stall (the projection undoing the
    // extrapolation). Without a 10 % gain on the best residual for anderson_stall_sweeps sweeps,
    // the rest of the solve runs plain sweeps, which converge on their own.
    if (result.residual < 0.9 * best) {
      best = result.residual;
      best_sweep = sweep;
    } else if (sweep - best_sweep > anderson_stall_sweeps) {
      mixing = false;
      continue;
    }
    if (sweep % every != 0) continue;
    double dots[kDepth + 1];
    anderson_differences<kRolling, kDepth>(ws, a, head, have_prev, dots);
    if (!have_prev) {
      have_prev = true;
      continue;
    }
    // Column j's right-hand side dF_j . f_k = dF_j . f_{k-1} + dF_j . dF_new; the new column's
    // is computed whole.
    count = std::min(count + 1, kDepth);
    for (int j = 0; j < kDepth; ++j) {
      a.gram[head * kDepth + j] = dots[j];
      a.gram[j * kDepth + head] = dots[j];
      a.rhs[j] += dots[j];
    }
    a.rhs[head] = dots[kDepth];
    head = (head + 1) % kDepth;
    if (!mixing_coefficients(a, count, kDepth)) {
      // Restart from G(x) with an empty history.
      count = 0;
      head = 0;
      have_prev = false;
      std::fill(a.df.begin(), a.df.end(), 0.0);
      std::fill(a.dg.begin(), a.dg.end(), 0.0);
      std::fill(a.gram, a.gram + kDepth * kDepth, 0.0);
      std::fill(a.rhs, a.rhs + kDepth, 0.0);
      continue;
    }
    anderson_mix<kRolling, kDepth>(ws, a, run.friction);
  }
  result.hit_cap = true;
  return result;
}

template <bool kRolling, bool kCorrection>
SolveResult run_anderson_depth(const ColouredRun& run, Rng& rng) {
  switch (run.settings->anderson) {
    case 1:
      return run_coloured_anderson<kRolling, kCorrection, 1>(run, rng);
    case 2:
      return run_coloured_anderson<kRolling, kCorrection, 2>(run, rng);
    case 3:
      return run_coloured_anderson<kRolling, kCorrection, 3>(run, rng);
    case 4:
      return run_coloured_anderson<kRolling, kCorrection, 4>(run, rng);
    case 5:
      return run_coloured_anderson<kRolling, kCorrection, 5>(run, rng);
    case 6:
      return run_coloured_anderson<kRolling, kCorrection, 6>(run, rng);
    case 7:
      return run_coloured_anderson<kRolling, kCorrection, 7>(run, rng);
    default:
      return run_coloured_anderson<kRolling, kCorrection, 8>(run, rng);  // 8 and above
  }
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
    return run_anderson_depth<kRolling, kCorrection>(run, rng);
  }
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

// ---- Domain-wise Gauss-Seidel ------------------------------------------------------------------
// The rows, in memory (pair-key) order, are cut into `domains` runs of equal length; a domain owns
// the discs that its rows' first bodies span. A row whose movable bodies all belong to one domain
// is interior to it; any other row is a boundary row. A sweep visits every domain's interior rows
// in a fresh random order, the domains concurrently (they share no movable body), then the
// boundary rows in a fresh random order on one thread: two barriers a sweep. Each domain and the
// boundary draw their orders from their own generator, seeded from State::rng at the start of the
// solve, and the eq. (14) sums are added per domain in domain order, so the result depends on
// `domains` but not on the number of threads.

struct DomainPlan {
  // The rows are packed list by list (the interior rows of each domain, then the boundary rows),
  // each list grouped by colour (rows of a colour share no movable body) and in memory order
  // within a colour; begin[l] holds the first packed row of each colour of list l (and its end).
  std::vector<std::vector<std::uint32_t>> begin;
  std::vector<Rng> rng;            // one generator per list
  std::vector<SweepSums> sums;     // per list, two buffers (sweep parity)
  std::vector<std::uint32_t> map;  // packed row -> input row
};

DomainPlan& domain_workspace() {
  thread_local DomainPlan p;
  return p;
}

// Splits, colours and orders the input rows; fills plan.map for pack().
void plan_domains(std::span<const ContactRow> rows, std::size_t discs, int domains, Rng& rng,
                  DomainPlan& plan) {
  const std::size_t n = rows.size();
  const std::size_t lists = static_cast<std::size_t>(domains) + 1;
  // owner[disc] = its domain: the domain of the first row (in memory order) it is the first
  // movable body of; discs that are no row's first body join the domain of the disc before.
  static thread_local std::vector<std::int32_t> owner;
  owner.assign(discs, -1);
  for (int d = 0; d < domains; ++d) {
    const std::size_t k0 = n * static_cast<std::size_t>(d) / static_cast<std::size_t>(domains);
    const std::size_t k1 = n * static_cast<std::size_t>(d + 1) / static_cast<std::size_t>(domains);
    for (std::size_t k = k0; k < k1; ++k) {
      const ContactRow& r = rows[k];
      const std::uint32_t a = movable(r.a, r.wa, r.ia, discs) ? r.a : r.b;
      if (a < discs && owner[a] < 0) owner[a] = d;
    }
  }
  std::int32_t last = 0;
  for (std::size_t i = 0; i < discs; ++i) {
    if (owner[i] < 0)
      owner[i] = last;
    else
      last = owner[i];
  }
  std::vector<std::vector<std::uint32_t>> list(lists);
  for (std::uint32_t k = 0; k < n; ++k) {
    const ContactRow& r = rows[k];
    const std::int32_t da = movable(r.a, r.wa, r.ia, discs) ? owner[r.a] : -1;
    const std::int32_t db = movable(r.b, r.wb, r.ib, discs) ? owner[r.b] : -1;
    std::int32_t d = da >= 0 ? da : db;
    if ((da >= 0 && db >= 0 && da != db) || d < 0) d = domains;  // boundary
    list[static_cast<std::size_t>(d)].push_back(k);
  }
  plan.rng.clear();
  for (std::size_t l = 0; l < lists; ++l) {
    const std::uint64_t hi = rng.next_u32();
    const std::uint64_t lo = rng.next_u32();
    plan.rng.emplace_back((hi << 32) | lo);
  }
  // Each list coloured (colour_list) and packed after the ones before it.
  static thread_local std::vector<std::uint64_t> masks;
  masks.assign(discs, 0);
  plan.begin.resize(lists);
  plan.map.clear();
  plan.map.reserve(n);
  for (std::size_t l = 0; l < lists; ++l)
    colour_list(rows, list[l], discs, plan.rng[l], masks, plan.map, plan.begin[l]);
  plan.sums.assign(2 * lists, SweepSums{});
}

// One sweep of one list: its colours in a fresh random order, each colour's rows in memory order.
template <bool kRolling, bool kCorrection>
void sweep_list(Workspace& ws, const std::vector<std::uint32_t>& begin,
                std::vector<std::uint32_t>& colour_order, Rng& rng, double friction, double omega,
                SweepSums& sums) {
  const std::size_t colours = begin.size() - 1;
  if (colours == 0) return;
  colour_order.resize(colours);
  for (std::size_t c = 0; c < colours; ++c)
    colour_order[c] = static_cast<std::uint32_t>(c);
  shuffle(colour_order, rng);
  FastRow* rows = ws.rows.data();
  RollingRow* roll = kRolling ? ws.rolling.data() : nullptr;
  FastBody* body = ws.bodies.data();
  for (const std::uint32_t c : colour_order) {
    for (std::uint32_t k = begin[c]; k < begin[c + 1]; ++k)
      visit<kRolling, kCorrection>(rows[k], kRolling ? roll + k : nullptr, body, friction, omega,
                                   sums);
  }
}

template <bool kRolling, bool kCorrection>
SolveResult run_domains(Workspace& ws, DomainPlan& plan, const SolverSettings& settings,
                        double friction, int workers, int thread, SpinBarrier* barrier) {
  const std::size_t lists = plan.begin.size();
  const std::size_t domains = lists - 1;
  std::vector<std::uint32_t> colour_order;
  SolveResult result;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    SweepSums* sums = plan.sums.data() + static_cast<std::size_t>(sweep % 2) * lists;
    for (std::size_t d = static_cast<std::size_t>(thread); d < domains;
         d += static_cast<std::size_t>(workers)) {
      SweepSums s;
      sweep_list<kRolling, kCorrection>(ws, plan.begin[d], colour_order, plan.rng[d], friction,
                                        settings.relaxation, s);
      sums[d] = s;
    }
    if (workers > 1) barrier->arrive_and_wait();
    if (thread == 0) {
      SweepSums s;
      sweep_list<kRolling, kCorrection>(ws, plan.begin[domains], colour_order, plan.rng[domains],
                                        friction, settings.relaxation, s);
      sums[domains] = s;
    }
    if (workers > 1) barrier->arrive_and_wait();
    SweepSums total;
    for (std::size_t l = 0; l < lists; ++l) {
      total.change += sums[l].change;
      total.force += sums[l].force;
      total.correction = std::max(total.correction, sums[l].correction);
    }
    if (converged(settings, sweep, total, result)) return result;
  }
  result.hit_cap = true;
  return result;
}

template <bool kRolling, bool kCorrection>
SolveResult solve_domains(Workspace& ws, DomainPlan& plan, const SolverSettings& settings,
                          double friction) {
  const int workers = std::clamp(settings.threads, 1, static_cast<int>(plan.begin.size()) - 1);
  if (workers == 1)
    return run_domains<kRolling, kCorrection>(ws, plan, settings, friction, 1, 0, nullptr);
  SpinBarrier barrier(workers);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t) {
    pool.emplace_back([&, t] {
      run_domains<kRolling, kCorrection>(ws, plan, settings, friction, workers, t, &barrier);
    });
  }
  const SolveResult result =
      run_domains<kRolling, kCorrection>(ws, plan, settings, friction, workers, 0, &barrier);
  for (std::thread& w : pool)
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

SolveResult solve_rows_domains(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                               const SolverSettings& settings, double friction, bool rolling,
                               Rng& rng) {
  if (rows.empty()) return {};
  Workspace& ws = workspace();
  DomainPlan& plan = domain_workspace();
  plan_domains(rows, velocity.size() - 1, std::max(1, settings.domains), rng, plan);
  pack(rows, velocity, plan.map, rolling, ws);
  const bool correction = settings.velocity_tolerance > 0.0;
  SolveResult result;
  if (rolling) {
    result = correction ? solve_domains<true, true>(ws, plan, settings, friction)
                        : solve_domains<true, false>(ws, plan, settings, friction);
  } else {
    result = correction ? solve_domains<false, true>(ws, plan, settings, friction)
                        : solve_domains<false, false>(ws, plan, settings, friction);
  }
  unpack(rows, velocity, plan.map, rolling, ws);
  return result;
}

}  // namespace qs::detail
