// The analysis of a study's other experiments (docs/analysis.md section 4b): the pull-out with
// restored cohesion, the shear profiles before and after the collapse, and the viscous-drag check.
// Pure functions on the records of pullout.csv, shear.csv and drag.csv (runs_table.h).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "analysis/runs_table.h"
#include "text/json.h"

namespace qs::analysis {

// tau = intercept + slope sigma_v over the failed tests of one state (eq. A8), unweighted least
// squares with the errors of eq. F3; with two points the line through them, without errors.
struct ShearLine {
  std::size_t points = 0;
  double intercept = 0.0;  // force / length
  std::optional<double> intercept_error;
  double slope = 0.0;  // tau / sigma_v growth: the Mohr-Coulomb friction coefficient
  std::optional<double> slope_error;
  MeanWithError strength;  // tau over the tests
  MeanWithError ratio;     // tau / sigma_v over the tests
  double normal_stress_min = 0.0;
  double normal_stress_max = 0.0;
};

// One force of the drag check: the penetrations without and with drag, over seeds.
struct DragComparison {
  double force_over_cohesion = 0.0;
  MeanWithError depth_without;  // w / w_T
  MeanWithError depth_with;
  std::optional<MeanWithError> speed_without;  // v_avg over the runs with a plateau
  std::optional<MeanWithError> speed_with;
};

struct ExtrasReport {
  std::size_t pullouts = 0;
  std::size_t escaped = 0;
  std::optional<MeanWithError> pull_over_drive;  // F_pull / F_d over the escaped runs
  std::optional<MeanWithError> pull_over_weight;
  std::optional<MeanWithError> pull_over_cohesion;
  std::optional<ShearLine> shear_intact;
  std::optional<ShearLine> shear_collapsed;
  std::vector<DragComparison> drag;
  std::vector<std::string> notes;  // what could not be analysed, and why
};

ExtrasReport analyze_extras(std::span<const PulloutRecord> pullouts,
                            std::span<const ShearRecord> shears, std::span<const DragRecord> drags);

// The "extras" object of the study's summary.json.
text::Json extras_json(const ExtrasReport& report);

}  // namespace qs::analysis
