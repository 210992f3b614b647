#include "study_spec.h"

#include <algorithm>
#include <cstdio>

#include "experiment_spec.h"
#include "io/error.h"
#include "io/scene.h"
#include "io/toml_reader.h"
#include "prepare_spec.h"
#include "text/json.h"
#include "text/numbers.h"

namespace quicksand {

using qs::io::Range;
using qs::io::TableReader;

namespace {

// The list of `key` (or `fallback`), recorded in the resolved inputs as used.
std::vector<double> read_number_list(TableReader& r, const char* key, const Range& range,
                                     std::vector<double> fallback) {
  std::vector<double> out;
  if (const toml::node* node = r.find(key)) {
    const toml::array* array = node->as_array();
    if (array == nullptr || array->empty()) r.fail(key, "expected a non-empty array of numbers");
    for (const toml::node& item : *array) {
      const std::optional<double> v = item.value<double>();
      if (!v || !range.contains(*v)) {
        r.fail(key, "expected every entry to be " + range.describe());
      }
      out.push_back(*v);
    }
  } else {
    out = std::move(fallback);
  }
  toml::array used;
  for (double v : out)
    used.push_back(v);
  r.record(key, std::move(used));
  return out;
}

// Each force names its run's folder and files by its first four decimals (force_label), so two
// forces that share them would write one folder.
void require_distinct_labels(TableReader& r, const char* key, const std::vector<double>& forces) {
  for (std::size_t i = 0; i < forces.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (qs::study::force_label(forces[i]) == qs::study::force_label(forces[j])) {
        r.fail(key, "expected forces that differ in their first four decimals, got " +
                        qs::text::format_number(forces[j]) + " and " +
                        qs::text::format_number(forces[i]) + " (both " +
                        qs::study::force_label(forces[i]) + ")");
      }
    }
  }
}

std::vector<qs::study::DensitySpec> read_densities(TableReader& r) {
  std::vector<qs::study::DensitySpec> out;
  const toml::node* node = r.find("densities");
  if (node == nullptr) {
    out.push_back({"max", qs::prep::Removal::none, 0.0});
    r.record("densities", toml::array{"max"});
    return out;
  }
  const toml::array* array = node->as_array();
  if (array == nullptr || array->empty()) {
    r.fail("densities", "expected a non-empty array of \"max\", \"min\" or volume fractions");
  }
  for (const toml::node& item : *array) {
    qs::study::DensitySpec d;
    if (const auto s = item.value<std::string>()) {
      if (*s == "max") {
        d = {"max", qs::prep::Removal::none, 0.0};
      } else if (*s == "min") {
        d = {"min", qs::prep::Removal::all, 0.0};
      } else {
        r.fail("densities", "expected \"max\", \"min\" or a number in (0, 1), got \"" + *s + "\"");
      }
    } else if (const auto v = item.value<double>(); v && *v > 0.0 && *v < 1.0) {
      char label[32];
      std::snprintf(label, sizeof label, "%.3f", *v);
      d = {label, qs::prep::Removal::to_target, *v};
    } else {
      r.fail("densities", "expected \"max\", \"min\" or a number in (0, 1)");
    }
    for (const auto& other : out) {
      if (other.label == d.label) r.fail("densities", "lists '" + d.label + "' twice");
    }
    out.push_back(d);
  }
  r.record("densities", *array);
  return out;
}

}  // namespace

qs::study::StudySpec parse_study_spec(const std::string& text, const std::filesystem::path& file,
                                      const std::vector<std::string>& overrides) {
  qs::study::StudySpec spec;
  spec.source_name = file.string();
  spec.source_text = text;
  spec.overrides = overrides;
  const toml::table root = parse_document(text, file, overrides);
  toml::table resolved;
  TableReader top(root, "", file.string(), resolved);
  read_preparation_tables(top, spec.prepare);

  TableReader grid = top.table("study");
  spec.seeds = static_cast<int>(grid.integer("seeds", 3, 1, 100000));
  spec.densities = read_densities(grid);
  spec.forces = read_number_list(grid, "forces", Range::positive(),
                                 {0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0});
  require_distinct_labels(grid, "forces", spec.forces);
  spec.intruder_x = read_number_list(grid, "intruder_x", {0.0, 1.0, false, true}, {0.5});
  grid.finish();

  TableReader pen = top.table("penetration");
  read_penetration_keys(pen, spec.penetration);
  pen.finish();

  qs::study::ExtrasSpec& x = spec.extras;
  TableReader extras = top.table("extras");
  x.seeds = static_cast<int>(extras.integer("seeds", x.seeds, 1, 100000));
  extras.finish();
  TableReader pull = top.table("pullout");
  x.pullout = pull.boolean("enabled", x.pullout);
  x.pullout_force = pull.number("force", x.pullout_force, Range::positive());
  pull.finish();
  TableReader shear = top.table("shear");
  x.shear = shear.boolean("enabled", x.shear);
  x.shear_params.depth_fractions =
      read_number_list(shear, "depths", {0.0, 1.0, true, true}, x.shear_params.depth_fractions);
  shear.finish();
  TableReader drag = top.table("drag");
  x.drag = drag.boolean("enabled", x.drag);
  x.drag_forces = read_number_list(drag, "forces", Range::positive(), x.drag_forces);
  require_distinct_labels(drag, "forces", x.drag_forces);
  x.drag_grain_radius = drag.number("grain_radius", x.drag_grain_radius, Range::positive());
  drag.finish();
  top.finish();
  spec.resolved_json = qs::text::json_text(qs::io::toml_to_json(resolved));
  return spec;
}

qs::study::StudySpec load_study_spec(const std::filesystem::path& file,
                                     const std::vector<std::string>& overrides) {
  return parse_study_spec(qs::io::read_text_file(file), file, overrides);
}

}  // namespace quicksand
