// Versioned binary checkpoints (docs/scene-format.md, "checkpoint.qsc"; docs/decisions/
// 0004-checkpoint-format.md). A checkpoint holds what rebuilds the World bit for bit (the model's
// inputs: the WorldDef with every solver setting, the walls, the per-disc inputs; and the whole
// State) and what continues the run exactly (the scene text and overrides, and the command's own
// record of its outputs). Little-endian, FNV-1a checksummed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "qs/world.h"

namespace qs::io {

// Version 2 stores every SolverSettings field. Version 1 files, which lack the kernel, relaxation,
// threads, anderson, anderson_every and domains, are still read: those take their defaults.
inline constexpr std::uint32_t checkpoint_version = 4;

struct Checkpoint {
  std::uint32_t version = checkpoint_version;  // the format version it was read from
  // The run's inputs, to parse the scene again on resume exactly as the first time.
  std::string scene_file;
  std::string scene_text;
  std::vector<std::string> overrides;
  ModelInputs model;
  std::vector<int> body_index;  // disc index of each scene body
  State state;
  // The command's record of its outputs (apps/quicksand/run_progress.h), kept as it gave it: the
  // rest of the payload.
  std::string run_data;
};

// Captures the world (model inputs and state) into a checkpoint; the caller fills the rest.
Checkpoint capture_world(const World& world);
// A World equal to the captured one: World(model inputs, state).
World restore_world(const Checkpoint& checkpoint);
// True when `def` agrees with every WorldDef field that the checkpoint's format version stores.
bool same_settings(const WorldDef& def, const Checkpoint& checkpoint);

std::string encode_checkpoint(const Checkpoint& checkpoint);
// A checkpoint file of this version around `payload`, the bytes after the header: the header with
// its length and the checksum (for the fuzzers, which vary the payload and not its wrapping).
std::string checkpoint_file_of_payload(std::string_view payload);
// Throws InputError naming `name` when the bytes are not a valid checkpoint of a version this
// quicksand reads.
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name);

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
// The checkpoint of `model` and `state` with the command's parts of `rest` (its scene,
// overrides, body index and run data; its own model and state are not read), streamed to the
// file from where they lie: a world's state is written without a copy of it, nor of the file,
// ever being held (docs/reliability.md, "Memory").
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& rest,
                      const ModelInputs& model, const State& state);
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace qs::io
