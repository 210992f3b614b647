// analyze_extras (docs/analysis.md section 4b).
#include "analysis/extras.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace qs::analysis {
namespace {

std::optional<MeanWithError> mean_of(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return average_with_probable_error(values);
}

std::optional<ShearLine> shear_line(std::span<const ShearRecord> rows, const std::string& state,
                                    std::vector<std::string>& notes) {
  std::vector<double> design, strength, ratio, stress;
  for (const ShearRecord& r : rows) {
    if (r.state != state || !r.failed) continue;
    design.push_back(1.0);
    design.push_back(r.normal_stress);
    strength.push_back(r.shear_strength);
    stress.push_back(r.normal_stress);
    ratio.push_back(r.normal_stress > 0.0 ? r.shear_strength / r.normal_stress : 0.0);
  }
  if (strength.size() < 2) {
    notes.push_back("shear " + state + ": fewer than 2 failed tests");
    return std::nullopt;
  }
  ShearLine line;
  line.points = strength.size();
  line.strength = average_with_probable_error(strength);
  line.ratio = average_with_probable_error(ratio);
  line.normal_stress_min = *std::min_element(stress.begin(), stress.end());
  line.normal_stress_max = *std::max_element(stress.begin(), stress.end());
  if (line.normal_stress_max <= line.normal_stress_min) {
    notes.push_back("shear " + state + ": every test at the same normal stress");
    return std::nullopt;
  }
  if (strength.size() == 2) {
    line.slope = (strength[1] - strength[0]) / (stress[1] - stress[0]);
    line.intercept = strength[0] - line.slope * stress[0];
    return line;
  }
  const LinearFit fit = fit_linear_least_squares(design, 2, strength);
  line.intercept = fit.parameters[0];
  line.slope = fit.parameters[1];
  line.intercept_error = std::sqrt(fit.covariance[0]);
  line.slope_error = std::sqrt(fit.covariance[3]);
  return line;
}

text::Json mean_json(const MeanWithError& m) {
  return {{"mean", m.mean}, {"error", text::json_or_null(m.error)}, {"count", m.count}};
}

text::Json optional_mean_json(const std::optional<MeanWithError>& m) {
  return m ? mean_json(*m) : text::Json();
}

text::Json shear_json(const std::optional<ShearLine>& s) {
  if (!s) return text::Json();
  return {{"equation", "tau = intercept + slope sigma_v"},
          {"points", s->points},
          {"intercept", s->intercept},
          {"intercept_error", text::json_or_null(s->intercept_error)},
          {"slope", s->slope},
          {"slope_error", text::json_or_null(s->slope_error)},
          {"shear_strength", mean_json(s->strength)},
          {"strength_over_normal_stress", mean_json(s->ratio)},
          {"normal_stress_min", s->normal_stress_min},
          {"normal_stress_max", s->normal_stress_max}};
}

}  // namespace

ExtrasReport analyze_extras(std::span<const PulloutRecord> pullouts,
                            std::span<const ShearRecord> shears,
                            std::span<const DragRecord> drags) {
  ExtrasReport r;
  std::vector<double> drive, weight, cohesion;
  for (const PulloutRecord& p : pullouts) {
    ++r.pullouts;
    if (!p.escaped) continue;
    ++r.escaped;
    drive.push_back(p.pull_force_over_drive);
    weight.push_back(p.pull_force_over_weight);
    cohesion.push_back(p.pull_force_over_cohesion);
  }
  if (r.pullouts > r.escaped) {
    r.notes.push_back(std::to_string(r.pullouts - r.escaped) +
                      " pull-outs did not escape below the force cap");
  }
  r.pull_over_drive = mean_of(drive);
  r.pull_over_weight = mean_of(weight);
  r.pull_over_cohesion = mean_of(cohesion);
  if (!shears.empty()) {
    r.shear_intact = shear_line(shears, "intact", r.notes);
    r.shear_collapsed = shear_line(shears, "collapsed", r.notes);
  }
  std::map<double, std::array<std::vector<double>, 4>> by_force;  // depth off/on, speed off/on
  for (const DragRecord& d : drags) {
    auto& v = by_force[d.force_over_cohesion];
    v[d.drag ? 1 : 0].push_back(d.depth_weight_fraction);
    if (d.average_velocity) v[d.drag ? 3 : 2].push_back(*d.average_velocity);
  }
  for (const auto& [force, v] : by_force) {
    if (v[0].empty() || v[1].empty()) {
      r.notes.push_back("drag at F_d/F_c = " + std::to_string(force) +
                        ": runs with and without drag are both needed");
      continue;
    }
    r.drag.push_back({force, average_with_probable_error(v[0]), average_with_probable_error(v[1]),
                      mean_of(v[2]), mean_of(v[3])});
  }
  return r;
}

text::Json extras_json(const ExtrasReport& r) {
  text::Json drag = text::Json::array();
  for (const DragComparison& d : r.drag) {
    drag.push_back({{"force_over_cohesion", d.force_over_cohesion},
                    {"depth_weight_fraction_without", mean_json(d.depth_without)},
                    {"depth_weight_fraction_with", mean_json(d.depth_with)},
                    {"average_velocity_without", optional_mean_json(d.speed_without)},
                    {"average_velocity_with", optional_mean_json(d.speed_with)}});
  }
  return {{"pullout",
           {{"runs", r.pullouts},
            {"escaped", r.escaped},
            {"pull_force_over_drive", optional_mean_json(r.pull_over_drive)},
            {"pull_force_over_weight", optional_mean_json(r.pull_over_weight)},
            {"pull_force_over_cohesion", optional_mean_json(r.pull_over_cohesion)}}},
          {"shear",
           {{"intact", shear_json(r.shear_intact)}, {"collapsed", shear_json(r.shear_collapsed)}}},
          {"drag", drag},
          {"notes", r.notes}};
}

}  // namespace qs::analysis
