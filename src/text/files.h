// File helpers for outputs: whole-file writes that are atomic (a temporary file in the same
// folder, flushed to disk, then renamed over the target), so a kill leaves either the old file
// or the new one, never a torn one.
#pragma once

#include <filesystem>
#include <string_view>

namespace qs::io {

// Throws std::runtime_error with the path and the system's reason on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace qs::io
