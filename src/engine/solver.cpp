// The single-contact solve of docs/theory.md eqs. (8)-(11), swept Gauss-Seidel style: each row
// reads the current body velocities (so it sees every other row's latest force, including the
// torques they exert), computes its new forces, and writes the change back at once.
#include "solver.h"

#include <algorithm>
#include <cmath>

namespace qs::detail {
namespace {

inline void apply_change(const ContactRow& row, double dn, double dt_force, double dm,
                         std::span<BodyVelocity> velocity) {
  const Vec2 t = rot90(row.n);
  const Vec2 p = dn * row.n + dt_force * t;
  BodyVelocity& va = velocity[row.a];
  BodyVelocity& vb = velocity[row.b];
  va.v -= row.wa * p;
  vb.v += row.wb * p;
  va.w += row.ia * (-row.ra * dt_force - dm);
  vb.w += row.ib * (-row.rb * dt_force + dm);
}

// One visit of one row. Returns |change| and |force| in the norm of eq. (14).
template <bool kRolling>
inline void solve_row(ContactRow& row, double friction, std::span<BodyVelocity> velocity,
                      double& change, double& magnitude, double& correction) {
  const BodyVelocity va = velocity[row.a];
  const BodyVelocity vb = velocity[row.b];
  const Vec2 dv = vb.v - va.v;
  const Vec2 t = rot90(row.n);

  // Normal, eq. (8)-(9): R_n* closes the predicted gap exactly; the lower bound is -b F_c.
  const double vn = dot(dv, row.n);
  const double rn = std::max(row.rn - row.kn * (row.bias + vn), lower_bound(row));
  const double dn = rn - row.rn;

  // Tangential, eq. (10): sticking trial, clipped to the cone mu (R_n + b F_c). The normal
  // change does not alter V_t (n is orthogonal to t), so V_t is read before it.
  const double vt = dot(dv, t) - row.ra * va.w - row.rb * vb.w;
  const double limit = friction * (rn + row.shift);
  const double rt = std::clamp(row.rt - row.kt * vt, -limit, limit);
  const double dtf = rt - row.rt;

  double dm = 0.0;
  double m = 0.0;
  if constexpr (kRolling) {
    // Rolling, eq. (11), with the spins already updated by this visit's tangential change.
    const double wa = va.w - row.ia * row.ra * dtf;
    const double wb = vb.w - row.ib * row.rb * dtf;
    const double rolling_limit = row.rolling_arm * (rn + row.rolling_shift);
    m = std::clamp(row.m - row.kr * (wb - wa), -rolling_limit, rolling_limit);
    dm = m - row.m;
  }

  apply_change(row, dn, dtf, dm, velocity);
  row.rn = rn;
  row.rt = rt;
  change = std::abs(dn) + std::abs(dtf);
  magnitude = std::abs(rn) + std::abs(rt);
  correction = std::abs(dn) / row.kn + std::abs(dtf) / row.kt;
  if constexpr (kRolling) {
    // Torques enter the norm as forces at the lever arm r_a + r_b.
    row.m = m;
    const double arm = row.ra + row.rb;
    change += std::abs(dm) / arm;
    magnitude += std::abs(m) / arm;
  }
}

template <bool kRolling>
SolveResult sweep_until_converged(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                                  const SolverSettings& settings, double friction, Rng& rng,
                                  std::vector<std::uint32_t>& order) {
  SolveResult result;
  if (rows.empty()) return result;
  order.resize(rows.size());
  for (std::uint32_t k = 0; k < order.size(); ++k)
    order[k] = k;
  for (int sweep = 1; sweep <= settings.max_sweeps; ++sweep) {
    shuffle(order, rng);
    double change_sum = 0.0;
    double force_sum = 0.0;
    double max_correction = 0.0;
    for (const std::uint32_t k : order) {
      double change, magnitude, correction;
      solve_row<kRolling>(rows[k], friction, velocity, change, magnitude, correction);
      change_sum += change;
      force_sum += magnitude;
      max_correction = std::max(max_correction, correction);
    }
    result.sweeps = sweep;
    result.residual = force_sum > 0.0 ? change_sum / force_sum : (change_sum > 0.0 ? 1.0 : 0.0);
    result.max_velocity_correction = max_correction;
    if (sweep >= settings.min_sweeps && result.residual <= settings.tolerance &&
        (settings.velocity_tolerance <= 0.0 || max_correction <= settings.velocity_tolerance)) {
      return result;
    }
  }
  result.hit_cap = true;
  return result;
}

}  // namespace

void shuffle(std::span<std::uint32_t> order, Rng& rng) {
  for (std::size_t i = order.size(); i > 1; --i) {
    const std::uint32_t j = rng.uniform_below(static_cast<std::uint32_t>(i));
    std::swap(order[i - 1], order[j]);
  }
}

void apply_row_forces(std::span<const ContactRow> rows, std::span<BodyVelocity> velocity) {
  for (const ContactRow& row : rows)
    apply_change(row, row.rn, row.rt, row.m, velocity);
}

SolveResult solve_rows(std::span<ContactRow> rows, std::span<BodyVelocity> velocity,
                       const SolverSettings& settings, double friction, bool rolling, Rng& rng,
                       std::vector<std::uint32_t>& order) {
  if (rolling) return sweep_until_converged<true>(rows, velocity, settings, friction, rng, order);
  return sweep_until_converged<false>(rows, velocity, settings, friction, rng, order);
}

}  // namespace qs::detail
