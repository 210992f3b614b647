// Whole-file reads and writes. Writes are atomic (a temporary file in the same folder, flushed to
// disk, then renamed over the target, and the folder flushed), so a kill leaves either the old
// file or the new one, never a torn one. Every file the project writes goes through
// write_file_atomic, except the series that grows row by row (io/series.h) and the PNG images.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace qs::text {

// Throws std::runtime_error with the path and the system's reason on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// The whole file as bytes. Throws std::runtime_error "PATH: cannot read: REASON" on failure (a
// folder, a missing file, a read error).
std::string read_file(const std::filesystem::path& path);

}  // namespace qs::text
