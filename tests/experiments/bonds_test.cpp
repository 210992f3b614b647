// The bond life cycle of the living-quicksand model (docs/theory.md eq. 12, docs/experiments.md
// section 1) on two and three discs: a bond holds any tension up to F_c, breaks for good once the
// gap passes d_c, comes back only after tau_bond of continuous closure, "restore cohesion" bonds
// exactly the closed contacts, and contacts of a disc with can_bond = false never bond.
#include <gtest/gtest.h>

#include <cmath>

#include "qs/world.h"

namespace qs {
namespace {

constexpr double kFc = 1.0;    // F_c (force)
constexpr double kDc = 0.005;  // d_c (length)
constexpr double kDt = 1e-3;   // time step (time)
constexpr double kRadius = 0.5;

WorldDef bonded_world_def(double bond_time = 1e300) {
  WorldDef def;
  def.gravity = {0.0, 0.0};
  def.material.friction = 0.3;
  def.material.rolling_friction = 0.1;
  def.material.cohesion_force = kFc;
  def.material.cohesion_range = kDc;
  def.cohesion = CohesionMode::bonded;
  def.bond_time = bond_time;
  def.solver.dt = kDt;
  def.solver.tolerance = 1e-12;
  def.solver.min_sweeps = 1;
  def.solver.max_sweeps = 2000;
  return def;
}

DiscDef disc(double x, double y, double radius = kRadius) {
  DiscDef d;
  d.position = {x, y};
  d.radius = radius;
  return d;
}

const ContactMemory* find_contact(const World& world, std::uint32_t a, std::uint32_t b) {
  for (const ContactMemory& c : world.state().contacts) {
    if (c.a == a && c.b == b) return &c;
  }
  return nullptr;
}

bool is_bonded(const World& world, std::uint32_t a, std::uint32_t b) {
  const ContactMemory* c = find_contact(world, a, b);
  return c != nullptr && c->bonded != 0;
}

double gap(const World& world, std::uint32_t a, std::uint32_t b) {
  Vec2 n;
  return contact_gap(world.model(), world.state().position, a, b, &n);
}

// Two touching discs on the x axis, bonded by a restore after one step at rest.
World bonded_pair(double bond_time = 1e300, bool second_can_bond = true) {
  World world(bonded_world_def(bond_time));
  world.add_disc(disc(0.0, 0.0, kRadius));
  DiscDef b = disc(2.0 * kRadius, 0.0, kRadius);
  b.can_bond = second_can_bond;
  world.add_disc(b);
  world.step();
  world.bond_closed_contacts();
  return world;
}

// Pulls the discs apart with +-f along x for `steps` steps; returns the bonds broken.
int pull_apart(World& world, double f, int steps) {
  int broken = 0;
  for (int s = 0; s < steps; ++s) {
    world.mutable_state().force[0] = {-f, 0.0};
    world.mutable_state().force[1] = {f, 0.0};
    world.step();
    broken += world.last_stats().bonds_broken;
  }
  return broken;
}

TEST(Bonds, HoldAnyTensionUpToTheCohesiveForce) {
  for (double fraction : {0.1, 0.5, 0.9, 0.999}) {
    World world = bonded_pair();
    ASSERT_TRUE(is_bonded(world, 0, 1));
    EXPECT_EQ(pull_apart(world, fraction * kFc, 2000), 0) << fraction;
    EXPECT_TRUE(is_bonded(world, 0, 1)) << fraction;
    EXPECT_LT(std::abs(gap(world, 0, 1)), 1e-9) << fraction;
    // The contact carries the tension: R_n = -f.
    EXPECT_NEAR(find_contact(world, 0, 1)->normal_force, -fraction * kFc, 1e-9) << fraction;
  }
}

TEST(Bonds, BreakOnceTheGapPassesTheRange) {
  World world = bonded_pair();
  int broken = 0;
  double gap_before_break = 0.0;
  for (int s = 0; s < 5000 && broken == 0; ++s) {
    gap_before_break = gap(world, 0, 1);
    broken += pull_apart(world, 1.05 * kFc, 1);
  }
  ASSERT_EQ(broken, 1);
  EXPECT_FALSE(is_bonded(world, 0, 1));
  // It held until the gap reached d_c and broke in the step that crossed it.
  EXPECT_LE(gap_before_break, kDc);
  EXPECT_GT(gap(world, 0, 1), kDc * (1.0 - 1e-9));
  // Open and unbonded, the pair now separates without counting another break.
  EXPECT_EQ(pull_apart(world, 1.05 * kFc, 200), 0);
  EXPECT_GT(gap(world, 0, 1), 2.0 * kDc);
}

// Breaks the bond of a fresh pair, then pushes the discs back into contact and holds them there
// for `hold` steps; returns the bonds formed while holding.
int break_then_hold_closed(World& world, int hold) {
  int broken = 0;
  for (int s = 0; s < 5000 && broken == 0; ++s)
    broken += pull_apart(world, 1.05 * kFc, 1);
  EXPECT_EQ(broken, 1);
  // Stop the separation and push back together with a small load.
  State& st = world.mutable_state();
  st.velocity[0] = {0.0, 0.0};
  st.velocity[1] = {0.0, 0.0};
  int formed = 0;
  for (int s = 0; s < hold; ++s) {
    world.mutable_state().force[0] = {0.1 * kFc, 0.0};
    world.mutable_state().force[1] = {-0.1 * kFc, 0.0};
    world.step();
    formed += world.last_stats().bonds_formed;
  }
  return formed;
}

TEST(Bonds, NeverComeBackWithInfiniteBondTime) {
  World world = bonded_pair();
  EXPECT_EQ(break_then_hold_closed(world, 20000), 0);
  EXPECT_LT(std::abs(gap(world, 0, 1)), 1e-9);  // closed again...
  EXPECT_FALSE(is_bonded(world, 0, 1));         // ...but cohesionless
  // A tension of 0.1 F_c now separates the pair freely.
  pull_apart(world, 0.1 * kFc, 500);
  EXPECT_GT(gap(world, 0, 1), kDc);
}

TEST(Bonds, ComeBackAfterTheBondTimeWhenHeldClosed) {
  const double bond_time = 0.5;
  World world = bonded_pair(bond_time);
  // Not yet: the contact closes within the first few of these steps, far short of tau_bond.
  EXPECT_EQ(break_then_hold_closed(world, 300), 0);
  EXPECT_FALSE(is_bonded(world, 0, 1));
  const ContactMemory* c = find_contact(world, 0, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_GT(c->closed_time, 0.0);
  EXPECT_LT(c->closed_time, bond_time);
  // Keep holding: it bonds once closed for tau_bond, exactly once.
  int formed = 0;
  double closed_at_bond = 0.0;
  for (int s = 0; s < 1000; ++s) {
    world.mutable_state().force[0] = {0.1 * kFc, 0.0};
    world.mutable_state().force[1] = {-0.1 * kFc, 0.0};
    world.step();
    if (world.last_stats().bonds_formed > 0)
      closed_at_bond = find_contact(world, 0, 1)->closed_time;
    formed += world.last_stats().bonds_formed;
  }
  EXPECT_EQ(formed, 1);
  EXPECT_TRUE(is_bonded(world, 0, 1));
  EXPECT_GE(closed_at_bond, bond_time - 1e-12);
  EXPECT_LT(closed_at_bond, bond_time + 2.0 * kDt);
  // The new bond holds 0.9 F_c.
  EXPECT_EQ(pull_apart(world, 0.9 * kFc, 1000), 0);
  EXPECT_TRUE(is_bonded(world, 0, 1));
}

// Three discs and a floor under gravity: A on the floor, B on top of A, C on the floor beside A
// at a gap of d_c / 2 (a candidate pair, but open). Nothing is bonded until the restore, which
// must bond exactly A-floor, B-A and C-floor.
TEST(Bonds, RestoreBondsExactlyTheClosedContacts) {
  WorldDef def = bonded_world_def();
  def.gravity = {0.0, -1.0};
  World world(def);
  const std::uint32_t floor = ContactMemory::wall_flag | 0u;
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  world.add_disc(disc(0.0, kRadius, kRadius));                        // A
  world.add_disc(disc(0.0, 3.0 * kRadius, kRadius));                  // B
  world.add_disc(disc(2.0 * kRadius + 0.5 * kDc, kRadius, kRadius));  // C
  for (int s = 0; s < 10; ++s)
    world.step();
  ASSERT_NE(find_contact(world, 0, 2), nullptr);  // A-C is a candidate
  for (const ContactMemory& c : world.state().contacts)
    EXPECT_EQ(c.bonded, 0);
  EXPECT_EQ(world.bond_closed_contacts(), 3);
  EXPECT_TRUE(is_bonded(world, 0, floor));
  EXPECT_TRUE(is_bonded(world, 0, 1));
  EXPECT_TRUE(is_bonded(world, 2, floor));
  EXPECT_FALSE(is_bonded(world, 0, 2));
  // Idempotent: a second restore makes nothing new.
  EXPECT_EQ(world.bond_closed_contacts(), 0);
  // The open pair stays open and unbonded: A and C do not attract.
  for (int s = 0; s < 500; ++s)
    world.step();
  EXPECT_NEAR(gap(world, 0, 2), 0.5 * kDc, 1e-9);
  EXPECT_FALSE(is_bonded(world, 0, 2));
}

// An intruder (can_bond = false) resting on a grain that rests on the floor, with a short bond
// time: the grain-floor contact bonds, the intruder-grain contact never does, not even on restore.
TEST(Bonds, IntruderContactsNeverBond) {
  WorldDef def = bonded_world_def(0.05);
  def.gravity = {0.0, -1.0};
  World world(def);
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  world.add_disc(disc(0.0, kRadius, kRadius));
  DiscDef intruder = disc(0.0, 2.0 * kRadius + 2.5, 2.5);
  intruder.can_bond = false;
  world.add_disc(intruder);
  int formed = 0;
  for (int s = 0; s < 1000; ++s) {
    world.step();
    formed += world.last_stats().bonds_formed;
  }
  EXPECT_EQ(formed, 1);
  EXPECT_TRUE(is_bonded(world, 0, ContactMemory::wall_flag));
  ASSERT_NE(find_contact(world, 0, 1), nullptr);
  EXPECT_GT(find_contact(world, 0, 1)->closed_time, 0.9);
  EXPECT_FALSE(is_bonded(world, 0, 1));
  EXPECT_EQ(world.bond_closed_contacts(), 0);
  EXPECT_FALSE(is_bonded(world, 0, 1));
  // The pair has no cohesion: a lift of 1.1 x the intruder's weight frees it.
  const double weight = world.model().mass[1];
  for (int s = 0; s < 500; ++s) {
    world.mutable_state().force[1] = {0.0, 1.1 * weight};
    world.step();
  }
  EXPECT_GT(gap(world, 0, 1), kDc);
}

TEST(Bonds, PairWithACannotBondDiscNeverBonds) {
  World world = bonded_pair(1e300, /*second_can_bond=*/false);
  EXPECT_FALSE(is_bonded(world, 0, 1));
  // 0.1 F_c separates it.
  pull_apart(world, 0.1 * kFc, 500);
  EXPECT_GT(gap(world, 0, 1), kDc);
}

}  // namespace
}  // namespace qs
