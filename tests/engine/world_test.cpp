// World as a container: a World made from saved data equals the original, the setters change only
// what they name, and the solved contacts line up with the contact memory.
#include "qs/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenes.h"

namespace qs {
namespace {

// 150 cohesive, frictional, rolling discs in a viscous fluid falling into a box, in bonded mode.
World falling_box(int steps) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.fluid_density = 0.2;
  def.fluid_viscosity = 0.05;
  def.material.rolling_friction = 0.05;
  def.material.cohesion_force = 0.3;
  def.material.cohesion_range = 0.02;
  def.cohesion = CohesionMode::bonded;
  def.bond_time = 0.2;
  World world(def);
  test::fill_box(world, 150, 10.0, 7);
  world.set_can_bond(3, false);
  for (int s = 0; s < steps; ++s)
    world.step();
  return world;
}

TEST(World, MadeFromItsInputsAndStateItContinuesIdentically) {
  World world = falling_box(150);
  ASSERT_GT(count_bonds(world.state()), 0u);
  World copy(world.inputs(), world.state());
  const Model& a = world.model();
  const Model& b = copy.model();
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.gravity_scale, b.gravity_scale);
  EXPECT_EQ(a.drag, b.drag);
  EXPECT_EQ(a.rotational_drag, b.rotational_drag);
  EXPECT_EQ(a.can_bond, b.can_bond);
  EXPECT_EQ(copy.solved_contact_count(), 0u);  // no step solved in it yet
  for (int s = 0; s < 50; ++s) {
    world.step();
    copy.step();
  }
  EXPECT_EQ(hash_state(world.state()), hash_state(copy.state()));
}

TEST(World, SettersChangeWhatTheyNameAndNothingElse) {
  const World before = falling_box(20);
  World world = before;
  world.set_motion(0, Motion::prescribed);
  world.set_can_bond(1, false);
  world.set_fluid_viscosity(0.1);
  const Model& m = world.model();
  EXPECT_EQ(m.motion[0], Motion::prescribed);
  EXPECT_EQ(m.motion[1], Motion::dynamic);
  EXPECT_EQ(m.can_bond[1], 0);
  EXPECT_EQ(m.can_bond[2], 1);
  EXPECT_EQ(m.def.fluid_viscosity, 0.1);
  const double r = m.radius[5];
  EXPECT_NEAR(m.drag[5], 6.0 * std::numbers::pi * 0.1 * r, 1e-14);
  EXPECT_NEAR(m.rotational_drag[5], 8.0 * std::numbers::pi * 0.1 * r * r * r, 1e-14);
  EXPECT_EQ(m.mass, before.model().mass);
  EXPECT_EQ(m.gravity_scale, before.model().gravity_scale);
  EXPECT_TRUE(world.state() == before.state());
  // The drag as add_disc makes it in that fluid.
  WorldDef def = before.model().def;
  def.fluid_viscosity = 0.1;
  World fresh(def);
  DiscDef d;
  d.radius = r;
  fresh.add_disc(d);
  EXPECT_EQ(fresh.model().drag[0], m.drag[5]);
  EXPECT_EQ(fresh.model().rotational_drag[0], m.rotational_drag[5]);
}

TEST(World, SolvedContactsLineUpWithTheMemory) {
  const World world = falling_box(600);
  const State& state = world.state();
  ASSERT_EQ(world.solved_contact_count(), state.contacts.size());
  ASSERT_GT(state.contacts.size(), 100u);
  int active = 0;
  for (std::size_t k = 0; k < world.solved_contact_count(); ++k) {
    const ContactMemory& c = state.contacts[k];
    const SolvedContact s = world.solved_contact(k);
    active += s.active ? 1 : 0;
    EXPECT_NEAR(std::hypot(s.normal.x, s.normal.y), 1.0, 1e-12);
    const double rb = c.with_wall() ? 0.0 : world.model().radius[c.b];
    EXPECT_EQ(s.reach, world.model().radius[c.a] + s.gap + rb);
    // Every contact that carries load was closed in the step.
    if (s.active) {
      EXPECT_TRUE(is_closed(c));
    }
  }
  EXPECT_EQ(active, world.last_stats().closed);
  World removed = world;
  const int first[] = {0};
  removed.remove_discs(first);
  EXPECT_EQ(removed.solved_contact_count(), 0u);
}

}  // namespace
}  // namespace qs
