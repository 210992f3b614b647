// The cell list is private to the engine (src/engine/broad_phase.h); this test holds it to the
// brute-force oracle.
#include "engine/broad_phase.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "scenes.h"

namespace qs {
namespace {

std::vector<std::uint64_t> keys(const std::vector<CandidatePair>& pairs) {
  std::vector<std::uint64_t> k;
  for (const auto& p : pairs)
    k.push_back((std::uint64_t{p.a} << 32u) | p.b);
  return k;
}

void expect_same_as_brute_force(const World& world, double cutoff) {
  std::vector<CandidatePair> fast, slow;
  CellList cells;
  find_candidates(world.model(), world.state().position, cutoff, cells, fast);
  find_candidates_brute_force(world.model(), world.state().position, cutoff, slow);
  const auto kf = keys(fast);
  EXPECT_TRUE(std::is_sorted(kf.begin(), kf.end()));
  EXPECT_EQ(kf, keys(slow));
  EXPECT_FALSE(slow.empty());
}

// Random gas of polydisperse discs: every pair within the cutoff is found, none twice.
TEST(BroadPhase, MatchesBruteForceInABox) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    WorldDef def;
    World world(def);
    world.add_wall(test::floor_at(0.0));
    world.add_wall({WallShape::segment, {2.0, 3.0}, {}, {9.0, 7.0}});
    Rng rng(seed);
    for (int i = 0; i < 600; ++i) {
      DiscDef d;
      d.radius = rng.uniform(0.2, 1.0);
      d.position = {rng.uniform(-5.0, 25.0), rng.uniform(0.0, 18.0)};
      world.add_disc(d);
    }
    for (double cutoff : {0.0, 0.05, 0.7})
      expect_same_as_brute_force(world, cutoff);
  }
}

TEST(BroadPhase, MatchesBruteForceWithPeriodicX) {
  for (double width : {2.5, 4.0, 31.0}) {  // narrower than three cells, and wide
    WorldDef def;
    def.periodic_x = true;
    def.x_min = -1.0;
    def.x_max = -1.0 + width;
    World world(def);
    world.add_wall(test::floor_at(0.0));
    Rng rng(17);
    for (int i = 0; i < 300; ++i) {
      DiscDef d;
      d.radius = rng.uniform(0.3, 0.6);
      d.position = {rng.uniform(def.x_min, def.x_max), rng.uniform(0.0, 40.0)};
      world.add_disc(d);
    }
    for (double cutoff : {0.0, 0.1, 0.4})
      expect_same_as_brute_force(world, cutoff);
  }
}

// A few discs far larger than the grains (intruders) stay out of the grid and are searched over
// their own reach: the same pairs, in the box, across a periodic seam, with a reach wider than a
// narrow periodic box, and with more large discs than are left out (all binned, as before).
TEST(BroadPhase, MatchesBruteForceWithLargeDiscsAmongGrains) {
  for (const double width : {0.0, 6.0, 24.0}) {
    for (const int large : {1, 3, 40}) {
      WorldDef def;
      def.periodic_x = width > 0.0;
      def.x_min = 0.0;
      def.x_max = width > 0.0 ? width : 1.0;
      World world(def);
      world.add_wall(test::floor_at(0.0));
      Rng rng(static_cast<std::uint64_t>(large) + 5);
      const double span = width > 0.0 ? width : 24.0;
      for (int i = 0; i < 500; ++i) {
        DiscDef d;
        d.radius = rng.uniform(0.4, 0.6);
        d.position = {rng.uniform(0.0, span), rng.uniform(0.0, 20.0)};
        if (i % (500 / large) == 7) {
          d.radius = rng.uniform(2.0, 3.5);
          // On the seam of the periodic box for the first, anywhere for the others.
          if (i == 7) d.position.x = width > 0.0 ? width - 0.3 : span;
        }
        world.add_disc(d);
      }
      for (double cutoff : {0.0, 0.05, 0.7})
        expect_same_as_brute_force(world, cutoff);
    }
  }
}

TEST(BroadPhase, SparseFarAwayDiscStillFound) {
  WorldDef def;
  World world(def);
  DiscDef d;
  d.position = {0.0, 0.0};
  world.add_disc(d);
  d.position = {0.9, 0.0};
  world.add_disc(d);
  d.position = {1e6, 1e6};
  world.add_disc(d);
  d.position = {1e6 + 0.5, 1e6 + 0.5};
  world.add_disc(d);
  expect_same_as_brute_force(world, 0.0);
}

}  // namespace
}  // namespace qs
