// The run viewer (docs/viewer.md): one self-contained HTML page that animates a run folder's
// ParaView frames in a browser (canvas and JavaScript, no network, no other file): discs, bonds,
// the bonds broken since the first frame, the intruder, the force chains, play/pause, a time
// slider and a readout of the time, w/w_T and the bonds broken.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "qs/types.h"

namespace qs::io {

// One frame as the page draws it.
struct ViewerFrame {
  double time = 0.0;
  std::vector<double> x, y;                     // (discs x 1) disc centres
  std::vector<long long> a, b;                  // (contacts x 1) the pair; b = -1 - w for wall w
  std::vector<int> bonded;                      // (contacts x 1) 1 for a bond
  std::vector<double> normal_force;             // (contacts x 1)
  std::vector<double> lines;                    // (contacts x 4) from x0, y0 to x1, y1
  std::optional<double> depth_weight_fraction;  // w / w_T at this time (penetrations)
};

struct ViewerRun {
  std::string title;
  std::vector<double> radius;  // (discs x 1)
  std::optional<int> intruder;
  std::vector<double> floors;  // heights of the floors (half planes facing up)
  double start_time = 0.0;     // the run's start: series.csv's first time, else the first frame
  std::vector<ViewerFrame> frames;
};

// The frames of a run folder (series.pvd and frames/), with the intruder from manifest.json, the
// floors from checkpoint.qsc and w / w_T from series.csv when they are there. Throws InputError
// naming the folder or file when the frames cannot be read.
ViewerRun read_viewer_run(const std::filesystem::path& folder);

// The heights of the floors among `walls` (half planes whose normal points up), as the page
// draws them.
std::vector<double> floor_heights(const std::vector<WallDef>& walls);

// The page.
std::string viewer_html(const ViewerRun& run);

// read_viewer_run, then the page into `file`. Returns the number of frames.
std::size_t write_viewer(const std::filesystem::path& folder, const std::filesystem::path& file);

}  // namespace qs::io
