// What the command-line tests of prepare, study and the experiments share: tiny samples, reading
// the JSON and CSV files back, and the rule for bad input.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "run_quicksand.h"
#include "text/csv.h"
#include "text/json.h"

namespace quicksand::test {

// 60 grains in a box 8 wide, at the settling F_c (no search for the barely-stable one): a
// sample in half a second.
inline const std::string tiny_sample =
    " --set deposition.grains=60 --set deposition.width=8 --set tuning.enabled=false";

inline qs::text::Json json_of(const std::filesystem::path& file) {
  return qs::text::parse_json(read_file(file), file.string());
}

inline std::vector<qs::text::CsvRecord> csv_of(const std::filesystem::path& file) {
  return qs::text::read_csv(read_file(file));
}

// The number in column `name` of row `row` (row 0 is the header).
inline double column(const std::vector<qs::text::CsvRecord>& rows, std::size_t row,
                     const std::string& name) {
  const std::vector<std::string>& head = rows.front().fields;
  const auto at = std::find(head.begin(), head.end(), name);
  EXPECT_NE(at, head.end()) << name;
  if (at == head.end()) return 0.0;
  return std::stod(rows.at(row).fields.at(static_cast<std::size_t>(at - head.begin())));
}

// A tiny sample prepared into dir/sample.
inline std::filesystem::path make_sample(const std::filesystem::path& dir) {
  const std::filesystem::path sample = dir / "sample";
  const Result r = run_quicksand(
      "prepare " + example("prepare.toml") + tiny_sample + " -q --out " + sample.string(), dir);
  EXPECT_EQ(r.status, 0) << r.err;
  return sample;
}

// Bad input: exit status 2, one line on stderr that holds `part`, and no output folder.
inline void expect_rejected(const std::filesystem::path& dir, const std::string& args,
                            const std::string& part) {
  static int calls = 0;
  const std::filesystem::path out = dir / ("rejected_" + std::to_string(calls++));
  const Result r = run_quicksand(args + " --out " + out.string(), dir);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("quicksand: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << args << "\n" << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << args;
}

}  // namespace quicksand::test
