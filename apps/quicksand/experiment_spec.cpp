#include "experiment_spec.h"

#include <sstream>

#include "io/error.h"
#include "text/json.h"

namespace quicksand {

using qs::io::Range;
using qs::io::TableReader;

namespace {

const Range non_negative = Range::non_negative();
const Range positive = Range::positive();

void read_time_step(TableReader& t, qs::experiments::TimeStepParams& p) {
  p.dt_max = t.number("dt_max", p.dt_max, positive);
  p.step_fraction = t.number("step_fraction", p.step_fraction, positive);
}

void read_penetration(TableReader& t, qs::experiments::PenetrationParams& p) {
  p.force_over_cohesion = t.required_number("force_over_cohesion", positive,
                                            "the drive force over F_c, given by --force F");
  p.intruder.x_fraction = t.number("intruder_x", p.intruder.x_fraction, {0.0, 1.0, false, true});
  read_penetration_keys(t, p);
}

void read_pullout(TableReader& t, qs::experiments::PulloutParams& p) {
  p.relax_time = t.number("relax_time", p.relax_time, positive);
  p.start_over_weight = t.number("start_over_weight", p.start_over_weight, positive);
  p.doubling_time = t.number("doubling_time", p.doubling_time, positive);
  p.escape_distance = t.number("escape_distance", p.escape_distance, positive);
  p.max_force_over_cohesion =
      t.number("max_force_over_cohesion", p.max_force_over_cohesion, positive);
  p.bond_intruder = t.boolean("bond_intruder", p.bond_intruder);
  p.restore_cohesion = t.boolean("restore_cohesion", p.restore_cohesion);
  p.record_interval = t.number("record_interval", p.record_interval, positive);
  read_time_step(t, p.time_step);
}

void read_shear(TableReader& t, qs::experiments::ShearParams& p, double& collapse_time) {
  if (const toml::node* node = t.find("depths")) {
    const toml::array* array = node->as_array();
    if (array == nullptr || array->empty()) {
      t.fail("depths", "expected a non-empty array of depth fractions in (0, 1)");
    }
    p.depth_fractions.clear();
    for (const toml::node& item : *array) {
      const std::optional<double> v = item.value<double>();
      if (!v || !(*v > 0.0 && *v < 1.0)) {
        t.fail("depths", "expected every entry to be a depth fraction in (0, 1)");
      }
      p.depth_fractions.push_back(*v);
    }
  } else {
    toml::array defaults;
    for (const double f : p.depth_fractions)
      defaults.push_back(f);
    t.record("depths", std::move(defaults));
  }
  p.band_thickness = t.number("band_thickness", p.band_thickness, positive);
  p.start_over_weight = t.number("start_over_weight", p.start_over_weight, positive);
  p.doubling_time = t.number("doubling_time", p.doubling_time, positive);
  p.failure_displacement = t.number("failure_displacement", p.failure_displacement, positive);
  p.max_time = t.number("max_time", p.max_time, positive);
  collapse_time = t.number("collapse_time", collapse_time, positive);
  read_time_step(t, p.time_step);
}

void read_output(TableReader& t, ExperimentKind kind, ExperimentOutput& o) {
  if (kind == ExperimentKind::pullout) o.frame_interval = 0.5;
  if (kind != ExperimentKind::shear) {
    o.frame_interval = t.number("frame_interval", o.frame_interval, non_negative);
    o.image_interval = t.number("image_interval", o.image_interval, non_negative);
    o.checkpoint_interval = t.number("checkpoint_interval", o.checkpoint_interval, positive);
  }
  o.image_width = static_cast<int>(t.integer("image_width", o.image_width, 16, 8192));
  const std::vector<std::string> fields = {"bonds", "force", "velocity", "plain"};
  const std::string field = t.choice("image_field", "bonds", fields);
  o.image_field = field == "force"      ? qs::io::ImageField::force
                  : field == "velocity" ? qs::io::ImageField::velocity
                  : field == "plain"    ? qs::io::ImageField::plain
                                        : qs::io::ImageField::bonds;
}

}  // namespace

const char* to_string(ExperimentKind kind) {
  switch (kind) {
    case ExperimentKind::penetration:
      return "penetration";
    case ExperimentKind::pullout:
      return "pullout";
    case ExperimentKind::shear:
      return "shear";
  }
  return "unknown";
}

const char* command_name(ExperimentKind kind) {
  return kind == ExperimentKind::penetration ? "penetrate" : to_string(kind);
}

void read_penetration_keys(TableReader& pen, qs::experiments::PenetrationParams& p) {
  p.force_includes_weight = pen.boolean("force_includes_weight", p.force_includes_weight);
  p.intruder.radius_factor =
      pen.number("intruder_radius_factor", p.intruder.radius_factor, positive);
  p.intruder.density_factor =
      pen.number("intruder_density_factor", p.intruder.density_factor, positive);
  p.rest_speed = pen.number("rest_speed", p.rest_speed, positive);
  p.rest_time = pen.number("rest_time", p.rest_time, positive);
  p.max_time = pen.number("max_time", p.max_time, positive);
  p.floor_margin = pen.number("floor_margin", p.floor_margin, non_negative);
  p.record_interval = pen.number("record_interval", p.record_interval, positive);
  p.fluid_viscosity = pen.number("fluid_viscosity", p.fluid_viscosity, non_negative);
  p.tolerance = pen.number("tolerance", p.tolerance, non_negative);
  p.bond_time = pen.number("bond_time", p.bond_time, Range::positive_or_infinite());
  read_time_step(pen, p.time_step);
}

std::string experiment_document(ExperimentKind kind) {
  return std::string("# the inputs of quicksand ") + command_name(kind) +
         " (docs/experiment-runs.md)\n[experiment]\nkind = \"" + to_string(kind) + "\"\n";
}

std::optional<ExperimentKind> experiment_kind_of(const std::string& text) {
  for (const ExperimentKind k :
       {ExperimentKind::penetration, ExperimentKind::pullout, ExperimentKind::shear}) {
    if (text == experiment_document(k)) return k;
  }
  return std::nullopt;
}

ExperimentSpec parse_experiment_spec(ExperimentKind kind, const std::filesystem::path& source,
                                     const std::string& text,
                                     const std::vector<std::string>& overrides) {
  ExperimentSpec spec;
  spec.kind = kind;
  spec.source = source;
  spec.text = text;
  spec.overrides = overrides;
  const std::string name = std::string("quicksand ") + command_name(kind);
  std::vector<qs::io::Override> sets;
  for (const std::string& s : overrides)
    sets.push_back({s});
  const toml::table root = qs::io::parse_toml_document(text, name, sets);
  toml::table resolved;
  TableReader top(root, "", name, resolved);
  {
    TableReader experiment = top.table("experiment");
    const std::vector<std::string> kinds = {to_string(kind)};
    experiment.choice("kind", to_string(kind), kinds);
    experiment.finish();
  }
  if (kind == ExperimentKind::penetration) {
    TableReader t = top.table("penetration");
    read_penetration(t, spec.penetration);
    t.finish();
  } else if (kind == ExperimentKind::pullout) {
    TableReader t = top.table("pullout");
    read_pullout(t, spec.pullout);
    t.finish();
  } else {
    TableReader t = top.table("shear");
    read_shear(t, spec.shear, spec.collapse_time);
    t.finish();
  }
  TableReader output = top.table("output");
  read_output(output, kind, spec.output);
  output.finish();
  top.finish();
  std::ostringstream toml_text;
  toml_text << resolved;
  spec.resolved_toml = toml_text.str() + "\n";
  spec.resolved_json = qs::text::json_text(qs::io::toml_to_json(resolved));
  return spec;
}

}  // namespace quicksand
