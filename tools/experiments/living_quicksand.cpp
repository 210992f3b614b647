// Driver for the long living-quicksand runs of docs/experiments.md (too long for the tests):
// prepares one sample with prep::prepare_sample, then runs one task and prints Markdown rows;
// time series and profiles go to CSV files under out=DIR (the project's CSV rule, src/text/csv.h:
// numbers in the shortest form that reads back to the same double).
//
// usage: qs_living_quicksand TASK [key=value ...]
//   TASK: penetrate  (forces=F1,F2,...; drag=1 adds the same runs with Stokes drag, 2: only)
//         pullout    (force=F: penetrate at F, then pull out with restored cohesion)
//         shear      (depths=f1,f2,...: shear profile of the intact and the collapsed sample)
//   keys: grains=600 width=24 seed=1 radius=5 (R_I / <r>) out=runs/living step=0.2
//         max_time=300 rest_time=10 drag_radius=50e-6 (m) removal=none|all
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "qs/experiments/penetration.h"
#include "qs/experiments/prepare.h"
#include "qs/experiments/shear.h"
#include "text/csv.h"
#include "text/files.h"

namespace {

using namespace qs;
using namespace qs::experiments;

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    out.push_back(std::atof(item.c_str()));
  return out;
}

struct Options {
  std::map<std::string, std::string> kv = {{"grains", "600"},
                                           {"width", "24"},
                                           {"seed", "1"},
                                           {"radius", "5"},
                                           {"out", "runs/living"},
                                           {"step", "0.2"},
                                           {"max_time", "300"},
                                           {"rest_time", "10"},
                                           {"drag_radius", "50e-6"},
                                           {"forces", "0.03,0.1,0.3,1,3"},
                                           {"drag", "0"},
                                           {"force", "0.3"},
                                           {"depths", "0.2,0.4,0.6,0.8"},
                                           {"removal", "none"}};
  double num(const std::string& k) const { return std::atof(kv.at(k).c_str()); }
  const std::string& str(const std::string& k) const { return kv.at(k); }
};

World make_sample(const Options& o, prep::PrepareReport& report) {
  prep::PrepareParams p;
  p.deposition.grains = static_cast<int>(o.num("grains"));
  p.deposition.width = o.num("width");
  p.deposition.seed = static_cast<std::uint64_t>(o.num("seed"));
  p.removal = o.str("removal") == "all" ? prep::Removal::all : prep::Removal::none;
  World w = prep::prepare_sample(p, report);
  std::printf(
      "sample: grains %d width %g seed %s: nu_bulk %.4f nu_whole %.4f F_c %.4g Bo %.0f "
      "bonds %d prepared in %.0f s\n",
      static_cast<int>(w.model().disc_count()), p.deposition.width, o.str("seed").c_str(),
      report.final.bulk, report.final.whole, report.cohesion_force, report.bond_number,
      static_cast<int>(count_bonds(w.state())), report.seconds_total);
  std::fflush(stdout);
  return w;
}

PenetrationParams penetration_params(const Options& o, double force) {
  PenetrationParams p;
  p.force_over_cohesion = force;
  p.intruder.radius_factor = o.num("radius");
  p.time_step.step_fraction = o.num("step");
  p.max_time = o.num("max_time");
  p.rest_time = o.num("rest_time");
  return p;
}

void write_series(const std::string& path, const PenetrationResult& r) {
  text::write_file_atomic(path, series_csv(r));
  std::string sites = text::csv_header({"x", "y"});
  for (const Vec2& s : r.broken_bond_sites)
    sites += text::CsvRow().number(s.x).number(s.y).line();
  text::write_file_atomic(path + ".bonds.csv", sites);
}

void print_penetration_header() {
  std::printf(
      "| F_d/F_c | drag | w/w_T | depth | plateau | v_avg | error | floor | stop | bonds "
      "broken | channel fraction | time | steps | sweeps | s |\n|---|---|---|---|---|---|"
      "---|---|---|---|---|---|---|---|---|\n");
}

// Fraction of the broken bonds within 2 R_I + <d> of the intruder's path (x_start).
double channel_fraction(const World& w, const PenetrationResult& r) {
  if (r.broken_bond_sites.empty()) return 0.0;
  const double width = w.model().def.x_max - w.model().def.x_min;
  const double half = 2.0 * r.intruder_radius + 2.0 * grain_stats(w, r.intruder).mean_radius;
  int in = 0;
  for (const Vec2& s : r.broken_bond_sites) {
    double dx = s.x - r.x_start;
    dx -= width * std::round(dx / width);
    in += std::abs(dx) <= half ? 1 : 0;
  }
  return static_cast<double>(in) / static_cast<double>(r.broken_bond_sites.size());
}

void print_penetration(const PenetrationResult& r, bool drag) {
  std::printf(
      "| %g | %s | %.4f | %.2f | %s | %.4g | %.2g | %s | %s | %ld / %d | %.2f | %.2f | %ld "
      "| %.0f | %.0f |\n",
      r.force_over_cohesion, drag ? "Stokes" : "off", r.depth_weight_fraction, r.depth,
      r.has_plateau ? "yes" : "no", r.average_velocity, r.average_velocity_error,
      r.reached_floor ? "yes" : "no", to_string(r.stop), r.bonds_broken, r.bonds_initial,
      channel_fraction(r.world, r), r.time, r.steps, r.mean_sweeps, r.seconds);
  std::fflush(stdout);
}

int run_penetrate(const Options& o, const World& sample) {
  // drag=0: without drag; 1: without and with; 2: with only.
  std::vector<bool> drags;
  if (o.num("drag") != 2.0) drags.push_back(false);
  if (o.num("drag") != 0.0) drags.push_back(true);
  const double eta = scaled_viscosity(sample, FluidScaling{.grain_radius = o.num("drag_radius")});
  std::printf("Stokes drag: field terminal velocity %.3f sqrt(g r), eta_sim = %.4g\n",
              field_terminal_velocity(FluidScaling{.grain_radius = o.num("drag_radius")}), eta);
  print_penetration_header();
  for (bool drag : drags) {
    for (double f : parse_list(o.str("forces"))) {
      PenetrationParams p = penetration_params(o, f);
      p.fluid_viscosity = drag ? eta : 0.0;
      const PenetrationResult r = run_penetration(sample, p);
      print_penetration(r, drag);
      char name[128];
      std::snprintf(name, sizeof name, "/penetration_F%g%s.csv", f, drag ? "_drag" : "");
      write_series(o.str("out") + name, r);
    }
  }
  return 0;
}

int run_pull(const Options& o, const World& sample) {
  const PenetrationResult pen = run_penetration(sample, penetration_params(o, o.num("force")));
  print_penetration_header();
  print_penetration(pen, false);
  PulloutParams pp;
  pp.time_step.step_fraction = o.num("step");
  const PulloutResult r = run_pullout(pen, pp);
  std::printf(
      "\npull-out: escaped %s, F_pull/F_d %.3f, F_pull/W_I %.1f, F_pull/F_c %.3f, bonds "
      "restored %d, broken %ld, relax displacement %.3g, time %.1f, steps %ld, %.0f s\n",
      r.escaped ? "yes" : "no", r.pull_force_over_drive, r.pull_force_over_weight,
      r.pull_force_over_cohesion, r.bonds_restored, r.bonds_broken, r.relax_displacement, r.time,
      r.steps, r.seconds);
  text::write_file_atomic(o.str("out") + "/pullout.csv", series_csv(r));
  return 0;
}

int run_shear(const Options& o, const World& sample) {
  ShearParams sp;
  sp.depth_fractions = parse_list(o.str("depths"));
  const auto t = std::chrono::steady_clock::now();
  const ShearProfile intact = measure_shear_profile(sample, sp);
  World collapsed = sample;
  const CollapseResult c = collapse_sample(collapsed);
  const ShearProfile after = measure_shear_profile(collapsed, sp);
  std::printf("collapse: bonds cleared %d, surface %.2f -> %.2f, relaxed %.1f, settled %s\n",
              c.bonds_cleared, c.surface_before, c.surface_after, c.time, c.settled ? "yes" : "no");
  std::string csv = shear_csv_header();
  std::printf(
      "| sample | depth | depth/H | sigma_v | tau | tau/sigma_v | bonds across | failed | "
      "time | s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto* prof : {&intact, &after}) {
    const char* name = prof == &intact ? "intact" : "collapsed";
    for (const ShearPoint& p : prof->points) {
      std::printf("| %s | %.2f | %.2f | %.4g | %.4g | %.3f | %d | %s | %.1f | %.0f |\n", name,
                  p.depth, p.depth_fraction, p.normal_stress, p.shear_strength,
                  p.normal_stress > 0 ? p.shear_strength / p.normal_stress : 0.0, p.bonds_across,
                  p.failed ? "yes" : "no", p.time, p.seconds);
      csv += shear_csv_row(name, p);
    }
  }
  text::write_file_atomic(o.str("out") + "/shear_profiles.csv", csv);
  std::printf("shear total %.0f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: qs_living_quicksand penetrate|pullout|shear [key=value ...]\n");
    return 2;
  }
  Options o;
  const std::string task = argv[1];
  for (int i = 2; i < argc; ++i) {
    const char* eq = std::strchr(argv[i], '=');
    if (eq == nullptr ||
        o.kv.find(std::string(argv[i], static_cast<std::size_t>(eq - argv[i]))) == o.kv.end()) {
      std::fprintf(stderr, "qs_living_quicksand: unknown argument '%s'\n", argv[i]);
      return 2;
    }
    o.kv[std::string(argv[i], static_cast<std::size_t>(eq - argv[i]))] = eq + 1;
  }
  if (task != "penetrate" && task != "pullout" && task != "shear") {
    std::fprintf(stderr, "qs_living_quicksand: unknown task '%s'\n", task.c_str());
    return 2;
  }
  try {
    std::filesystem::create_directories(o.str("out"));
    prep::PrepareReport report;
    const World sample = make_sample(o, report);
    if (task == "penetrate") return run_penetrate(o, sample);
    if (task == "pullout") return run_pull(o, sample);
    return run_shear(o, sample);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qs_living_quicksand: %s\n", e.what());
    return 1;
  }
}
