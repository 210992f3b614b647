// The preparation file of `quicksand prepare` (docs/preparation.md, "The preparation file"): a
// TOML file whose tables map onto qs::prep::PrepareParams, with --set overrides.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/toml_reader.h"
#include "qs/experiments/prepare.h"
#include "text/json.h"

namespace quicksand {

struct PrepareSpec {
  std::filesystem::path file;
  std::string text;                    // the file's text, kept in the sample
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order
  qs::prep::PrepareParams params;
};

// Reads and checks the file; throws qs::io::InputError naming the file:line:column or key.
PrepareSpec load_prepare_spec(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides);
// The tables of a preparation ([deposition], [material], [settling], [solver], [tuning]) and,
// separately, [removal]; shared with the study file.
void read_preparation_tables(qs::io::TableReader& top, qs::prep::PrepareParams& params);
void read_removal_table(qs::io::TableReader& top, qs::prep::PrepareParams& params);
// Parses TOML text with --set overrides (throws qs::io::InputError).
toml::table parse_document(const std::string& text, const std::filesystem::path& file,
                           const std::vector<std::string>& overrides);

// Prepares seed `seed` of `spec` into `folder` as quicksand prepare does (sample.qsc, summary.json,
// fig1a.png, fig1b.png) and returns the summary. Throws std::runtime_error on output errors.
qs::text::Json prepare_sample_folder(const PrepareSpec& spec, std::uint64_t seed,
                                     const std::filesystem::path& folder);

// The same from text (for tests).
PrepareSpec parse_prepare_spec(const std::string& text, const std::filesystem::path& file,
                               const std::vector<std::string>& overrides);

}  // namespace quicksand
