// Command-line options shared by the commands.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace quicksand {

struct Args {
  std::vector<std::string> positional;
  std::vector<std::string> sets;  // --set KEY=VALUE, in order
  std::optional<std::string> out;
  std::optional<std::uint64_t> kill_after_step;
  std::optional<int> kill_after_tasks;  // study, testing
  std::optional<int> seeds;             // prepare: number of seeds
  std::optional<int> jobs;              // prepare, study: worker threads
  std::optional<std::string> preset;    // reproduce
  bool force = false;
  bool quiet = false;
  bool help = false;
};

// Parses `args` of `command`, accepting only the options in `allowed` (e.g. {"--set", "--out"};
// --help is always accepted). Throws qs::io::InputError with a one-line message.
Args parse_args(const std::vector<std::string>& args, const std::string& command,
                const std::vector<std::string>& allowed);

// The output folder must be new, empty, or (with --force) an earlier output of the command,
// recognised by one of the `markers` files; that folder is then emptied. Throws InputError.
void claim_output_folder(const std::filesystem::path& folder, bool force,
                         const std::vector<std::string>& markers);

}  // namespace quicksand
