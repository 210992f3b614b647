// analyze_study and the report files (docs/analysis.md section 5).
#include "analysis/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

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
}

// ------------------------------------------------------------------------ text output

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

std::string csv_number(double x) {
  return std::isfinite(x) ? number(x) : "";
}
std::string csv_number(const std::optional<double>& x) {
  return x ? csv_number(*x) : "";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A small pretty-printing JSON writer: keys in the order written.
class Json {
 public:
  Json& key(const std::string& k) {
    separate();
    out_ += quoted(k) + ": ";
    after_key_ = true;
    return *this;
  }
  Json& raw(const std::string& text) {
    if (!after_key_) separate();
    after_key_ = false;
    out_ += text;
    return *this;
  }
  Json& value(double x) { return raw(number(x)); }
  Json& value(const std::optional<double>& x) { return raw(x ? number(*x) : "null"); }
  Json& value(std::size_t x) { return raw(std::to_string(x)); }
  Json& value(int x) { return raw(std::to_string(x)); }
  Json& value(bool x) { return raw(x ? "true" : "false"); }
  Json& value(const std::string& s) { return raw(quoted(s)); }
  Json& value(const char* s) { return raw(quoted(s)); }
  Json& null() { return raw("null"); }
  Json& open(char bracket) {
    raw(std::string(1, bracket));
    first_.push_back(true);
    return *this;
  }
  Json& close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) newline();
    out_ += bracket;
    return *this;
  }
  template <class T>
  Json& field(const std::string& k, const T& v) {
    return key(k).value(v);
  }
  std::string text() const { return out_ + "\n"; }

 private:
  void newline() {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  void separate() {
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    newline();
  }
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

void write_mean(Json& j, const std::string& k, const MeanWithError& m) {
  j.key(k).open('{');
  j.field("mean", m.mean).field("error", m.error).field("count", m.count);
  j.close('}');
}

void write_ranges(Json& j, const std::string& k, const std::optional<SampleRanges>& r) {
  j.key(k);
  if (!r) {
    j.null();
    return;
  }
  j.open('{').field("samples", r->samples);
  const auto one = [&](const char* name, const ValueRange& v) {
    j.key(name).open('{').field("min", v.min).field("max", v.max);
    write_mean(j, "mean", v.mean);
    j.close('}');
  };
  one("volume_fraction_max", r->volume_fraction_max);
  one("volume_fraction_min", r->volume_fraction_min);
  one("bond_number", r->bond_number);
  j.close('}');
}

void write_parabola(Json& j, const std::string& k, const std::optional<ParabolaFit>& p) {
  j.key(k);
  if (!p) {
    j.null();
    return;
  }
  j.open('{');
  j.field("equation",
          p->vertex_fixed ? "F_d/F_c = F_thr/F_c + a v^2" : "F_d/F_c = F_thr/F_c + a v^2 + b v");
  j.field("points", p->points);
  j.field("threshold_force_over_cohesion", p->threshold)
      .field("threshold_error", p->threshold_error);
  j.field("a", p->a).field("a_error", p->a_error);
  j.field("b", p->b).field("b_error", p->b_error);
  j.field("vertex_velocity", p->vertex_speed).field("vertex_velocity_error", p->vertex_speed_error);
  j.field("vertex_force_over_cohesion", p->vertex_force);
  j.field("residual_rms", p->residual_rms);
  j.close('}');
}

void write_power_law(Json& j, const std::optional<PowerLawResult>& p) {
  j.key("power_law");
  if (!p) {
    j.null();
    return;
  }
  j.open('{');
  j.field("equation", "v = C (F_d/F_c - F_thr/F_c)^theta");
  j.field("points", p->best.points);
  j.field("threshold_force_over_cohesion", p->best.threshold);
  j.field("threshold_error", p->threshold_error);
  j.field("exponent", p->best.exponent);
  j.field("exponent_error", p->exponent_error);
  j.field("exponent_variation_spread", p->exponent_variation_spread);
  j.field("exponent_statistical_error", p->exponent_statistical_error);
  j.field("exponent_regression_error_fixed_threshold", p->best.exponent_error);
  j.field("exponent_at_lower_threshold", p->exponent_lower);
  j.field("exponent_at_upper_threshold", p->exponent_upper);
  j.field("log_prefactor", p->best.log_prefactor);
  j.field("residual_sum_of_squares", p->best.residual_sum_of_squares);
  j.field("threshold_at_scan_edge", p->threshold_at_scan_edge);
  j.key("scan").open('[').value(p->scan.lower).value(p->scan.upper).close(']');
  j.close('}');
}

void write_collapse(Json& j, const std::string& k, const CollapseReport& c) {
  j.key(k).open('{').field("power", c.power);
  if (c.quality) {
    const auto one = [&](const char* name, const CollapseQuality& q) {
      j.key(name).open('{').field("quality", q.quality);
      j.field("relative_rms_spread", q.relative_rms_spread);
      j.key("range").open('[').value(q.range.lower).value(q.range.upper).close(']');
      j.close('}');
    };
    one("all", c.quality->all);
    one("small_forces", c.quality->small_forces);
    one("large_forces", c.quality->large_forces);
  } else {
    j.field("note", c.note);
  }
  j.close('}');
}

void write_density(Json& j, const DensityReport& d) {
  j.open('{');
  j.field("density_label", d.label);
  j.field("target_volume_fraction", d.target_volume_fraction);
  j.field("target_given", d.has_target);
  write_mean(j, "volume_fraction", d.volume_fraction);
  j.field("runs", d.runs).field("forces", d.forces).field("sample_seeds", d.sample_seeds);
  j.field("plateau_forces", d.plateau_points.size());
  // The headline numbers of issue 6, from the power law (null when it could not be fitted).
  if (d.power_law) {
    j.field("threshold_force_over_cohesion", d.power_law->best.threshold);
    j.field("threshold_error", d.power_law->threshold_error);
    j.field("exponent", d.power_law->best.exponent);
    j.field("exponent_error", d.power_law->exponent_error);
  } else {
    j.key("threshold_force_over_cohesion").null();
    j.key("threshold_error").null();
    j.key("exponent").null();
    j.key("exponent_error").null();
  }
  j.field("depth_threshold_force_over_cohesion", d.depth_threshold);
  write_power_law(j, d.power_law);
  write_parabola(j, "parabola_free", d.parabola_free);
  write_parabola(j, "parabola_fixed", d.parabola_fixed);
  write_ranges(j, "samples", d.samples);
  j.key("notes").open('[');
  for (const std::string& n : d.notes)
    j.value(n);
  j.close(']');
  j.close('}');
}

void write_text(const fs::path& path, const std::string& text) {
  // Written beside and renamed, so that a reader never sees half a file.
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write");
    out << text;
    if (!out.flush()) throw std::runtime_error(temporary.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": " + ec.message());
}

std::string fig2_depth_csv(const StudyReport& r) {
  std::string s =
      "density_label,volume_fraction,force_over_cohesion,depth_weight_fraction,"
      "depth_weight_fraction_error,runs,floor_runs\n";
  for (const ForceGroup& g : r.groups) {
    s += csv_text(g.density_label) + "," + csv_number(g.volume_fraction.mean) + "," +
         csv_number(g.force_over_cohesion) + "," + csv_number(g.depth.mean) + "," +
         csv_number(g.depth.error) + "," + std::to_string(g.runs) + "," +
         std::to_string(g.floor_runs) + "\n";
  }
  return s;
}

std::string fig2_collapse_csv(const StudyReport& r) {
  std::string s =
      "scaling,density_label,volume_fraction,scaled_force,depth_weight_fraction,"
      "depth_weight_fraction_error\n";
  for (const CollapseReport* c : {&r.collapse_nu, &r.collapse_nu2}) {
    const std::string name = c->power == 1 ? "nu" : "nu2";
    for (const Curve& curve : c->curves) {
      for (const CurvePoint& p : curve.points) {
        s += name + "," + csv_text(curve.label) + "," + csv_number(curve.volume_fraction) + "," +
             csv_number(p.x) + "," + csv_number(p.y) + "," + csv_number(p.y_error) + "\n";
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
  std::string s =
      "density_label,force_over_cohesion,average_velocity,average_velocity_error,plateau_runs,"
      "runs,used_in_fit,fit_force_vertex_free,fit_force_vertex_fixed\n";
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
    s += csv_text(g.density_label) + "," + csv_number(g.force_over_cohesion) + "," + csv_number(v) +
         "," + csv_number(g.speed->error) + "," + std::to_string(g.plateau_runs) + "," +
         std::to_string(g.runs) + "," +
         (d && used_in_fit(*d, g.force_over_cohesion) ? "true" : "false") + "," +
         csv_number(free_fit) + "," + csv_number(fixed_fit) + "\n";
  }
  return s;
}

std::string fig4_csv(const StudyReport& r) {
  std::string s =
      "density_label,volume_fraction,threshold_force_over_cohesion,force_over_cohesion,"
      "force_minus_threshold,average_velocity,average_velocity_error,plateau_runs,runs,"
      "fit_velocity\n";
  for (const ForceGroup& g : r.groups) {
    const DensityReport* d = density_of(r, g.density_label);
    if (!g.speed || !d || !d->power_law || !used_in_fit(*d, g.force_over_cohesion)) continue;
    const PowerLawFit& p = d->power_law->best;
    const double x = g.force_over_cohesion - p.threshold;
    s += csv_text(g.density_label) + "," + csv_number(d->volume_fraction.mean) + "," +
         csv_number(p.threshold) + "," + csv_number(g.force_over_cohesion) + "," + csv_number(x) +
         "," + csv_number(g.speed->mean) + "," + csv_number(g.speed->error) + "," +
         std::to_string(g.plateau_runs) + "," + std::to_string(g.runs) + "," +
         csv_number(std::exp(p.log_prefactor) * std::pow(x, p.exponent)) + "\n";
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
    const double distance = std::abs(d.target_volume_fraction - options.reference_volume_fraction);
    if (distance < best_distance) {
      best_distance = distance;
      r.reference_label = d.label;
    }
    r.densities.push_back(std::move(d));
  }
  return r;
}

std::string summary_json(const StudyReport& r) {
  Json j;
  j.open('{');
  j.field("format", "quicksand-study-summary/1");
  j.key("inputs").open('{');
  j.field("runs_csv", r.options.runs_source).field("runs", r.runs);
  if (r.options.samples_source.empty()) {
    j.key("samples_csv").null();
  } else {
    j.field("samples_csv", r.options.samples_source);
  }
  j.close('}');
  j.key("options").open('{');
  j.field("reference_volume_fraction", r.options.reference_volume_fraction);
  j.field("min_plateau_fraction", r.options.min_plateau_fraction);
  j.field("depth_threshold_level", r.options.depth_threshold_level);
  j.field("threshold_scan_lower", r.options.power_law.scan_lower);
  j.field("threshold_scan_points", r.options.power_law.scan_points);
  j.field("threshold_variation", r.options.power_law.threshold_variation);
  j.close('}');
  j.field("reference_density_label", r.reference_label);
  write_ranges(j, "samples", r.samples);
  j.key("collapse").open('{');
  write_collapse(j, "nu", r.collapse_nu);
  write_collapse(j, "nu2", r.collapse_nu2);
  j.close('}');
  j.key("densities").open('[');
  for (const DensityReport& d : r.densities)
    write_density(j, d);
  j.close(']');
  j.key("notes").open('[');
  for (const std::string& n : r.notes)
    j.value(n);
  j.close(']');
  j.close('}');
  return j.text();
}

void write_report(const StudyReport& report, const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": " + ec.message());
  write_text(folder / "fig2_depth.csv", fig2_depth_csv(report));
  write_text(folder / "fig2_collapse.csv", fig2_collapse_csv(report));
  write_text(folder / "fig3_force_velocity.csv", fig3_csv(report));
  write_text(folder / "fig4_powerlaw.csv", fig4_csv(report));
  // Last, so that its presence means the report's tables are complete.
  write_text(folder / "summary.json", summary_json(report));
}

}  // namespace qs::analysis
