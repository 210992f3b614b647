// Many-contact behaviour: static balance of a pile, energy decay, solver convergence and
// bit-reproducibility.
#include <gtest/gtest.h>

#include <cmath>

#include "scenes.h"

namespace qs {
namespace {

// Periodic in x, so that no frictional side wall shares the load: then statics fixes the floor
// force at the weight, whatever frictional history the pile has.
TEST(Pile, FloorCarriesTheWeightAndOverlapStaysSmall) {
  const World world = test::settled_periodic_pile(SolverSettings{});
  const double weight = test::total_weight(world);
  const auto loads = world.wall_loads();
  EXPECT_NEAR(-loads[0].force.y / weight, 1.0, 1e-3);
  EXPECT_NEAR(loads[0].force.x / weight, 0.0, 1e-3);  // no net shear on the floor
  EXPECT_LT(world.last_stats().kinetic_energy, 1e-6 * weight);
  // Documented overlap tolerance: 1 % of the mean radius (docs/theory.md section 6).
  EXPECT_LT(max_overlap(world.model(), world.state()), 0.01 * 0.5);
}

TEST(Pile, KineticEnergyNeverRisesWithoutDriving) {
  WorldDef def;
  def.gravity = {0.0, 0.0};
  def.solver.dt = 0.005;
  def.solver.tolerance = 1e-6;
  def.material.friction = 0.3;
  def.material.rolling_friction = 0.05;
  World world(def);
  test::fill_box(world, 150, 15.0, 8);
  world.add_wall({WallShape::half_plane, {0.0, 16.0}, {0.0, -1.0}, {}});
  Rng rng(9);
  for (std::size_t i = 0; i < world.model().disc_count(); ++i) {
    world.mutable_state().velocity[i] = {rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)};
    world.mutable_state().angular_velocity[i] = rng.uniform(-3.0, 3.0);
  }
  double previous = kinetic_energy(world.model(), world.state());
  const double initial = previous;
  for (int s = 0; s < 600; ++s) {
    world.step();
    const double e = world.last_stats().kinetic_energy;
    ASSERT_LE(e, previous * (1.0 + 1e-9)) << "step " << s;
    previous = e;
  }
  EXPECT_LT(previous, 0.5 * initial);  // collisions dissipate
}

TEST(Solver, ReachesToleranceOnAThousandDiscPileAndReportsSweeps) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.tolerance = 1e-4;
  def.solver.min_sweeps = 1;
  World world(def);
  test::fill_box(world, 1000, 40.0, 2);
  int capped = 0;
  for (int s = 0; s < 1500; ++s) {
    world.step();
    capped += world.last_stats().hit_cap ? 1 : 0;
  }
  const StepStats& st = world.last_stats();
  EXPECT_EQ(capped, 0);
  EXPECT_FALSE(st.hit_cap);
  EXPECT_LE(st.residual, 1e-4);
  EXPECT_GE(st.sweeps, 1);
  EXPECT_LT(st.sweeps, def.solver.max_sweeps);
  EXPECT_GT(st.closed, 1000);  // a pile: more than one closed contact per disc
}

std::uint64_t hash_after(int steps, std::uint64_t seed) {
  WorldDef def;
  def.solver.dt = 0.01;
  def.solver.seed = seed;
  def.material.rolling_friction = 0.1;
  def.material.cohesion_force = 0.5;
  def.material.cohesion_range = 0.01;
  World world(def);
  test::fill_box(world, 120, 8.0, 4);
  for (int s = 0; s < steps; ++s)
    world.step();
  return hash_state(world.state());
}

TEST(Determinism, SameInputsAndSeedGiveTheSameStateHash) {
  const std::uint64_t h = hash_after(300, 1);
  EXPECT_EQ(h, hash_after(300, 1));
  EXPECT_NE(h, hash_after(300, 2));  // the sweep order matters at the bit level
}

TEST(Determinism, CopiedWorldContinuesIdentically) {
  WorldDef def;
  def.solver.dt = 0.01;
  World a(def);
  test::fill_box(a, 100, 8.0, 3);
  for (int s = 0; s < 100; ++s)
    a.step();
  World b = a;
  for (int s = 0; s < 100; ++s) {
    a.step();
    b.step();
  }
  EXPECT_EQ(hash_state(a.state()), hash_state(b.state()));
}

}  // namespace
}  // namespace qs
