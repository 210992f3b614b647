// qs_analyze RUNS.csv --out REPORT_DIR: the analysis of a study's runs (docs/analysis.md).
// Writes REPORT_DIR/summary.json and the figure tables; scripts/plot_study.py REPORT_DIR then
// draws the figures and index.html.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "analysis/runs_table.h"
#include "text/files.h"
#include "text/message.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* usage =
    "usage: qs_analyze RUNS.csv --out REPORT_DIR [options]\n"
    "\n"
    "Reads the study's runs table (and samples.csv beside it, if present), fits the paper's\n"
    "figures and writes REPORT_DIR/summary.json, fig2_depth.csv, fig2_collapse.csv,\n"
    "fig3_force_velocity.csv and fig4_powerlaw.csv. A parameters.json beside RUNS.csv is copied\n"
    "into REPORT_DIR for the report. Draw the figures with:\n"
    "  /usr/bin/python3 scripts/plot_study.py REPORT_DIR\n"
    "\n"
    "options:\n"
    "  --samples PATH               samples.csv (default: beside RUNS.csv, if present)\n"
    "  --parameters PATH            parameters.json to copy (default: beside RUNS.csv)\n"
    "  --reference-nu X             Fig. 3 density: target nu closest to X (default 0.432)\n"
    "  --min-plateau-fraction X     share of a force's runs with a plateau for the velocity\n"
    "                               fits (default 0.5)\n"
    "  --depth-level X              w/w_T for the depth-curve threshold (default 0.02)\n"
    "  --scan-lower X               smallest F_thr/F_c the power-law scan tries (default 0)\n"
    "  --threshold-variation X      relative F_thr change for the exponent error (default 0.05)\n"
    "  -q                           no summary on stdout\n";

double parse_number(const std::string& option, const char* text) {
  char* end = nullptr;
  const double x = std::strtod(text, &end);
  if (end == text || *end != '\0') {
    throw std::runtime_error(option + ": '" + text + "' is not a number");
  }
  return x;
}

struct Arguments {
  fs::path runs;
  fs::path out;
  std::optional<fs::path> samples;
  std::optional<fs::path> parameters;
  qs::analysis::ReportOptions options;
  bool quiet = false;
};

Arguments parse_arguments(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(usage, stdout);
      std::exit(0);
    } else if (arg == "--out") {
      a.out = next();
    } else if (arg == "--samples") {
      a.samples = next();
    } else if (arg == "--parameters") {
      a.parameters = next();
    } else if (arg == "--reference-nu") {
      a.options.reference_volume_fraction = parse_number(arg, next());
    } else if (arg == "--min-plateau-fraction") {
      a.options.min_plateau_fraction = parse_number(arg, next());
    } else if (arg == "--depth-level") {
      a.options.depth_threshold_level = parse_number(arg, next());
    } else if (arg == "--scan-lower") {
      a.options.power_law.scan_lower = parse_number(arg, next());
    } else if (arg == "--threshold-variation") {
      a.options.power_law.threshold_variation = parse_number(arg, next());
    } else if (arg == "-q") {
      a.quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw std::runtime_error("unknown option " + arg);
    } else if (a.runs.empty()) {
      a.runs = arg;
    } else {
      throw std::runtime_error("more than one runs table: " + arg);
    }
  }
  if (a.runs.empty() || a.out.empty()) throw std::runtime_error("RUNS.csv and --out are required");
  const fs::path beside = a.runs.parent_path();
  if (!a.samples && fs::exists(beside / "samples.csv")) a.samples = beside / "samples.csv";
  if (!a.parameters && fs::exists(beside / "parameters.json")) {
    a.parameters = beside / "parameters.json";
  }
  return a;
}

void print_summary(const qs::analysis::StudyReport& r) {
  std::printf("qs_analyze: %zu runs, %zu densities; Fig. 3 density '%s'\n", r.runs,
              r.densities.size(), r.reference_label.c_str());
  for (const qs::analysis::DensityReport& d : r.densities) {
    std::printf("  %-12s nu = %.4f  ", d.label.c_str(), d.volume_fraction.mean);
    if (d.power_law) {
      std::printf("F_thr/F_c = %.4f +- %.4f  theta = %.4f +- %.4f", d.power_law->best.threshold,
                  d.power_law->threshold_error, d.power_law->best.exponent,
                  d.power_law->exponent_error);
    } else {
      std::printf("no power law");
    }
    if (d.parabola_fixed) {
      std::printf("  parabola F_thr/F_c = %.4f +- %.4f", d.parabola_fixed->threshold,
                  d.parabola_fixed->threshold_error);
    }
    std::printf("\n");
    for (const std::string& n : d.notes)
      std::printf("    note: %s\n", n.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Arguments a = parse_arguments(argc, argv);
    const std::vector<qs::analysis::RunRecord> runs = qs::analysis::read_runs_csv(a.runs);
    std::vector<qs::analysis::SampleRecord> samples;
    a.options.runs_source = a.runs.string();
    if (a.samples) {
      samples = qs::analysis::read_samples_csv(*a.samples);
      a.options.samples_source = a.samples->string();
    }
    std::optional<std::span<const qs::analysis::SampleRecord>> sample_span;
    if (a.samples) sample_span = std::span<const qs::analysis::SampleRecord>(samples);
    const qs::analysis::StudyReport report =
        qs::analysis::analyze_study(runs, sample_span, a.options);
    // Read before anything is written: a parameters file that cannot be read leaves no report.
    std::optional<std::string> parameters;
    if (a.parameters) parameters = qs::text::read_file(*a.parameters);
    qs::analysis::write_report(report, a.out);
    if (parameters) qs::text::write_file_atomic(a.out / "parameters.json", *parameters);
    if (!a.quiet) print_summary(report);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qs_analyze: %s\n", qs::text::one_line(e.what()).c_str());
    return 1;
  }
}
