// A scene: everything one run needs, resolved from a TOML file plus --set overrides, with every
// default filled in and every value checked (docs/scene-format.md lists the keys). Parsing reads
// only the scene text; particle files are read when the discs are made (particles.h).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "qs/world.h"

namespace qs::io {

// Radii of generated discs: `min == max` is a constant radius, else uniform in [min, max).
struct RadiusSpec {
  double min = 0.5;  // length, > 0
  double max = 0.5;  // length, >= min
};

enum class ParticleKind : std::uint8_t { lattice, box_fill, file };

// One [[particles]] block: a group of discs made the same way.
struct ParticleBlock {
  ParticleKind kind = ParticleKind::lattice;
  std::string name;                  // optional label
  std::string where;                 // "scene.toml:12:1" of the block, for messages
  std::int64_t count = 0;            // lattice, box_fill: number of discs
  RadiusSpec radius;                 // lattice, box_fill
  std::uint64_t seed = 0;            // lattice (radii, jitter), box_fill (radii, positions)
  Vec2 origin;                       // lattice: centre of the first disc (length)
  double spacing = 1.0;              // lattice: centre distance (length)
  std::int64_t columns = 1;          // lattice: discs per row
  double jitter = 0.0;               // lattice: x shifted by uniform(-jitter, jitter) (length)
  double box[4] = {0, 0, 0, 0};      // box_fill: x_min, y_min, x_max, y_max (length)
  std::int64_t max_attempts = 1000;  // box_fill: tries per disc
  std::filesystem::path path;        // file: resolved against the scene's folder
  std::string path_text;             // file: as written in the scene
  double density = 1.0;              // mass / area
  Vec2 velocity;                     // length / time
  Motion motion = Motion::dynamic;
  bool can_bond = true;
};

// One [[bodies]] entry: a single named disc, tracked in the time series, with an optional
// constant external force and torque.
struct BodySpec {
  std::string name;
  std::string where;  // "scene.toml:30:1 [bodies[0]]", for messages
  DiscDef disc;
  Vec2 force;           // force
  double torque = 0.0;  // force length
};

struct WallSpec {
  std::string name;
  WallDef wall;
};

enum class ImageField : std::uint8_t { bonds, force, velocity, plain };

struct StopSpec {
  std::uint64_t steps = 0;          // stop after this many steps (from time and/or steps)
  bool settled = false;             // also stop when settled:
  double settled_energy = 0.0;      // kinetic energy per dynamic disc below this (energy)
  std::uint64_t settled_steps = 0;  // for this many consecutive steps
};

// Output schedule in steps; 0 turns an output off. Outputs are also written at step 0 and at
// the last step.
struct OutputSpec {
  std::uint64_t series_every = 0;
  std::uint64_t frame_every = 0;
  std::uint64_t image_every = 0;
  std::uint64_t checkpoint_every = 0;
  ImageField image_field = ImageField::bonds;
  int image_width = 800;                      // pixels
  std::optional<std::array<double, 4>> view;  // x_min, y_min, x_max, y_max; none: automatic
  std::string directory;                      // default output folder (--out wins)
};

struct Scene {
  std::filesystem::path file;  // the scene file as given
  std::string name;
  std::string description;
  std::string units;
  WorldDef world;
  double max_initial_overlap = 1e-9;  // length
  std::vector<ParticleBlock> particles;
  std::vector<WallSpec> walls;
  std::vector<BodySpec> bodies;
  StopSpec stop;
  OutputSpec output;
  // The resolved scene (every key with its value, defaults included) as TOML text and as JSON.
  std::string resolved_toml;
  std::string resolved_json;
};

// One "--set key.path=value" override. `value` is read as a TOML value; when it is not valid
// TOML it is taken as a string (so --set material.cohesion=bonded works).
struct Override {
  std::string text;  // the whole "key.path=value"
};

// Parses and validates scene text. `file` names the source in messages and anchors relative
// paths. Throws InputError with one line naming the place and what was expected.
Scene parse_scene(std::string_view text, const std::filesystem::path& file,
                  std::span<const Override> overrides = {});
// Reads the file, then parse_scene. Throws InputError when it cannot be read.
Scene load_scene(const std::filesystem::path& file, std::span<const Override> overrides = {});
std::string read_text_file(const std::filesystem::path& file);

}  // namespace qs::io
