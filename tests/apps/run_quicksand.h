// Runs the quicksand binary as a user would, capturing exit status, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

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

// `args` is pasted into a shell command line: keep it free of quotes. `wrapper` is a command
// that runs the binary, e.g. "timeout -s INT 1".
inline Result run_quicksand(const std::string& args, const std::filesystem::path& dir,
                            const std::string& wrapper = "") {
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  const std::string command = std::string("cd '") + QS_SOURCE_DIR + "' && " + wrapper + " '" +
                              QS_BINARY + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int raw = std::system(command.c_str());
  Result r;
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
