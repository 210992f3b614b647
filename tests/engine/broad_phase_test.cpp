// The cell list is private to the engine (src/engine/broad_phase.h); this test holds it to the
// brute-force oracle.
#include "engine/broad_phase.h"
#include "engine/geometry.h"
#include "engine/stages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

// The pair list of the contact-rows stage (a Verlet list, docs/theory.md section 5): every step's
// rows are exactly the pairs within that step's cutoff, as the brute-force search finds them,
// whether the list was reused or searched again. It is reused while the discs move little (here
// 0.002 a step and coordinate against a margin of 0.25), and searched again when two discs move
// past its margin together (0.3 a coordinate; and two that each move less than it), when the
// cutoff grows past it (a fast disc), when a radius changes and when a position is not a number.
TEST(BroadPhase, PairListGivesExactlyEachStepsPairs) {
  for (const bool periodic : {false, true}) {
    WorldDef def;
    def.solver.dt = 0.01;
    def.solver.skin = 0.1;  // pairs near the cutoff, which the moves take across it
    def.periodic_x = periodic;
    def.x_min = 0.0;
    def.x_max = 24.0;
    World world(def);
    world.add_wall(test::floor_at(0.0));
    Rng rng(periodic ? 4 : 3);
    for (int i = 0; i < 600; ++i) {
      DiscDef d;
      d.radius = 0.5;
      d.position = {rng.uniform(0.0, 24.0), rng.uniform(0.0, 18.0)};
      world.add_disc(d);
    }
    Model model = world.model();
    State state = world.state();
    detail::StepScratch scratch;
    auto check_step = [&](const std::string& what) {
      StepStats stats;
      detail::find_candidate_pairs(model, state, scratch);
      detail::build_contact_rows(model, state, scratch, stats);
      std::vector<std::uint64_t> rows;
      for (const ContactRow& r : scratch.rows)
        rows.push_back((std::uint64_t{r.a} << 32u) | r.pair_b);
      std::vector<CandidatePair> expected;
      find_candidates_brute_force(model, state.position, scratch.cutoff, expected);
      EXPECT_EQ(rows, keys(expected)) << what;
      EXPECT_FALSE(rows.empty());
    };
    for (int step = 0; step < 60; ++step) {
      const double move = step % 20 == 19 ? 0.3 : 0.002;
      for (Vec2& x : state.position) {
        x.x = std::clamp(x.x + rng.uniform(-move, move), 0.0, 23.999);
        x.y += rng.uniform(-move, move);
      }
      check_step("step " + std::to_string(step));
    }
    EXPECT_EQ(scratch.pair_list.builds, 4u);  // the first step and the three large moves
    // Two discs just outside the list, each moved by 0.15 towards the other: neither alone passes
    // the margin, together they do, and their gap falls below the cutoff.
    {
      std::vector<CandidatePair> near;
      find_candidates_brute_force(model, state.position, scratch.pair_list.cutoff + 0.05, near);
      bool moved = false;
      for (const CandidatePair& p : near) {
        if ((p.b & ContactMemory::wall_flag) != 0) continue;
        Vec2 n;
        const double gap =
            detail::disc_gap(state.position[p.a], model.radius[p.a], state.position[p.b],
                             model.radius[p.b], detail::periodic_width(model.def), &n);
        if (gap < scratch.pair_list.cutoff) continue;
        state.position[p.a] = state.position[p.a] + 0.15 * n;
        state.position[p.b] = state.position[p.b] - 0.15 * n;
        moved = true;
        break;
      }
      ASSERT_TRUE(moved);
      check_step("two discs closing together");
      EXPECT_EQ(scratch.pair_list.builds, 5u);
    }
    state.velocity[0] = {30.0, 0.0};  // the cutoff grows by 4 |v| dt = 1.2
    check_step("fast disc");
    EXPECT_EQ(scratch.pair_list.builds, 6u);
    check_step("fast disc again");
    EXPECT_EQ(scratch.pair_list.builds, 6u);
    model.radius[7] = 0.55;
    check_step("a radius changed");
    EXPECT_EQ(scratch.pair_list.builds, 7u);
    state.position[9].x = std::nan("");  // left to the check stage; no pair of it either way
    check_step("a position not a number");
    EXPECT_EQ(scratch.pair_list.builds, 8u);
  }
}

}  // namespace
}  // namespace qs
