// Runs the quicksand binary as a user would, capturing exit status, stdout and stderr. The binary
// is started from an argument vector (posix_spawn), never through a shell.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace quicksand::test {

struct Result {
  int status = -1;  // exit status, or 128 + signal
  std::string out;
  std::string err;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh folder for one test (one per build, so that two builds' tests can run at once).
inline std::filesystem::path scratch(const std::string& name) {
  const std::string build = std::to_string(std::hash<std::string>{}(QS_BINARY) % 100000);
  const auto dir = std::filesystem::path(testing::TempDir()) / ("qs_apps_" + build + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs quicksand with `args`, split at spaces into its arguments (so no argument may hold a
// space), in the source folder; stdout and stderr go to files in `dir`.
inline Result run_quicksand(const std::string& args, const std::filesystem::path& dir) {
  std::vector<std::string> argv = {QS_BINARY};
  std::istringstream words(args);
  for (std::string word; words >> word;)
    argv.push_back(word);
  std::vector<char*> pointers;
  for (std::string& a : argv)
    pointers.push_back(a.data());
  pointers.push_back(nullptr);
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, QS_SOURCE_DIR);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, QS_BINARY, &actions, nullptr, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  Result r;
  if (spawned != 0) {
    r.err = "cannot start " + std::string(QS_BINARY);
    return r;
  }
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) r.status = 128 + WTERMSIG(raw);
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

inline std::string example(const std::string& name) {
  return std::string(QS_SOURCE_DIR) + "/examples/" + name;
}

}  // namespace quicksand::test
