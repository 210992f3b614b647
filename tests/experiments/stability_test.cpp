// A prepared sample is barely stable: it holds at its own F_c for a long time, and collapses at
// 0.9 F_c (docs/preparation.md section 3). One small sample is prepared for the whole suite.
#include <gtest/gtest.h>

#include <memory>

#include "qs/experiments/prepare.h"

namespace qs::prep {
namespace {

PrepareParams small_sample() {
  PrepareParams p;
  p.deposition.grains = 250;
  p.deposition.width = 16.0;
  p.deposition.seed = 3;
  return p;
}

class PreparedSample : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    report_ = std::make_unique<PrepareReport>();
    sample_ = std::make_unique<World>(prepare_sample(small_sample(), *report_));
  }
  static void TearDownTestSuite() {
    sample_.reset();
    report_.reset();
  }
  static std::unique_ptr<World> sample_;
  static std::unique_ptr<PrepareReport> report_;
};
std::unique_ptr<World> PreparedSample::sample_;
std::unique_ptr<PrepareReport> PreparedSample::report_;

TEST_F(PreparedSample, CohesionWasTunedToAOnePercentBracket) {
  ASSERT_FALSE(report_->trials.empty());
  // The last unstable trial lies within 1 % below the kept F_c.
  double highest_unstable = 0.0;
  for (const TrialRecord& t : report_->trials) {
    if (!t.stable) highest_unstable = std::max(highest_unstable, t.cohesion_force);
    if (t.stable) {
      EXPECT_GE(t.cohesion_force, report_->cohesion_force);
    }
  }
  EXPECT_GT(highest_unstable, 0.0);
  EXPECT_LT(report_->cohesion_force - highest_unstable, 0.01 * report_->cohesion_force);
  EXPECT_EQ(sample_->model().def.material.cohesion_force, report_->cohesion_force);
  EXPECT_EQ(sample_->model().def.cohesion, CohesionMode::bonded);
}

TEST_F(PreparedSample, HoldsForALongTimeWithoutBreaksOrMotion) {
  // 100 time units (4x the test time of the search), under the solver settings of the search (its
  // sweep cap, trial_max_sweeps): no bond may break and no grain may move more than 1 % of a mean
  // diameter.
  const int cap = small_sample().trial_max_sweeps;
  const TrialRecord r = test_stability(*sample_, report_->cohesion_force, 100.0, 0.05, cap);
  EXPECT_TRUE(r.stable);
  EXPECT_EQ(r.bonds_broken, 0);
  EXPECT_LT(r.max_displacement, 0.01);
}

TEST_F(PreparedSample, CollapsesAtNinetyPercentOfItsCohesion) {
  const TrialRecord r = test_stability(*sample_, 0.9 * report_->cohesion_force, 25.0, 0.05);
  EXPECT_FALSE(r.stable);
}

TEST_F(PreparedSample, VolumeFractionsAreLooseAndOrdered) {
  // Ballistic deposit < settled (compaction under gravity), and every grain kept (no removal).
  EXPECT_LT(report_->deposit.bulk, report_->settled.bulk);
  EXPECT_EQ(report_->removed, 0);
  EXPECT_GT(report_->settled.bulk, 0.3);
  EXPECT_LT(report_->settled.bulk, 0.6);
}

TEST_F(PreparedSample, RemovalStopsAtTheTargetVolumeFraction) {
  World all = *sample_;
  const int removed_all = remove_loose_ends_from(all, Removal::all, 0.0, 7);
  const double nu_max = report_->settled.bulk;
  const double nu_min = measure_volume_fraction(all).bulk;
  ASSERT_LT(nu_min, nu_max - 0.02);
  // No loose end is left: every remaining grain has zero or at least two contacts.
  World relaxed = all;
  relaxed.step();
  const ContactGraph g = closed_contact_graph(relaxed);
  std::vector<int> coordination(g.nodes, 0);
  for (const auto& [a, b] : g.edges) {
    ++coordination[a];
    ++coordination[b];
  }
  int loose = 0;
  for (int i = 0; i < g.nodes; ++i)
    loose += (coordination[i] + g.wall_contacts[i] == 1) ? 1 : 0;
  EXPECT_EQ(loose, 0);
  // The removal stops at the first grain that brings the sample's measured fraction (its band
  // moves with the surface) to the target: at or below it, by about one grain's area over the
  // band (~0.001 here) and what the surface moves when that grain goes.
  const double target = 0.5 * (nu_min + nu_max);
  World part = *sample_;
  const int removed = remove_loose_ends_from(part, Removal::to_target, target, 7);
  EXPECT_GT(removed, 0);
  EXPECT_LT(removed, removed_all);
  EXPECT_LE(measure_volume_fraction(part).bulk, target);
  EXPECT_GT(measure_volume_fraction(part).bulk, target - 0.005);
  const TrialRecord check = test_stability(part, report_->cohesion_force, 25.0, 0.05);
  EXPECT_TRUE(check.stable);
}

// A layered deposit (docs/preparation.md section 1): every grain lands, and the layers below the
// last one have settled before it landed, so right after the last layer the deposit is denser
// than the geometric deposit of the same grains (eq. P1), and holds every grain. Measured: 0.396
// geometric, 0.426 layered; the bound asks for half that compaction.
TEST(LayeredDeposition, EveryGrainLandsOnLayersThatSettled) {
  PrepareParams p = small_sample();
  p.deposition.grains = 200;
  p.deposition.layers = 4;
  p.tune_cohesion = false;
  PrepareReport report;
  const World world = prepare_maximal(p, report);
  EXPECT_EQ(world.model().disc_count(), 200u);
  EXPECT_EQ(report.grains_deposited, 200);
  const std::vector<DiscDef> geometric = deposit_ballistic(p.deposition);
  std::vector<Vec2> pos;
  std::vector<double> rad;
  for (const DiscDef& d : geometric) {
    pos.push_back(d.position);
    rad.push_back(d.radius);
  }
  const VolumeFraction whole_deposit =
      measure_volume_fraction(pos, rad, p.deposition.width, 2.0, 5.0);
  EXPECT_GT(report.deposit.bulk, whole_deposit.bulk + 0.015);
  // The same grains (radii and x drawn from the seed), in the order they were drawn.
  const std::vector<DiscDef> drawn = draw_grains(p.deposition);
  for (std::size_t i = 0; i < drawn.size(); ++i)
    ASSERT_EQ(world.model().radius[i], drawn[i].radius) << i;
}

}  // namespace
}  // namespace qs::prep
