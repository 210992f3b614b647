// Where the command finds its data files (scripts/plot_study.py): relative to the binary itself,
// so that an installed quicksand (bin/ beside share/quicksand/) or a moved one finds them, and so
// does the binary in the build folder (which holds share/quicksand/ too).
#pragma once

#include <filesystem>
#include <string>

namespace quicksand {

// The folder that holds `file`: <binary's folder>/../share/quicksand, else
// <binary's folder>/share/quicksand. Throws std::runtime_error naming both when neither has it.
std::filesystem::path data_file(const std::string& file);

// The first of those folders that exists, or "" when none does (for --version).
std::filesystem::path data_folder();

}  // namespace quicksand
