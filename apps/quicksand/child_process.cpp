#include "child_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

extern char** environ;

namespace quicksand {
namespace {

// What the child wrote on its standard error, read until it closes the pipe. Only the last
// `keep` bytes are kept: a child that writes without end cannot exhaust memory.
std::string drain(int fd) {
  constexpr std::size_t keep = 1 << 20;
  std::string text;
  char buffer[4096];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > 2 * keep) text.erase(0, text.size() - keep);
  }
  return text;
}

std::string last_line(const std::string& text) {
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  const std::size_t newline = text.rfind('\n', end);
  const std::size_t begin = newline == std::string::npos ? 0 : newline + 1;
  return text.substr(begin, end + 1 - begin);
}

// The child's side, between fork and execve: only async-signal-safe calls. On failure it writes
// errno into `report` (closed on a successful execve) and exits.
[[noreturn]] void become_child(char* const* args, pid_t parent, bool quiet, int error_out,
                               int report) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // quicksand ended before the line above
  if (quiet) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
  }
  ::dup2(error_out, 2);
  ::execve(args[0], args, environ);
  const int error = errno;
  [[maybe_unused]] const ssize_t n = ::write(report, &error, sizeof error);
  ::_exit(127);
}

}  // namespace

ChildResult run_child(const std::vector<std::string>& argv, bool quiet) {
  ChildResult result;
  if (argv.empty()) {
    result.error = "no program given";
    return result;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int err_pipe[2];
  int exec_pipe[2];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    result.error = argv[0] + ": " + std::strerror(errno);
    return result;
  }
  if (::pipe2(exec_pipe, O_CLOEXEC) != 0) {
    result.error = argv[0] + ": " + std::strerror(errno);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    return result;
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) become_child(args.data(), parent, quiet, err_pipe[1], exec_pipe[1]);
  const int fork_error = errno;
  ::close(err_pipe[1]);
  ::close(exec_pipe[1]);
  if (pid < 0) {
    ::close(err_pipe[0]);
    ::close(exec_pipe[0]);
    result.error = argv[0] + ": " + std::strerror(fork_error);
    return result;
  }
  int exec_error = 0;
  ssize_t got = 0;
  do {
    got = ::read(exec_pipe[0], &exec_error, sizeof exec_error);
  } while (got < 0 && errno == EINTR);
  ::close(exec_pipe[0]);
  const std::string child_errors = drain(err_pipe[0]);
  ::close(err_pipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      result.error = argv[0] + ": " + std::strerror(errno);
      return result;
    }
  }
  if (got == static_cast<ssize_t>(sizeof exec_error)) {  // execve failed: nothing ran
    result.error = argv[0] + ": " + std::strerror(exec_error);
    return result;
  }
  result.started = true;
  if (WIFEXITED(status)) result.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    result.exit_status = 128 + WTERMSIG(status);
    result.error = argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
  } else if (result.exit_status != 0) {
    result.error = argv[0] + " exited with status " + std::to_string(result.exit_status);
  }
  if (result.exit_status == 0) {
    std::fwrite(child_errors.data(), 1, child_errors.size(), stderr);
  } else if (const std::string reason = last_line(child_errors); !reason.empty()) {
    result.error += ": " + reason;
  }
  return result;
}

}  // namespace quicksand
