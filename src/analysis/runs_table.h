// The tables a study writes and the analysis reads (docs/analysis.md section 5): runs.csv, one
// row per penetration run, samples.csv, one row per prepared sample configuration, and the
// tables of the other experiments (pullout.csv, shear.csv, drag.csv). Each table
// is described once (runs_table.cpp: a column's name, how it is written and how it is read back),
// and the study's writer (src/study/study.cpp) and the readers here both follow that description.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/analysis.h"

namespace qs::analysis {

// Thrown for a table that cannot be read: the message names the file (or "<text>"), the line and
// the column.
class TableError : public std::runtime_error {
 public:
  explicit TableError(const std::string& message) : std::runtime_error(message) {}
};

// One row of runs.csv. Columns are found by their header name, in any order; columns not listed
// here are ignored, so the study may add more.
struct RunRecord {
  std::string density_label;  // names the density, e.g. "nu0.43"
  // The nu the sample was pruned to; empty for a density without a target (no removal, or every
  // loose end removed).
  std::optional<double> target_volume_fraction;
  double volume_fraction = 0.0;            // the nu measured on the sample
  std::uint64_t sample_seed = 0;           // the configuration (joins samples.csv)
  double intruder_x = 0.0;                 // intruder start x (length)
  double force_over_cohesion = 0.0;        // F_d / F_c
  double depth_weight_fraction = 0.0;      // w / w_T
  std::optional<double> average_velocity;  // v_avg (length / time); empty without a plateau
  bool has_plateau = false;
  bool reached_floor = false;
  std::int64_t bonds_broken = 0;
  std::string run_dir;
};

// One row of samples.csv.
struct SampleRecord {
  std::uint64_t sample_seed = 0;
  double volume_fraction_max = 0.0;  // after settling, before any removal [QS11 Fig. 1a]
  double volume_fraction_min = 0.0;  // after removing every loose end [QS11 Fig. 1b]
  double bond_number = 0.0;          // F_c / (m g_eff) of the barely stable sample
};

// One row of pullout.csv: a pull-out with restored cohesion after a penetration (docs/study.md,
// docs/experiments.md section 3).
struct PulloutRecord {
  std::uint64_t sample_seed = 0;
  std::string density_label;
  double force_over_cohesion = 0.0;  // F_d / F_c of the penetration before the pull
  bool escaped = false;
  double pull_force_over_drive = 0.0;   // F_pull / F_d
  double pull_force_over_weight = 0.0;  // F_pull / W_I
  double pull_force_over_cohesion = 0.0;
  std::int64_t bonds_restored = 0;
};

// One row of shear.csv: one direct shear at one depth (docs/experiments.md section 4).
struct ShearRecord {
  std::uint64_t sample_seed = 0;
  std::string state;  // "intact" or "collapsed"
  double depth_fraction = 0.0;
  double depth = 0.0;           // length
  double normal_stress = 0.0;   // sigma_v (force / length)
  double shear_strength = 0.0;  // tau (force / length)
  bool failed = false;
  std::int64_t bonds_across = 0;
};

// One row of drag.csv: a penetration with or without Stokes drag on the grains
// (docs/experiments.md section 5).
struct DragRecord {
  std::uint64_t sample_seed = 0;
  std::string density_label;
  double force_over_cohesion = 0.0;
  bool drag = false;
  double viscosity = 0.0;  // eta in simulation units; 0 without drag
  double depth_weight_fraction = 0.0;
  std::optional<double> average_velocity;  // empty without a plateau
  std::int64_t bonds_broken = 0;
};

// The exact header names, in the order the study writes them.
const std::vector<std::string>& run_columns();
const std::vector<std::string>& sample_columns();

// The header line and one record's line, as the study writes them (the project's CSV rule,
// text/csv.h): numbers in the shortest form that reads back to the same bits, an empty field for
// a missing value, booleans as 1/0.
std::string runs_csv_header();
std::string format_run_row(const RunRecord& record);
std::string samples_csv_header();
std::string format_sample_row(const SampleRecord& record);
std::string pullout_csv_header();
std::string format_pullout_row(const PulloutRecord& record);
std::string shear_csv_header();
std::string format_shear_row(const ShearRecord& record);
std::string drag_csv_header();
std::string format_drag_row(const DragRecord& record);

// Parse a whole table; `source` names it in error messages. Booleans are true/false or 1/0; a row
// with has_plateau true needs an average_velocity. Empty lines are skipped; fields may be quoted
// ("a, b" with "" for a quote).
std::vector<RunRecord> parse_runs_csv(std::string_view text, const std::string& source);
std::vector<SampleRecord> parse_samples_csv(std::string_view text, const std::string& source);

std::vector<PulloutRecord> parse_pullout_csv(std::string_view text, const std::string& source);
std::vector<ShearRecord> parse_shear_csv(std::string_view text, const std::string& source);
std::vector<DragRecord> parse_drag_csv(std::string_view text, const std::string& source);

std::vector<RunRecord> read_runs_csv(const std::filesystem::path& path);
std::vector<SampleRecord> read_samples_csv(const std::filesystem::path& path);
std::vector<PulloutRecord> read_pullout_csv(const std::filesystem::path& path);
std::vector<ShearRecord> read_shear_csv(const std::filesystem::path& path);
std::vector<DragRecord> read_drag_csv(const std::filesystem::path& path);

// The part of a record the analysis uses.
RunResult to_run_result(const RunRecord& record);

}  // namespace qs::analysis
