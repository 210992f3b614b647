// analyze_study and the report files (docs/analysis.md section 5).
#include "analysis/report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "text/csv.h"
#include "text/files.h"
#include "text/json.h"

namespace qs::analysis {

namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------ analysis

ValueRange range_of(const std::vector<double>& values) {
  ValueRange r;
  r.min = *std::min_element(values.begin(), values.end());
  r.max = *std::max_element(values.begin(), values.end());
  r.mean = average_with_probable_error(values);
  return r;
}

SampleRanges ranges_of(const std::vector<const SampleRecord*>& rows) {
  std::vector<double> hi, lo, bo;
  for (const SampleRecord* s : rows) {
    hi.push_back(s->volume_fraction_max);
    lo.push_back(s->volume_fraction_min);
    bo.push_back(s->bond_number);
  }
  SampleRanges r;
  r.samples = rows.size();
  r.volume_fraction_max = range_of(hi);
  r.volume_fraction_min = range_of(lo);
  r.bond_number = range_of(bo);
  return r;
}

CollapseReport collapse_of(const std::vector<Curve>& curves, int power) {
  CollapseReport c;
  c.power = power;
  try {
    for (const Curve& curve : curves)
      c.curves.push_back(scale_force_by_volume_fraction(curve, power));
    c.quality = summarize_collapse(c.curves);
  } catch (const AnalysisError& e) {
    c.note = e.what();
  }
  return c;
}

void fit_velocity(DensityReport& d, std::span<const ForceGroup> groups, const ReportOptions& o) {
  try {
    d.plateau_points = plateau_points(groups, d.label, o.min_plateau_fraction);
  } catch (const AnalysisError& e) {
    d.notes.push_back(e.what());
    return;
  }
  const auto attempt = [&](auto&& fit, const char* what) {
    try {
      fit();
    } catch (const AnalysisError& e) {
      d.notes.push_back(std::string(what) + ": " + e.what());
    }
  };
  attempt([&] { d.parabola_free = fit_parabola(d.plateau_points, false); }, "parabola_free");
  attempt([&] { d.parabola_fixed = fit_parabola(d.plateau_points, true); }, "parabola_fixed");
  attempt([&] { d.power_law = fit_power_law(d.plateau_points, o.power_law); }, "power_law");
  attempt(
      [&] { d.power_law_without_threshold = fit_power_law_at_threshold(d.plateau_points, 0.0); },
      "power_law_without_threshold");
}

// ------------------------------------------------------------------------ text output

using text::Json;
using text::json_or_null;

// A number of a figure table: empty when it is missing or not finite (docs/analysis.md: never
// NaN).
std::optional<double> table_number(double x) {
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}
std::optional<double> table_number(const std::optional<double>& x) {
  return x ? table_number(*x) : std::nullopt;
}

Json mean_json(const MeanWithError& m) {
  return {{"mean", m.mean}, {"error", json_or_null(m.error)}, {"count", m.count}};
}

Json range_json(const ValueRange& v) {
  return {{"min", v.min}, {"max", v.max}, {"mean", mean_json(v.mean)}};
}

Json ranges_json(const std::optional<SampleRanges>& r) {
  if (!r) return nullptr;
  return {{"samples", r->samples},
          {"volume_fraction_max", range_json(r->volume_fraction_max)},
          {"volume_fraction_min", range_json(r->volume_fraction_min)},
          {"bond_number", range_json(r->bond_number)}};
}

Json parabola_json(const std::optional<ParabolaFit>& p) {
  if (!p) return nullptr;
  return {{"equation",
           p->vertex_fixed ? "F_d/F_c = F_thr/F_c + a v^2" : "F_d/F_c = F_thr/F_c + a v^2 + b v"},
          {"points", p->points},
          {"threshold_force_over_cohesion", p->threshold},
          {"threshold_error", p->threshold_error},
          {"a", p->a},
          {"a_error", p->a_error},
          {"b", p->b},
          {"b_error", p->b_error},
          {"vertex_velocity", p->vertex_speed},
          {"vertex_velocity_error", p->vertex_speed_error},
          {"vertex_force_over_cohesion", p->vertex_force},
          {"residual_rms", p->residual_rms}};
}

Json power_law_json(const std::optional<PowerLawResult>& p) {
  if (!p) return nullptr;
  return {{"equation", "v = C (F_d/F_c - F_thr/F_c)^theta"},
          {"points", p->best.points},
          {"threshold_force_over_cohesion", p->best.threshold},
          {"threshold_error", p->threshold_error},
          {"exponent", p->best.exponent},
          {"exponent_error", p->exponent_error},
          {"exponent_variation_spread", p->exponent_variation_spread},
          {"exponent_statistical_error", p->exponent_statistical_error},
          {"exponent_regression_error_fixed_threshold", p->best.exponent_error},
          {"exponent_at_lower_threshold", p->exponent_lower},
          {"exponent_at_upper_threshold", json_or_null(p->exponent_upper)},
          {"log_prefactor", p->best.log_prefactor},
          {"residual_sum_of_squares", p->best.residual_sum_of_squares},
          {"threshold_at_scan_edge", p->threshold_at_scan_edge},
          {"scan", {p->scan.lower, p->scan.upper}}};
}

Json collapse_json(const CollapseReport& c) {
  Json j = {{"power", c.power}};
  if (!c.quality) {
    j["note"] = c.note;
    return j;
  }
  const auto one = [](const CollapseQuality& q) {
    return Json{{"quality", q.quality},
                {"relative_rms_spread", q.relative_rms_spread},
                {"range", {q.range.lower, q.range.upper}}};
  };
  j["all"] = one(c.quality->all);
  j["small_forces"] = one(c.quality->small_forces);
  j["large_forces"] = one(c.quality->large_forces);
  return j;
}

Json density_json(const DensityReport& d) {
  Json j = {{"density_label", d.label},
            {"target_volume_fraction", d.target_volume_fraction},
            {"target_given", d.has_target},
            {"volume_fraction", mean_json(d.volume_fraction)},
            {"runs", d.runs},
            {"forces", d.forces},
            {"sample_seeds", d.sample_seeds},
            {"plateau_forces", d.plateau_points.size()}};
  // The headline numbers, from the power law (null when it could not be fitted).
  const std::optional<PowerLawResult>& p = d.power_law;
  j["threshold_force_over_cohesion"] = p ? Json(p->best.threshold) : Json();
  j["threshold_error"] = p ? Json(p->threshold_error) : Json();
  j["exponent"] = p ? Json(p->best.exponent) : Json();
  j["exponent_error"] = p ? Json(p->exponent_error) : Json();
  j["depth_threshold_force_over_cohesion"] = json_or_null(d.depth_threshold);
  j["power_law"] = power_law_json(d.power_law);
  const std::optional<PowerLawFit>& z = d.power_law_without_threshold;
  j["power_law_without_threshold"] =
      z ? Json{{"equation", "v = C (F_d/F_c)^theta"},
               {"points", z->points},
               {"exponent", z->exponent},
               {"exponent_error", z->exponent_error},
               {"log_prefactor", z->log_prefactor},
               {"residual_sum_of_squares", z->residual_sum_of_squares}}
        : Json();
  j["parabola_free"] = parabola_json(d.parabola_free);
  j["parabola_fixed"] = parabola_json(d.parabola_fixed);
  j["samples"] = ranges_json(d.samples);
  j["notes"] = d.notes;
  return j;
}

std::string fig2_depth_csv(const StudyReport& r) {
  std::string s = text::csv_header({"density_label", "volume_fraction", "force_over_cohesion",
                                    "depth_weight_fraction", "depth_weight_fraction_error", "runs",
                                    "floor_runs"});
  for (const ForceGroup& g : r.groups) {
    s += text::CsvRow()
             .text(g.density_label)
             .number(table_number(g.volume_fraction.mean))
             .number(table_number(g.force_over_cohesion))
             .number(table_number(g.depth.mean))
             .number(table_number(g.depth.error))
             .number(g.runs)
             .number(g.floor_runs)
             .line();
  }
  return s;
}

std::string fig2_collapse_csv(const StudyReport& r) {
  std::string s = text::csv_header({"scaling", "density_label", "volume_fraction", "scaled_force",
                                    "depth_weight_fraction", "depth_weight_fraction_error"});
  for (const CollapseReport* c : {&r.collapse_nu, &r.collapse_nu2}) {
    const char* name = c->power == 1 ? "nu" : "nu2";
    for (const Curve& curve : c->curves) {
      for (const CurvePoint& p : curve.points) {
        s += text::CsvRow()
                 .text(name)
                 .text(curve.label)
                 .number(table_number(curve.volume_fraction))
                 .number(table_number(p.x))
                 .number(table_number(p.y))
                 .number(table_number(p.y_error))
                 .line();
      }
    }
  }
  return s;
}

bool used_in_fit(const DensityReport& d, double force) {
  return std::any_of(d.plateau_points.begin(), d.plateau_points.end(),
                     [&](const ForceSpeed& p) { return p.force == force; });
}

const DensityReport* density_of(const StudyReport& r, const std::string& label) {
  for (const DensityReport& d : r.densities) {
    if (d.label == label) return &d;
  }
  return nullptr;
}

std::string fig3_csv(const StudyReport& r) {
  std::string s = text::csv_header({"density_label", "force_over_cohesion", "average_velocity",
                                    "average_velocity_error", "plateau_runs", "runs", "used_in_fit",
                                    "fit_force_vertex_free", "fit_force_vertex_fixed"});
  for (const ForceGroup& g : r.groups) {
    if (!g.speed) continue;
    const DensityReport* d = density_of(r, g.density_label);
    const double v = g.speed->mean;
    std::optional<double> free_fit, fixed_fit;
    if (d && d->parabola_free)
      free_fit =
          d->parabola_free->threshold + d->parabola_free->a * v * v + d->parabola_free->b * v;
    if (d && d->parabola_fixed)
      fixed_fit = d->parabola_fixed->threshold + d->parabola_fixed->a * v * v;
    s += text::CsvRow()
             .text(g.density_label)
             .number(table_number(g.force_over_cohesion))
             .number(table_number(v))
             .number(table_number(g.speed->error))
             .number(g.plateau_runs)
             .number(g.runs)
             .text(d && used_in_fit(*d, g.force_over_cohesion) ? "true" : "false")
             .number(table_number(free_fit))
             .number(table_number(fixed_fit))
             .line();
  }
  return s;
}

std::string fig4_csv(const StudyReport& r) {
  std::string s =
      text::csv_header({"density_label", "volume_fraction", "threshold_force_over_cohesion",
                        "force_over_cohesion", "force_minus_threshold", "average_velocity",
                        "average_velocity_error", "plateau_runs", "runs", "fit_velocity"});
  for (const ForceGroup& g : r.groups) {
    const DensityReport* d = density_of(r, g.density_label);
    if (!g.speed || !d || !d->power_law || !used_in_fit(*d, g.force_over_cohesion)) continue;
    const PowerLawFit& p = d->power_law->best;
    const double x = g.force_over_cohesion - p.threshold;
    s += text::CsvRow()
             .text(g.density_label)
             .number(table_number(d->volume_fraction.mean))
             .number(table_number(p.threshold))
             .number(table_number(g.force_over_cohesion))
             .number(table_number(x))
             .number(table_number(g.speed->mean))
             .number(table_number(g.speed->error))
             .number(g.plateau_runs)
             .number(g.runs)
             .number(table_number(std::exp(p.log_prefactor) * std::pow(x, p.exponent)))
             .line();
  }
  return s;
}

}  // namespace

StudyReport analyze_study(std::span<const RunRecord> runs,
                          std::optional<std::span<const SampleRecord>> samples,
                          const ReportOptions& options) {
  StudyReport r;
  r.options = options;
  r.runs = runs.size();
  std::vector<RunResult> results;
  for (const RunRecord& rec : runs)
    results.push_back(to_run_result(rec));
  r.groups = group_runs(results);
  r.depth = depth_curves(r.groups);
  r.collapse_nu = collapse_of(r.depth, 1);
  r.collapse_nu2 = collapse_of(r.depth, 2);

  std::map<std::uint64_t, const SampleRecord*> sample_by_seed;
  if (samples) {
    std::vector<const SampleRecord*> all;
    for (const SampleRecord& s : *samples) {
      sample_by_seed[s.sample_seed] = &s;
      all.push_back(&s);
    }
    if (all.empty()) {
      r.notes.push_back("samples table has no rows");
    } else {
      r.samples = ranges_of(all);
    }
  }

  double best_distance = INFINITY;
  for (const Curve& curve : r.depth) {
    DensityReport d;
    d.label = curve.label;
    std::vector<double> nu, target;
    bool every_target = true;
    std::set<std::uint64_t> seeds;
    for (const RunRecord& rec : runs) {
      if (rec.density_label != d.label) continue;
      nu.push_back(rec.volume_fraction);
      if (rec.target_volume_fraction) {
        target.push_back(*rec.target_volume_fraction);
      } else {
        every_target = false;
      }
      seeds.insert(rec.sample_seed);
    }
    d.runs = nu.size();
    d.forces = curve.points.size();
    d.sample_seeds = seeds.size();
    d.volume_fraction = average_with_probable_error(nu);
    // A density without a target (e.g. "max": no removal) stands for its measured nu.
    d.has_target = every_target;
    d.target_volume_fraction =
        every_target ? average_with_probable_error(target).mean : d.volume_fraction.mean;
    d.depth_threshold = depth_threshold(curve, options.depth_threshold_level);
    fit_velocity(d, r.groups, options);
    if (samples) {
      std::vector<const SampleRecord*> used;
      std::vector<std::uint64_t> missing;
      for (std::uint64_t seed : seeds) {
        const auto it = sample_by_seed.find(seed);
        if (it == sample_by_seed.end()) {
          missing.push_back(seed);
        } else {
          used.push_back(it->second);
        }
      }
      if (!used.empty()) d.samples = ranges_of(used);
      if (!missing.empty()) {
        d.notes.push_back(std::to_string(missing.size()) +
                          " sample seeds of this density are not in the samples table, e.g. " +
                          std::to_string(missing.front()));
      }
    }
    // The measured nu, not the target: a target above a seed's minimal fraction is not reached.
    const double distance = std::abs(d.volume_fraction.mean - options.reference_volume_fraction);
    if (distance < best_distance) {
      best_distance = distance;
      r.reference_label = d.label;
    }
    r.densities.push_back(std::move(d));
  }
  return r;
}

std::string summary_json(const StudyReport& r) {
  const ReportOptions& o = r.options;
  const Json inputs = {{"runs_csv", o.runs_source},
                       {"runs", r.runs},
                       {"samples_csv", o.samples_source.empty() ? Json() : Json(o.samples_source)}};
  const Json options = {{"reference_volume_fraction", o.reference_volume_fraction},
                        {"min_plateau_fraction", o.min_plateau_fraction},
                        {"depth_threshold_level", o.depth_threshold_level},
                        {"threshold_scan_lower", o.power_law.scan_lower},
                        {"threshold_scan_points", o.power_law.scan_points},
                        {"threshold_variation", o.power_law.threshold_variation}};
  Json densities = Json::array();
  for (const DensityReport& d : r.densities)
    densities.push_back(density_json(d));
  const Json summary = {
      {"format", "quicksand-study-summary/1"},
      {"inputs", inputs},
      {"options", options},
      {"reference_density_label", r.reference_label},
      {"samples", ranges_json(r.samples)},
      {"collapse", {{"nu", collapse_json(r.collapse_nu)}, {"nu2", collapse_json(r.collapse_nu2)}}},
      {"densities", densities},
      {"extras", r.extras ? extras_json(*r.extras) : Json()},
      {"notes", r.notes}};
  return text::json_text(summary);
}

void write_report(const StudyReport& report, const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": " + ec.message());
  text::write_file_atomic(folder / "fig2_depth.csv", fig2_depth_csv(report));
  text::write_file_atomic(folder / "fig2_collapse.csv", fig2_collapse_csv(report));
  text::write_file_atomic(folder / "fig3_force_velocity.csv", fig3_csv(report));
  text::write_file_atomic(folder / "fig4_powerlaw.csv", fig4_csv(report));
  // Last, so that its presence means the report's tables are complete.
  text::write_file_atomic(folder / "summary.json", summary_json(report));
}

}  // namespace qs::analysis
