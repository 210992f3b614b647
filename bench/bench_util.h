// Small helpers shared by the benchmark programs.
#pragma once
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/error.h"
#include "io/particles.h"
#include "io/scene.h"
#include "qs/world.h"

namespace qs::bench {

// Processor time of this process (all threads): robust against waiting for a shared core.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 == 1 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// "a:b:c" -> {"a", "b", "c"}: the fields of a VARIANT argument.
inline std::vector<std::string> split_fields(const std::string& text, char sep = ':') {
  std::vector<std::string> out(1);
  for (const char c : text) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

// The kernel called `name`, or a one-line error naming `tool` and exit status 2.
inline SolverKernel kernel_or_exit(const std::string& name, const char* tool) {
  if (const auto k = parse_solver_kernel(name)) return *k;
  std::fprintf(stderr,
               "%s: unknown kernel '%s' (expected auto, reference, fast, colored or domains)\n",
               tool, name.c_str());
  std::exit(2);
}

// The discs of an "x y r" file (the project's particle-file reader; needs qs_io), or a one-line
// error and exit status 2.
inline std::vector<DiscDef> read_discs_or_exit(const std::string& file, const char* tool) {
  try {
    return io::parse_particle_text(io::read_text_file(file), file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    std::exit(2);
  }
}

}  // namespace qs::bench
