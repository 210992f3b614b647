// A study folder is reused only for the inputs its tasks were made from (claim_study_inputs,
// docs/study.md "Parallelism, resume, MPI").
#include <gtest/gtest.h>

#include <filesystem>

#include "fresh_dir.h"
#include "io/error.h"
#include "qs/study/study.h"
#include "text/files.h"

namespace qs::study {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return test::fresh_dir("qs_inputs_test_", name);
}

StudySpec with_inputs(const std::string& json) {
  StudySpec spec;
  spec.resolved_json = json;
  return spec;
}

std::string error_of(const fs::path& out, const StudySpec& spec) {
  try {
    claim_study_inputs(out, spec);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyInputs, SameInputsAndMoreSeedsAreTakenOtherInputsRefused) {
  const fs::path out = fresh_dir("claim");
  const std::string base =
      R"({"study": {"seeds": 3, "forces": [0.5, 1.0]}, "penetration": {"max_time": 40.0}})";
  EXPECT_EQ(error_of(out, with_inputs(base)), "");  // a new folder: written
  ASSERT_TRUE(fs::exists(out / inputs_file));
  EXPECT_EQ(text::read_file(out / inputs_file).find("seeds"), std::string::npos);
  EXPECT_EQ(error_of(out, with_inputs(base)), "");  // the same inputs: resumed
  EXPECT_EQ(error_of(out, with_inputs(R"({"study": {"seeds": 6, "forces": [0.5, 1.0]},
                                          "penetration": {"max_time": 40.0}})")),
            "");  // more seeds: the same tasks and more

  const std::string changed = error_of(out, with_inputs(R"({"study": {"forces": [0.5, 1.0]},
                                                          "penetration": {"max_time": 20.0}})"));
  EXPECT_NE(changed.find("penetration.max_time = 40.0 (inputs.json), this study has 20.0"),
            std::string::npos)
      << changed;
  const std::string inserted = error_of(out, with_inputs(R"({"study": {"forces": [0.7, 0.5, 1.0]},
                                                           "penetration": {"max_time": 40.0}})"));
  EXPECT_NE(inserted.find("study.forces = [0.5,1.0]"), std::string::npos) << inserted;
  const std::string added = error_of(out, with_inputs(R"({"study": {"forces": [0.5, 1.0]},
      "penetration": {"max_time": 40.0, "bond_time": 1.0}})"));
  EXPECT_NE(added.find("penetration.bond_time = (absent)"), std::string::npos) << added;
  // A refused study leaves the folder's inputs as they were.
  EXPECT_EQ(error_of(out, with_inputs(base)), "");
}

TEST(StudyInputs, DensitiesAppendedAreTakenInsertedOrDroppedRefused) {
  const fs::path out = fresh_dir("densities");
  auto with = [](const std::string& densities) {
    return with_inputs(R"({"study": {"densities": )" + densities + R"(, "forces": [0.5]}})");
  };
  EXPECT_EQ(error_of(out, with(R"(["max"])")), "");
  EXPECT_EQ(error_of(out, with(R"(["max", 0.4])")), "");  // appended: the same tasks and more
  EXPECT_EQ(error_of(out, with(R"(["max", 0.4, "min"])")), "");
  const std::string inserted = error_of(out, with(R"(["max", 0.35, 0.4, "min"])"));
  EXPECT_NE(inserted.find("study.densities = [\"max\",0.4,\"min\"] (inputs.json)"),
            std::string::npos)
      << inserted;
  const std::string dropped = error_of(out, with(R"(["max", 0.4])"));
  EXPECT_NE(dropped.find("study.densities = [\"max\",0.4,\"min\"] (inputs.json)"),
            std::string::npos)
      << dropped;
  const std::string first = error_of(out, with(R"([0.4, "max", 0.4, "min"])"));
  EXPECT_NE(first.find("study.densities"), std::string::npos) << first;
  // Appending does not excuse another key.
  const std::string other = error_of(
      out, with_inputs(R"({"study": {"densities": ["max", 0.4, "min", 0.3], "forces": [0.7]}})"));
  EXPECT_NE(other.find("study.forces = [0.5]"), std::string::npos) << other;
}

TEST(StudyInputs, ForcesAppendedAreTakenInsertedOrDroppedRefused) {
  const fs::path out = fresh_dir("forces");
  auto with = [](const std::string& forces) {
    return with_inputs(R"({"study": {"densities": ["max"], "forces": )" + forces + "}}");
  };
  EXPECT_EQ(error_of(out, with("[0.5, 1.0]")), "");
  EXPECT_EQ(error_of(out, with("[0.5, 1.0, 0.7]")), "");  // appended: the same runs and more
  const std::string inserted = error_of(out, with("[0.5, 0.6, 1.0, 0.7]"));
  EXPECT_NE(inserted.find("study.forces = [0.5,1.0,0.7] (inputs.json)"), std::string::npos)
      << inserted;
  const std::string dropped = error_of(out, with("[0.5, 1.0]"));
  EXPECT_NE(dropped.find("study.forces = [0.5,1.0,0.7] (inputs.json)"), std::string::npos)
      << dropped;
  // Densities and forces appended together.
  EXPECT_EQ(error_of(out, with_inputs(R"({"study": {"densities": ["max", "min"],
                                           "forces": [0.5, 1.0, 0.7, 2.0]}})")),
            "");
}

}  // namespace
}  // namespace qs::study
