// Versioned binary checkpoints (docs/scene-format.md, "checkpoint.qsc"; docs/decisions/
// 0004-checkpoint-format.md). A checkpoint holds what rebuilds the World bit for bit (the
// WorldDef, walls, per-disc model inputs and the whole State) and what continues the run exactly
// (the scene text and overrides, the output progress). Little-endian, FNV-1a checksummed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/vtk.h"
#include "qs/world.h"

namespace qs::io {

inline constexpr std::uint32_t checkpoint_version = 1;

// How far the run's outputs had got when the checkpoint was written.
struct RunProgress {
  std::uint64_t settled_steps = 0;  // consecutive steps below the settled threshold
  std::uint64_t series_bytes = 0;   // length of series.csv (rows after this are dropped)
  std::vector<FrameRecord> frames;  // VTP frames written, in order
  std::uint64_t images = 0;         // PNG snapshots written
  // Totals over the run, for the manifest.
  std::uint64_t sweeps_total = 0;
  std::uint64_t capped_steps = 0;
  std::int64_t sweeps_max = 0;
  double max_overlap = 0.0;
  std::uint64_t bonds_formed = 0;
  std::uint64_t bonds_broken = 0;
  double wall_seconds = 0.0;     // wall time spent before this checkpoint (all sessions)
  std::array<double, 4> view{};  // the PNG view, fixed at the start so every image matches
  friend bool operator==(const RunProgress&, const RunProgress&) = default;
};

bool operator==(const FrameRecord& a, const FrameRecord& b);

struct Checkpoint {
  // The run's inputs, to parse the scene again on resume exactly as the first time.
  std::string scene_file;
  std::string scene_text;
  std::vector<std::string> overrides;
  // The model's inputs.
  WorldDef def;
  std::vector<WallDef> walls;
  std::vector<double> radius;          // (discs x 1) length
  std::vector<double> density;         // (discs x 1) mass / area
  std::vector<Motion> motion;          // (discs x 1)
  std::vector<std::uint8_t> can_bond;  // (discs x 1)
  std::vector<int> body_index;         // disc index of each scene body
  State state;
  RunProgress progress;
};

// Captures the world (model inputs and state) into a checkpoint; the caller fills the rest.
Checkpoint capture_world(const World& world);
// A World equal to the captured one: same model arrays, same state.
World restore_world(const Checkpoint& checkpoint);
// True when the two agree on every WorldDef field the checkpoint format stores.
bool same_settings(const WorldDef& a, const WorldDef& b);

std::string encode_checkpoint(const Checkpoint& checkpoint);
// Throws InputError naming `name` when the bytes are not a valid checkpoint of this version.
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name);

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace qs::io
