// Tests of the science layer against stated expectations (docs/fidelity.md section 6), on a small
// sample tuned to its barely-stable cohesion with the default model (docs/decisions/0010):
// - the penetration threshold, from both sides: held near the surface at half the sample's
//   measured threshold, sunk at twice it, and w/w_T and v_avg growing over three forces through it;
// - the energy budget closing on a penetration;
// - the pull-out with restored cohesion against the control without it, which needs what a free
//   body of the intruder's buoyant weight needs under the same ramp;
// - the collapsed sample's shear strength against the saw-tooth friction expectation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "qs/experiments/living.h"
#include "qs/experiments/penetration.h"
#include "qs/experiments/prepare.h"
#include "qs/experiments/shear.h"
#include "ramp.h"

namespace qs::experiments {
namespace {

// 300 grains in a periodic box 16 wide (about 23 high), the preparation's defaults, the
// barely-stable search on (so F_c is the sample's marginal cohesion, as in the study): nu = 0.414,
// Bo = 457. Prepared once.
const World& calibrated_sample() {
  static const World sample = [] {
    prep::PrepareParams p;
    p.deposition.grains = 300;
    p.deposition.width = 16.0;
    p.deposition.seed = 1;
    prep::PrepareReport report;
    World w = prep::prepare_sample(p, report);
    std::printf("calibrated sample: nu %.4f, Bo %.1f\n", report.final.bulk, report.bond_number);
    return w;
  }();
  return sample;
}

// The intruder 3 <r> (width 16 holds 5 of its diameters), the step bound of the study.
PenetrationParams science_params(double force_over_cohesion) {
  PenetrationParams p;
  p.force_over_cohesion = force_over_cohesion;
  p.intruder.radius_factor = 3.0;
  p.max_time = 60.0;
  return p;
}

const PenetrationResult& run_at(double force_over_cohesion) {
  static std::map<double, PenetrationResult> runs;
  auto it = runs.find(force_over_cohesion);
  if (it == runs.end()) {
    it = runs.emplace(force_over_cohesion,
                      run_penetration(calibrated_sample(), science_params(force_over_cohesion)))
             .first;
    const PenetrationResult& r = it->second;
    std::printf("F_d/F_c %.2f: w/w_T %.3f, v_avg %.3f +- %.3f (plateau %d), broken %ld, stop %s\n",
                force_over_cohesion, r.depth_weight_fraction, r.average_velocity,
                r.average_velocity_error, r.has_plateau ? 1 : 0, r.bonds_broken, to_string(r.stop));
  }
  return it->second;
}

// The sample's threshold, measured (docs/fidelity.md section 6): held (w/w_T <= 0.054, at most 3
// bonds broken) up to 0.84 F_c, sunk (w/w_T >= 0.69, 40 bonds and more) from 1.2 F_c.
constexpr double kThreshold = 1.0;

// Held near the surface at half the threshold (w/w_T small, hardly a bond broken, the floor far),
// sunk at twice it (most of the weight above the intruder, bonds broken along its path). The
// threshold itself lies between the measured 0.84 and 1.2 F_thr: held at the one, sunk at the
// other, by the same criteria.
void expect_held(const PenetrationResult& r) {
  EXPECT_LT(r.depth_weight_fraction, 0.1) << r.force_over_cohesion;
  EXPECT_LE(r.bonds_broken, 5) << r.force_over_cohesion;
  EXPECT_FALSE(r.reached_floor) << r.force_over_cohesion;
}
void expect_sunk(const PenetrationResult& r) {
  EXPECT_GT(r.depth_weight_fraction, 0.5) << r.force_over_cohesion;
  EXPECT_GT(r.bonds_broken, 20) << r.force_over_cohesion;
  EXPECT_TRUE(r.has_plateau) << r.force_over_cohesion;
}

TEST(Science, HeldAtHalfTheThresholdSunkAtTwice) {
  expect_held(run_at(0.5 * kThreshold));
  expect_sunk(run_at(2.0 * kThreshold));
  expect_held(run_at(0.84 * kThreshold));
  expect_sunk(run_at(1.2 * kThreshold));
}

// Over three forces through the threshold (0.5, 0.84 and 1.2 F_thr): deeper and faster, each
// step of v_avg larger than the two stated errors. (Past 1.2 F_thr the intruder reaches the floor
// of this 23-high sample and w/w_T saturates.)
TEST(Science, DepthAndVelocityGrowWithTheForce) {
  const double forces[] = {0.5 * kThreshold, 0.84 * kThreshold, 1.2 * kThreshold};
  for (int k = 0; k + 1 < 3; ++k) {
    const PenetrationResult& a = run_at(forces[k]);
    const PenetrationResult& b = run_at(forces[k + 1]);
    EXPECT_GT(b.depth_weight_fraction, a.depth_weight_fraction) << forces[k + 1];
    EXPECT_GT(b.average_velocity - a.average_velocity,
              2.0 * (a.average_velocity_error + b.average_velocity_error))
        << forces[k + 1];
  }
}

// The budget of a penetration past the threshold closes (eq. E12): the target is 1 % of the
// input, and the work of each force is summed from the same impulses that move the bodies, so it
// closes to round-off (about 1e-13 measured; 1e-9 allows for the sum over 10^4-10^5 steps). The
// drive's work is F_d times the depth travelled (a constant force; the mid-step velocities differ
// from the displacements by O(dt)), and the work against cohesion covers F_c d_c for every
// broken bond.
TEST(Science, EnergyBudgetClosesOnAPenetration) {
  const PenetrationResult& r = run_at(1.2 * kThreshold);
  EXPECT_LT(std::abs(r.energy.residual()), 1e-9 * r.energy.input());
  EXPECT_NEAR(r.energy.drive / (r.drive_force * r.depth), 1.0, 0.01);
  ASSERT_GT(r.bonds_broken, 0);
  const Material& m = calibrated_sample().model().def.material;
  EXPECT_GT(r.energy.bond_breaking + r.energy.cohesion_other,
            0.9 * static_cast<double>(r.bonds_broken) * m.cohesion_force * m.cohesion_range);
}

// After the held penetration at half the threshold: the control without restored cohesion needs
// what a free body of the intruder's buoyant weight needs under the same ramp (the grains around
// it, unbonded, only fall away), within 2 % (the time step's discretisation of the ramp); with
// every closed contact re-bonded the network holds it far more: at least twice the control.
TEST(Science, PulloutWithRestoredCohesionAgainstTheControl) {
  const PenetrationResult& pen = run_at(0.5 * kThreshold);
  PulloutParams p;
  p.relax_time = 2.0;
  p.start_over_weight = 1.0;
  p.doubling_time = 10.0;
  p.restore_cohesion = false;
  const PulloutResult control = run_pullout(pen, p);
  const double g_eff = pen.intruder_weight / pen.world.model().mass[pen.intruder];
  const double escape = p.escape_distance * 2.0 * grain_stats(pen.world, pen.intruder).mean_radius;
  const double expected = free_body_escape_over_weight(p.doubling_time, g_eff, escape);
  ASSERT_TRUE(control.escaped);
  EXPECT_EQ(control.bonds_restored, 0);
  EXPECT_NEAR(control.pull_force_over_weight / expected, 1.0, 0.02)
      << control.pull_force_over_weight << " against " << expected;
  p.restore_cohesion = true;
  const PulloutResult restored = run_pullout(pen, p);
  ASSERT_TRUE(restored.escaped);
  EXPECT_GT(restored.bonds_restored, 0);
  EXPECT_GT(restored.pull_force_over_weight, 2.0 * control.pull_force_over_weight);
}

// The collapsed sample (every bond cleared, relaxed) is a frictional packing: a direct shear
// between two bands of grains fails when the rows of one band climb over those of the other. For
// discs sitting in the hollows of the row below the climbing angle is 30 degrees, so the peak
// strength is the saw-tooth (Rowe) value tau / sigma_v = tan(arctan mu + 30 deg) = 1.06 at mu =
// 0.3. A disordered packing has climbing angles spread around it: the test takes 20-40 degrees,
// 0.74-1.53, for the mean over three depths, and asks more than sliding alone (mu) at every depth.
TEST(Science, CollapsedShearFollowsFriction) {
  World collapsed = calibrated_sample();
  const CollapseResult c = collapse_sample(collapsed, 40.0);
  EXPECT_GT(c.bonds_cleared, 0);
  ShearParams p;
  p.depth_fractions = {0.3, 0.5, 0.7};
  const ShearProfile after = measure_shear_profile(collapsed, p);
  ASSERT_EQ(after.points.size(), 3u);
  const double mu = collapsed.model().def.material.friction;
  const double deg = std::numbers::pi / 180.0;
  double mean = 0.0;
  for (const ShearPoint& q : after.points) {
    ASSERT_TRUE(q.failed);
    const double ratio = q.shear_strength / q.normal_stress;
    EXPECT_GT(ratio, mu) << q.depth_fraction;
    mean += ratio / 3.0;
  }
  EXPECT_GT(mean, std::tan(std::atan(mu) + 20.0 * deg));
  EXPECT_LT(mean, std::tan(std::atan(mu) + 40.0 * deg));
}

}  // namespace
}  // namespace qs::experiments
