#include "text/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace qs::text {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int error) {
  throw std::runtime_error("cannot " + std::string(what) + " " + path.string() + ": " +
                           std::strerror(error));
}

// Writes every byte to `fd`, retrying short writes; false (errno set) on failure.
bool write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  write_file_atomic(path, [bytes](const ByteSink& write) { write(bytes); });
}

void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(const ByteSink&)>& produce) {
  const std::filesystem::path temp = path.string() + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "write", errno);
  // On any failure: the temporary goes, the old file stays as it was.
  auto give_up = [&](int error) {
    ::close(fd);
    ::unlink(temp.c_str());
    fail(path, "write", error);
  };
  int write_error = 0;  // the first failed write's errno; later pieces are dropped
  const ByteSink sink = [&](std::string_view piece) {
    if (write_error == 0 && !write_all(fd, piece)) write_error = errno;
  };
  try {
    produce(sink);
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (write_error != 0) give_up(write_error);
  if (::fsync(fd) != 0) give_up(errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail(path, "write", error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail(path, "write", error);
  }
  // Make the rename itself durable.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(path.string() + ": cannot read: it is a folder, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read: " + std::strerror(errno));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": cannot read: read error");
  return bytes.str();
}

AppendFile::AppendFile(const std::filesystem::path& path, const char* mode) : path_(path) {
  file_ = std::fopen(path.c_str(), mode);
  if (file_ == nullptr) fail(path_, "write", errno);
}

AppendFile::~AppendFile() {
  // The rows not flushed yet are not claimed by anything: losing them on an error is harmless.
  if (file_ != nullptr) std::fclose(file_);
}

void AppendFile::append(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    fail(path_, "write", errno);
  }
}

void AppendFile::flush() {
  if (std::fflush(file_) != 0) fail(path_, "write", errno);
  if (::fsync(fileno(file_)) != 0) fail(path_, "write", errno);
}

}  // namespace qs::text
