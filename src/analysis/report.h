// The whole analysis of a study's runs.csv (and samples.csv) and the files it writes for the
// figures and the report (docs/analysis.md section 5): summary.json and fig*.csv.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "analysis/extras.h"
#include "analysis/runs_table.h"

namespace qs::analysis {

struct ReportOptions {
  // Fig. 3 is drawn for the density whose target volume fraction is closest to this [QS11].
  double reference_volume_fraction = 0.432;
  // A force enters the velocity fits when at least this fraction of its runs had a plateau.
  double min_plateau_fraction = 0.5;
  // w / w_T that the depth curve must reach for the Fig. 2 threshold estimate (eq. A7).
  double depth_threshold_level = 0.02;
  PowerLawOptions power_law;
  std::string runs_source;     // recorded in summary.json
  std::string samples_source;  // empty when no samples.csv was given
};

// Smallest, largest and mean (with probable error) of a quantity over samples.
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
  MeanWithError mean;
};

struct SampleRanges {
  std::size_t samples = 0;
  ValueRange volume_fraction_max;
  ValueRange volume_fraction_min;
  ValueRange bond_number;
};

struct DensityReport {
  std::string label;
  // Mean target nu over its runs; the mean measured nu when any run has no target.
  double target_volume_fraction = 0.0;
  bool has_target = false;        // every run had a target
  MeanWithError volume_fraction;  // initial nu over its runs
  std::size_t runs = 0;
  std::size_t forces = 0;
  std::size_t sample_seeds = 0;            // distinct seeds
  std::vector<ForceSpeed> plateau_points;  // the points the velocity fits used
  std::optional<ParabolaFit> parabola_free;
  std::optional<ParabolaFit> parabola_fixed;
  std::optional<PowerLawResult> power_law;
  // ln v against ln F_d with no threshold (eq. P2 at F_thr = 0): the exponent a reader gets
  // without the threshold scan.
  std::optional<PowerLawFit> power_law_without_threshold;
  std::optional<double> depth_threshold;
  std::optional<SampleRanges> samples;  // over the seeds its runs used
  std::vector<std::string> notes;       // why a fit or a range is missing
};

struct CollapseReport {
  int power = 1;  // force divided by nu^power
  std::vector<Curve> curves;
  std::optional<CollapseSummary> quality;
  std::string note;  // why quality is missing
};

struct StudyReport {
  ReportOptions options;
  std::size_t runs = 0;
  std::vector<ForceGroup> groups;
  std::vector<Curve> depth;  // Fig. 2
  CollapseReport collapse_nu;
  CollapseReport collapse_nu2;
  std::vector<DensityReport> densities;
  std::string reference_label;          // the density of Fig. 3
  std::optional<SampleRanges> samples;  // over every row of samples.csv
  std::optional<ExtrasReport> extras;   // pull-out, shear, drag (when the study ran them)
  std::vector<std::string> notes;
};

// Runs every analysis; a fit that cannot be made is recorded in `notes` rather than aborting.
// Throws AnalysisError only for no runs at all.
StudyReport analyze_study(std::span<const RunRecord> runs,
                          std::optional<std::span<const SampleRecord>> samples,
                          const ReportOptions& options);

// Writes summary.json, fig2_depth.csv, fig2_collapse.csv, fig3_force_velocity.csv and
// fig4_powerlaw.csv into `folder` (created if needed). Throws std::runtime_error on I/O failure.
void write_report(const StudyReport& report, const std::filesystem::path& folder);

// The text of summary.json (docs/analysis.md section 5.3).
std::string summary_json(const StudyReport& report);

}  // namespace qs::analysis
