// The compact rows of the optimised NSGS kernels (docs/decisions/0006-solver-performance.md) and
// the one row visit they share. The single-row update is that of solver.cpp, eqs. (8)-(11), with
// the same floating-point operations in the same order (so with omega = 1 and the reference's
// order it gives the reference's numbers); what differs:
//  - a 128-byte row (two cache lines, aligned) instead of the 176-byte ContactRow, with the
//    rolling data in a side array touched only when mu_r > 0;
//  - 32-byte aligned body slots, so one body is one cache line;
//  - a row whose forces are zero, that is not cohesive and whose predicted gap stays open
//    (bias + V_n >= 0) is skipped after reading V_n: its update would give exactly zero;
//  - the largest velocity correction (eq. 14b, two divisions a row) is computed only when the
//    velocity criterion is on;
//  - bodies of infinite mass (walls, prescribed discs) get a private read-only slot per row, so
//    that no two rows write one body unless both can move it (needed by the coloured kernel's
//    threads, harmless in the serial one).
// The kernels: kernel_fast.cpp (random order), kernel_coloured.cpp (graph colours, threads;
// anderson.cpp mixes its sweeps), kernel_domains.cpp (domains, threads); their plans are in
// colouring.cpp, their threads in threads.h.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "solver.h"

namespace qs::detail {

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
  double kr = 0.0;     // I_r / dt
  double arm = 0.0;    // mu_r l_r
  double m = 0.0;      // rolling torque
  double shift = 0.0;  // b F_c (1 + beta bonded), eq. (11b)
};

struct alignas(32) FastBody {
  double vx = 0.0, vy = 0.0, w = 0.0, pad = 0.0;
};
static_assert(sizeof(FastBody) == 32);

// The sums of eq. (14) (and the maximum of eq. 14b) over the rows of a sweep, or of a part of it.
struct SweepSums {
  double change = 0.0;
  double force = 0.0;
  double correction = 0.0;
};

// The sums of a sweep from its parts, added in the parts' order: a fixed order of fixed parts
// gives the same bits for any number of threads.
inline SweepSums total_of(std::span<const SweepSums> parts) {
  SweepSums total;
  for (const SweepSums& s : parts) {
    total.change += s.change;
    total.force += s.force;
    total.correction = std::max(total.correction, s.correction);
  }
  return total;
}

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

// The calling thread's workspace.
Workspace& workspace();

// Packs rows into FastRow order `map` (fast row k <- input row map[k], or identity when empty).
// Bodies 0..discs-1 are copied; every infinite-mass side of a row gets its own slot after them.
void pack(std::span<const ContactRow> rows, std::span<const BodyVelocity> velocity,
          std::span<const std::uint32_t> map, bool rolling, Workspace& ws);
// Writes the forces and the disc velocities back.
void unpack(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
            std::span<const std::uint32_t> map, bool rolling, const Workspace& ws);

// Gives back the packed rows and body slots when they are large: they lie idle from the end of
// the solve while the step writes the new contact memory, its peak (docs/reliability.md,
// "Memory"). Small ones, up to release_above bytes (about 30 000 discs), are kept for the next
// step.
inline constexpr std::size_t release_above = std::size_t{8} << 20;
void release_large(Workspace& ws);

// The admissible set of eqs. (9)-(11), the one projection of every fast kernel and of the
// Anderson mixing: R_n >= -b F_c, |R_t| <= mu (R_n + b F_c), |M| <= mu_r r_red (R_n + b F_c).
inline double project_normal(const FastRow& row, double rn) {
  return std::max(rn, -row.shift);
}
inline double project_tangential(const FastRow& row, double friction, double rn, double rt) {
  const double limit = friction * (rn + row.shift);
  return std::clamp(rt, -limit, limit);
}
inline double project_rolling(const RollingRow& roll, double rn, double m) {
  const double rolling_limit = roll.arm * (rn + roll.shift);
  return std::clamp(m, -rolling_limit, rolling_limit);
}

// The bodies of a row take a change (dn, dt, dm) of its forces (normal, tangential, torque).
inline void apply_change(const FastRow& row, FastBody* body, double dn, double dtf, double dm) {
  const double tx = -row.ny;
  const double ty = row.nx;
  const double px = dn * row.nx + dtf * tx;
  const double py = dn * row.ny + dtf * ty;
  FastBody& va = body[row.a];
  FastBody& vb = body[row.b];
  va.vx -= row.wa * px;
  va.vy -= row.wa * py;
  vb.vx += row.wb * px;
  vb.vy += row.wb * py;
  va.w += row.ia * (-row.ra * dtf - dm);
  vb.w += row.ib * (-row.rb * dtf + dm);
}

// One visit of one row: eqs. (8)-(11) with over-relaxation omega (omega = 1: solver.cpp's
// solve_row operation for operation).
template <bool kRolling, bool kCorrection>
inline void visit(FastRow& row, RollingRow* roll, FastBody* body, double friction, double omega,
                  SweepSums& sums) {
  const FastBody& va = body[row.a];
  const FastBody& vb = body[row.b];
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
  const double rn = project_normal(row, row.rn - (omega * row.kn) * (row.bias + vn));
  const double dn = rn - row.rn;
  const double tx = -row.ny;
  const double ty = row.nx;
  const double vt = (dvx * tx + dvy * ty) - row.ra * va.w - row.rb * vb.w;
  const double rt = project_tangential(row, friction, rn, row.rt - (omega * row.kt) * vt);
  const double dtf = rt - row.rt;
  double dm = 0.0;
  double m = 0.0;
  if constexpr (kRolling) {
    const double wa = va.w - row.ia * row.ra * dtf;
    const double wb = vb.w - row.ib * row.rb * dtf;
    m = project_rolling(*roll, rn, roll->m - (omega * roll->kr) * (wb - wa));
    dm = m - roll->m;
  }
  apply_change(row, body, dn, dtf, dm);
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

// Stops when eq. (14) (and 14b, when on) holds after at least min_sweeps; fills `result`.
bool converged(const SolverSettings& s, int sweep, const SweepSums& sums, SolveResult& result);

// Calls kernel.template operator()<kRolling, kCorrection>() with the two flags known only at run
// time as constants: the rolling terms only when mu_r > 0, eq. (14b)'s maximum only when the
// velocity criterion is on.
template <class Kernel>
SolveResult dispatch_variant(bool rolling, bool correction, Kernel&& kernel) {
  if (rolling) {
    return correction ? kernel.template operator()<true, true>()
                      : kernel.template operator()<true, false>();
  }
  return correction ? kernel.template operator()<false, true>()
                    : kernel.template operator()<false, false>();
}

// Packs the rows in order `map`, runs `kernel` (dispatch_variant) on the workspace and writes
// the forces and velocities back.
template <class Kernel>
SolveResult solve_packed(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                         std::span<const std::uint32_t> map, const SolverSettings& settings,
                         bool rolling, Workspace& ws, Kernel&& kernel) {
  pack(rows, velocity, map, rolling, ws);
  const SolveResult result = dispatch_variant(rolling, settings.velocity_tolerance > 0.0, kernel);
  unpack(rows, velocity, map, rolling, ws);
  release_large(ws);
  return result;
}

}  // namespace qs::detail
