// Child processes started from an argument vector (fork and execve), never through a shell: a path
// with quotes, `$(...)`, spaces or newlines reaches the child as one argument, unchanged. The child
// dies with quicksand (PR_SET_PDEATHSIG): a killed study leaves no plotting child writing into its
// folder behind it.
#pragma once

#include <string>
#include <vector>

namespace quicksand {

struct ChildResult {
  bool started = false;  // false: the program could not be started (see `error`)
  int exit_status = -1;  // the child's exit status, or 128 + signal
  // Why it did not start, or how it ended badly, on one line: with the last line the child wrote
  // on its standard error (its reason, e.g. a Python exception).
  std::string error;
};

// Runs argv[0] (an absolute path: no PATH search) with the arguments argv[1..] and waits for it.
// quiet: the child's standard output goes to /dev/null. The child's standard error is collected:
// on success it is passed on to ours as it was; on failure its last line goes into `error`.
ChildResult run_child(const std::vector<std::string>& argv, bool quiet);

}  // namespace quicksand
