// Stage: contact memory and bonds (docs/theory.md section 3.2). Each row's solved forces go into
// its pair's memory for the next warm start. A contact is closed in this step when it carries
// load or its end-of-step gap, predicted in the frozen frame, shuts; closed for tau_bond without a
// break, a pair that may bond does (in CohesionMode::bonded), and a bond breaks when the
// predicted gap opens beyond d_c.
#include "stages.h"

namespace qs::detail {

void update_contact_memory(const Model& model, State& state, StepScratch& scratch,
                           StepStats& stats) {
  const WorldDef& def = model.def;
  const double dt = def.solver.dt;
  const bool bonded_mode = def.cohesion == CohesionMode::bonded;
  clear_for(state.contacts, scratch.rows.size());
  for (const ContactRow& row : scratch.rows) {
    ContactMemory mem;
    mem.a = row.a;
    mem.b = row.pair_b;
    mem.normal_force = row.rn;
    mem.tangential_force = row.rt;
    mem.rolling_torque = row.m;
    mem.bonded = row.bonded;
    const BodyVelocity& va = scratch.velocity[row.a];
    const BodyVelocity& vb = scratch.velocity[row.b];
    const double gap_end = row.gap + dt * dot(vb.v - va.v, row.n);
    const bool closed = is_active(row) || gap_end <= 0.0;
    mem.closed_time = closed ? row.closed_time + dt : 0.0;
    if (bonded_mode) {
      if (mem.bonded && gap_end > def.material.cohesion_range) {
        mem.bonded = 0;
        mem.closed_time = 0.0;
        ++stats.bonds_broken;
      }
      if (!mem.bonded && can_bond(model, mem.a, mem.b) && closed &&
          mem.closed_time >= def.bond_time) {
        mem.bonded = 1;
        ++stats.bonds_formed;
      }
    }
    state.contacts.push_back(mem);
  }
}

}  // namespace qs::detail
