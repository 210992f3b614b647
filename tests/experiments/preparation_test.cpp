#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <span>

#include "qs/experiments/prepare.h"
#include "qs/experiments/sample.h"

namespace qs::prep {
namespace {

std::set<int> as_set(const std::vector<int>& v) {
  return {v.begin(), v.end()};
}

// A chain 0-1-2-3-4 with nothing else: the ends are loose, then the new ends, ... until one
// isolated node is left (coordination 0, which is not a loose end).
TEST(LooseEnds, ChainIsEatenFromBothEndsDownToOneNode) {
  ContactGraph g;
  g.nodes = 5;
  g.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  const auto removed = remove_loose_ends(g, 1);
  EXPECT_EQ(removed.size(), 4u);
  EXPECT_EQ(as_set(removed).size(), 4u);
}

// A chain standing on a foot that touches two walls: the free end goes, then the next, down to
// the foot, which keeps its two wall contacts.
TEST(LooseEnds, ChainOnTheFloorKeepsAFootWithTwoWallContacts) {
  ContactGraph g;
  g.nodes = 4;
  g.edges = {{0, 1}, {1, 2}, {2, 3}};
  g.wall_contacts = {2, 0, 0, 0};
  EXPECT_EQ(as_set(remove_loose_ends(g, 3)), (std::set<int>{1, 2, 3}));
}

// A tree: root 0 on two walls, branches 0-1-2, 1-3, 0-4-5. All but the root are loose.
TEST(LooseEnds, TreeLosesEveryBranch) {
  ContactGraph g;
  g.nodes = 6;
  g.edges = {{0, 1}, {1, 2}, {1, 3}, {0, 4}, {4, 5}};
  g.wall_contacts = {2, 0, 0, 0, 0, 0};
  EXPECT_EQ(as_set(remove_loose_ends(g, 5)), (std::set<int>{1, 2, 3, 4, 5}));
}

// A loop 0-1-2-3-0 with branches 2-4-5 and 0-6: exactly the branches go, the cycle stays.
TEST(LooseEnds, LoopStaysBranchesGo) {
  ContactGraph g;
  g.nodes = 7;
  g.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {2, 4}, {4, 5}, {0, 6}};
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    EXPECT_EQ(as_set(remove_loose_ends(g, seed)), (std::set<int>{4, 5, 6})) << seed;
  }
}

TEST(LooseEnds, StopsWhenTheCallbackSaysSo) {
  ContactGraph g;
  g.nodes = 7;
  g.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {2, 4}, {4, 5}, {0, 6}};
  int calls = 0;
  const auto removed = remove_loose_ends(g, 1, [&](int) { return ++calls < 2; });
  EXPECT_EQ(removed.size(), 2u);
}

TEST(VolumeFraction, BandAreaOfADiscIsExact) {
  const double r = 0.5, a = std::numbers::pi * r * r;
  EXPECT_NEAR(disc_area_in_band(0.0, r, -1.0, 1.0), a, 1e-15);
  EXPECT_NEAR(disc_area_in_band(0.0, r, 0.0, 1.0), 0.5 * a, 1e-15);
  EXPECT_NEAR(disc_area_in_band(0.0, r, 2.0, 3.0), 0.0, 1e-15);
  // A band of half-height r/2 around the centre: 2 (r^2 asin(1/2) + (r/2) sqrt(3) r / 2).
  const double expected = 2.0 * (r * r * std::asin(0.5) + 0.5 * r * std::sqrt(0.75) * r);
  EXPECT_NEAR(disc_area_in_band(0.0, r, -0.25, 0.25), expected, 1e-14);
}

TEST(VolumeFraction, SquareLatticeGivesPiOverFour) {
  // Discs of radius 0.5 on a unit square lattice, 20 wide and 30 high: whole = pi/4 and the
  // bulk band (whole rows) pi/4 too.
  std::vector<Vec2> pos;
  std::vector<double> rad;
  for (int row = 0; row < 30; ++row) {
    for (int col = 0; col < 20; ++col) {
      pos.push_back({col + 0.5, row + 0.5});
      rad.push_back(0.5);
    }
  }
  const VolumeFraction vf = measure_volume_fraction(pos, rad, 20.0, 2.0, 5.0);
  EXPECT_NEAR(vf.surface_height, 30.0, 1e-12);
  EXPECT_NEAR(vf.whole, std::numbers::pi / 4.0, 1e-12);
  EXPECT_NEAR(vf.bulk, std::numbers::pi / 4.0, 1e-12);
}

TEST(Deposition, GrainsTouchWithoutOverlapAndFormALooseDeposit) {
  DepositionParams p;
  p.grains = 1500;
  p.width = 40.0;
  const auto discs = deposit_ballistic(p);
  ASSERT_EQ(discs.size(), 1500u);
  int touching = 0;
  for (std::size_t i = 0; i < discs.size(); ++i) {
    EXPECT_GE(discs[i].position.y, discs[i].radius - 1e-12);
    bool touches = std::abs(discs[i].position.y - discs[i].radius) < 1e-9;
    for (std::size_t j = 0; j < i; ++j) {
      double dx = discs[j].position.x - discs[i].position.x;
      dx -= p.width * std::round(dx / p.width);
      const double dy = discs[j].position.y - discs[i].position.y;
      const double gap = std::sqrt(dx * dx + dy * dy) - discs[i].radius - discs[j].radius;
      ASSERT_GT(gap, -1e-9) << i << " overlaps " << j;
      touches = touches || gap < 1e-9;
    }
    touching += touches ? 1 : 0;
  }
  EXPECT_EQ(touching, 1500);  // every grain stuck where it first touched
  std::vector<Vec2> pos;
  std::vector<double> rad;
  for (const auto& d : discs) {
    pos.push_back(d.position);
    rad.push_back(d.radius);
  }
  // Ballistic deposition of sticking discs is loose: docs/model.md section 3 gives 0.36-0.39
  // in the bulk (0.366 here; the deposit is fixed by its seed).
  const VolumeFraction vf = measure_volume_fraction(pos, rad, p.width, 2.0, 5.0);
  EXPECT_GT(vf.bulk, 0.36);
  EXPECT_LT(vf.bulk, 0.39);
}

// Eq. P1: a grain at horizontal offset dx from a disc of the deposit lands at
// y_j + sqrt((r_i + r_j)^2 - dx^2), across the periodic edge too, and on the floor where nothing
// is within reach.
TEST(Deposition, AGrainLandsOnTheDiscBelowItAcrossThePeriodicEdge) {
  const std::vector<Vec2> deposit = {{5.0, 3.0}, {0.2, 2.0}};
  const std::vector<double> radii = {0.5, 0.4};
  std::vector<DiscDef> grains(3);
  grains[0].radius = 0.5;
  grains[0].position = {5.3, 0.0};
  grains[1].radius = 0.6;
  grains[1].position = {9.9, 0.0};  // 0.3 from the disc at x = 0.2 across the edge of width 10
  grains[2].radius = 0.45;
  grains[2].position = {2.5, 0.0};  // nothing within reach: the floor
  land_grains(deposit, radii, 10.0, grains);
  EXPECT_NEAR(grains[0].position.y, 3.0 + std::sqrt(1.0 - 0.09), 1e-12);
  EXPECT_NEAR(grains[1].position.y, 2.0 + std::sqrt(1.0 - 0.09), 1e-12);
  EXPECT_NEAR(grains[2].position.y, 0.45, 1e-12);
  EXPECT_EQ(grains[1].position.x, 9.9);
}

// Landing the grains in two parts, the second onto the first as it lies, is landing them at once:
// a layer sees the deposit below it and nothing else.
TEST(Deposition, LandingInTwoPartsIsLandingAtOnce) {
  DepositionParams p;
  p.grains = 400;
  p.width = 20.0;
  const std::vector<DiscDef> whole = deposit_ballistic(p);
  std::vector<DiscDef> parts = draw_grains(p);
  const std::span<DiscDef> first = std::span(parts).first(150);
  land_grains({}, {}, p.width, first);
  std::vector<Vec2> pos;
  std::vector<double> rad;
  for (const DiscDef& d : first) {
    pos.push_back(d.position);
    rad.push_back(d.radius);
  }
  land_grains(pos, rad, p.width, std::span(parts).subspan(150));
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(parts[i].position.x, whole[i].position.x) << i;
    EXPECT_EQ(parts[i].position.y, whole[i].position.y) << i;
    EXPECT_EQ(parts[i].radius, whole[i].radius) << i;
  }
}

// Removal to a target measures the sample as it is: where taking the top grains away lowers the
// surface, the band moves down with it. Here a square lattice (20 x 20 touching discs, fraction
// pi/4) carries five upright chains of 20 discs in five of the ten 2-wide bins, so the surface
// height is 30, the band [5, 25] and the fraction 0.638; only the chains' tops are loose. Eaten
// from their tops, the chains take the surface and the band down into the lattice, and the
// measured fraction rises towards pi/4 while the band it started from empties: a removal that
// kept that band would stop at 0.60 with chain stubs left and the sample at about 0.78. The
// target cannot be reached, so every loose end goes.
TEST(LooseEnds, RemovalToATargetMeasuresTheBandWhereTheSurfaceIs) {
  WorldDef def;
  def.periodic_x = true;
  def.x_min = 0.0;
  def.x_max = 20.0;
  World world(def);
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  auto disc = [&](double x, double y) {
    DiscDef d;
    d.radius = 0.5;
    d.position = {x, y};
    world.add_disc(d);
  };
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col)
      disc(col + 0.5, row + 0.5);
  for (int chain = 0; chain < 5; ++chain)
    for (int k = 0; k < 20; ++k)
      disc(4.0 * chain + 0.5, 20.5 + k);
  world.step();  // the contacts of the structure as it stands
  const VolumeFraction before = measure_volume_fraction(world);
  ASSERT_NEAR(before.surface_height, 30.0, 1e-6);
  ASSERT_NEAR(before.bulk,
              (15.0 * 20.0 * std::numbers::pi / 4.0 + 25.0 * std::numbers::pi / 4.0) / 400.0, 1e-3);
  const int removed = remove_loose_ends_from(world, Removal::to_target, 0.60, 7);
  EXPECT_EQ(removed, 100);  // every chain disc
  EXPECT_NEAR(measure_volume_fraction(world).bulk, std::numbers::pi / 4.0, 1e-3);
}

}  // namespace
}  // namespace qs::prep
