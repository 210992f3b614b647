// Does a solver variant keep a barely-stable sample standing? Prepares one sample with the
// default solver (prep::prepare_sample: barely-stable F_c to a 1 % bracket), then holds it at
// that F_c for --time with each variant in turn, from the same sample, as the test of
// tests/experiments/stability_test.cpp does (stable: no bond breaks and no grain moves more
// than 0.05 <d>).
//
// usage: qs_hold_ab [--grains 250] [--width 16] [--seed 3] [--time 100] VARIANT...
//   VARIANT: kernel[:anderson depth[:tolerance]], e.g. fast colored colored:3 colored:3:1e-6
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_util.h"
#include "qs/experiments/prepare.h"

int main(int argc, char** argv) {
  qs::prep::PrepareParams p;
  p.deposition.grains = 250;
  p.deposition.width = 16.0;
  p.deposition.seed = 3;
  double hold_time = 100.0;
  std::vector<std::string> variants;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if ((key == "--grains" || key == "--width" || key == "--seed" || key == "--time") &&
        i + 1 < argc) {
      const double v = std::atof(argv[++i]);
      if (key == "--grains") p.deposition.grains = static_cast<int>(v);
      if (key == "--width") p.deposition.width = v;
      if (key == "--seed") p.deposition.seed = static_cast<std::uint64_t>(v);
      if (key == "--time") hold_time = v;
      continue;
    }
    variants.push_back(key);
  }
  if (variants.empty()) {
    std::fprintf(stderr,
                 "usage: qs_hold_ab [--grains N] [--width W] [--seed S] [--time T] "
                 "kernel[:anderson[:tolerance]]...\n");
    return 2;
  }
  qs::prep::PrepareReport report;
  const qs::World sample = qs::prep::prepare_sample(p, report);
  std::printf("sample: %d grains, width %g, seed %llu: F_c %.6g (Bo %.0f), nu %.4f\n",
              p.deposition.grains, p.deposition.width,
              static_cast<unsigned long long>(p.deposition.seed), report.cohesion_force,
              report.bond_number, report.final.bulk);
  std::printf("%-22s %7s %10s %7s %8s %9s %8s\n", "variant", "stable", "max_disp", "broken",
              "sweeps", "capped", "time");
  for (const std::string& text : variants) {
    const std::vector<std::string> f = qs::bench::split_fields(text);
    qs::World w = sample;
    qs::SolverSettings& s = w.mutable_def().solver;
    s.kernel = qs::bench::kernel_or_exit(f[0], "qs_hold_ab");
    if (f.size() > 1) s.anderson = std::atoi(f[1].c_str());
    if (f.size() > 2) s.tolerance = std::atof(f[2].c_str());
    const qs::prep::TrialRecord r =
        qs::prep::test_stability(w, report.cohesion_force, hold_time, 0.05);
    std::printf("%-22s %7s %10.3g %7ld %8.2f %9ld %8.1f\n", text.c_str(), r.stable ? "yes" : "no",
                r.max_displacement, r.bonds_broken, r.mean_sweeps, r.steps_capped, r.time);
    std::fflush(stdout);
  }
  return 0;
}
