// Child processes started from an argument vector (posix_spawn), never through a shell: a path
// with quotes, `$(...)`, spaces or newlines reaches the child as one argument, unchanged.
#pragma once

#include <string>
#include <vector>

namespace quicksand {

struct ChildResult {
  bool started = false;  // false: the program could not be started (see `error`)
  int exit_status = -1;  // the child's exit status, or 128 + signal
  std::string error;     // why it did not start, or how it ended badly
};

// Runs argv[0] (an absolute path: no PATH search) with the arguments argv[1..] and waits for it.
// quiet: the child's standard output goes to /dev/null (its errors still reach stderr).
ChildResult run_child(const std::vector<std::string>& argv, bool quiet);

}  // namespace quicksand
