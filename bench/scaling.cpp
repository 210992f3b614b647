// Cost per step against N (bench/README.md): a square pile of N equal discs (r = 0.5) on a
// square lattice of spacing 1 (every neighbour touching, so every row is a real contact from the
// first step), in a box as wide as the pile, under gravity 1, mu = 0.3, dt = 0.01. Each step runs
// a fixed number of sweeps (min = max = --sweeps), so the time per step measures the cost of the
// sweeps themselves: O(N) per sweep is the claim. Prints one line per N: rows, seconds per step
// (median of --steps steps) for the solve and for the whole step, nanoseconds per row visit, and
// the same from the process's processor time (whole step; includes the broad phase).
//
// usage: qs_scaling [--sizes 1000,4000,16000,64000,100000] [--steps 5] [--sweeps 50]
//                   [--kernel auto|reference|fast|colored|domains] [--threads 1]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "qs/world.h"

using qs::bench::cpu_seconds;
using qs::bench::median;

int main(int argc, char** argv) {
  std::string sizes = "1000,4000,16000,64000,100000", kernel = "colored";
  int steps = 5, sweeps = 50, threads = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string v = argv[i + 1];
    if (key == "--sizes")
      sizes = v;
    else if (key == "--steps")
      steps = std::atoi(v.c_str());
    else if (key == "--sweeps")
      sweeps = std::atoi(v.c_str());
    else if (key == "--kernel")
      kernel = v;
    else if (key == "--threads")
      threads = std::atoi(v.c_str());
    else {
      std::fprintf(stderr, "qs_scaling: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::printf("# kernel %s threads %d sweeps/step %d\n", kernel.c_str(), threads, sweeps);
  std::printf("%8s %8s %14s %14s %14s\n", "N", "rows", "solve_s/step", "step_s/step",
              "ns/row_visit");
  std::stringstream list(sizes);
  std::string item;
  while (std::getline(list, item, ',')) {
    const int n = std::atoi(item.c_str());
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    qs::WorldDef def;
    def.material.friction = 0.3;
    def.solver.dt = 0.01;
    def.solver.min_sweeps = sweeps;
    def.solver.max_sweeps = sweeps;
    def.solver.threads = threads;
    def.solver.kernel = qs::bench::kernel_or_exit(kernel, "qs_scaling");
    qs::World world(def);
    world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
    world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {1.0, 0.0}, {}});
    world.add_wall({qs::WallShape::half_plane, {1.0 * side, 0.0}, {-1.0, 0.0}, {}});
    for (int i = 0; i < n; ++i) {
      qs::DiscDef d;
      d.radius = 0.5;
      d.position = {0.5 + (i % side), 0.5 + (i / side)};
      world.add_disc(d);
    }
    std::vector<double> solve, total, cpu;
    int rows = 0;
    for (int s = 0; s < steps; ++s) {
      const double c0 = cpu_seconds();
      world.step();
      cpu.push_back(cpu_seconds() - c0);
      const qs::StepStats& st = world.last_stats();
      solve.push_back(st.seconds_solve);
      total.push_back(st.seconds_step());
      rows = st.candidates;
    }
    const double m = median(solve);
    const double c = median(cpu);
    const double visits = static_cast<double>(rows) * sweeps;
    std::printf("%8d %8d %14.6g %14.6g %14.4g %14.6g %14.4g\n", n, rows, m, median(total),
                1e9 * m / visits, c, 1e9 * c / visits);
    std::fflush(stdout);
  }
  return 0;
}
