#include "io/viewer.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "io/checkpoint.h"
#include "io/error.h"
#include "io/run_files.h"
#include "io/viewer_template.h"
#include "io/vtk.h"
#include "text/csv.h"
#include "text/files.h"
#include "text/json.h"

namespace qs::io {
namespace fs = std::filesystem;

namespace {

std::string read_input(const fs::path& file) {
  try {
    return text::read_file(file);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

// The value of attribute `name` in the tag text `tag`, or empty.
std::string attribute(std::string_view tag, const std::string& name) {
  const std::string key = name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string_view::npos) return {};
  const std::size_t end = tag.find('"', at + key.size());
  return std::string(tag.substr(at + key.size(), end - at - key.size()));
}

struct FrameFiles {
  double time = 0.0;
  std::string particles, contacts;
};

// The frames series.pvd lists, in order.
std::vector<FrameFiles> read_pvd(const fs::path& file) {
  const std::string text = read_input(file);
  std::map<std::string, FrameFiles> by_time;
  std::vector<std::string> order;
  std::size_t at = 0;
  while ((at = text.find("<DataSet ", at)) != std::string::npos) {
    const std::size_t end = text.find("/>", at);
    if (end == std::string::npos) throw InputError(file.string() + ": an unterminated DataSet");
    const std::string_view tag(text.data() + at, end - at);
    const std::string time = attribute(tag, "timestep");
    const std::string part = attribute(tag, "part");
    const std::string name = attribute(tag, "file");
    const std::optional<double> t = text::parse_double(time);
    if (!t || name.empty() || (part != "0" && part != "1")) {
      throw InputError(file.string() + ": a DataSet without a time, part or file");
    }
    // Frames are files of the run folder: a name that leads out of it (absolute, or through
    // "..") could name any file of the machine, a device that never ends among them.
    const fs::path relative(name);
    if (relative.is_absolute() || std::any_of(relative.begin(), relative.end(),
                                              [](const fs::path& p) { return p == ".."; })) {
      throw InputError(file.string() + ": the frame file '" + name +
                       "' is outside the run folder (expected a path inside it)");
    }
    if (!by_time.count(time)) order.push_back(time);
    FrameFiles& f = by_time[time];
    f.time = *t;
    (part == "0" ? f.particles : f.contacts) = name;
    at = end;
  }
  std::vector<FrameFiles> frames;
  for (const std::string& t : order)
    frames.push_back(by_time[t]);
  return frames;
}

const std::vector<double>& array(const std::map<std::string, std::vector<double>>& arrays,
                                 const std::string& name, std::size_t size, const fs::path& file) {
  const auto it = arrays.find(name);
  if (it == arrays.end() || it->second.size() != size) {
    throw InputError(file.string() + ": expected a DataArray '" + name + "' of " +
                     std::to_string(size) + " values");
  }
  return it->second;
}

struct SeriesTimes {
  std::optional<double> first;     // the first row's time
  std::map<double, double> depth;  // w / w_T by time (a penetration's series)
};

// The times of a series.csv, and w / w_T by the time it was recorded when it has them.
SeriesTimes read_series_times(const fs::path& file) {
  SeriesTimes out;
  std::error_code ec;
  if (!fs::exists(file, ec)) return out;
  std::vector<text::CsvRecord> rows;
  try {
    rows = text::read_csv(read_input(file));
  } catch (const text::CsvSyntaxError&) {
    return out;
  }
  if (rows.empty()) return out;
  const std::vector<std::string>& head = rows.front().fields;
  const auto time = std::find(head.begin(), head.end(), "time");
  const auto depth = std::find(head.begin(), head.end(), "depth_weight_fraction");
  if (time == head.end()) return out;
  const auto ti = static_cast<std::size_t>(time - head.begin());
  const auto di = static_cast<std::size_t>(depth - head.begin());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& f = rows[r].fields;
    const std::optional<double> t = ti < f.size() ? text::parse_double(f[ti]) : std::nullopt;
    if (!t) continue;
    if (!out.first) out.first = *t;
    if (depth == head.end() || di >= f.size()) continue;
    if (const std::optional<double> d = text::parse_double(f[di])) out.depth[*t] = *d;
  }
  return out;
}

double rounded(double x, double unit) {
  return std::round(x / unit) * unit;
}

}  // namespace

ViewerRun read_viewer_run(const fs::path& folder) {
  std::error_code ec;
  const fs::path pvd = folder / "series.pvd";
  if (!fs::exists(pvd, ec)) {
    throw InputError(folder.string() +
                     ": no series.pvd here (expected the folder of a run with frames)");
  }
  ViewerRun run;
  run.title = folder.filename().empty() ? folder.parent_path().filename().string()
                                        : folder.filename().string();
  const std::vector<FrameFiles> files = read_pvd(pvd);
  if (files.empty()) throw InputError(pvd.string() + ": lists no frames");
  const SeriesTimes series = read_series_times(folder / series_file);
  run.start_time = series.first ? *series.first : files.front().time;
  for (const FrameFiles& f : files) {
    const fs::path particles = folder / f.particles;
    const fs::path contacts = folder / f.contacts;
    const auto p = read_vtp_arrays(read_input(particles), particles.string());
    const auto c = read_vtp_arrays(read_input(contacts), contacts.string());
    const std::size_t n = p.count("radius") ? p.at("radius").size() : 0;
    if (run.frames.empty()) {
      run.radius = array(p, "radius", n, particles);
    } else if (n != run.radius.size()) {
      throw InputError(particles.string() + ": " + std::to_string(n) + " discs, the first frame " +
                       std::to_string(run.radius.size()));
    }
    ViewerFrame frame;
    frame.time = f.time;
    const std::vector<double>& points = array(p, "Points", 3 * n, particles);
    for (std::size_t i = 0; i < n; ++i) {
      frame.x.push_back(points[3 * i]);
      frame.y.push_back(points[3 * i + 1]);
    }
    const std::size_t m = c.count("normal_force") ? c.at("normal_force").size() : 0;
    frame.normal_force = array(c, "normal_force", m, contacts);
    const std::vector<double>& bonded = array(c, "bonded", m, contacts);
    const std::vector<double>& a = array(c, "a", m, contacts);
    const std::vector<double>& b = array(c, "b", m, contacts);
    const std::vector<double>& ends = array(c, "Points", 6 * m, contacts);
    for (std::size_t k = 0; k < m; ++k) {
      frame.a.push_back(std::llround(a[k]));
      frame.b.push_back(std::llround(b[k]));
      frame.bonded.push_back(bonded[k] != 0.0 ? 1 : 0);
      for (const std::size_t j : {0, 1, 3, 4})
        frame.lines.push_back(ends[6 * k + j]);
    }
    if (const auto it = series.depth.find(f.time); it != series.depth.end()) {
      frame.depth_weight_fraction = it->second;
    }
    run.frames.push_back(std::move(frame));
  }
  // The intruder (an experiment's manifest names it) and the floors (the checkpoint's walls).
  try {
    const text::Json manifest = text::parse_json(read_input(folder / manifest_file), manifest_file);
    if (manifest.contains("intruder") && manifest["intruder"].is_number_integer()) {
      run.intruder = manifest["intruder"].get<int>();
    }
    if (manifest.contains("experiment")) {
      run.title += " (" + manifest["experiment"].get<std::string>();
      const text::Json& parameters = manifest.value("parameters", text::Json::object());
      if (parameters.contains("penetration")) {
        run.title += ", F_d/F_c = " + text::format_number(parameters["penetration"].value(
                                          "force_over_cohesion", 0.0));
      }
      run.title += ")";
    }
  } catch (const std::exception&) {
    // A run without a readable manifest shows no intruder.
  }
  if (fs::exists(folder / checkpoint_file, ec)) {
    run.floors = floor_heights(read_checkpoint(folder / checkpoint_file).model.walls);
  }
  return run;
}

std::vector<double> floor_heights(const std::vector<WallDef>& walls) {
  std::vector<double> floors;
  for (const WallDef& w : walls) {
    if (w.shape == WallShape::half_plane && w.normal.y > 0.9) floors.push_back(w.point.y);
  }
  return floors;
}

std::string viewer_html(const ViewerRun& run) {
  // The view: every disc of every frame, with a margin.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const ViewerFrame& f : run.frames) {
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      x0 = std::min(x0, f.x[i] - run.radius[i]);
      x1 = std::max(x1, f.x[i] + run.radius[i]);
      y0 = std::min(y0, f.y[i] - run.radius[i]);
      y1 = std::max(y1, f.y[i] + run.radius[i]);
    }
  }
  for (const double floor : run.floors)
    y0 = std::min(y0, floor);
  const double margin = 0.03 * std::max(x1 - x0, y1 - y0) + 1e-9;
  // Positions to 1e-3 of a length, forces to 4 digits: what a screen shows, a third of the text.
  constexpr double place = 1e-3;
  using text::Json;
  Json frames = Json::array();
  for (const ViewerFrame& f : run.frames) {
    Json x = Json::array(), y = Json::array(), fn = Json::array(), ek = Json::array(),
         el = Json::array();
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      x.push_back(rounded(f.x[i], place));
      y.push_back(rounded(f.y[i], place));
    }
    double max_force = 0.0;
    for (const double v : f.normal_force)
      max_force = std::max(max_force, v);
    for (std::size_t k = 0; k < f.a.size(); ++k) {
      const double unit = max_force > 0.0 ? max_force * 1e-4 : 1.0;
      fn.push_back(rounded(f.normal_force[k], unit));
      // A disc pair drawn centre to centre unless the segment goes elsewhere (a periodic image).
      const bool pair = f.b[k] >= 0 && static_cast<std::size_t>(f.b[k]) < f.x.size() &&
                        std::abs(f.lines[4 * k + 2] - f.x[f.b[k]]) < place &&
                        std::abs(f.lines[4 * k + 3] - f.y[f.b[k]]) < place;
      if (pair) continue;
      ek.push_back(k);
      for (int j = 0; j < 4; ++j)
        el.push_back(rounded(f.lines[4 * k + j], place));
    }
    frames.push_back({{"t", f.time},
                      {"x", x},
                      {"y", y},
                      {"a", f.a},
                      {"b", f.b},
                      {"bonded", f.bonded},
                      {"fn", fn},
                      {"max_force", max_force},
                      {"ek", ek},
                      {"el", el},
                      {"w", text::json_or_null(f.depth_weight_fraction)}});
  }
  Json radius = Json::array();
  for (const double r : run.radius)
    radius.push_back(rounded(r, place * 1e-2));
  const Json data = {
      {"title", run.title},   {"view", {x0 - margin, y0 - margin, x1 + margin, y1 + margin}},
      {"radius", radius},     {"intruder", text::json_or_null(run.intruder)},
      {"floors", run.floors}, {"start_time", run.start_time},
      {"frames", frames}};
  std::string json = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  // Inside <script>, "</" would end the element.
  for (std::size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3)
    json.replace(at, 2, "<\\/");
  std::string page = viewer_template;
  const std::string marker = "/*QS_VIEWER_DATA*/null";
  page.replace(page.find(marker), marker.size(), json);
  return page;
}

std::size_t write_viewer(const fs::path& folder, const fs::path& file) {
  const ViewerRun run = read_viewer_run(folder);
  text::write_file_atomic(file, viewer_html(run));
  return run.frames.size();
}

}  // namespace qs::io
