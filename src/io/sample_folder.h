// A prepared sample's folder, as `quicksand prepare` and the study write it (docs/preparation.md):
// sample.qsc (a checkpoint: grains, bonds, F_c) and summary.json (what the preparation measured).
// Both are read, each checked, and checked against each other before any experiment uses them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "io/checkpoint.h"

namespace qs::io {

struct SampleFolder {
  Checkpoint checkpoint;       // sample.qsc
  std::uint64_t seed = 0;      // summary.json: the preparation's seed
  std::int64_t particles = 0;  // summary.json: the grains, = the checkpoint's discs
  double volume_fraction = 0;  // summary.json: the bulk volume fraction, in (0, 1)
  double cohesive_force = 0;   // summary.json: F_c, = the checkpoint's cohesion force
};

// The two files' bytes, checked. `folder` names them in messages. Throws InputError with one line
// naming the file, the key and what was expected.
SampleFolder parse_sample_folder(std::string_view checkpoint_bytes, std::string_view summary_text,
                                 const std::filesystem::path& folder);
// Reads folder/sample.qsc and folder/summary.json, then parse_sample_folder. Throws InputError.
SampleFolder read_sample_folder(const std::filesystem::path& folder);

}  // namespace qs::io
