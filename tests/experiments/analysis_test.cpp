// w / w_T on a hand-made configuration, and the plateau finder on synthetic trajectories with a
// known plateau slope and noise, and on curves without a plateau (docs/experiments.md 2.3-2.4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "qs/experiments/analysis.h"
#include "qs/rng.h"

namespace qs::experiments {
namespace {

TEST(DepthWeightFraction, EqualsTheHandCount) {
  // Five grains and an intruder (index 2) at height 3; weights 1, 2, 3, 4, 5 for the grains.
  const std::vector<Vec2> pos = {{0, 1}, {1, 5}, {2, 3}, {3, 3.5}, {4, 2.9}, {5, 10}};
  const std::vector<double> w = {1, 2, 100, 3, 4, 5};
  // Above y = 3: grains at 5, 3.5 and 10 -> (2 + 3 + 5) / (1 + 2 + 3 + 4 + 5).
  EXPECT_DOUBLE_EQ(depth_weight_fraction(pos, w, 3.0, 2), 10.0 / 15.0);
  // Without skipping, the intruder counts in the total (it is not above its own centre).
  EXPECT_DOUBLE_EQ(depth_weight_fraction(pos, w, 3.0), 10.0 / 115.0);
  EXPECT_DOUBLE_EQ(depth_weight_fraction(pos, w, -1.0, 2), 1.0);
  EXPECT_DOUBLE_EQ(depth_weight_fraction(pos, w, 20.0, 2), 0.0);
  EXPECT_DOUBLE_EQ(depth_weight_fraction({}, {}, 0.0), 0.0);
}

// Standard normal from the project's generator (Box-Muller).
double normal(Rng& rng) {
  const double u = 1.0 - rng.uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * rng.uniform());
}

struct Curve {
  std::vector<double> t, y;
};

// A penetration-like trajectory: acceleration to v0 over t_a, constant v0 (with a velocity
// fluctuation of relative amplitude `wobble` and white noise sigma on y) for t_p, linear
// deceleration over t_d, then rest for t_r. Samples every 0.01.
Curve three_phase(double v0, double t_a, double t_p, double t_d, double t_r, double wobble,
                  double sigma, std::uint64_t seed) {
  Rng rng(seed);
  Curve c;
  double y = 10.0, v = 0.0;
  const double h = 0.01;
  const double total = t_a + t_p + t_d + t_r;
  for (double s = 0.0; s <= total + 1e-12; s += h) {
    if (s < t_a) {
      v = v0 * s / t_a;
    } else if (s < t_a + t_p) {
      v = v0 * (1.0 + wobble * std::sin(2.0 * std::numbers::pi * (s - t_a) / 0.37));
    } else if (s < t_a + t_p + t_d) {
      v = v0 * (1.0 - (s - t_a - t_p) / t_d);
    } else {
      v = 0.0;
    }
    y += v * h;
    c.t.push_back(s);
    c.y.push_back(y + sigma * normal(rng));
  }
  return c;
}

TEST(Plateau, RecoversAKnownSlopeWithinItsStatedError) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const double v0 = -1.5;
    const Curve c = three_phase(v0, 2.0, 12.0, 2.0, 6.0, 0.15, 0.01, seed);
    const Plateau p = find_plateau(c.t, c.y);
    ASSERT_TRUE(p.found) << seed;
    EXPECT_NEAR(p.velocity, v0, p.error) << seed;
    EXPECT_LT(p.error, 0.05 * std::abs(v0)) << seed;
    // The window lies inside the constant phase [2, 14], widened by the parts of the two ramps
    // (2 time units each) within the tolerance of v0, give or take a bin.
    const PlateauParams defaults;
    const double bin = p.moving_time / defaults.bins;
    const double ramp = defaults.tolerance * 2.0;
    EXPECT_GE(p.t_begin, 2.0 - ramp - bin) << seed;
    EXPECT_LE(p.t_end, 14.0 + ramp + bin) << seed;
    EXPECT_GT(p.t_end - p.t_begin, 0.6 * 12.0) << seed;
  }
}

TEST(Plateau, ShortPlateauAmongLongRampsIsStillFound) {
  const Curve c = three_phase(-3.0, 3.0, 5.0, 3.0, 1.0, 0.05, 0.005, 7);
  const Plateau p = find_plateau(c.t, c.y);
  ASSERT_TRUE(p.found);
  // The stated error comes from the 5 % wobble: an rms of 0.05 |v0| / sqrt(2) over the window's
  // few bins, about 0.01 |v0| (0.035 measured); it must stay below 2 % of |v0|, and the velocity
  // within it of the truth, as for the long plateau above.
  EXPECT_LT(p.error, 0.02 * 3.0);
  EXPECT_NEAR(p.velocity, -3.0, p.error);
}

TEST(Plateau, SteadyAccelerationHasNone) {
  Curve c;
  for (double s = 0.0; s <= 10.0; s += 0.01) {
    c.t.push_back(s);
    c.y.push_back(20.0 - 0.5 * 0.8 * s * s);
  }
  EXPECT_FALSE(find_plateau(c.t, c.y).found);
}

TEST(Plateau, AccelerationThenDecelerationHasNone) {
  // The small-force case: the intruder speeds up and at once slows down to rest.
  const Curve c = three_phase(-0.5, 2.0, 0.0, 2.0, 10.0, 0.0, 0.0005, 3);
  EXPECT_FALSE(find_plateau(c.t, c.y).found);
}

TEST(Plateau, ExponentialCreepHasNone) {
  Curve c;
  for (double s = 0.0; s <= 20.0; s += 0.01) {
    c.t.push_back(s);
    c.y.push_back(10.0 - 0.3 * (1.0 - std::exp(-s / 1.0)));
  }
  EXPECT_FALSE(find_plateau(c.t, c.y).found);
}

TEST(Plateau, NoiseAtRestHasNone) {
  Rng rng(5);
  Curve c;
  for (double s = 0.0; s <= 20.0; s += 0.01) {
    c.t.push_back(s);
    c.y.push_back(10.0 + 1e-4 * normal(rng));
  }
  EXPECT_FALSE(find_plateau(c.t, c.y).found);
  EXPECT_FALSE(find_plateau(std::vector<double>{0.0, 1.0}, std::vector<double>{0.0, 1.0}).found);
}

TEST(Plateau, MinimumSpeedRejectsASlowDrift) {
  Curve c;
  for (double s = 0.0; s <= 20.0; s += 0.01) {
    c.t.push_back(s);
    c.y.push_back(10.0 - 1e-3 * s);
  }
  PlateauParams p;
  p.min_displacement = 0.0;  // the drift covers 0.02: this tests the speed alone
  EXPECT_TRUE(find_plateau(c.t, c.y, p).found);
  p.min_speed = 1e-2;
  EXPECT_FALSE(find_plateau(c.t, c.y, p).found);
}

// An intruder that seats itself into the surface: a short constant-speed jerk of 0.21 (a fifth of
// a grain diameter) and rest. Without the displacement bound the finder reads the jerk as a
// plateau; with the default bound (one diameter) it is no sinking velocity. The same shape over
// 1.5 diameters is one, from the other side of the bound.
TEST(Plateau, MinimumDisplacementRejectsASeatingJerk) {
  const Curve jerk = three_phase(-1.5, 0.02, 0.12, 0.02, 6.0, 0.0, 1e-4, 5);
  PlateauParams without;
  without.min_displacement = 0.0;
  const Plateau read = find_plateau(jerk.t, jerk.y, without);
  ASSERT_TRUE(read.found);
  EXPECT_NEAR(read.velocity, -1.5, 0.1);
  EXPECT_FALSE(find_plateau(jerk.t, jerk.y).found);
  const Curve sink = three_phase(-1.5, 0.1, 1.0, 0.1, 6.0, 0.0, 1e-4, 5);
  const Plateau real = find_plateau(sink.t, sink.y);
  ASSERT_TRUE(real.found);
  EXPECT_NEAR(real.velocity, -1.5, 0.05);
}

}  // namespace
}  // namespace qs::experiments
