// Prepares samples for a list of seeds with parameters given as key=value arguments and prints
// one Markdown row per sample: the volume fractions before and after loose-end removal, the
// barely-stable Bond number and the time. Used for docs/preparation.md's parameter table.
//
// usage: qs_prepare_scan [grains=600] [width=24] [bo=3000] [mu_r=0.1] [mu=0.3] [rmin=0.4]
//                        [rmax=0.6] [dc=0.005] [seeds=1] [seed0=1] [tune=1]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "qs/experiments/prepare.h"

int main(int argc, char** argv) {
  std::map<std::string, double> kv = {{"grains", 600}, {"width", 24}, {"bo", 3000},  {"mu_r", 0.1},
                                      {"mu", 0.3},     {"rmin", 0.4}, {"rmax", 0.6}, {"dc", 0.005},
                                      {"seeds", 1},    {"seed0", 1},  {"tune", 1}};
  for (int i = 1; i < argc; ++i) {
    const char* eq = std::strchr(argv[i], static_cast<int>('='));
    if (eq == nullptr ||
        kv.find(std::string(argv[i], static_cast<std::size_t>(eq - argv[i]))) == kv.end()) {
      std::fprintf(stderr, "qs_prepare_scan: expected key=value with a known key, got '%s'\n",
                   argv[i]);
      return 2;
    }
    kv[std::string(argv[i], static_cast<std::size_t>(eq - argv[i]))] = std::atof(eq + 1);
  }
  const int seeds = static_cast<int>(kv["seeds"]);
  for (int k = 0; k < seeds; ++k) {
    qs::prep::PrepareParams p;
    p.deposition.grains = static_cast<int>(kv["grains"]);
    p.deposition.width = kv["width"];
    p.deposition.radius_min = kv["rmin"];
    p.deposition.radius_max = kv["rmax"];
    p.deposition.seed = static_cast<std::uint64_t>(kv["seed0"]) + static_cast<std::uint64_t>(k);
    p.settle_bond_number = kv["bo"];
    p.rolling_friction = kv["mu_r"];
    p.friction = kv["mu"];
    p.cohesion_range = kv["dc"];
    p.tune_cohesion = kv["tune"] != 0.0;
    p.removal = qs::prep::Removal::all;
    qs::prep::PrepareReport r;
    qs::prep::prepare_sample(p, r);
    std::printf(
        "| %d | %g | %g | %g | %g | [%g, %g] | %g | %llu | %.4f | %.4f | %.4f | %.4f | %.0f | %d "
        "| %d | %.0f |\n",
        p.deposition.grains, p.deposition.width, p.settle_bond_number, p.rolling_friction,
        p.friction, p.deposition.radius_min, p.deposition.radius_max, p.cohesion_range,
        static_cast<unsigned long long>(p.deposition.seed), r.deposit.bulk, r.settled.bulk,
        r.settled.whole, r.final.bulk, r.bond_number, r.removed, r.stable_after_removal ? 1 : 0,
        r.seconds_total);
    std::fflush(stdout);
  }
  return 0;
}
