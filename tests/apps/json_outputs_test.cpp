// Every JSON file the commands write (run, prepare with --seeds, study and its report) parses
// with a strict RFC 8259 parser, which rejects NaN and Infinity; non-finite numbers are null and
// booleans are true/false (text/json.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "run_quicksand.h"
#include "text/json.h"

namespace quicksand::test {
namespace {

namespace fs = std::filesystem;
using qs::text::Json;

// Strings that a hand-written writer would have put where a number belongs.
void expect_no_number_as_text(const Json& j, const std::string& where) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      expect_no_number_as_text(value, where + "." + key);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      expect_no_number_as_text(j[i], where + "[" + std::to_string(i) + "]");
  } else if (j.is_string()) {
    const std::string s = j.get<std::string>();
    for (const char* bad : {"nan", "-nan", "inf", "-inf", "Infinity", "-Infinity", "NaN"})
      EXPECT_NE(s, bad) << where;
  }
}

Json parse_file(const fs::path& path) {
  return qs::text::parse_json(read_file(path), path.string());
}

TEST(JsonOutputs, EveryFileTheCommandsWriteParsesStrictly) {
  const fs::path dir = scratch("json_outputs");
  const std::string small = " --set deposition.grains=60 --set deposition.width=8";
  ASSERT_EQ(run_quicksand("run " + example("settling_pile.toml") +
                              " --set stop.steps=20 -q --out " + (dir / "run").string(),
                          dir)
                .status,
            0);
  ASSERT_EQ(run_quicksand("prepare " + example("prepare.toml") + small +
                              " --set tuning.enabled=false --seeds 2 --jobs 2 -q --out " +
                              (dir / "prepare").string(),
                          dir)
                .status,
            0);
  // One density, one force and a short run: the report's fits cannot be made, so its summary
  // holds nulls where a hand-written writer once put "nan".
  ASSERT_EQ(
      run_quicksand("study " + std::string(QS_SOURCE_DIR) + "/tests/study/tiny_study.toml" + small +
                        " --set study.forces=[3.0] --set study.densities=['max']"
                        " --set penetration.max_time=2 --jobs 2 -q --out " +
                        (dir / "study").string(),
                    dir)
          .status,
      0);

  std::set<std::string> parsed;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = fs::relative(entry.path(), dir).string();
    Json j;
    ASSERT_NO_THROW(j = parse_file(entry.path())) << name;
    expect_no_number_as_text(j, name);
    parsed.insert(name);
  }
  for (const char* expected :
       {"run/manifest.json", "prepare/seeds.json", "prepare/seed_1/summary.json",
        "prepare/seed_2/summary.json", "study/report/summary.json", "study/report/parameters.json",
        "study/samples/seed_5/summary.json", "study/samples/seed_5_max/summary.json",
        "study/runs/max/seed_5_x0/F3.0000/summary.json"}) {
    EXPECT_EQ(parsed.count(expected), 1u) << expected;
  }

  // Booleans are booleans; a missing or non-finite number is null.
  const Json prepared = parse_file(dir / "prepare/seed_1/summary.json");
  EXPECT_TRUE(prepared.at("stable_after_removal").is_boolean());
  EXPECT_TRUE(prepared.at("settled").is_boolean());
  EXPECT_TRUE(
      parse_file(dir / "study/report/parameters.json").at("force_includes_weight").is_boolean());
  const Json run = parse_file(dir / "study/runs/max/seed_5_x0/F3.0000/summary.json");
  EXPECT_TRUE(run.at("has_plateau").is_boolean());
  EXPECT_TRUE(run.at("reached_floor").is_boolean());
  const Json summary = parse_file(dir / "study/report/summary.json");
  const Json& density = summary.at("densities").at(0);
  EXPECT_TRUE(density.at("power_law").is_null());
  EXPECT_TRUE(density.at("exponent").is_null());
  EXPECT_TRUE(density.at("volume_fraction").at("error").is_null());  // one run: no error
  const Json manifest = parse_file(dir / "run/manifest.json");
  EXPECT_TRUE(manifest.at("resumed_from_step").is_null());
  EXPECT_TRUE(manifest.at("scene").at("material").at("bond_time").is_null());  // infinite
  EXPECT_EQ(manifest.at("final").at("step").get<int>(), 20);
  // Frictional discs without cohesion or rolling friction: the default kernel runs `colored`.
  EXPECT_EQ(manifest.at("solver_kernel").at("setting"), "auto");
  EXPECT_EQ(manifest.at("solver_kernel").at("in_use"), "colored");
}

}  // namespace
}  // namespace quicksand::test
