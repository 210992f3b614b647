// Which seeds stand for a density (docs/study.md, "Densities a seed cannot reach"): a pruned
// sample counts for its target within target_slack above it; `max` and `min` always count.
#include <gtest/gtest.h>

#include <fstream>

#include "io/error.h"
#include "qs/study/study.h"

namespace qs::study {
namespace {
namespace fs = std::filesystem;

DensitySpec target(const std::string& label, double nu) {
  return {label, prep::Removal::to_target, nu};
}

TEST(Densities, ATargetCountsWithinTheSlackAboveIt) {
  const DensitySpec d = target("0.350", 0.35);
  EXPECT_TRUE(reaches_density(d, 0.3535));  // the removal's usual overshoot (a standard sample)
  EXPECT_TRUE(reaches_density(d, 0.30));    // below: pruned past it
  EXPECT_TRUE(reaches_density(d, 0.35 + target_slack - 1e-9));
  EXPECT_FALSE(reaches_density(d, 0.35 + target_slack + 1e-9));
  EXPECT_FALSE(reaches_density(d, 0.4006));  // every loose end gone above the target
  // No target: the maximal and the minimal sample stand for themselves at any fraction.
  EXPECT_TRUE(reaches_density({"max", prep::Removal::none, 0.0}, 0.9));
  EXPECT_TRUE(reaches_density({"min", prep::Removal::all, 0.0}, 0.9));
}

fs::path write_table(const std::string& name, const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("qs_densities_test_" + name + ".csv");
  std::ofstream(file) << text;
  return file;
}

TEST(Densities, LeftOutNotesNameEachSeedAndFraction) {
  StudySpec spec;
  spec.densities = {
      {"max", prep::Removal::none, 0.0}, target("0.400", 0.40), target("0.350", 0.35)};
  const fs::path file = write_table("notes",
                                    "sample_seed,density_label,volume_fraction,particles,removed,"
                                    "stable\n"
                                    "1,max,0.4506,600,0,1\n"
                                    "1,0.400,0.4008,486,114,1\n"
                                    "1,0.350,0.4006,482,118,1\n"
                                    "2,max,0.4146,600,0,1\n"
                                    "2,0.400,0.4025,574,26,1\n"
                                    "2,0.350,0.3535,490,110,1\n");
  const std::vector<std::string> notes = densities_left_out(spec, file);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("density 0.350: seed 1 left out"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("0.401"), std::string::npos) << notes[0];
  EXPECT_EQ(notes[0], density_left_out_note(spec.densities[2], 1, 0.4006));
}

TEST(Densities, AMalformedRowIsOneErrorNamingTheFileAndLine) {
  StudySpec spec;
  spec.densities = {target("0.350", 0.35)};
  const fs::path file = write_table("bad",
                                    "sample_seed,density_label,volume_fraction,particles,removed,"
                                    "stable\n"
                                    "1,0.350,0.36,482,118,1\n"
                                    "2,0.350,not-a-number,490,110,1\n");
  try {
    densities_left_out(spec, file);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + " line 3"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace qs::study
