// The stages of World::step (docs/theory.md section 2), one file each, in the order they run:
//   contact_rows.cpp   candidate pairs (eq. 15), then one row per pair with the memory carried over
//   free_velocity.cpp  free velocities (eq. 5)
//   solve.cpp          warm start and sweeps with the kernel of the settings (eqs. 8-14)
//   work.cpp           the work of every force over the step (eqs. 7a-7c)
//   bonds.cpp          contact memory from the solved rows and the bond life cycle (section 3.2)
//   integrate.cpp      positions from the new velocities (eq. 7), time, kinetic energy
//   check.cpp          numerical faults (non-finite values, runaway overlaps, energy growth)
// Each reads the Model, the State and the scratch the stages before it left.
#pragma once

#include <cstdint>
#include <vector>

#include "broad_phase.h"
#include "contact_row.h"
#include "qs/types.h"

namespace qs::detail {

// The candidate pairs of eq. (15) found with a cutoff widened by a margin (a Verlet list), kept
// while no pair outside it can have come within the step's cutoff (contact_rows.cpp).
struct PairList {
  double cutoff = -1.0;             // the widened cutoff it was found with; < 0: none
  std::vector<Vec2> position;       // the discs' positions then
  std::vector<double> radius;       // their radii
  std::vector<WallDef> walls;       // the walls
  double width = 0.0, x_min = 0.0;  // the periodic box
  std::uint64_t builds = 0;         // searches made (for tests)
};

// Per-step buffers of a World (their contents never carry over into a result: the pair list
// only saves searches, every step keeps exactly the pairs within its own cutoff); kept to reuse
// their memory.
struct StepScratch {
  std::vector<CandidatePair> candidates;  // sorted by (a, b): the pair list's, a superset
  double cutoff = 0.0;                    // this step's cutoff of eq. (15)
  PairList pair_list;
  CellList cells;
  std::vector<ContactRow> rows;        // one per candidate within the cutoff, of finite total mass
  std::vector<BodyVelocity> velocity;  // (discs + 1): the last slot is the walls' static one
  std::vector<std::uint32_t> order;    // the reference kernel's visiting order
};

// Whether a pair may carry a bond: both its discs may (a wall always may).
inline bool can_bond(const Model& model, std::uint32_t a, std::uint32_t b) {
  return model.can_bond[a] && ((b & ContactMemory::wall_flag) != 0 || model.can_bond[b]);
}

void find_candidate_pairs(const Model& model, const State& state, StepScratch& scratch);
// Takes state.contacts into the rows (it is empty until update_contact_memory).
void build_contact_rows(const Model& model, State& state, StepScratch& scratch, StepStats& stats);
void compute_free_velocities(const Model& model, const State& state, StepScratch& scratch);
// Draws the sweep orders from state.rng.
void solve_contacts(const Model& model, State& state, StepScratch& scratch, StepStats& stats);
// Needs the State's velocities from the start of the step and the solved velocities.
void account_work(const Model& model, const State& state, const StepScratch& scratch,
                  StepStats& stats);
// Writes the new memory, one entry a row, into state.contacts.
void update_contact_memory(const Model& model, State& state, StepScratch& scratch,
                           StepStats& stats);
void integrate(const Model& model, State& state, const StepScratch& scratch, StepStats& stats);
// Reads only; `kinetic_before` is the kinetic energy at the start of the step.
void check_step(const Model& model, const State& state, const StepScratch& scratch,
                double kinetic_before, StepStats& stats);

}  // namespace qs::detail
