// Side-by-side solver comparison on one settled pile, in one process: settles the settle2d scene
// for --settle time units with the reference settings, then, several times in turn, copies the
// world and runs --steps steps with each variant. Prints per variant the median and range of the
// solve time per step, the sweeps per step, the contact row updates per second and the floor force
// over the weight at the end, the ratio of each median to the first variant's, and the processor
// time per step of the whole process (all threads, whole step) with its ratio.
//
// usage: qs_kernel_ab FILE [--settle 15] [--steps 50] [--reps 5] [--dt 0.01] [--tol 1e-4]
//                          [--settle-tol eps] VARIANT...
// VARIANT is kernel[:omega[:threads[:anderson depth[:sweeps per mixing]]]], e.g. reference fast:1.3
// colored:1:2 colored:1:1:5
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "qs/world.h"

namespace {

struct Variant {
  std::string name;
  qs::SolverKernel kernel = qs::SolverKernel::fast;
  double omega = 1.0;
  int threads = 1;
  int anderson = 0;
  int every = 1;
  std::vector<double> seconds_per_step, sweeps_per_step, updates_per_second, floor, cpu_per_step;
};

Variant parse_variant(const std::string& text) {
  Variant v;
  v.name = text;
  const std::vector<std::string> f = qs::bench::split_fields(text);
  const std::string& kernel = f[0];
  if (f.size() > 1) v.omega = std::atof(f[1].c_str());
  if (f.size() > 2) v.threads = std::atoi(f[2].c_str());
  if (f.size() > 3) v.anderson = std::atoi(f[3].c_str());
  if (f.size() > 4) v.every = std::atoi(f[4].c_str());
  v.kernel = qs::bench::kernel_or_exit(kernel, "qs_kernel_ab");
  return v;
}

}  // namespace

using qs::bench::cpu_seconds;
using qs::bench::median;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: qs_kernel_ab FILE [--settle t] [--steps n] VARIANT...\n");
    return 2;
  }
  double settle = 15.0, dt = 0.01, tol = 1e-4, settle_tol = 0.0;
  int steps = 50, reps = 5;
  std::vector<Variant> variants;
  for (int i = 2; i < argc; ++i) {
    const std::string key = argv[i];
    if (key.rfind("--", 0) == 0 && i + 1 < argc) {
      const char* v = argv[++i];
      if (key == "--settle")
        settle = std::atof(v);
      else if (key == "--steps")
        steps = std::atoi(v);
      else if (key == "--reps")
        reps = std::atoi(v);
      else if (key == "--dt")
        dt = std::atof(v);
      else if (key == "--tol")
        tol = std::atof(v);
      else if (key == "--settle-tol")
        settle_tol = std::atof(v);
      else {
        std::fprintf(stderr, "qs_kernel_ab: unknown option %s\n", key.c_str());
        return 2;
      }
    } else {
      variants.push_back(parse_variant(key));
    }
  }
  qs::WorldDef def;
  def.material.friction = 0.3;
  def.solver.dt = dt;
  def.solver.tolerance = settle_tol > 0.0 ? settle_tol : tol;
  def.solver.min_sweeps = 1;
  def.solver.kernel = qs::SolverKernel::reference;  // settling; each variant sets its own
  qs::World base(def);
  base.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  base.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {1.0, 0.0}, {}});
  base.add_wall({qs::WallShape::half_plane, {40.0, 0.0}, {-1.0, 0.0}, {}});
  for (const qs::DiscDef& d : qs::bench::read_discs_or_exit(argv[1], "qs_kernel_ab"))
    base.add_disc(d);
  double weight = 0.0;
  for (double m : base.model().mass)
    weight += m;
  const long settle_steps = std::lround(settle / dt);
  for (long s = 0; s < settle_steps; ++s)
    base.step();
  std::printf("discs %zu settled_for %g rows %d\n", base.model().disc_count(), settle,
              base.last_stats().candidates);
  for (int r = 0; r < reps; ++r) {
    for (Variant& v : variants) {
      qs::World w = base;
      w.mutable_def().solver.tolerance = tol;
      w.mutable_def().solver.kernel = v.kernel;
      w.mutable_def().solver.relaxation = v.omega;
      w.mutable_def().solver.threads = v.threads;
      w.mutable_def().solver.anderson = v.anderson;
      w.mutable_def().solver.anderson_every = v.every;
      double solve = 0.0, sweeps = 0.0, updates = 0.0;
      const double c0 = cpu_seconds();
      for (int s = 0; s < steps; ++s) {
        w.step();
        solve += w.last_stats().seconds_solve;
        sweeps += w.last_stats().sweeps;
        updates += static_cast<double>(w.last_stats().sweeps) * w.last_stats().candidates;
      }
      v.cpu_per_step.push_back((cpu_seconds() - c0) / steps);
      v.seconds_per_step.push_back(solve / steps);
      v.sweeps_per_step.push_back(sweeps / steps);
      v.updates_per_second.push_back(updates / solve);
      v.floor.push_back(-w.wall_loads()[0].force.y / weight);
    }
  }
  const double base_median = median(variants.front().seconds_per_step);
  const double base_cpu = median(variants.front().cpu_per_step);
  std::printf("%-20s %12s %10s %10s %10s %12s %10s %9s %12s %9s\n", "variant", "solve_s/step",
              "min", "max", "sweeps", "updates/s", "floor/W", "ratio", "cpu_s/step", "cpu_ratio");
  for (const Variant& v : variants) {
    const double m = median(v.seconds_per_step);
    std::printf("%-20s %12.5g %10.5g %10.5g %10.2f %12.4g %10.5f %9.3f %12.5g %9.3f\n",
                v.name.c_str(), m,
                *std::min_element(v.seconds_per_step.begin(), v.seconds_per_step.end()),
                *std::max_element(v.seconds_per_step.begin(), v.seconds_per_step.end()),
                median(v.sweeps_per_step), median(v.updates_per_second), median(v.floor),
                m / base_median, median(v.cpu_per_step), median(v.cpu_per_step) / base_cpu);
  }
  return 0;
}
