// settle2d reference scene (../shared/bench/README.md): N discs read from an `x y r` file, box
// walls at y = 0, x = 0, x = 40, density 1, gravity 1, mu = 0.3, no cohesion, settle for T.
//
// usage: qs_settle2d FILE [--T 30] [--dt 0.01] [--tol 1e-4] [--min-sweeps 1]
//                         [--max-sweeps 10000] [--seed 1]
//                         [--kernel auto|reference|fast|colored|domains]
//                         [--omega 1] [--vtol 0] [--anderson 0]
//                         [--anderson-every 1] [--domains 2] [--threads 1] [--out DIR]
// Prints one `key value` line per metric (time per step, sweeps per step, contact updates per
// second, max overlap over the mean radius, floor force over the weight, kinetic energy).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench_util.h"
#include "qs/world.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: qs_settle2d FILE [--T t] [--dt dt] [--tol eps] ...\n");
    return 2;
  }
  double total_time = 30.0, dt = 0.01, tol = 1e-4;
  long min_sweeps = 1, max_sweeps = 10000, seed = 1, threads = 1, anderson = 0, every = 1,
       domains = 2;
  double omega = 1.0, vtol = 0.0;
  std::string kernel = "auto";  // the library's default
  std::string out_dir;  // --out DIR: final.txt (x y r vx vy w) and ke.txt (t KE), as the peers
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* v = argv[i + 1];
    if (key == "--T")
      total_time = std::atof(v);
    else if (key == "--dt")
      dt = std::atof(v);
    else if (key == "--tol")
      tol = std::atof(v);
    else if (key == "--min-sweeps")
      min_sweeps = std::atol(v);
    else if (key == "--max-sweeps")
      max_sweeps = std::atol(v);
    else if (key == "--seed")
      seed = std::atol(v);
    else if (key == "--kernel")
      kernel = v;
    else if (key == "--out")
      out_dir = v;
    else if (key == "--omega")
      omega = std::atof(v);
    else if (key == "--anderson")
      anderson = std::atol(v);
    else if (key == "--domains")
      domains = std::atol(v);
    else if (key == "--anderson-every")
      every = std::atol(v);
    else if (key == "--vtol")
      vtol = std::atof(v);
    else if (key == "--threads")
      threads = std::atol(v);
    else {
      std::fprintf(stderr, "qs_settle2d: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  qs::WorldDef def;
  def.gravity = {0.0, -1.0};
  def.material.friction = 0.3;
  def.solver.dt = dt;
  def.solver.tolerance = tol;
  def.solver.min_sweeps = static_cast<int>(min_sweeps);
  def.solver.max_sweeps = static_cast<int>(max_sweeps);
  def.solver.seed = static_cast<std::uint64_t>(seed);
  def.solver.relaxation = omega;
  def.solver.velocity_tolerance = vtol;
  def.solver.anderson = static_cast<int>(anderson);
  def.solver.anderson_every = static_cast<int>(every);
  def.solver.domains = static_cast<int>(domains);
  def.solver.threads = static_cast<int>(threads);
  def.solver.kernel = qs::bench::kernel_or_exit(kernel, "qs_settle2d");
  qs::World world(def);
  world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  world.add_wall({qs::WallShape::half_plane, {0.0, 0.0}, {1.0, 0.0}, {}});
  world.add_wall({qs::WallShape::half_plane, {40.0, 0.0}, {-1.0, 0.0}, {}});

  double radius_sum = 0.0;
  for (const qs::DiscDef& d : qs::bench::read_discs_or_exit(argv[1], "qs_settle2d")) {
    radius_sum += d.radius;
    world.add_disc(d);
  }
  const std::size_t n = world.model().disc_count();
  double weight = 0.0;
  for (double m : world.model().mass)
    weight += m;

  const long steps = std::lround(total_time / dt);
  double sweeps = 0.0, updates = 0.0, solve_seconds = 0.0, peak_energy = 0.0;
  double late_solve_seconds = 0.0, late_updates = 0.0;
  // The stages of World::step other than the solve, in the order they run, and their wall time
  // summed over the run.
  constexpr std::pair<const char*, double qs::StepStats::*> other_stages[] = {
      {"broad_phase", &qs::StepStats::seconds_broad_phase},
      {"contacts", &qs::StepStats::seconds_contacts},
      {"free_velocity", &qs::StepStats::seconds_free_velocity},
      {"work", &qs::StepStats::seconds_work},
      {"bonds", &qs::StepStats::seconds_bonds},
      {"integrate", &qs::StepStats::seconds_integrate},
      {"check", &qs::StepStats::seconds_check}};
  double stage_seconds[std::size(other_stages)] = {};
  std::vector<std::pair<double, double>> ke_series;
  long capped = 0;
  std::vector<std::pair<long, double>> capped_at;  // (step, final residual) of capped steps
  const auto start = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) {
    world.step();
    const qs::StepStats& st = world.last_stats();
    sweeps += st.sweeps;
    updates += static_cast<double>(st.sweeps) * st.candidates;
    capped += st.hit_cap ? 1 : 0;
    if (st.hit_cap) capped_at.emplace_back(s, st.residual);
    solve_seconds += st.seconds_solve;
    for (std::size_t k = 0; k < std::size(other_stages); ++k)
      stage_seconds[k] += st.*other_stages[k].second;
    if (2 * s >= steps) {  // the second half: the settled pile
      late_solve_seconds += st.seconds_solve;
      late_updates += static_cast<double>(st.sweeps) * st.candidates;
    }
    peak_energy = std::max(peak_energy, st.kinetic_energy);
    if (!out_dir.empty() && (s + 1) % std::max(1L, std::lround(0.5 / dt)) == 0)
      ke_series.emplace_back(world.state().time, st.kinetic_energy);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double r_mean = radius_sum / static_cast<double>(n);
  const auto loads = world.wall_loads();
  std::printf("discs %zu\nsteps %ld\ndt %g\ntolerance %g\nkernel %s\nomega %g\nthreads %ld\n", n,
              steps, dt, tol, kernel.c_str(), omega, threads);
  std::printf("loop_seconds %.4f\nseconds_per_step %.6g\nsweeps_per_step %.2f\n", wall,
              wall / static_cast<double>(steps), sweeps / static_cast<double>(steps));
  std::printf("steps_capped %ld\ncontact_updates_per_second %.4g\n", capped, updates / wall);
  for (const auto& [step, residual] : capped_at)  // one line a capped step: index, time, residual
    std::printf("capped_step %ld %.4g %.4g\n", step, static_cast<double>(step + 1) * dt, residual);
  std::printf("max_overlap_over_mean_radius %.5f\n",
              qs::max_overlap(world.model(), world.state()) / r_mean);
  std::printf("floor_force_over_weight %.5f\n", -loads[0].force.y / weight);
  std::printf("kinetic_energy %.4g\n", world.last_stats().kinetic_energy);
  double max_speed = 0.0;
  for (const qs::Vec2& v : world.state().velocity)
    max_speed = std::max(max_speed, qs::length(v));
  std::printf("max_speed %.4g\n", max_speed);
  // The peers' criterion (../shared/bench/README.md): KE < 1e-6 peak KE and max speed < 0.02.
  std::printf("settled %d\n",
              world.last_stats().kinetic_energy < 1e-6 * peak_energy && max_speed < 0.02 ? 1 : 0);
  std::printf("solve_seconds %.4f\n", solve_seconds);
  std::printf("stage_seconds");
  for (std::size_t k = 0; k < std::size(other_stages); ++k)
    std::printf(" %s %.4f", other_stages[k].first, stage_seconds[k]);
  std::printf("\n");
  // Solver throughput over the second half of the run (contact row visits per second).
  std::printf("late_updates_per_solve_second %.4g\n", late_updates / late_solve_seconds);
  if (!out_dir.empty()) {
    std::ofstream ke(out_dir + "/ke.txt");
    for (const auto& [t, e] : ke_series)
      ke << t << ' ' << e << '\n';
    std::ofstream fin(out_dir + "/final.txt");
    fin.precision(12);
    const qs::State& state = world.state();
    for (std::size_t i = 0; i < n; ++i) {
      fin << state.position[i].x << ' ' << state.position[i].y << ' ' << world.model().radius[i]
          << ' ' << state.velocity[i].x << ' ' << state.velocity[i].y << ' '
          << state.angular_velocity[i] << '\n';
    }
  }
  return 0;
}
