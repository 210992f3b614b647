// Whole-state diagnostics (qs/diagnostics.h).
#include "qs/diagnostics.h"

#include "broad_phase.h"

namespace qs {

std::size_t count_bonds(const State& state) {
  std::size_t bonds = 0;
  for (const ContactMemory& c : state.contacts)
    bonds += c.bonded ? 1 : 0;
  return bonds;
}

double kinetic_energy(const Model& model, const State& state) {
  double e = 0.0;
  for (std::size_t i = 0; i < model.disc_count(); ++i) {
    if (model.motion[i] != Motion::dynamic) continue;
    e += 0.5 * model.mass[i] * dot(state.velocity[i], state.velocity[i]) +
         0.5 * model.inertia[i] * state.angular_velocity[i] * state.angular_velocity[i];
  }
  return e;
}

Overlap deepest_overlap(const Model& model, const State& state, double floor) {
  std::vector<CandidatePair> pairs;
  CellList cells;
  find_candidates(model, state.position, 0.0, cells, pairs);
  Overlap worst;
  worst.depth = floor;
  for (const CandidatePair& p : pairs) {
    Vec2 n;
    const double depth = -contact_gap(model, state.position, p.a, p.b, &n);
    if (depth > worst.depth) worst = {depth, true, p.a, p.b};
  }
  return worst;
}

double max_overlap(const Model& model, const State& state) {
  return deepest_overlap(model, state).depth;
}

}  // namespace qs
