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
  std::optional<std::uint64_t> kill_after_step;       // run, resume, experiments: testing
  std::optional<std::uint64_t> interrupt_after_step;  // run, resume: testing
  std::optional<int> kill_rank;                       // study: testing
  std::optional<int> kill_after_tasks;                // study, testing
  std::optional<int> seeds;                           // prepare: number of seeds
  std::optional<int> jobs;                            // prepare, study: worker threads
  std::optional<std::string> preset;                  // reproduce
  std::optional<std::string> drive;   // penetrate: --force F (F_d / F_c), checked finite > 0
  std::optional<std::string> depths;  // shear: --depths f1,f2,... as a TOML array
  bool force = false;  // replace an earlier output (--replace; --force where it takes no value)
  bool quiet = false;
  bool help = false;
};

// Parses `args` of `command`, accepting only the options in `allowed` (e.g. {"--set", "--out"};
// --help is always accepted). `penetrate` reads --force as its drive force, every other command
// as the flag that --replace also is. After "--" every argument is positional (a file named "-x").
// Throws qs::io::InputError with a one-line message.
Args parse_args(const std::vector<std::string>& args, const std::string& command,
                const std::vector<std::string>& allowed);

// The output folder must be new, empty (but for the temporaries a kill left, which go), or (with
// --force) an earlier output of the command, recognised by one of the `markers` files; that
// folder is then emptied. Throws InputError.
void claim_output_folder(const std::filesystem::path& folder, bool force,
                         const std::vector<std::string>& markers);

// Removes everything in `folder`, the files named in `markers` last.
void empty_folder(const std::filesystem::path& folder, const std::vector<std::string>& markers);

}  // namespace quicksand
