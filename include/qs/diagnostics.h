// Free functions over the engine's types (qs/types.h): whole-state diagnostics and the queries
// that every layer asks of a contact, defined once here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "qs/types.h"

namespace qs {

// Closed in the last step: its normal force ended above its lower bound or its gap was predicted
// to shut by the end of the step (the bond rule of docs/theory.md section 3.2 counts such a step
// towards tau_bond). A wider set than SolvedContact::active.
inline bool is_closed(const ContactMemory& contact) {
  return contact.closed_time > 0.0;
}

// Number of bonded contacts in the state.
std::size_t count_bonds(const State& state);

double kinetic_energy(const Model& model, const State& state);

// A 64-bit hash of every field that defines the state (FNV-1a over the fields of qs/fields.h,
// field by field, so that padding never enters).
std::uint64_t hash_state(const State& state);

// Gap between disc a and disc b, or wall w when b has ContactMemory::wall_flag, honouring the
// periodic boundary. Also gives the unit normal from a towards b.
double contact_gap(const Model& model, std::span<const Vec2> position, std::uint32_t a,
                   std::uint32_t b, Vec2* normal);

// The deepest overlap deeper than `floor` between two discs or a disc and a wall, found by the
// broad phase on the current positions.
struct Overlap {
  double depth = 0.0;   // -gap (length); `floor` when no pair overlaps more
  bool found = false;   // a pair overlaps by more than `floor`
  std::uint32_t a = 0;  // the first such pair of greatest depth, in (a, b) order; b is a
  std::uint32_t b = 0;  // disc or ContactMemory::wall_flag | w
};
Overlap deepest_overlap(const Model& model, const State& state, double floor = 0.0);

// Largest overlap (-gap, length; 0 when none): deepest_overlap(model, state).depth.
double max_overlap(const Model& model, const State& state);

}  // namespace qs
