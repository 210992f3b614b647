// The check stage (src/engine/check.cpp): each numerical fault is reported in the step that makes
// it, naming the disc, and nothing is reported on the near side of each threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "qs/world.h"
#include "scenes.h"

namespace qs {
namespace {

DiscDef disc_at(Vec2 position) {
  DiscDef d;
  d.position = position;
  d.radius = 0.5;
  return d;
}

// One disc of radius 0.5 at rest on a floor (gap 0), dt = 0.01.
World disc_on_floor(double relaxation, int sweeps) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.relaxation = relaxation;
  def.solver.min_sweeps = sweeps;
  def.solver.max_sweeps = sweeps;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  world.add_disc(disc_at({0.0, 0.5}));
  return world;
}

TEST(Check, ANonFiniteVelocityIsCaughtInTheStepNamingTheDisc) {
  WorldDef def;
  World world(def);
  test::fill_box(world, 20, 8.0, 3);
  for (int s = 0; s < 5; ++s) {
    world.step();
    ASSERT_EQ(world.last_stats().fault, StepFault::none) << s;
  }
  world.mutable_state().velocity[7].y = std::numeric_limits<double>::quiet_NaN();
  world.step();
  EXPECT_EQ(world.last_stats().fault, StepFault::non_finite);
  EXPECT_EQ(world.last_stats().fault_disc, 7u);
}

// Two discs of radius 0.5 whose centres are `distance` apart, at rest, no gravity.
StepStats overlapping_pair(double distance) {
  WorldDef def;
  def.gravity = {0.0, 0.0};
  World world(def);
  world.add_disc(disc_at({0.0, 0.0}));
  world.add_disc(disc_at({distance, 0.0}));
  world.step();
  return world.last_stats();
}

TEST(Check, AnOverlapBeyondHalfTheSmallerRadiusIsARunaway) {
  // Overlap 0.26 > 0.25 (half of 0.5): caught, naming both discs; 0.24 is not.
  const StepStats deep = overlapping_pair(1.0 - 0.26);
  EXPECT_EQ(deep.fault, StepFault::overlap);
  EXPECT_EQ(deep.fault_disc, 0u);
  EXPECT_EQ(deep.fault_other, 1u);
  EXPECT_NEAR(deep.fault_value, 0.26, 1e-12);
  EXPECT_EQ(overlapping_pair(1.0 - 0.24).fault, StepFault::none);
}

TEST(Check, AnUndrivenStepThatGainsEnergyIsCaught) {
  // Over-relaxed by 1.99 with a single sweep, the floor throws the resting disc up at
  // 0.99 g dt: kinetic energy from nothing, 1/2 m (0.99 g dt)^2 = 3.8e-5, ten times the floor
  // 1e-5 m g r = 3.9e-6. Solved plainly, the disc stays at rest.
  World bounced = disc_on_floor(1.99, 1);
  bounced.step();
  EXPECT_EQ(bounced.last_stats().fault, StepFault::energy_growth);
  EXPECT_EQ(bounced.last_stats().fault_disc, 0u);
  const double m = bounced.model().mass[0];
  EXPECT_NEAR(bounced.last_stats().fault_value, 0.5 * m * std::pow(0.99 * 0.01, 2), 1e-12);
  World plain = disc_on_floor(1.0, 20);
  for (int s = 0; s < 100; ++s) {
    plain.step();
    ASSERT_EQ(plain.last_stats().fault, StepFault::none) << s;
  }
  // A driven world is not held to the bound: a force on the disc turns the energy check off.
  World driven = disc_on_floor(1.99, 1);
  driven.mutable_state().force[0] = {1e-9, 0.0};
  driven.step();
  EXPECT_EQ(driven.last_stats().fault, StepFault::none);
}

TEST(Check, SettlingAndCohesivePilesRunWithoutAFault) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.material.cohesion_force = 0.3;
  def.material.cohesion_range = 0.02;
  World world(def);
  test::fill_box(world, 150, 10.0, 7);
  for (int s = 0; s < 1500; ++s) {
    world.step();
    ASSERT_EQ(world.last_stats().fault, StepFault::none) << "step " << s;
  }
}

}  // namespace
}  // namespace qs
