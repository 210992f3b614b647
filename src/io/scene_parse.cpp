// Scene TOML -> Scene (docs/scene-format.md). Tables are read in dependency order: the solver
// first (dt turns times into step counts), then the stop condition (it sets the default output
// intervals), then everything else.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/error.h"
#include "io/scene.h"
#include "io/text.h"
#include "io/toml_reader.h"

namespace qs::io {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
// Upper bounds that keep a typo from asking for years of work or all memory.
constexpr std::int64_t max_discs_per_block = 10'000'000;
constexpr std::int64_t max_steps = 1'000'000'000'000;
// Purpose tags for derived seeds (rng.h: derive_seed).
constexpr std::uint64_t particle_seed_purpose = 0x7061727469636c65ULL;  // "particle"

std::vector<std::string> options(std::initializer_list<const char*> names) {
  return {names.begin(), names.end()};
}

// ---- --set overrides --------------------------------------------------------------------------

std::string toml_basic_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The override's value as a one-entry table {v = value}, its nodes' source naming the override.
toml::table parse_override_value(std::string_view value, const std::string& source) {
  try {
    return toml::parse("v = " + std::string(value), source);
  } catch (const toml::parse_error&) {
    try {
      return toml::parse("v = " + toml_basic_string(value), source);
    } catch (const toml::parse_error& e) {
      throw InputError(source + ": cannot read the value as TOML (" + std::string(e.description()) +
                       ")");
    }
  }
}

void apply_override(toml::table& root, const Override& override_) {
  const std::string source = "--set " + override_.text;
  const std::size_t eq = override_.text.find('=');
  if (eq == std::string::npos) throw InputError(source + ": expected key.path=value");
  const std::string key = override_.text.substr(0, eq);
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& part : parts) {
    if (part.empty()) throw InputError(source + ": empty key in '" + key + "'");
  }
  toml::table value_table = parse_override_value(override_.text.substr(eq + 1), source);
  toml::node* value = value_table.get("v");

  toml::node* at = &root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (auto* table = at->as_table()) {
      if (last) {
        value->visit([&](auto& v) { table->insert_or_assign(part, std::move(v)); });
        return;
      }
      if (!table->contains(part)) table->insert(part, toml::table{});
      at = table->get(part);
    } else if (auto* array = at->as_array()) {
      const std::optional<std::int64_t> index = parse_int(part);
      if (!index || *index < 0 || static_cast<std::size_t>(*index) >= array->size()) {
        throw InputError(source + ": '" + walked + "' has " + std::to_string(array->size()) +
                         " entries; '" + part + "' is not an index in [0, " +
                         std::to_string(array->size()) + ")");
      }
      const auto k = static_cast<std::size_t>(*index);
      if (last) {
        value->visit([&](auto& v) { array->replace(array->cbegin() + *index, std::move(v)); });
        return;
      }
      at = array->get(k);
    } else {
      throw InputError(source + ": '" + walked + "' is " + describe_type(*at) +
                       ", not a table, so it has no key '" + part + "'");
    }
    walked += (walked.empty() ? "" : ".") + part;
  }
}

// ---- tables ---------------------------------------------------------------------------------

std::uint64_t steps_for(double interval, double dt) {
  const double steps = std::round(interval / dt);
  if (!(steps < static_cast<double>(max_steps))) return static_cast<std::uint64_t>(max_steps);
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(steps));
}

void read_solver(TableReader r, SolverSettings& s) {
  s.dt = r.number("dt", s.dt, Range::positive());
  s.tolerance = r.number("tolerance", s.tolerance, Range::positive());
  s.min_sweeps = static_cast<int>(r.integer("min_sweeps", s.min_sweeps, 1, 1'000'000));
  s.max_sweeps = static_cast<int>(r.integer("max_sweeps", s.max_sweeps, 1, 1'000'000));
  if (s.max_sweeps < s.min_sweeps) {
    r.fail(r.has("max_sweeps") ? "max_sweeps" : "min_sweeps",
           "expected max_sweeps >= min_sweeps, got min_sweeps = " + std::to_string(s.min_sweeps) +
               ", max_sweeps = " + std::to_string(s.max_sweeps));
  }
  s.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<std::int64_t>(s.seed), 0,
                                                std::numeric_limits<std::int64_t>::max()));
  s.skin = r.number("skin", s.skin, Range::non_negative());
  r.finish();
}

void read_world(TableReader r, Scene& scene) {
  WorldDef& w = scene.world;
  w.gravity = r.vec2("gravity", w.gravity);
  w.periodic_x = r.boolean("periodic_x", false);
  if (w.periodic_x) {
    w.x_min = r.required_number("x_min", Range::any(), "periodic_x needs x_min and x_max");
    w.x_max = r.required_number("x_max", Range::any(), "periodic_x needs x_min and x_max");
    if (!(w.x_max > w.x_min)) {
      r.fail("x_max", "expected x_max > x_min = " + format_number(w.x_min) + ", got " +
                          format_number(w.x_max));
    }
  }
  scene.max_initial_overlap =
      r.number("max_initial_overlap", scene.max_initial_overlap, Range::non_negative());
  r.finish();
}

void read_fluid(TableReader r, WorldDef& w) {
  w.fluid_density = r.number("density", 0.0, Range::non_negative());
  w.fluid_viscosity = r.number("viscosity", 0.0, Range::non_negative());
  r.finish();
}

double read_material(TableReader r, WorldDef& w) {
  const double density = r.number("density", 1.0, Range::positive());
  Material& m = w.material;
  m.friction = r.number("friction", m.friction, Range::non_negative());
  m.rolling_friction = r.number("rolling_friction", m.rolling_friction, Range::non_negative());
  m.cohesion_force = r.number("cohesion_force", m.cohesion_force, Range::non_negative());
  m.cohesion_range = r.number("cohesion_range", m.cohesion_range, Range::non_negative());
  const std::string mode =
      r.choice("cohesion", "all_in_range", options({"all_in_range", "bonded"}));
  w.cohesion = mode == "bonded" ? CohesionMode::bonded : CohesionMode::all_in_range;
  Range bond_range = Range::positive();
  bond_range.allow_infinite = true;
  w.bond_time = r.number("bond_time", infinity, bond_range);
  if (std::isinf(w.bond_time)) w.bond_time = 1e300;  // the engine's "never"
  r.finish();
  return density;
}

RadiusSpec read_radius(TableReader& r) {
  const toml::node* node = r.find("radius");
  RadiusSpec spec;
  if (node == nullptr || !node->is_table()) {
    spec.min = spec.max = r.number("radius", 0.5, Range::positive());
    return spec;
  }
  TableReader t = r.table("radius");
  spec.min = t.required_number("min", Range::positive());
  spec.max = t.required_number("max", Range::positive());
  if (spec.max < spec.min) {
    t.fail("max",
           "expected max >= min = " + format_number(spec.min) + ", got " + format_number(spec.max));
  }
  t.finish();
  return spec;
}

ParticleBlock read_particles(TableReader& r, std::size_t index, double density,
                             std::uint64_t base_seed, const std::filesystem::path& scene_dir) {
  ParticleBlock b;
  b.where = r.where();
  const std::string kind = r.choice("kind", "", options({"lattice", "box_fill", "file"}));
  b.name = r.string("name", "");
  b.density = r.number("density", density, Range::positive());
  b.velocity = r.vec2("velocity", {});
  b.motion = r.choice("motion", "dynamic", options({"dynamic", "prescribed"})) == "prescribed"
                 ? Motion::prescribed
                 : Motion::dynamic;
  b.can_bond = r.boolean("can_bond", true);
  if (kind == "file") {
    b.kind = ParticleKind::file;
    b.path_text = r.optional_string("path").value_or("");
    if (!r.has("path")) r.fail_missing("path", "a file of 'x y r' lines");
    if (b.path_text.empty()) r.fail("path", "expected a file name, got an empty string");
    const std::filesystem::path p(b.path_text);
    b.path = p.is_absolute() ? p : scene_dir / p;
    r.finish();
    return b;
  }
  const auto derived =
      static_cast<std::int64_t>(derive_seed(base_seed, particle_seed_purpose, index) >> 1u);
  b.seed = static_cast<std::uint64_t>(
      r.integer("seed", derived, 0, std::numeric_limits<std::int64_t>::max()));
  b.count = r.required_integer("count", 1, max_discs_per_block);
  b.radius = read_radius(r);
  if (kind == "lattice") {
    b.kind = ParticleKind::lattice;
    b.origin = r.required_vec2("origin");
    b.spacing = r.required_number("spacing", Range::positive());
    b.columns = r.required_integer("columns", 1, max_discs_per_block);
    b.jitter = r.number("jitter", 0.0, Range::non_negative());
  } else {
    b.kind = ParticleKind::box_fill;
    const std::vector<double> box = r.numbers("box", 4);
    if (!(box[2] > box[0] && box[3] > box[1])) {
      r.fail("box", "expected [x_min, y_min, x_max, y_max] with x_max > x_min and y_max > y_min");
    }
    for (int k = 0; k < 4; ++k)
      b.box[k] = box[static_cast<std::size_t>(k)];
    b.max_attempts = r.integer("max_attempts", b.max_attempts, 1, 1'000'000);
  }
  r.finish();
  return b;
}

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

BodySpec read_body(TableReader& r, double density, const std::vector<BodySpec>& earlier) {
  BodySpec b;
  b.name = r.optional_string("name").value_or("");
  if (!r.has("name")) r.fail_missing("name", "bodies are named, for the time series");
  if (!valid_name(b.name)) {
    r.fail("name", "expected a name of letters, digits, '_' or '-', got '" + b.name + "'");
  }
  for (const BodySpec& e : earlier) {
    if (e.name == b.name) r.fail("name", "a body named '" + b.name + "' already exists");
  }
  b.disc.position = r.required_vec2("position");
  b.disc.radius = r.number("radius", 0.5, Range::positive());
  b.disc.density = r.number("density", density, Range::positive());
  b.disc.angle = r.number("angle", 0.0, Range::any());
  b.disc.velocity = r.vec2("velocity", {});
  b.disc.angular_velocity = r.number("angular_velocity", 0.0, Range::any());
  b.disc.motion = r.choice("motion", "dynamic", options({"dynamic", "prescribed"})) == "prescribed"
                      ? Motion::prescribed
                      : Motion::dynamic;
  b.disc.can_bond = r.boolean("can_bond", true);
  b.force = r.vec2("force", {});
  b.torque = r.number("torque", 0.0, Range::any());
  r.finish();
  return b;
}

WallSpec read_wall(TableReader& r) {
  WallSpec w;
  const std::string kind = r.choice("kind", "", options({"half_plane", "segment"}));
  w.name = r.string("name", "");
  w.wall.point = r.required_vec2("point");
  if (kind == "half_plane") {
    w.wall.shape = WallShape::half_plane;
    const Vec2 n = r.required_vec2("normal");
    const double len = length(n);
    if (!(len > 0.0)) r.fail("normal", "expected a non-zero vector, got [0, 0]");
    w.wall.normal = (1.0 / len) * n;
  } else {
    w.wall.shape = WallShape::segment;
    w.wall.end = r.required_vec2("end");
    if (w.wall.end == w.wall.point) r.fail("end", "expected an end point different from point");
  }
  r.finish();
  return w;
}

void read_stop(TableReader r, Scene& scene) {
  const double dt = scene.world.solver.dt;
  const std::optional<double> time = r.optional_number("time", Range::positive());
  const std::optional<std::int64_t> steps = r.optional_integer("steps", 1, max_steps);
  if (!time && !steps) {
    r.fail_missing("time", "or 'stop.steps': a run needs an end, even when it stops on settling");
  }
  std::uint64_t n = std::numeric_limits<std::uint64_t>::max();
  if (time) n = steps_for(*time, dt);
  if (steps) n = std::min(n, static_cast<std::uint64_t>(*steps));
  scene.stop.steps = n;
  if (r.has("settled")) {
    TableReader s = r.table("settled");
    scene.stop.settled = true;
    scene.stop.settled_energy = s.required_number("energy_per_grain", Range::positive());
    scene.stop.settled_steps = steps_for(s.required_number("duration", Range::positive()), dt);
    s.finish();
  } else {
    r.find("settled");
  }
  r.finish();
}

// An output interval in time: absent = `per_run` outputs over the run; 0 = off.
std::uint64_t read_interval(TableReader& r, std::string_view key, std::uint64_t run_steps,
                            std::uint64_t per_run, double dt) {
  if (!r.has(key)) {
    const std::uint64_t every = std::max<std::uint64_t>(1, run_steps / per_run);
    r.find(key);
    r.record(key, static_cast<double>(every) * dt);
    return every;
  }
  const double interval = r.number(key, 0.0, Range::non_negative());
  return interval == 0.0 ? 0 : steps_for(interval, dt);
}

void read_output(TableReader r, Scene& scene) {
  OutputSpec& o = scene.output;
  const double dt = scene.world.solver.dt;
  const std::uint64_t n = scene.stop.steps;
  std::string stem = scene.file.stem().string();
  if (stem.empty()) stem = "run";
  o.directory = r.string("directory", "out/" + stem);
  o.series_every = read_interval(r, "series_interval", n, 1000, dt);
  o.frame_every = read_interval(r, "frame_interval", n, 50, dt);
  o.image_every = read_interval(r, "image_interval", n, 10, dt);
  o.checkpoint_every = read_interval(r, "checkpoint_interval", n, 10, dt);
  const std::string field =
      r.choice("image_field", "bonds", options({"bonds", "force", "velocity", "plain"}));
  o.image_field = field == "force"      ? ImageField::force
                  : field == "velocity" ? ImageField::velocity
                  : field == "plain"    ? ImageField::plain
                                        : ImageField::bonds;
  o.image_width = static_cast<int>(r.integer("image_width", 800, 16, 8192));
  if (r.has("view")) {
    const std::vector<double> v = r.numbers("view", 4);
    if (!(v[2] > v[0] && v[3] > v[1])) {
      r.fail("view", "expected [x_min, y_min, x_max, y_max] with x_max > x_min and y_max > y_min");
    }
    o.view = std::array<double, 4>{v[0], v[1], v[2], v[3]};
  } else {
    r.find("view");
  }
  r.finish();
}

}  // namespace

std::string read_text_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(file.string() + ": cannot read: it is a folder, expected a file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(file.string() + ": cannot read: " + std::string(std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": read error");
  return text.str();
}

Scene load_scene(const std::filesystem::path& file, std::span<const Override> overrides) {
  return parse_scene(read_text_file(file), file, overrides);
}

Scene parse_scene(std::string_view text, const std::filesystem::path& file,
                  std::span<const Override> overrides) {
  const std::string name = file.string();
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(describe_source(e.source(), name) +
                     ": invalid TOML: " + std::string(e.description()));
  }
  for (const Override& o : overrides)
    apply_override(root, o);

  Scene scene;
  scene.file = file;
  toml::table resolved;
  TableReader top(root, "", name, resolved);
  {
    TableReader meta = top.table("scene");
    scene.name = meta.string("name", file.stem().string());
    scene.description = meta.string("description", "");
    scene.units = meta.string("units", "");
    meta.finish();
  }
  read_solver(top.table("solver"), scene.world.solver);
  read_world(top.table("world"), scene);
  read_fluid(top.table("fluid"), scene.world);
  const double density = read_material(top.table("material"), scene.world);

  const std::filesystem::path scene_dir = file.parent_path();
  std::vector<TableReader> blocks = top.tables("particles");
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    scene.particles.push_back(
        read_particles(blocks[i], i, density, scene.world.solver.seed, scene_dir));
  }
  std::vector<TableReader> walls = top.tables("walls");
  for (TableReader& w : walls)
    scene.walls.push_back(read_wall(w));
  std::vector<TableReader> bodies = top.tables("bodies");
  for (TableReader& b : bodies)
    scene.bodies.push_back(read_body(b, density, scene.bodies));
  if (scene.particles.empty() && scene.bodies.empty()) {
    throw InputError(name + ": the scene has no discs (expected a [[particles]] block or a " +
                     "[[bodies]] entry)");
  }

  if (!root.contains("stop")) {
    throw InputError(name + ": missing required table [stop] (expected stop.time or stop.steps)");
  }
  read_stop(top.table("stop"), scene);
  read_output(top.table("output"), scene);
  top.finish();

  std::ostringstream toml_text;
  toml_text << resolved;
  scene.resolved_toml = toml_text.str();
  std::ostringstream json_text;
  json_text << toml::json_formatter{resolved};
  scene.resolved_json = json_text.str();
  return scene;
}

}  // namespace qs::io
