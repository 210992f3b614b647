// The saved fields of the engine's types, each listed once, in the order that hash_state
// (src/engine/hash.cpp) and the checkpoint format (src/io/checkpoint.cpp) write them; the
// checkpoint's decoder and its consistency checks, and World::remove_discs, follow the same
// lists. A field added to State or ContactMemory goes here, and then into all of them
// (tests/io/checkpoint_test.cpp fails when one of these types grows without it).
//
// Each function calls f(name, field) for every field in order; S may be const or not.
#pragma once

#include <concepts>
#include <type_traits>

#include "qs/types.h"

namespace qs {

// The per-disc arrays of the State, (discs x 1) each.
template <class S, class F>
requires std::same_as<std::remove_const_t<S>, State>
void for_each_disc_array(S& state, F&& f) {
  f("position", state.position);
  f("angle", state.angle);
  f("velocity", state.velocity);
  f("angular_velocity", state.angular_velocity);
  f("force", state.force);
  f("torque", state.torque);
}

template <class S, class F>
requires std::same_as<std::remove_const_t<S>, State>
void for_each_field(S& state, F&& f) {
  f("time", state.time);
  f("step", state.step);
  for_each_disc_array(state, f);
  f("contacts", state.contacts);
  f("rng", state.rng);
}

template <class C, class F>
requires std::same_as<std::remove_const_t<C>, ContactMemory>
void for_each_field(C& contact, F&& f) {
  f("a", contact.a);
  f("b", contact.b);
  f("normal_force", contact.normal_force);
  f("tangential_force", contact.tangential_force);
  f("rolling_torque", contact.rolling_torque);
  f("closed_time", contact.closed_time);
  f("bonded", contact.bonded);
}

}  // namespace qs
