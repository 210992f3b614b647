// The work of each force over a step (docs/theory.md section 2.1, eqs. 7a-7c) against closed-form
// answers: a block sliding a distance d loses mu N d to friction, a disc rolling against mu_r
// loses mu_r r_red N theta (= mu_r N d on a wall), pulling a bond apart costs F_c d_c, and a
// perfectly inelastic collision takes (1/2) m_red v^2; and the terms add up to the kinetic energy
// change of every step, in a scene with everything at once.
#include <gtest/gtest.h>

#include <cmath>

#include "qs/diagnostics.h"
#include "scenes.h"

namespace qs {
namespace {

WorldDef converged(double dt) {
  WorldDef def;
  def.solver.dt = dt;
  def.solver.tolerance = 1e-12;
  def.solver.min_sweeps = 1;
  def.solver.max_sweeps = 1000;
  return def;
}

DiscDef disc(Vec2 position, double radius, Vec2 velocity = {}, double spin = 0.0) {
  DiscDef d;
  d.position = position;
  d.radius = radius;
  d.velocity = velocity;
  d.angular_velocity = spin;
  return d;
}

// Steps until the disc is at rest (or `max_steps`), summing the work of every step.
StepWork run_to_rest(World& world, int max_steps) {
  StepWork sum;
  for (int s = 0; s < max_steps; ++s) {
    world.step();
    const StepWork& w = world.last_stats().work;
    sum.external += w.external;
    sum.drag += w.drag;
    sum.cohesion += w.cohesion;
    sum.normal += w.normal;
    sum.tangential += w.tangential;
    sum.rolling += w.rolling;
    sum.prescribed += w.prescribed;
    if (length(world.state().velocity[0]) == 0.0 && s > 0) break;
  }
  return sum;
}

// A disc launched along a floor with its spin locked by a large rolling friction slides as a
// block: friction mu m g acts over the distance d it slides, and takes all its kinetic energy.
TEST(Work, SlidingBlockLosesMuNd) {
  const double mu = 0.3, v0 = 2.0, dt = 1e-4;
  WorldDef def = converged(dt);
  def.material.friction = mu;
  def.material.rolling_friction = 10.0;  // threshold 10 r N: the spin never starts
  World world(def);
  world.add_wall(test::floor_at(0.0));
  world.add_disc(disc({0.0, 0.5}, 0.5, {v0, 0.0}));
  const double m = world.model().mass[0];
  const StepWork w = run_to_rest(world, 100000);
  const double d = world.state().position[0].x;
  // Stopping distance v0^2 / (2 mu g), to O(dt) for implicit Euler.
  EXPECT_NEAR(d / (v0 * v0 / (2.0 * mu)), 1.0, 1e-3);
  // mu N d: the mid-step velocities differ from the positions' v+ by one step's deceleration.
  EXPECT_NEAR(-w.tangential / (mu * m * d), 1.0, 2.0 * mu * dt / v0 + 1e-9);
  EXPECT_NEAR(-w.tangential / (0.5 * m * v0 * v0), 1.0, 1e-9);
  EXPECT_LT(std::abs(w.rolling), 1e-12 * m * v0 * v0);  // no spin, no rolling work
  EXPECT_NEAR(w.normal, 0.0, 1e-12);
  // Without the spin lock the disc slips only until it rolls at (2/3) v0 (angular momentum about
  // the contact point is kept), so friction takes 1/2 m v0^2 - 3/4 m (2 v0 / 3)^2 = m v0^2 / 6.
  def.material.rolling_friction = 0.0;
  World free(def);
  free.add_wall(test::floor_at(0.0));
  free.add_disc(disc({0.0, 0.5}, 0.5, {v0, 0.0}));
  double friction = 0.0;
  for (int s = 0; s < 30000; ++s) {  // the slip lasts v0 / (3 mu g) = 2.2 time units
    free.step();
    friction += free.last_stats().work.tangential;
  }
  EXPECT_NEAR(free.state().velocity[0].x / (2.0 / 3.0 * v0), 1.0, 1e-9);
  EXPECT_NEAR(-friction / (m * v0 * v0 / 6.0), 1.0, 1e-9);
}

// A disc rolling without slip on a floor against rolling friction mu_r: the torque mu_r r N
// (r_red = r on a wall) acts through the angle d / r it rolls, so the rolling row takes
// mu_r N d, all of the kinetic energy (3/4) m v0^2, and friction takes nothing.
TEST(Work, RollingDiscLosesMuRNd) {
  const double mu_r = 0.05, v0 = 1.0, r = 0.5, dt = 2e-4;  // 30 time units to rest
  WorldDef def = converged(dt);
  def.material.friction = 1.0;  // no slip
  def.material.rolling_friction = mu_r;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  world.add_disc(disc({0.0, r}, r, {v0, 0.0}, -v0 / r));
  const double m = world.model().mass[0];
  const StepWork w = run_to_rest(world, 200000);
  const double d = world.state().position[0].x;
  // Deceleration (2/3) mu_r g: stopping distance 3 v0^2 / (4 mu_r g).
  EXPECT_NEAR(d / (0.75 * v0 * v0 / mu_r), 1.0, 1e-3);
  EXPECT_NEAR(-w.rolling / (mu_r * m * d), 1.0, 1e-3);
  EXPECT_NEAR(-w.rolling / (0.75 * m * v0 * v0), 1.0, 1e-9);
  EXPECT_LT(std::abs(w.tangential), 1e-9 * m * v0 * v0);
}

// A disc bonded to a wall, pulled off by F = 1.5 F_c without gravity: the cohesive rows take
// F_c times the distance the disc moves while in range, F_c d_c up to the overshoot of the step
// that leaves the range (at most F_c v dt).
TEST(Work, PullOffCostsFcDc) {
  const double fc = 1.0, dc = 0.01, dt = 1e-4;
  WorldDef def = converged(dt);
  def.gravity = {0.0, 0.0};
  def.material.cohesion_force = fc;
  def.material.cohesion_range = dc;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  world.add_disc(disc({0.0, 0.5}, 0.5));
  world.mutable_state().force[0] = {0.0, 1.5 * fc};
  StepWork sum;
  double speed = 0.0;
  for (int s = 0; s < 100000; ++s) {
    world.step();
    sum.cohesion += world.last_stats().work.cohesion;
    sum.external += world.last_stats().work.external;
    speed = world.state().velocity[0].y;
    if (world.state().position[0].y - 0.5 > 2.0 * dc) break;
  }
  EXPECT_NEAR(-sum.cohesion / (fc * dc), 1.0, fc * speed * dt / (fc * dc));
  // Kinetic energy = the pull's work minus the barrier.
  EXPECT_NEAR(kinetic_energy(world.model(), world.state()), sum.external + sum.cohesion,
              1e-12 * sum.external);
  // A pull below F_c does no cohesive work: the bond holds the disc where it is.
  World weak(def);
  weak.add_wall(test::floor_at(0.0));
  weak.add_disc(disc({0.0, 0.5}, 0.5));
  weak.mutable_state().force[0] = {0.0, 0.99 * fc};
  double weak_cohesion = 0.0;
  for (int s = 0; s < 2000; ++s) {
    weak.step();
    weak_cohesion += weak.last_stats().work.cohesion;
  }
  EXPECT_EQ(weak_cohesion, 0.0);
}

// Head-on collision of unequal discs: perfectly inelastic, the normal rows take the kinetic
// energy of the relative motion, (1/2) m_red v^2, to round-off.
TEST(Work, InelasticCollisionTakesHalfReducedMassVSquared) {
  WorldDef def = converged(1e-3);
  def.gravity = {0.0, 0.0};
  World world(def);
  world.add_disc(disc({0.0, 0.0}, 0.5, {1.0, 0.0}));
  DiscDef heavy = disc({1.3, 0.0}, 0.7, {-0.5, 0.0});
  heavy.density = 2.0;
  world.add_disc(heavy);
  const double ma = world.model().mass[0], mb = world.model().mass[1];
  const double m_red = ma * mb / (ma + mb), v = 1.5;
  double normal = 0.0;
  for (int s = 0; s < 400; ++s) {
    world.step();
    normal += world.last_stats().work.normal;
  }
  EXPECT_NEAR(-normal / (0.5 * m_red * v * v), 1.0, 1e-12);
}

// Everything at once: gravity, cohesion, friction, rolling friction, Stokes drag, a prescribed
// disc and an external torque; every step's terms add up to its kinetic energy change.
TEST(Work, TermsAddUpToTheKineticEnergyChangeEveryStep) {
  WorldDef def;
  def.solver.dt = 2e-3;
  def.solver.tolerance = 1e-4;  // not converged tightly: the balance holds regardless
  def.material.friction = 0.4;
  def.material.rolling_friction = 0.2;
  def.material.cohesion_force = 5.0;
  def.material.cohesion_range = 0.02;
  def.fluid_viscosity = 0.05;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  Rng rng(7);
  for (int i = 0; i < 40; ++i) {
    const double x = 1.02 * (i % 8), y = 0.5 + 1.02 * (i / 8) + 0.01 * rng.uniform();
    world.add_disc(disc({x, y}, 0.4 + 0.1 * rng.uniform()));
  }
  DiscDef piston = disc({-1.2, 0.6}, 0.6, {0.3, 0.0});  // pushing the pile sideways
  piston.motion = Motion::prescribed;
  world.add_disc(piston);
  world.mutable_state().torque[3] = 2.0;
  double worst = 0.0;
  StepWork sum;
  for (int s = 0; s < 1500; ++s) {
    world.step();
    const StepWork& w = world.last_stats().work;
    const double change = world.last_stats().kinetic_energy - w.kinetic_before;
    const double scale = std::abs(w.external) + std::abs(w.drag) + std::abs(w.cohesion) +
                         std::abs(w.normal) + std::abs(w.tangential) + std::abs(w.rolling) +
                         std::abs(w.prescribed) + w.kinetic_before;
    worst = std::max(worst, std::abs(change - w.total()) / scale);
    sum.drag += w.drag;
    sum.cohesion += w.cohesion;
    sum.tangential += w.tangential;
    sum.rolling += w.rolling;
    sum.prescribed += w.prescribed;
  }
  EXPECT_LT(worst, 1e-10);
  // Every term took part.
  EXPECT_LT(sum.drag, 0.0);
  EXPECT_NE(sum.cohesion, 0.0);
  EXPECT_LT(sum.tangential, 0.0);
  EXPECT_LT(sum.rolling, 0.0);
  EXPECT_GT(sum.prescribed, 0.0);
}

}  // namespace
}  // namespace qs
