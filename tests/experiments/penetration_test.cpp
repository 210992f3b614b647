// Smoke tests of the living-quicksand experiments on a small sample (docs/experiments.md): the
// intruder stays near the surface at small F_d / F_c and sinks to the floor at large F_d / F_c,
// bonds break in a channel around its path, the pull-out force with restored cohesion exceeds
// the drive, and the shear strength of the intact network exceeds that of the collapsed one,
// which grows with the overburden. Plus the tools: time-step control, drag scaling.
#include <gtest/gtest.h>

#include <cmath>

#include "qs/experiments/penetration.h"
#include "qs/experiments/prepare.h"
#include "qs/experiments/shear.h"
#include "ramp.h"

namespace qs::experiments {
namespace {

// A small sample, prepared once: 200 grains in a periodic box 16 wide (about 20 high), settled
// with cohesion on every contact, then bonded. The barely-stable search is skipped to keep the
// tests short (it takes tens of seconds even here). Its model is written out (mu_r = 0.1,
// Bo_settle = 2500), so that these smoke tests do not move with the calibrated defaults, which
// qs_science_tests covers.
const World& small_sample() {
  static const World sample = [] {
    prep::PrepareParams p;
    p.deposition.grains = 200;
    p.deposition.width = 16.0;
    p.deposition.seed = 3;
    p.rolling_friction = 0.1;
    p.settle_bond_number = 2500.0;
    p.tune_cohesion = false;
    p.collapse.max_time = 10.0;
    p.settle.max_time = 10.0;
    p.check_time = 1.0;
    prep::PrepareReport report;
    return prep::prepare_sample(p, report);
  }();
  return sample;
}

// Penetration settings for the tests: the default intruder (R_I = 5 <r>, a third of the box) and
// a coarser step bound (v dt <= d_c instead of d_c / 5) to keep them short.
PenetrationParams test_params(double force_over_cohesion) {
  PenetrationParams p;
  p.force_over_cohesion = force_over_cohesion;
  p.time_step.step_fraction = 1.0;
  p.rest_time = 2.0;
  p.max_time = 40.0;
  return p;
}

double periodic_dx(const World& w, double a, double b) {
  const double width = w.model().def.x_max - w.model().def.x_min;
  double dx = a - b;
  dx -= width * std::round(dx / width);
  return dx;
}

TEST(Tools, TimeStepKeepsTheFastestBondedDiscWithinAFifthOfTheRange) {
  World w = small_sample();
  TimeStepParams p;
  EXPECT_DOUBLE_EQ(choose_time_step(w, p, 0.0), p.dt_max);  // at rest
  // Give a bonded disc a speed of 10: (10 + a dt) dt = 0.2 d_c.
  const ContactMemory* bonded = nullptr;
  for (const ContactMemory& c : w.state().contacts) {
    if (c.bonded) bonded = &c;
  }
  ASSERT_NE(bonded, nullptr);
  w.mutable_state().velocity[bonded->a] = {10.0, 0.0};
  const double dt = choose_time_step(w, p, 100.0);
  const double reach = 0.2 * w.model().def.material.cohesion_range;
  EXPECT_NEAR((10.0 + (100.0 + 1.0) * dt) * dt, reach, 1e-12 * reach);
}

TEST(Tools, ScaledViscosityGivesTheFieldTerminalVelocity) {
  // 50 um quartz in water: v_t = (2/9) 1650 9.81 (50e-6)^2 / 1e-3 = 8.99 mm/s, over
  // sqrt(9.81 (1650 / 2650) 50e-6) = 17.5 mm/s.
  const FluidScaling fluid;
  EXPECT_NEAR(field_terminal_velocity(fluid), 0.5146, 1e-3);
  // A lone disc of the sample's mean size falling in the scaled fluid reaches that speed.
  const World& s = small_sample();
  const GrainStats g = grain_stats(s);
  WorldDef def;
  def.gravity = s.model().def.gravity;
  def.fluid_viscosity = scaled_viscosity(s, fluid);
  def.solver.dt = 1e-3;
  World w(def);
  DiscDef d;
  d.radius = g.mean_radius;
  d.density = g.mean_density;
  w.add_disc(d);
  for (int k = 0; k < 20000; ++k)
    w.step();
  const double expected = field_terminal_velocity(fluid) * std::sqrt(g.gravity * g.mean_radius);
  EXPECT_NEAR(-w.state().velocity[0].y, expected, 1e-6 * expected);
}

// Small force: F_d = 0.001 F_c, a quarter of the intruder's own weight (the rest is held up by
// an upward push). The test sample is not tuned to the barely-stable F_c and is not fully at
// rest (short settling), and it creeps under the intruder by rolling at its bonds: given tens of
// time units, it sinks without breaking a bond. Within 5 time units it moves by less than a grain
// radius, against more than half the sample height in 3 time units at large force (below).
const PenetrationResult& shallow_run() {
  static const PenetrationResult r = [] {
    PenetrationParams p = test_params(0.001);
    p.max_time = 5.0;
    return run_penetration(small_sample(), p);
  }();
  return r;
}

TEST(Penetration, IntruderStaysNearTheSurfaceAtSmallForce) {
  const PenetrationResult& r = shallow_run();
  EXPECT_FALSE(r.reached_floor);
  EXPECT_FALSE(r.has_plateau);
  EXPECT_LT(r.depth, 0.5);  // half a grain diameter
  EXPECT_LT(r.depth_weight_fraction, 0.05);
  EXPECT_EQ(r.bonds_broken, 0);
  EXPECT_GT(r.volume_fraction, 0.3);
  EXPECT_LT(r.volume_fraction, 0.6);
  ASSERT_GE(r.series.size(), 2u);
  EXPECT_NEAR(r.intruder_radius, 5.0 * grain_stats(small_sample()).mean_radius, 1e-12);
}

// The large-force run is shared by the channel and pull-out tests.
// The floor counts as reached with less than two grain layers under the intruder.
const PenetrationResult& deep_run() {
  static const PenetrationResult r = [] {
    PenetrationParams p = test_params(3.0);
    p.floor_margin = 2.0;
    return run_penetration(small_sample(), p);
  }();
  return r;
}

TEST(Penetration, IntruderSinksToTheFloorAtLargeForce) {
  const PenetrationResult& r = deep_run();
  EXPECT_TRUE(r.reached_floor) << to_string(r.stop) << " depth " << r.depth;
  EXPECT_LT(r.time, 3.0);
  EXPECT_GT(r.depth_weight_fraction, 0.7);
  EXPECT_GT(r.bonds_broken, 0);
  EXPECT_EQ(r.bonds_formed, 0);  // tau_bond = infinity
  EXPECT_EQ(static_cast<long>(r.broken_bond_sites.size()), r.bonds_broken);
  // The trajectory goes down.
  EXPECT_LT(r.series.back().y, r.series.front().y - 5.0);
}

// The energy budget of the deep run (docs/experiments.md eqs. E11-E12): its entries add up to the
// input to round-off (the target is 1 %), the drive's work is F_d times the depth (it is a
// constant vertical force; the mid-step velocities differ from the displacements by O(dt)),
// every broken bond took F_c d_c, and the dissipation is spread over the contact laws.
TEST(Penetration, EnergyBudgetCloses) {
  const PenetrationResult& r = deep_run();
  const EnergyBudget& e = r.energy;
  EXPECT_LT(std::abs(e.residual()), 1e-9 * e.input());
  EXPECT_NEAR(e.drive / (r.drive_force * r.depth), 1.0, 0.01);
  // The work the engine measured against cohesion (bond_breaking + cohesion_other, summed from
  // the contact forces, not from the count of broken bonds) is F_c d_c a broken bond, less what the
  // bonds partly open at the start give back, plus the overshoot of the step that breaks a bond:
  // the step bound here (step_fraction 1) moves every bonded disc at most d_c a step, so a pair
  // opens at most 2 d_c past d_c, and the bound is 3 F_c d_c a bond. Measured: 1.28.
  const Material& m = small_sample().model().def.material;
  const double per_bond = m.cohesion_force * m.cohesion_range;
  const double cohesive_work = e.bond_breaking + e.cohesion_other;
  EXPECT_GT(cohesive_work, 0.9 * static_cast<double>(r.bonds_broken) * per_bond) << cohesive_work;
  EXPECT_LT(cohesive_work, 3.0 * static_cast<double>(r.bonds_broken) * per_bond) << cohesive_work;
  EXPECT_GT(e.grain_gravity, 0.0);  // the network fell
  for (double dissipated : {e.rolling, e.sliding, e.impact})
    EXPECT_GT(dissipated, 0.01 * e.input());
  EXPECT_EQ(e.drag, 0.0);  // no fluid
  // The series carries the budget so far: it starts at zero and ends at the summary's.
  ASSERT_GE(r.series.size(), 2u);
  EXPECT_EQ(r.series.front().energy.drive, 0.0);
  EXPECT_DOUBLE_EQ(r.series.back().energy.drive, e.drive);
}

TEST(Penetration, BondsBreakInAChannelAroundThePath) {
  const PenetrationResult& r = deep_run();
  ASSERT_GT(r.broken_bond_sites.size(), 5u);
  const double half = 2.0 * r.intruder_radius + 2.0 * grain_stats(r.world, r.intruder).mean_radius;
  int inside = 0;
  for (const Vec2& s : r.broken_bond_sites)
    inside += std::abs(periodic_dx(r.world, s.x, r.x_start)) <= half ? 1 : 0;
  // The channel (half-width 2 R_I + <d>) is 2/3 of the box here; most breaks are in it, and far
  // more than its share of the area would give.
  const double fraction =
      static_cast<double>(inside) / static_cast<double>(r.broken_bond_sites.size());
  EXPECT_GT(fraction, 0.85) << inside << " of " << r.broken_bond_sites.size();
}

// With a finite tau_bond (penetration.bond_time) grain-grain contacts that stay closed that long
// during the run bond, and the intruder's never do (can_bond false), though some lasted as long.
// A bond time longer than the run forms none: the default (infinite) is the limit of that case.
// (The bond clock itself is tested on a pair, qs_bonds_tests.)
TEST(Penetration, BondTimeLetsLastingContactsBondDuringTheRun) {
  PenetrationParams p = test_params(3.0);
  p.max_time = 1.0;
  p.bond_time = 0.05;
  const PenetrationResult fast_bonds = run_penetration(small_sample(), p);
  EXPECT_GT(fast_bonds.bonds_formed, 0);
  const auto intruder = static_cast<std::uint32_t>(fast_bonds.intruder);
  int lasting_intruder_contacts = 0;
  for (const ContactMemory& c : fast_bonds.world.state().contacts) {
    const bool with_intruder = c.a == intruder || c.b == intruder;
    if (with_intruder) {
      EXPECT_FALSE(c.bonded);
      lasting_intruder_contacts += c.closed_time >= p.bond_time ? 1 : 0;
    }
  }
  EXPECT_GT(lasting_intruder_contacts, 0);  // so the check above had something to refuse
  p.bond_time = 2.0;                        // longer than the run
  EXPECT_EQ(run_penetration(small_sample(), p).bonds_formed, 0);
}

// Pulled out from where the small force left it, with every closed contact re-bonded (the
// intruder's too, the default), and the control without restored cohesion. On this untuned,
// briefly settled sample and a fast ramp (T_2 = 1) neither is held much by bonds, so what is
// checked is the ramp and its bookkeeping: the pull at the end is F_0 2^(t/T_2) at the start of the
// last step (eq. E7), and the control needs at least what a free body of the intruder's buoyant
// weight needs under the same ramp, since grains resting on it can only hold it back. (Restored
// against control on a tuned sample with a slow ramp:
// Science.PulloutWithRestoredCohesionAgainstTheControl.)
TEST(Pullout, FollowsTheRampAndRestoresBonds) {
  const PenetrationResult& pen = shallow_run();
  PulloutParams p;
  p.relax_time = 2.0;
  p.start_over_weight = 1.0;
  p.doubling_time = 1.0;
  p.time_step.step_fraction = 1.0;
  const PulloutResult r = run_pullout(pen, p);
  ASSERT_TRUE(r.escaped);
  EXPECT_GT(r.bonds_restored, 0);
  const double ramp = r.pull_force / (p.start_over_weight * pen.intruder_weight);
  EXPECT_LE(ramp, std::exp2(r.time / p.doubling_time));
  EXPECT_GE(ramp, std::exp2((r.time - p.time_step.dt_max) / p.doubling_time));
  p.restore_cohesion = false;
  const PulloutResult control = run_pullout(pen, p);
  ASSERT_TRUE(control.escaped);
  EXPECT_EQ(control.bonds_restored, 0);
  const double g_eff = pen.intruder_weight / pen.world.model().mass[pen.intruder];
  const double escape = p.escape_distance * 2.0 * grain_stats(pen.world, pen.intruder).mean_radius;
  EXPECT_GE(control.pull_force_over_weight,
            0.98 * free_body_escape_over_weight(p.doubling_time, g_eff, escape));
}

TEST(Shear, IntactStrongerThanCollapsedWhichFollowsTheOverburden) {
  ShearParams p;
  p.depth_fractions = {0.3, 0.7};
  p.start_over_weight = 0.1;
  p.doubling_time = 1.0;
  const ShearProfile intact = measure_shear_profile(small_sample(), p);
  World collapsed = small_sample();
  const CollapseResult c = collapse_sample(collapsed, 40.0);
  EXPECT_GT(c.bonds_cleared, 0);
  EXPECT_EQ(count_bonds(collapsed.state()), 0u);
  EXPECT_LT(c.surface_after, c.surface_before);
  const ShearProfile after = measure_shear_profile(collapsed, p);
  ASSERT_EQ(intact.points.size(), 2u);
  ASSERT_EQ(after.points.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(intact.points[k].failed);
    EXPECT_TRUE(after.points[k].failed);
    EXPECT_GT(intact.points[k].shear_strength, after.points[k].shear_strength) << k;
  }
  // Collapsed: strength grows with the normal stress, tau / sigma_v nearly the same at both.
  const ShearPoint& a = after.points[0];
  const ShearPoint& b = after.points[1];
  EXPECT_GT(b.normal_stress, 1.5 * a.normal_stress);
  EXPECT_GT(b.shear_strength, 1.3 * a.shear_strength);
  const double ratio_a = a.shear_strength / a.normal_stress;
  const double ratio_b = b.shear_strength / b.normal_stress;
  EXPECT_GT(ratio_b, 0.5 * ratio_a) << ratio_a << " " << ratio_b;
  EXPECT_LT(ratio_b, 2.0 * ratio_a) << ratio_a << " " << ratio_b;
  // Intact: much stronger than the collapsed sample at the shallow level, where the network,
  // not the overburden, carries the shear.
  EXPECT_GT(intact.points[0].shear_strength, 2.0 * a.shear_strength);
}

}  // namespace
}  // namespace qs::experiments
