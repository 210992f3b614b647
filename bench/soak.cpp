// Soak: a settled cohesive sample held for a long run (docs/reliability.md, "Soak"). Prepares one
// small sample (deposition, settling with cohesion on every contact at Bond number
// --bond-number, bonds on every closed contact: prep::prepare_sample with that F_c kept, no
// removal), lets it come to rest for --settle more steps with the preparation's solver settings
// (both criteria of eq. 14), then steps it --steps times, and samples every --every steps: the
// largest
// displacement of any disc from where it started, over the mean radius; the kinetic energy; the
// bonds and the bonds broken so far; the resident and the peak resident memory of the process.
// Prints one CSV row per sample, then the verdict on each criterion:
//   drift      every disc within 1e-9 <r> of where it started;
//   energy     the kinetic energy of the last tenth of the run no higher than of the first tenth,
//              or than the round-off floor: the energy of every disc moving at the speed that
//              would carry it 1e-9 <r> over the whole run (below it no disc can drift past the
//              drift criterion, and energies there are round-off, which goes up as well as down);
//   bonds      none broken;
//   memory     the resident memory after the first sample never above it by more than 1 MiB.
// Exit status 0 when every criterion holds, 1 otherwise.
//
// usage: qs_soak [--grains 120] [--width 10] [--seed 3] [--bond-number 50] [--settle 100000]
//                [--steps 1000000] [--every 10000]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "qs/experiments/prepare.h"

namespace {

// VmRSS and VmHWM of this process (KiB), from /proc/self/status.
struct Memory {
  long resident_kib = 0;
  long peak_kib = 0;
};

Memory read_memory() {
  Memory m;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) m.resident_kib = std::atol(line.c_str() + 6);
    if (line.rfind("VmHWM:", 0) == 0) m.peak_kib = std::atol(line.c_str() + 6);
  }
  return m;
}

double max_displacement(const std::vector<qs::Vec2>& from, const std::vector<qs::Vec2>& to) {
  double worst = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i)
    worst = std::max(worst, qs::length(to[i] - from[i]));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  qs::prep::PrepareParams p;
  p.deposition.grains = 120;
  p.deposition.width = 10.0;
  p.deposition.seed = 3;
  p.tune_cohesion = false;  // keep the settling F_c: a firmly cohesive sample
  p.settle_bond_number = 50.0;
  long long steps = 1000000;
  long long settle = 100000;
  long long every = 10000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (key == "--grains") {
      p.deposition.grains = static_cast<int>(v);
    } else if (key == "--width") {
      p.deposition.width = v;
    } else if (key == "--seed") {
      p.deposition.seed = static_cast<std::uint64_t>(v);
    } else if (key == "--bond-number") {
      p.settle_bond_number = v;
    } else if (key == "--settle") {
      settle = static_cast<long long>(v);
    } else if (key == "--steps") {
      steps = static_cast<long long>(v);
    } else if (key == "--every") {
      every = static_cast<long long>(v);
    } else {
      std::fprintf(
          stderr,
          "usage: qs_soak [--grains N] [--width W] [--seed S] [--bond-number B] [--settle N] "
          "[--steps N] [--every N]\n");
      return 2;
    }
  }
  if (every < 1 || steps < every) {
    std::fprintf(stderr, "qs_soak: expected 1 <= --every <= --steps\n");
    return 2;
  }
  qs::prep::PrepareReport report;
  qs::World world = qs::prep::prepare_sample(p, report);
  for (long long s = 0; s < settle; ++s)
    world.step();
  const qs::Model& model = world.model();
  double mean_radius = 0.0;
  for (const double r : model.radius)
    mean_radius += r / static_cast<double>(model.disc_count());
  const std::vector<qs::Vec2> start = world.state().position;
  const std::size_t bonds_start = qs::count_bonds(world.state());
  std::printf(
      "# qs_soak: %zu discs, <r> = %.6g, %zu bonds, F_c = %.6g, dt = %.6g, tolerance "
      "%.3g, %lld steps after %lld steps of settling (KE %.3e)\n",
      model.disc_count(), mean_radius, bonds_start, model.def.material.cohesion_force,
      model.def.solver.dt, model.def.solver.tolerance, steps, settle,
      world.last_stats().kinetic_energy);
  std::printf(
      "step,time,max_displacement_over_r,kinetic_energy,bonds,bonds_broken,"
      "steps_at_sweep_cap,faults,rss_kib,peak_rss_kib,cpu_seconds\n");
  long long broken = 0, capped = 0, faults = 0;
  std::vector<double> energy;
  std::vector<long> resident;
  double worst_drift = 0.0;
  const double cpu_start = qs::bench::cpu_seconds();
  for (long long s = 1; s <= steps; ++s) {
    world.step();
    const qs::StepStats& stats = world.last_stats();
    broken += stats.bonds_broken;
    capped += stats.hit_cap ? 1 : 0;
    faults += stats.fault != qs::StepFault::none ? 1 : 0;
    if (s % every != 0) continue;
    const double drift = max_displacement(start, world.state().position) / mean_radius;
    worst_drift = std::max(worst_drift, drift);
    const Memory m = read_memory();
    energy.push_back(stats.kinetic_energy);
    resident.push_back(m.resident_kib);
    std::printf("%lld,%.6f,%.6e,%.6e,%zu,%lld,%lld,%lld,%ld,%ld,%.1f\n", s, world.state().time,
                drift, stats.kinetic_energy, qs::count_bonds(world.state()), broken, capped, faults,
                m.resident_kib, m.peak_kib, qs::bench::cpu_seconds() - cpu_start);
    std::fflush(stdout);
  }
  const std::size_t tenth = std::max<std::size_t>(1, energy.size() / 10);
  const double first_energy = *std::max_element(energy.begin(), energy.begin() + tenth);
  const double last_energy = *std::max_element(energy.end() - tenth, energy.end());
  const long rss_growth = *std::max_element(resident.begin(), resident.end()) - resident.front();
  const bool drift_ok = worst_drift < 1e-9;
  const double floor_speed =
      1e-9 * mean_radius / (static_cast<double>(steps) * model.def.solver.dt);
  double energy_floor = 0.0;
  for (const double m : model.mass)
    energy_floor += 0.5 * m * floor_speed * floor_speed;
  const bool energy_ok = last_energy <= std::max(first_energy, energy_floor);
  const bool bonds_ok = broken == 0;
  const bool memory_ok = rss_growth <= 1024;
  std::printf("# drift: max displacement %.3e <r> (criterion < 1e-9): %s\n", worst_drift,
              drift_ok ? "holds" : "FAILS");
  std::printf("# energy: max KE first tenth %.3e, last tenth %.3e, round-off floor %.3e: %s\n",
              first_energy, last_energy, energy_floor, energy_ok ? "holds" : "FAILS");
  std::printf("# bonds: %lld broken of %zu: %s\n", broken, bonds_start,
              bonds_ok ? "holds" : "FAILS");
  std::printf("# memory: resident growth %ld KiB after the first sample (criterion <= 1024): %s\n",
              rss_growth, memory_ok ? "holds" : "FAILS");
  std::printf("# steps at the sweep cap: %lld; numerical faults: %lld; %.0f s of processor time\n",
              capped, faults, qs::bench::cpu_seconds() - cpu_start);
  return drift_ok && energy_ok && bonds_ok && memory_ok ? 0 : 1;
}
