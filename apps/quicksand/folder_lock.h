// One process per output folder: a command holds an exclusive lock on its folder (flock on the
// folder itself, so no lock file is left behind) from before it looks inside until it exits. The
// kernel drops the lock when the process ends, however it ends (a kill included), so a folder is
// never left locked.
#pragma once

#include <filesystem>

namespace quicksand {

class FolderLock {
 public:
  // Creates the folder (and its parents) when missing, then locks it. Throws qs::io::InputError
  // when another process holds the lock, std::runtime_error when the folder cannot be made.
  explicit FolderLock(const std::filesystem::path& folder);
  // An empty lock (holds nothing).
  FolderLock() = default;
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// create_directories with a one-line error naming the folder and the system's reason (a
// read-only file system, a parent that is a file, a full disk). Throws std::runtime_error.
void make_folder(const std::filesystem::path& folder);

}  // namespace quicksand
