// runs.csv and samples.csv reading, and analyze_study / write_report on a small table.
#include "analysis/runs_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "analysis/report.h"

namespace qs::analysis {
namespace {

const std::string header =
    "density_label,target_volume_fraction,volume_fraction,sample_seed,intruder_x,"
    "force_over_cohesion,depth_weight_fraction,average_velocity,has_plateau,reached_floor,"
    "bonds_broken,run_dir\n";

std::string message_of(const std::string& text) {
  try {
    parse_runs_csv(text, "runs.csv");
  } catch (const TableError& e) {
    return e.what();
  }
  return "";
}

TEST(RunsTable, ReadsEveryColumn) {
  const std::string text = header +
                           "nu0.43,0.43,0.4312,7,12.5,0.8,0.25,-0.031,true,false,120,runs/a\n"
                           "\n"
                           "nu0.43,0.43,0.4301,8,12.5,0.3,0.0,,false,false,3,\"runs/b,c\"\r\n";
  const std::vector<RunRecord> runs = parse_runs_csv(text, "runs.csv");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].density_label, "nu0.43");
  ASSERT_TRUE(runs[0].target_volume_fraction);
  EXPECT_DOUBLE_EQ(*runs[0].target_volume_fraction, 0.43);
  EXPECT_DOUBLE_EQ(runs[0].volume_fraction, 0.4312);
  EXPECT_EQ(runs[0].sample_seed, 7u);
  EXPECT_DOUBLE_EQ(runs[0].intruder_x, 12.5);
  EXPECT_DOUBLE_EQ(runs[0].force_over_cohesion, 0.8);
  EXPECT_DOUBLE_EQ(runs[0].depth_weight_fraction, 0.25);
  ASSERT_TRUE(runs[0].average_velocity);
  EXPECT_DOUBLE_EQ(*runs[0].average_velocity, -0.031);
  EXPECT_TRUE(runs[0].has_plateau);
  EXPECT_FALSE(runs[0].reached_floor);
  EXPECT_EQ(runs[0].bonds_broken, 120);
  EXPECT_EQ(runs[0].run_dir, "runs/a");
  EXPECT_FALSE(runs[1].average_velocity);
  EXPECT_EQ(runs[1].run_dir, "runs/b,c");
  const RunResult r = to_run_result(runs[1]);
  EXPECT_FALSE(r.has_plateau);
}

TEST(RunsTable, ColumnsInAnyOrderAndExtraColumnsAreIgnored) {
  const std::string text =
      "run_dir,extra,bonds_broken,reached_floor,has_plateau,average_velocity,"
      "depth_weight_fraction,force_over_cohesion,intruder_x,sample_seed,volume_fraction,"
      "target_volume_fraction,density_label\n"
      "r,x,0,1,1,0.5,0.1,2,3,4,0.41,0.4,nu0.40\n";
  const std::vector<RunRecord> runs = parse_runs_csv(text, "runs.csv");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].density_label, "nu0.40");
  EXPECT_TRUE(runs[0].reached_floor);
  EXPECT_DOUBLE_EQ(*runs[0].average_velocity, 0.5);
}

TEST(RunsTable, ErrorsNameTheLineAndColumn) {
  EXPECT_NE(message_of("density_label,volume_fraction\nx,1\n").find("missing column"),
            std::string::npos);
  const std::string bad_number = message_of(header + "a,0.4,0.4x,1,0,1,0,,false,false,0,r\n");
  EXPECT_NE(bad_number.find("runs.csv:2: column 'volume_fraction'"), std::string::npos)
      << bad_number;
  EXPECT_NE(message_of(header + "a,0.4,0.4,1,0,1,0,,true,false,0,r\n").find("has_plateau is true"),
            std::string::npos);
  EXPECT_NE(message_of(header + "a,0.4,0.4,1,0,1,0,,yes,false,0,r\n").find("true/false"),
            std::string::npos);
  EXPECT_NE(message_of(header + "a,0.4,0.4,1,0,1,0,,false,false,0\n").find("11 fields"),
            std::string::npos);
  EXPECT_NE(message_of(header + "a,0.4,0.4,-1,0,1,0,,false,false,0,r\n").find("integer"),
            std::string::npos);
  EXPECT_NE(message_of(header + "a,0.4,0.4,1,0,nan,0,,false,false,0,r\n").find("finite"),
            std::string::npos);
  EXPECT_NE(message_of("").find("empty table"), std::string::npos);
}

// What the study writes (format_run_row, format_sample_row) reads back to the same records, bit
// for bit, under the header the study writes.
TEST(RunsTable, WhatTheStudyWritesReadsBackEqual) {
  EXPECT_EQ(runs_csv_header(), header);
  RunRecord a;
  a.density_label = "nu0.43, \"odd\"";
  a.target_volume_fraction = 0.43;
  a.volume_fraction = 0.1 + 0.2;  // 0.30000000000000004
  a.sample_seed = 18446744073709551615ULL;
  a.intruder_x = 1.0 / 3.0;
  a.force_over_cohesion = 2.17;
  a.depth_weight_fraction = 1.827863318759615e-05;
  a.average_velocity = -0.031;
  a.has_plateau = true;
  a.bonds_broken = 120;
  a.run_dir = "runs/a,b";
  RunRecord b;
  b.density_label = "max";
  b.volume_fraction = 0.44;
  b.reached_floor = true;
  const std::string text = runs_csv_header() + format_run_row(a) + format_run_row(b);
  EXPECT_EQ(format_run_row(b), "max,,0.44,0,0,0,0,,0,1,0,\n");
  const std::vector<RunRecord> back = parse_runs_csv(text, "runs.csv");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const RunRecord& w = i == 0 ? a : b;
    const RunRecord& r = back[i];
    EXPECT_EQ(r.density_label, w.density_label);
    EXPECT_EQ(r.target_volume_fraction, w.target_volume_fraction);
    EXPECT_EQ(r.volume_fraction, w.volume_fraction);
    EXPECT_EQ(r.sample_seed, w.sample_seed);
    EXPECT_EQ(r.intruder_x, w.intruder_x);
    EXPECT_EQ(r.force_over_cohesion, w.force_over_cohesion);
    EXPECT_EQ(r.depth_weight_fraction, w.depth_weight_fraction);
    EXPECT_EQ(r.average_velocity, w.average_velocity);
    EXPECT_EQ(r.has_plateau, w.has_plateau);
    EXPECT_EQ(r.reached_floor, w.reached_floor);
    EXPECT_EQ(r.bonds_broken, w.bonds_broken);
    EXPECT_EQ(r.run_dir, w.run_dir);
  }
  const SampleRecord s{7, 0.441, 0.1 + 0.2, 350.5};
  const auto samples =
      parse_samples_csv(samples_csv_header() + format_sample_row(s), "samples.csv");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].sample_seed, 7u);
  EXPECT_EQ(samples[0].volume_fraction_max, 0.441);
  EXPECT_EQ(samples[0].volume_fraction_min, 0.1 + 0.2);
  EXPECT_EQ(samples[0].bond_number, 350.5);
}

TEST(SamplesTable, ReadsAndRefusesDuplicateSeeds) {
  const std::string h = "sample_seed,volume_fraction_max,volume_fraction_min,bond_number\n";
  const auto s = parse_samples_csv(h + "1,0.441,0.344,350\n2,0.43,0.33,360\n", "samples.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].volume_fraction_min, 0.344);
  EXPECT_DOUBLE_EQ(s[1].bond_number, 360.0);
  EXPECT_THROW(parse_samples_csv(h + "1,0.44,0.34,1\n1,0.43,0.33,1\n", "samples.csv"), TableError);
}

// Two densities, four seeds, v = (F - F_thr)^(1/2) exactly: the report's fits recover F_thr.
TEST(Report, AnalyzesASmallStudyAndWritesItsFiles) {
  std::ostringstream csv;
  csv << std::setprecision(17) << header;
  const double thresholds[2] = {0.42, 0.30};
  const double nus[2] = {0.43, 0.35};
  const char* labels[2] = {"nu0.43", "nu0.35"};
  for (int d = 0; d < 2; ++d) {
    for (int seed = 1; seed <= 4; ++seed) {
      for (int i = 0; i < 12; ++i) {
        const double f = 0.2 + 0.25 * i;
        const bool plateau = f > thresholds[d] + 0.05;
        const double depth = std::min(1.0, std::max(0.0, (f / nus[d] - 1.0) / 6.0));
        csv << labels[d] << "," << nus[d] << "," << nus[d] + 0.001 * seed << "," << seed << ",10,"
            << f << "," << depth << ",";
        if (plateau) csv << -std::sqrt(f - thresholds[d]);
        csv << "," << (plateau ? "true" : "false") << ",false,10,run\n";
      }
    }
  }
  const auto runs = parse_runs_csv(csv.str(), "runs.csv");
  const std::string samples_text =
      "sample_seed,volume_fraction_max,volume_fraction_min,bond_number\n"
      "1,0.441,0.344,300\n2,0.428,0.327,310\n3,0.451,0.35,320\n4,0.44,0.34,330\n";
  const auto samples = parse_samples_csv(samples_text, "samples.csv");
  ReportOptions o;
  o.runs_source = "runs.csv";
  const StudyReport r = analyze_study(runs, std::span<const SampleRecord>(samples), o);
  ASSERT_EQ(r.densities.size(), 2u);
  EXPECT_EQ(r.reference_label, "nu0.43");
  for (const DensityReport& d : r.densities) {
    ASSERT_TRUE(d.power_law) << d.label;
    const double truth = d.label == "nu0.43" ? 0.42 : 0.30;
    EXPECT_NEAR(d.power_law->best.threshold, truth, 1e-6) << d.label;
    EXPECT_NEAR(d.power_law->best.exponent, 0.5, 1e-6) << d.label;
    ASSERT_TRUE(d.parabola_fixed);
    EXPECT_NEAR(d.parabola_fixed->threshold, truth, 1e-9);
    EXPECT_EQ(d.sample_seeds, 4u);
    ASSERT_TRUE(d.samples);
    EXPECT_DOUBLE_EQ(d.samples->volume_fraction_max.min, 0.428);
    EXPECT_DOUBLE_EQ(d.samples->volume_fraction_min.max, 0.35);
  }
  ASSERT_TRUE(r.samples);
  EXPECT_EQ(r.samples->samples, 4u);
  ASSERT_TRUE(r.collapse_nu.quality);
  EXPECT_LT(r.collapse_nu.quality->all.quality, r.collapse_nu2.quality->all.quality);

  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "qs_study_report_test";
  std::filesystem::remove_all(dir);
  write_report(r, dir);
  for (const char* name : {"summary.json", "fig2_depth.csv", "fig2_collapse.csv",
                           "fig3_force_velocity.csv", "fig4_powerlaw.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  std::ifstream in(dir / "summary.json");
  std::stringstream json;
  json << in.rdbuf();
  for (const char* key : {"\"threshold_force_over_cohesion\"", "\"exponent\"", "\"exponent_error\"",
                          "\"volume_fraction_max\"", "\"parabola_free\""}) {
    EXPECT_NE(json.str().find(key), std::string::npos) << key;
  }
  EXPECT_EQ(json.str().find("nan"), std::string::npos);
}

// The study writes an empty target for densities without one ("max": no removal); such a density
// stands for its measured nu when choosing the Fig. 3 density.
TEST(Report, DensityWithoutTargetUsesItsMeasuredVolumeFraction) {
  const std::string text = header + "max,,0.44,1,0,0.5,0.0,,false,false,0,r\n" +
                           "max,,0.42,2,0,1.0,0.1,,false,false,0,r\n" +
                           "0.35,0.35,0.351,1,0,1.0,0.3,,false,false,0,r\n";
  const auto runs = parse_runs_csv(text, "runs.csv");
  EXPECT_FALSE(runs[0].target_volume_fraction);
  const StudyReport r = analyze_study(runs, std::nullopt, ReportOptions{});
  ASSERT_EQ(r.densities.size(), 2u);
  const DensityReport& max = r.densities[1];
  ASSERT_EQ(max.label, "max");
  EXPECT_FALSE(max.has_target);
  EXPECT_NEAR(max.target_volume_fraction, 0.43, 1e-15);
  EXPECT_EQ(r.reference_label, "max");
}

TEST(Report, MissingPlateausBecomeNotesNotFailures) {
  const std::string text = header + "a,0.4,0.4,1,0,0.5,0.0,,false,false,0,r\n" +
                           "a,0.4,0.4,1,0,1.0,0.1,,false,false,0,r\n";
  const auto runs = parse_runs_csv(text, "runs.csv");
  const StudyReport r = analyze_study(runs, std::nullopt, ReportOptions{});
  ASSERT_EQ(r.densities.size(), 1u);
  EXPECT_FALSE(r.densities[0].power_law);
  ASSERT_FALSE(r.densities[0].notes.empty());
  EXPECT_NE(r.densities[0].notes[0].find("plateau"), std::string::npos);
  EXPECT_FALSE(r.collapse_nu.quality);  // one density: no collapse to measure
  EXPECT_NE(summary_json(r).find("\"exponent\": null"), std::string::npos);
}

}  // namespace
}  // namespace qs::analysis
