#include "prepare_spec.h"

#include "io/error.h"
#include "io/scene.h"
#include "io/toml_reader.h"

namespace quicksand {

using qs::io::Range;
using qs::io::TableReader;

void read_preparation_tables(TableReader& top, qs::prep::PrepareParams& p) {
  TableReader dep = top.table("deposition");
  p.deposition.grains = static_cast<int>(dep.integer("grains", p.deposition.grains, 1, 10000000));
  p.deposition.width = dep.number("width", p.deposition.width, Range::positive());
  p.deposition.radius_min = dep.number("radius_min", p.deposition.radius_min, Range::positive());
  p.deposition.radius_max = dep.number("radius_max", p.deposition.radius_max, Range::positive());
  if (p.deposition.radius_max < p.deposition.radius_min) {
    dep.fail("radius_max",
             "expected a number >= radius_min (" + std::to_string(p.deposition.radius_min) + ")");
  }
  if (p.deposition.width < 2.0 * 2.0 * p.deposition.radius_max) {
    dep.fail("width", "expected at least four grain radii (radius_max)");
  }
  p.deposition.density = dep.number("density", p.deposition.density, Range::positive());
  p.deposition.layers = static_cast<int>(dep.integer("layers", p.deposition.layers, 1, 10000000));
  if (p.deposition.layers > p.deposition.grains) {
    dep.fail("layers", "expected at most grains (" + std::to_string(p.deposition.grains) + ")");
  }
  p.deposition.seed =
      static_cast<std::uint64_t>(dep.integer("seed", static_cast<std::int64_t>(p.deposition.seed),
                                             0, std::numeric_limits<std::int64_t>::max()));
  dep.finish();

  TableReader mat = top.table("material");
  p.friction = mat.number("friction", p.friction, Range::non_negative());
  p.rolling_friction = mat.number("rolling_friction", p.rolling_friction, Range::non_negative());
  p.rolling_length = mat.number("rolling_length", p.rolling_length, Range::non_negative());
  p.bond_moment = mat.number("bond_moment", p.bond_moment, Range::non_negative());
  p.cohesion_range = mat.number("cohesion_range", p.cohesion_range, Range::positive());
  mat.finish();

  TableReader settle = top.table("settling");
  p.settle_bond_number = settle.number("bond_number", p.settle_bond_number, Range::positive());
  p.gravity = settle.number("gravity", p.gravity, Range::positive());
  p.fluid_density = settle.number("fluid_density", p.fluid_density, Range::non_negative());
  if (p.fluid_density >= p.deposition.density) {
    settle.fail("fluid_density", "expected a number below the grain density " +
                                     std::to_string(p.deposition.density) + " (grains must sink)");
  }
  p.collapse.max_time = settle.number("collapse_time", p.collapse.max_time, Range::positive());
  p.settle.max_time = settle.number("rest_time", p.settle.max_time, Range::positive());
  settle.finish();

  TableReader solver = top.table("solver");
  p.dt = solver.number("dt", p.dt, Range::positive());
  p.tolerance = solver.number("tolerance", p.tolerance, Range::positive());
  p.velocity_tolerance =
      solver.number("velocity_tolerance", p.velocity_tolerance, Range::non_negative());
  p.max_sweeps = static_cast<int>(solver.integer("max_sweeps", p.max_sweeps, 1, 100000000));
  solver.finish();

  TableReader tune = top.table("tuning");
  p.tune_cohesion = tune.boolean("enabled", p.tune_cohesion);
  p.test_time = tune.number("test_time", p.test_time, Range::positive());
  p.avalanche_displacement =
      tune.number("avalanche_displacement", p.avalanche_displacement, Range::positive());
  p.bracket = tune.number("bracket", p.bracket, {0.0, 1.0, true, true});
  tune.finish();
}

void read_removal_table(TableReader& top, qs::prep::PrepareParams& p) {
  TableReader rem = top.table("removal");
  const std::vector<std::string> modes = {"none", "to_target", "all"};
  const std::string mode = rem.choice("mode", "none", modes);
  p.removal = mode == "all"         ? qs::prep::Removal::all
              : mode == "to_target" ? qs::prep::Removal::to_target
                                    : qs::prep::Removal::none;
  if (p.removal == qs::prep::Removal::to_target) {
    p.target_volume_fraction =
        rem.required_number("target_volume_fraction", {0.0, 1.0, true, true},
                            "the bulk volume fraction to stop at, e.g. 0.40");
  } else if (rem.has("target_volume_fraction")) {
    rem.fail("target_volume_fraction", "is only read with mode = \"to_target\"");
  }
  p.check_time = rem.number("check_time", p.check_time, Range::positive());
  rem.finish();
}

toml::table parse_document(const std::string& text, const std::filesystem::path& file,
                           const std::vector<std::string>& overrides) {
  std::vector<qs::io::Override> sets;
  for (const std::string& s : overrides)
    sets.push_back({s});
  return qs::io::parse_toml_document(text, file.string(), sets);
}

PrepareSpec parse_prepare_spec(const std::string& text, const std::filesystem::path& file,
                               const std::vector<std::string>& overrides) {
  PrepareSpec spec;
  spec.file = file;
  spec.text = text;
  spec.overrides = overrides;
  const toml::table root = parse_document(text, file, overrides);
  toml::table resolved;
  TableReader top(root, "", file.string(), resolved);
  read_preparation_tables(top, spec.params);
  read_removal_table(top, spec.params);
  top.finish();
  return spec;
}

PrepareSpec load_prepare_spec(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides) {
  return parse_prepare_spec(qs::io::read_text_file(file), file, overrides);
}

}  // namespace quicksand
