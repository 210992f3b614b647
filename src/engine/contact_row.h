// The hot per-contact record the solver works on (docs/theory.md sections 3 and 4). Private to the
// engine: World::solved_contact shows what the other layers need of it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "qs/vec2.h"

namespace qs {

// Velocity of a body during the solve. Walls and prescribed bodies have zero inverse mass.
struct BodyVelocity {
  Vec2 v;          // length / time
  double w = 0.0;  // rad / time
};

// One candidate pair. Bodies a and b index the solver velocity array, where walls share one
// static slot (index = disc count). Forces act on b; minus them act on a.
struct ContactRow {
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  Vec2 n;             // unit normal from a to b
  double gap = 0.0;   // gap at the start of the step (length), < 0 is overlap
  double bias = 0.0;  // max(gap, 0) / dt (length / time), eq. (8)
  double ra = 0.0;    // lever arm of a (its radius)
  double rb = 0.0;    // lever arm of b (its radius; 0 for a wall)
  // Inverse masses and inertias, times dt: velocity change per unit force.
  double wa = 0.0, wb = 0.0;  // dt / m
  double ia = 0.0, ib = 0.0;  // dt / I
  // Effective "stiffness" of each row: force per unit velocity, m_eff / dt (eq. 4).
  double kn = 0.0;
  double kt = 0.0;
  double kr = 0.0;
  double shift = 0.0;  // b F_c: R_n >= -shift (lower_bound), added to R_n in the thresholds (force)
  double rolling_arm = 0.0;    // mu_r l_r (length), eq. (11)
  double rolling_shift = 0.0;  // added to R_n in the rolling threshold: b F_c (1 + beta bonded)
  double rn = 0.0;             // R_n (force)
  double rt = 0.0;             // R_t (force)
  double m = 0.0;              // rolling torque M (force length)
  // The pair's memory from the last step that the forces above do not hold (ContactMemory): the
  // time closed, the bond, and b as the memory names it (a disc, or wall_flag | wall index).
  double closed_time = 0.0;  // time
  std::uint32_t pair_b = 0;
  std::uint8_t bonded = 0;
};

// Empties a scratch buffer that is about to be refilled with up to `n` items. One that must
// grow is released before the larger one is taken, with an eighth to spare, so that the old and
// the new buffer are never held together and a slowly growing count does not reallocate every
// step (docs/reliability.md, "Memory").
template <class T>
void clear_for(std::vector<T>& buffer, std::size_t n) {
  buffer.clear();
  if (buffer.capacity() >= n) return;
  std::vector<T>().swap(buffer);
  buffer.reserve(n + n / 8);
}

// The lower bound of R_n, -b F_c (eq. 9), in force.
inline double lower_bound(const ContactRow& row) {
  return -row.shift;
}
// R_n above its lower bound: the contact carries load (SolvedContact::active, StepStats::closed).
inline bool is_active(const ContactRow& row) {
  return row.rn > lower_bound(row);
}

}  // namespace qs
