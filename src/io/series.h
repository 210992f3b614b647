// The CSV time series: one row per output step with the step's statistics and the tracked
// bodies' positions and velocities (docs/scene-format.md, "series.csv").
#pragma once

#include <string>
#include <vector>

#include "io/scene.h"
#include "qs/world.h"

namespace qs::io {

std::string series_header(const Scene& scene);

// A row for the world as it is now. `stats` is the last step's statistics (all zero before the
// first step); `body_index` gives the disc of each scene body.
std::string series_row(const World& world, const StepStats& stats, const Scene& scene,
                       const std::vector<int>& body_index);

}  // namespace qs::io
