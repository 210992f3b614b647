// Shear strength against depth (docs/experiments.md section 4; docs/model.md section 5): a direct
// shear between a driven band and a fixed band at each depth, on the intact bonded sample and on
// the collapsed one. Field data [QS11, GM09]: depth-independent before the collapse, Mohr-Coulomb
// (growing with the overburden) after.
#pragma once

#include <string>
#include <vector>

#include "qs/experiments/living.h"
#include "qs/world.h"
#include "text/json.h"

namespace qs::experiments {

// One direct shear at the level h = floor + (1 - depth_fraction) (surface - floor):
//   - the fixed band, grains with centres in [h - t, h), is held still (prescribed, zero velocity);
//   - the driven band, centres in [h, h + t), gets a horizontal force distributed by mass (each
//     grain free to move in x and y, so the overburden's weight reaches the shear plane), of total
//     F(t) = F_0 2^(t / T_2), F_0 = start_over_weight x the weight above h (eq. E10);
//   - failure: the driven band's mean horizontal displacement exceeds failure_displacement <d>;
//     the strength is tau = F / L_x at that moment, and sigma_v = (weight above h) / L_x.
// t = band_thickness <d>. Everything else is free; the intruder (skip) is never in a band.
struct ShearParams {
  std::vector<double> depth_fractions = {0.2, 0.4, 0.6, 0.8};
  double band_thickness = 2.0;        // in mean grain diameters
  double start_over_weight = 0.02;    // F_0 / W_above
  double doubling_time = 2.0;         // T_2 (time)
  double failure_displacement = 0.1;  // in mean grain diameters
  double max_time = 100.0;            // give up (time)
  TimeStepParams time_step;
};

struct ShearPoint {
  double depth = 0.0;           // surface - h (length)
  double depth_fraction = 0.0;  // depth / (surface - floor)
  double level = 0.0;           // h (length)
  double normal_stress = 0.0;   // sigma_v = weight above h / L_x (force / length)
  double shear_strength = 0.0;  // tau = F_fail / L_x (force / length)
  int bonds_across = 0;         // bonded disc-disc contacts crossing h at the start
  int driven = 0;               // grains in the driven band
  int fixed = 0;                // grains in the fixed band
  bool failed = false;
  double time = 0.0;
  long steps = 0;
  long bonds_broken = 0;
  double seconds = 0.0;
};

struct ShearProfile {
  double surface = 0.0;  // surface height (docs/preparation.md eq. P1)
  std::vector<ShearPoint> points;
};

ShearPoint measure_shear_at(const World& sample, const ShearParams& params, double depth_fraction,
                            int skip = -1);
ShearProfile measure_shear_profile(const World& sample, const ShearParams& params, int skip = -1);

// A shear profile as a CSV table by the project's CSV rule: the header, and one row per point
// of a sample labelled `sample` ("intact", "collapsed"): depth, depth_fraction, level,
// normal_stress, shear_strength, bonds_across, driven, fixed, failed (1 or 0), time, steps,
// bonds_broken.
std::string shear_csv_header();
std::string shear_csv_row(const std::string& sample, const ShearPoint& point);

// One depth of a shear profile as the JSON object of a summary.json (docs/experiment-runs.md):
// depth, level, sigma_v, tau, bands, bonds, failure, cost.
text::Json summary_json(const ShearPoint& point);

// The collapse by perturbation: every bond cleared (no new ones form with tau_bond = inf), then
// relaxed under gravity until at rest.
struct CollapseResult {
  int bonds_cleared = 0;
  double surface_before = 0.0;
  double surface_after = 0.0;
  double time = 0.0;
  bool settled = false;
};
CollapseResult collapse_sample(World& world, double max_time = 100.0);

}  // namespace qs::experiments
