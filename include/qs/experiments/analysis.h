// Pure measurements on the output of the living-quicksand experiments (docs/experiments.md):
// the penetration depth w / w_T of [QS11] and the plateau (constant-velocity phase) of an
// intruder's trajectory. No World, no I/O: they are tested on hand-made and synthetic data.
#pragma once

#include <span>

#include "qs/vec2.h"

namespace qs::experiments {

// Penetration depth of [QS11] (docs/experiments.md eq. E1): the weight of the grains whose centre
// lies above `level` (the intruder's centre height) over the total grain weight. `weight` is
// aligned with `position` (force, >= 0); the disc `skip` (the intruder; -1 for none) is in
// neither sum. Returns 0 when the total weight is 0.
double depth_weight_fraction(std::span<const Vec2> position, std::span<const double> weight,
                             double level, int skip = -1);

// The plateau finder of docs/experiments.md section 2.4. Defaults are the ones the tests and
// the experiments use.
struct PlateauParams {
  int bins = 40;                  // uniform time bins over the moving phase
  double tolerance = 0.35;        // every bin velocity within +-tolerance |v_mean| of the run mean
  double trend_tolerance = 0.15;  // fitted change of v across the run <= this x |v_mean|
  double min_fraction = 0.3;      // the run spans at least this fraction of the moving phase
  int min_bins = 5;               // ... and at least this many bins
  double min_speed = 0.0;         // |v_mean| must exceed this (length / time)
  // The run must carry y at least this far, |v_mean| x its duration (length; 1 = one mean grain
  // diameter in the project's units): an intruder seating itself into the surface by a fraction
  // of a grain, then held, has no sinking velocity.
  double min_displacement = 1.0;
  double rest_fraction = 0.05;  // the moving phase ends once |y - y_end| stays below this x |D|
};

struct Plateau {
  bool found = false;
  double velocity = 0.0;  // dy/dt of the plateau (length / time; negative when sinking)
  double error = 0.0;     // stated error of `velocity` (eq. E4), length / time
  double t_begin = 0.0;   // time window of the plateau
  double t_end = 0.0;
  int bins = 0;              // bins in the plateau run
  double moving_time = 0.0;  // duration of the moving phase (time)
  double fluctuation = 0.0;  // std of the bin velocities in the run / |v_mean|
};

// Finds the longest run of bins whose velocity is constant within the tolerances and returns
// the least-squares slope of y(t) over it. Samples need not be evenly spaced but must have
// increasing t; fewer than 3 samples or no net displacement give "no plateau".
Plateau find_plateau(std::span<const double> t, std::span<const double> y,
                     const PlateauParams& params = {});

}  // namespace qs::experiments
