// Whole-file reads and writes. Writes are atomic (a temporary file in the same folder, flushed to
// disk, then renamed over the target, and the folder flushed), so a kill leaves either the old
// file or the new one, never a torn one. Every file the project writes goes through
// write_file_atomic, except the series that grows row by row (AppendFile). A failed write removes
// its temporary and leaves the old file as it was (docs/reliability.md).
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace qs::text {

// Throws std::runtime_error "cannot write PATH: REASON" (the target's path and the system's
// reason) on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Receives the bytes of a file in order, in pieces of any size.
using ByteSink = std::function<void(std::string_view)>;
// The same for a file made piece by piece: `produce` hands every byte to the sink it is given,
// so a large file is never held whole in memory. A write that fails is reported (as above) once
// `produce` returns; an exception from `produce` removes the temporary and passes on.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(const ByteSink&)>& produce);

// The whole file as bytes. Throws std::runtime_error "PATH: cannot read: REASON" on failure (a
// folder, a missing file, a read error).
std::string read_file(const std::filesystem::path& path);

// A file that grows by appending (a time series). Rows are buffered; flush() puts them on disk
// (fsync) before anything else claims them. Every failure throws std::runtime_error naming the
// file and the system's reason.
class AppendFile {
 public:
  // mode "wb" (a new file) or "ab" (continue one).
  AppendFile(const std::filesystem::path& path, const char* mode);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(std::string_view bytes);
  void flush();

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

}  // namespace qs::text
