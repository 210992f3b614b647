// Holds a prepared sample at fractions of its own F_c (docs/preparation.md section 3): a
// barely-stable sample must stand at 1.0 F_c and collapse at 0.9 F_c. The sample is read as
// `quicksand prepare` or `quicksand study` wrote it (its solver settings included), so the hold
// runs with the solver a user gets. Only qs::io::read_checkpoint and qs::prep::test_stability
// are used, which every commit since the stability test has, so bench/workload.sh builds this
// one file against both sides of a comparison.
//
// usage: qs_hold SAMPLE.qsc [--time 25] [--max-sweeps 1000] FACTOR...
//   prints per FACTOR: stable (no bond broke, no grain moved 0.05), bonds broken, the largest
//   displacement, the time held, steps, sweeps a step, capped steps, wall and processor seconds.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "io/checkpoint.h"
#include "qs/experiments/prepare.h"

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A positive number, or a one-line error and exit status 2.
double positive_or_exit(const char* text, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0.0)) {
    std::fprintf(stderr, "qs_hold: %s: expected a positive number, got '%s'\n", what, text);
    std::exit(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  double hold_time = 25.0;
  int max_sweeps = 1000;  // the sweep cap of the preparation's trials (PrepareParams)
  std::vector<double> factors;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--time" && i + 1 < argc) {
      hold_time = positive_or_exit(argv[++i], "--time");
    } else if (arg == "--max-sweeps" && i + 1 < argc) {
      max_sweeps = static_cast<int>(positive_or_exit(argv[++i], "--max-sweeps"));
    } else if (file.empty()) {
      file = arg;
    } else {
      factors.push_back(positive_or_exit(argv[i], "FACTOR"));
    }
  }
  if (file.empty() || factors.empty()) {
    std::fprintf(stderr, "usage: qs_hold SAMPLE.qsc [--time T] [--max-sweeps N] FACTOR...\n");
    return 2;
  }
  qs::World sample{qs::WorldDef{}};
  try {
    sample = qs::io::restore_world(qs::io::read_checkpoint(file));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qs_hold: %s\n", e.what());
    return 2;
  }
  const double fc = sample.model().def.material.cohesion_force;
  std::printf("sample %s: %zu discs, F_c %.6g, hold %g\n", file.c_str(),
              sample.model().disc_count(), fc, hold_time);
  std::printf("%-7s %7s %7s %10s %7s %8s %8s %7s %9s %9s\n", "factor", "stable", "broken",
              "max_disp", "time", "steps", "sweeps", "capped", "wall_s", "cpu_s");
  for (const double factor : factors) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    const qs::prep::TrialRecord r =
        qs::prep::test_stability(sample, factor * fc, hold_time, 0.05, max_sweeps);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double steps = r.time / sample.model().def.solver.dt;
    std::printf("%-7g %7s %7ld %10.3g %7.2f %8.0f %8.2f %7ld %9.2f %9.2f\n", factor,
                r.stable ? "yes" : "no", r.bonds_broken, r.max_displacement, r.time, steps,
                r.mean_sweeps, r.steps_capped, wall, cpu_seconds() - cpu0);
    std::fflush(stdout);
  }
  return 0;
}
