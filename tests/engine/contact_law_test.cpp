// Single-contact physics against closed-form results (docs/theory.md section 6), each on both
// sides of its threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenes.h"

namespace qs {
namespace {

constexpr double kTightTolerance = 1e-12;

WorldDef exact_solver(double dt) {
  WorldDef def;
  def.solver.dt = dt;
  def.solver.tolerance = kTightTolerance;
  def.solver.min_sweeps = 1;
  def.solver.max_sweeps = 1000;
  return def;
}

struct InclineResult {
  double acceleration;  // down the slope
  double slip;          // tangential slip velocity at the contact (v - omega r)
  double speed;
};

// A disc of radius 0.5 resting on a half plane inclined at angle theta, gravity 1 downwards,
// released from rest; returns its motion after time T.
InclineResult roll_down_incline(double theta, double mu, double mu_r, double T = 2.0,
                                double rolling_length = 0.0) {
  WorldDef def = exact_solver(1e-3);
  def.material.friction = mu;
  def.material.rolling_friction = mu_r;
  def.material.rolling_length = rolling_length;
  World world(def);
  const Vec2 normal{-std::sin(theta), std::cos(theta)};
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, normal, {}});
  DiscDef d;
  d.radius = 0.5;
  d.position = 0.5 * normal;
  world.add_disc(d);
  const int steps = static_cast<int>(std::lround(T / def.solver.dt));
  for (int s = 0; s < steps; ++s)
    world.step();
  const Vec2 down_slope{-std::cos(theta), -std::sin(theta)};
  const State& st = world.state();
  // Implicit Euler with a constant acceleration a gives v(T) = a T exactly.
  InclineResult r;
  r.speed = dot(st.velocity[0], down_slope);
  r.acceleration = r.speed / st.time;
  // Contact-point velocity along the slope: the contact point sits at x - r n, so its velocity
  // is v - omega r rot90(n), and rot90(n) is the down-slope direction.
  r.slip = r.speed - st.angular_velocity[0] * d.radius;
  return r;
}

TEST(Incline, RollsWithoutSlippingBelowThreeMu) {
  const double mu = 0.3;
  const double theta = std::atan(0.97 * 3.0 * mu);
  const InclineResult r = roll_down_incline(theta, mu, 0.0);
  EXPECT_NEAR(r.acceleration / (2.0 / 3.0 * std::sin(theta)), 1.0, 1e-6);
  EXPECT_NEAR(r.slip, 0.0, 1e-6);
}

TEST(Incline, SlipsAboveThreeMu) {
  const double mu = 0.3;
  const double theta = std::atan(1.03 * 3.0 * mu);
  const InclineResult r = roll_down_incline(theta, mu, 0.0);
  // Sliding: a = g (sin - mu cos); the slip grows.
  EXPECT_NEAR(r.acceleration / (std::sin(theta) - mu * std::cos(theta)), 1.0, 1e-6);
  EXPECT_GT(r.slip, 0.01 * r.speed);
}

// With r_red = r for a disc on a wall, the disc holds while tan(theta) <= mu_r.
TEST(Incline, RollingFrictionHoldsAtAndBelowThreshold) {
  const double mu = 0.5, mu_r = 0.1;
  for (double factor : {0.5, 0.98, 1.0}) {
    const InclineResult r = roll_down_incline(std::atan(factor * mu_r), mu, mu_r);
    EXPECT_LT(std::abs(r.speed), 1e-9) << "tan(theta) / mu_r = " << factor;
  }
}

TEST(Incline, RollingFrictionRollsJustAbove) {
  const double mu = 0.5, mu_r = 0.1;
  const double theta = std::atan(1.02 * mu_r);
  const InclineResult r = roll_down_incline(theta, mu, mu_r);
  // m a = m g sin - f, I a / r = f r - M, M = mu_r r N: a = (2/3) g (sin - mu_r cos).
  const double expected = 2.0 / 3.0 * (std::sin(theta) - mu_r * std::cos(theta));
  EXPECT_GT(r.speed, 0.0);
  EXPECT_NEAR(r.acceleration / expected, 1.0, 1e-5);
  EXPECT_NEAR(r.slip, 0.0, 1e-9);
}

// A rolling length l_r in place of r_red (= r on a wall) scales the threshold to
// tan(theta) <= mu_r l_r / r: here l_r = r / 2 halves it.
TEST(Incline, RollingLengthSetsTheThreshold) {
  const double mu = 0.5, mu_r = 0.2, r = 0.5, length = 0.25;
  const double tan_limit = mu_r * length / r;
  const InclineResult held = roll_down_incline(std::atan(0.98 * tan_limit), mu, mu_r, 2.0, length);
  EXPECT_LT(std::abs(held.speed), 1e-9);
  const double theta = std::atan(1.02 * tan_limit);
  const InclineResult rolls = roll_down_incline(theta, mu, mu_r, 2.0, length);
  EXPECT_NEAR(rolls.acceleration / (2.0 / 3.0 * (std::sin(theta) - tan_limit * std::cos(theta))),
              1.0, 1e-5);
  // With the default (r_red = r) the same slope holds.
  EXPECT_LT(std::abs(roll_down_incline(theta, mu, mu_r).speed), 1e-9);
}

// A disc bonded to an incline (cohesion F_c = its weight m g, bonded after the first step, mu = 0.9
// so that it never slides): with a bond moment beta the rolling threshold is
// mu_r r (R_n + (1 + beta) F_c), eq. (11b), and R_n = m g cos(theta) at rest, so the disc holds
// while
//   sin(theta) <= mu_r (cos(theta) + 1 + beta)
// and above it rolls with a = 2/3 g (sin(theta) - mu_r (cos(theta) + 1 + beta)).
InclineResult roll_bonded(double theta, double mu_r, double beta, double T = 2.0) {
  WorldDef def = exact_solver(1e-3);
  def.material.friction = 0.9;
  def.material.rolling_friction = mu_r;
  def.material.bond_moment = beta;
  def.material.cohesion_range = 0.01;
  def.cohesion = CohesionMode::all_in_range;
  World world(def);
  const Vec2 normal{-std::sin(theta), std::cos(theta)};
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, normal, {}});
  DiscDef d;
  d.radius = 0.5;
  d.position = 0.5 * normal;
  world.add_disc(d);
  world.set_cohesion_force(world.model().mass[0] * 1.0);  // g = 1
  world.step();
  EXPECT_EQ(world.bond_closed_contacts(), 1);
  world.mutable_def().cohesion = CohesionMode::bonded;
  const int steps = static_cast<int>(std::lround(T / def.solver.dt));
  for (int s = 1; s < steps; ++s)
    world.step();
  const Vec2 down_slope{-std::cos(theta), -std::sin(theta)};
  InclineResult r;
  r.speed = dot(world.state().velocity[0], down_slope);
  r.acceleration = r.speed / world.state().time;
  r.slip = r.speed - world.state().angular_velocity[0] * d.radius;
  return r;
}

// The angle where sin(theta) = mu_r (cos(theta) + k): theta = asin(mu_r k / s) + atan(mu_r),
// s = sqrt(1 + mu_r^2).
double rolling_angle(double mu_r, double k) {
  return std::asin(mu_r * k / std::sqrt(1.0 + mu_r * mu_r)) + std::atan(mu_r);
}

TEST(Incline, BondMomentRaisesTheRollingThreshold) {
  const double mu_r = 0.2, beta = 2.0;
  const double plain = rolling_angle(mu_r, 1.0);          // 22.6 degrees
  const double bonded = rolling_angle(mu_r, 1.0 + beta);  // 47.3 degrees
  const double between = 0.5 * (plain + bonded);
  // Between the two thresholds: the plain bond rolls, the bond with a moment holds.
  EXPECT_GT(roll_bonded(between, mu_r, 0.0).speed, 0.1);
  EXPECT_LT(std::abs(roll_bonded(between, mu_r, beta).speed), 1e-9);
  EXPECT_LT(std::abs(roll_bonded(0.98 * bonded, mu_r, beta).speed), 1e-9);
  // Just above it rolls, at the acceleration the threshold leaves, without slipping: the first
  // step (cohesive, not yet bonded) under mu_r r (R_n + F_c), every later one under eq. (11b), so
  // implicit Euler gives v(T) = a_1 dt + a (T - dt) exactly.
  const double theta = 1.02 * bonded;
  const InclineResult r = roll_bonded(theta, mu_r, beta);
  const double a1 = 2.0 / 3.0 * (std::sin(theta) - mu_r * (std::cos(theta) + 1.0));
  const double a = 2.0 / 3.0 * (std::sin(theta) - mu_r * (std::cos(theta) + 1.0 + beta));
  const double dt = 1e-3, T = 2.0;
  EXPECT_NEAR(r.speed / (a1 * dt + a * (T - dt)), 1.0, 1e-5);
  EXPECT_NEAR(r.slip, 0.0, 1e-6);
}

// A vertical chain of n bonded discs hanging from a ceiling: the top contact carries n m g.
struct ChainResult {
  double top_gap;
  double max_lower_gap;
  double max_speed;
};

ChainResult hang_chain(int n, double weight_over_cohesion, double T) {
  WorldDef def = exact_solver(1e-3);
  def.material.friction = 0.3;
  def.material.cohesion_range = 0.01;
  def.cohesion = CohesionMode::all_in_range;
  World world(def);
  const double top = 10.0, r = 0.5;
  world.add_wall({WallShape::half_plane, {0.0, top}, {0.0, -1.0}, {}});
  for (int k = 0; k < n; ++k) {
    DiscDef d;
    d.radius = r;
    d.position = {0.0, top - r - 2.0 * r * k};
    world.add_disc(d);
  }
  const double weight = world.model().mass[0] * n;
  world.set_cohesion_force(weight / weight_over_cohesion);
  const int steps = static_cast<int>(std::lround(T / def.solver.dt));
  for (int s = 0; s < steps; ++s)
    world.step();
  const State& st = world.state();
  ChainResult res{};
  res.top_gap = top - (st.position[0].y + r);
  for (int k = 1; k < n; ++k) {
    const double gap = st.position[k - 1].y - st.position[k].y - 2.0 * r;
    res.max_lower_gap = std::max(res.max_lower_gap, gap);
  }
  for (int k = 0; k < n; ++k)
    res.max_speed = std::max(res.max_speed, length(st.velocity[k]));
  return res;
}

TEST(Cohesion, HangingChainHoldsJustBelowPullOff) {
  const ChainResult r = hang_chain(6, 0.98, 3.0);
  EXPECT_LT(r.top_gap, 1e-9);
  EXPECT_LT(r.max_lower_gap, 1e-9);
  EXPECT_LT(r.max_speed, 1e-9);
}

TEST(Cohesion, HangingChainTearsAtTheTopJustAbovePullOff) {
  // Net acceleration g (1 - 1/1.02): the top gap passes d_c = 0.01 after ~1 time unit.
  const ChainResult r = hang_chain(6, 1.02, 3.0);
  EXPECT_GT(r.top_gap, 0.01);
  EXPECT_LT(r.max_lower_gap, 1e-9);  // the rest of the chain stays closed
}

// A disc bonded to a wall, pulled off by a constant F = 1.5 F_c without gravity, leaves the
// range d_c with the kinetic energy (F - F_c) d_c.
TEST(Cohesion, PullOffEnergyIsForceExcessTimesRange) {
  WorldDef def = exact_solver(1e-4);
  def.gravity = {0.0, 0.0};
  def.material.cohesion_force = 1.0;
  def.material.cohesion_range = 0.01;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  DiscDef d;
  d.radius = 0.5;
  d.position = {0.0, 0.5};
  world.add_disc(d);
  const double fc = 1.0, f = 1.5 * fc, dc = 0.01;
  world.mutable_state().force[0] = {0.0, f};
  double energy_at_exit = -1.0, gap_at_exit = 0.0;
  for (int s = 0; s < 100000 && energy_at_exit < 0.0; ++s) {
    world.step();
    const double gap = world.state().position[0].y - d.radius;
    if (gap >= dc) {
      energy_at_exit = kinetic_energy(world.model(), world.state());
      gap_at_exit = gap;
    }
  }
  ASSERT_GT(energy_at_exit, 0.0);
  // Past d_c only F acts: subtract its work over the overshoot of the last step.
  const double expected = (f - fc) * dc + f * (gap_at_exit - dc);
  EXPECT_NEAR(energy_at_exit / expected, 1.0, 0.02);
  // Without the bond's barrier the energy would be F d_c, three times as much.
  EXPECT_LT(energy_at_exit, 0.5 * f * dc);
}

TEST(Cohesion, WeakPullDoesNotDetach) {
  WorldDef def = exact_solver(1e-3);
  def.gravity = {0.0, 0.0};
  def.material.cohesion_force = 1.0;
  def.material.cohesion_range = 0.01;
  World world(def);
  world.add_wall(test::floor_at(0.0));
  DiscDef d;
  d.position = {0.0, 0.5};
  world.add_disc(d);
  world.mutable_state().force[0] = {0.0, 0.99};
  for (int s = 0; s < 2000; ++s)
    world.step();
  EXPECT_LT(std::abs(world.state().position[0].y - 0.5), 1e-9);
}

// Head-on collision: perfectly inelastic (common normal velocity), momentum to round-off.
TEST(Collision, HeadOnIsPerfectlyInelasticAndConservesMomentum) {
  WorldDef def = exact_solver(1e-3);
  def.gravity = {0.0, 0.0};
  World world(def);
  DiscDef a;
  a.radius = 0.5;
  a.position = {0.0, 0.0};
  a.velocity = {1.0, 0.0};
  DiscDef b;
  b.radius = 0.7;
  b.density = 2.0;
  b.position = {1.3, 0.0};
  b.velocity = {-0.5, 0.0};
  world.add_disc(a);
  world.add_disc(b);
  const double ma = world.model().mass[0], mb = world.model().mass[1];
  const double p0 = ma * a.velocity.x + mb * b.velocity.x;
  for (int s = 0; s < 400; ++s)
    world.step();
  const State& st = world.state();
  const double p1 = ma * st.velocity[0].x + mb * st.velocity[1].x;
  EXPECT_NEAR(p1, p0, 1e-14 * (ma + mb));
  EXPECT_NEAR(st.velocity[0].x, p0 / (ma + mb), 1e-12);
  EXPECT_NEAR(st.velocity[1].x - st.velocity[0].x, 0.0, 1e-12);
  EXPECT_EQ(st.velocity[0].y, 0.0);
  // The discs ended touching (gap closed to round-off, no overlap beyond one step's motion).
  const double gap = st.position[1].x - st.position[0].x - 1.2;
  EXPECT_NEAR(gap, 0.0, 1e-12);
}

}  // namespace
}  // namespace qs
