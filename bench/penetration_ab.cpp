// The quicksand workload: one penetration run on a prepared sample
// with each solver variant in turn, from the same sample, and what it cost.
//
// usage: qs_penetration_ab SAMPLE.qsc [--force 0.3] [--max-time 300] [--tol 1e-4] VARIANT...
//   SAMPLE.qsc: the sample.qsc that `quicksand prepare` writes (a barely-stable sample)
//   VARIANT: kernel[:anderson depth[:sweeps per mixing]], e.g. fast colored colored:3
// Prints per variant: steps, simulated time, wall and processor seconds, steps per second,
// sweeps per step, steps that hit the sweep cap, and the physics (w / w_T at the end, the plateau
// velocity with its error, bonds broken, why the run stopped), so that a faster variant can be
// checked to give the same penetration.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench_util.h"
#include "io/checkpoint.h"
#include "qs/experiments/penetration.h"

namespace {

struct Variant {
  std::string name;
  qs::SolverKernel kernel = qs::SolverKernel::fast;
  int anderson = 0;
  int every = 1;
};

bool parse_variant(const std::string& text, Variant& v) {
  v.name = text;
  const std::vector<std::string> f = qs::bench::split_fields(text);
  v.kernel = qs::bench::kernel_or_exit(f[0], "qs_penetration_ab");
  if (f.size() > 1) v.anderson = std::atoi(f[1].c_str());
  if (f.size() > 2) v.every = std::atoi(f[2].c_str());
  return f.size() <= 3 && v.anderson >= 0 && v.anderson <= 8 && v.every >= 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: qs_penetration_ab SAMPLE.qsc [--force F/F_c] [--max-time t] [--tol eps] "
                 "VARIANT...\n");
    return 2;
  }
  double force = 0.3, max_time = 300.0, tol = 1e-4;
  std::vector<Variant> variants;
  for (int i = 2; i < argc; ++i) {
    const std::string key = argv[i];
    if ((key == "--force" || key == "--max-time" || key == "--tol") && i + 1 < argc) {
      const double v = std::atof(argv[++i]);
      (key == "--force" ? force : key == "--max-time" ? max_time : tol) = v;
      continue;
    }
    Variant v;
    if (!parse_variant(key, v)) {
      std::fprintf(stderr,
                   "qs_penetration_ab: bad variant '%s' (expected kernel[:depth[:every]])\n",
                   key.c_str());
      return 2;
    }
    variants.push_back(v);
  }
  qs::World sample = qs::io::restore_world(qs::io::read_checkpoint(argv[1]));
  std::printf("sample %s: %zu discs, F_d/F_c %g, tolerance %g\n", argv[1],
              sample.model().disc_count(), force, tol);
  std::printf("%-14s %8s %8s %9s %9s %9s %9s %6s %8s %13s %6s %s\n", "variant", "steps", "time",
              "wall_s", "cpu_s", "steps/s", "sweeps", "capped", "w/w_T", "v_avg", "broken", "stop");
  for (const Variant& v : variants) {
    qs::World w = sample;
    w.mutable_def().solver.kernel = v.kernel;
    w.mutable_def().solver.anderson = v.anderson;
    w.mutable_def().solver.anderson_every = v.every;
    w.mutable_def().solver.tolerance = tol;
    qs::experiments::PenetrationParams p;
    p.force_over_cohesion = force;
    p.max_time = max_time;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = qs::bench::cpu_seconds();
    const qs::experiments::PenetrationResult r = qs::experiments::run_penetration(w, p);
    const double cpu = qs::bench::cpu_seconds() - c0;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char velocity[64] = "-";
    if (r.has_plateau)
      std::snprintf(velocity, sizeof velocity, "%.3f+-%.3f", r.average_velocity,
                    r.average_velocity_error);
    std::printf("%-14s %8ld %8.2f %9.2f %9.2f %9.1f %9.2f %6ld %8.4f %13s %6ld %s\n",
                v.name.c_str(), r.steps, r.time, wall, cpu, static_cast<double>(r.steps) / wall,
                r.mean_sweeps, r.steps_capped, r.depth_weight_fraction, velocity, r.bonds_broken,
                qs::experiments::to_string(r.stop));
    std::fflush(stdout);
  }
  return 0;
}
