#include "qs/study/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/checkpoint.h"
#include "io/files.h"
#include "io/image.h"
#include "io/text.h"

namespace qs::study {
namespace fs = std::filesystem;

namespace {

std::string number(double x) {
  return io::format_number(x);
}

std::string force_label(double f) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "F%.4f", f);
  return buffer;
}

void write_world(const fs::path& file, const World& world, const StudySpec& spec) {
  io::Checkpoint c = io::capture_world(world);
  c.scene_file = spec.source_name;
  c.scene_text = spec.source_text;
  c.overrides = spec.overrides;
  io::write_checkpoint(file, c);
}

World read_world(const fs::path& file) {
  return io::restore_world(io::read_checkpoint(file));
}

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct JsonObject {
  std::string text = "{\n";
  bool first = true;
  void key(const char* k) {
    text += first ? "  \"" : ",\n  \"";
    text += k;
    text += "\": ";
    first = false;
  }
  void add(const char* k, double v) {
    key(k);
    text += std::isfinite(v) ? number(v) : "null";
  }
  void add(const char* k, bool v) {
    key(k);
    text += v ? "true" : "false";
  }
  void add(const char* k, const std::string& v) {
    key(k);
    text += "\"" + io::json_escape(v) + "\"";
  }
  std::string done() { return text + "\n}\n"; }
};

std::string sample_summary(std::uint64_t seed, const prep::PrepareReport& r, double nu_min,
                           const std::string& label) {
  JsonObject j;
  j.add("seed", static_cast<double>(seed));
  j.add("density_label", label);
  j.add("particles", static_cast<double>(r.final_particles));
  j.add("removed", static_cast<double>(r.removed));
  j.add("volume_fraction", r.final.bulk);
  j.add("volume_fraction_whole", r.final.whole);
  j.add("volume_fraction_before_removal", r.settled.bulk);
  j.add("volume_fraction_minimal", nu_min);
  j.add("bond_number", r.bond_number);
  j.add("cohesive_force", r.cohesion_force);
  // The maximal sample of a seed is checked as the "max" density, in its own folder.
  if (label != "maximal") j.add("stable_after_removal", r.stable_after_removal);
  j.add("seconds_total", r.seconds_total);
  return j.done();
}

// One seed: the maximal sample, the minimal fraction, and every requested density.
void prepare_seed_task(const StudySpec& spec, std::uint64_t seed, const fs::path& out,
                       const fs::path& folder) {
  prep::PrepareParams p = spec.prepare;
  p.deposition.seed = seed;
  prep::PrepareReport report;
  World maximal = prep::prepare_maximal(p, report);
  report.final_particles = static_cast<int>(maximal.model().disc_count());
  const std::array<double, 4> view = io::automatic_view(maximal);
  io::write_png(folder / "fig1a.png", maximal, io::ImageField::bonds, 900, view);
  World minimal = maximal;
  prep::remove_loose_ends_from(minimal, prep::Removal::all, 0.0,
                               derive_seed(seed, 0x6c6f6f7365ULL));
  const double nu_min = prep::measure_volume_fraction(minimal).bulk;
  io::write_png(folder / "fig1b.png", minimal, io::ImageField::bonds, 900, view);
  write_world(folder / "sample.qsc", maximal, spec);
  io::write_file_atomic(folder / "summary.json", sample_summary(seed, report, nu_min, "maximal"));

  std::string rows;
  for (const DensitySpec& d : spec.densities) {
    const fs::path dir = density_folder(out, seed, d);
    fs::create_directories(dir);
    World sample = maximal;
    prep::PrepareParams pd = p;
    pd.removal = d.removal;
    pd.target_volume_fraction = d.target;
    prep::PrepareReport rd = report;
    rd.removed = 0;
    prep::finish_sample(sample, pd, rd);
    write_world(dir / "sample.qsc", sample, spec);
    io::write_file_atomic(dir / "summary.json", sample_summary(seed, rd, nu_min, d.label));
    rows += std::to_string(seed) + "," + d.label + "," + number(rd.final.bulk) + "," +
            std::to_string(rd.final_particles) + "," + std::to_string(rd.removed) + "," +
            (rd.stable_after_removal ? "1" : "0") + "\n";
  }
  io::write_file_atomic(folder / "densities.row", rows);
  io::write_file_atomic(folder / "sample.row",
                        std::to_string(seed) + "," + number(report.settled.bulk) + "," +
                            number(nu_min) + "," + number(report.bond_number) + "\n");
}

std::string run_summary(const experiments::PenetrationResult& r, const DensitySpec& d,
                        std::uint64_t seed, double x) {
  JsonObject j;
  j.add("density_label", d.label);
  j.add("sample_seed", static_cast<double>(seed));
  j.add("intruder_x", x);
  j.add("force_over_cohesion", r.force_over_cohesion);
  j.add("depth_weight_fraction", r.depth_weight_fraction);
  j.add("average_velocity", r.has_plateau ? r.average_velocity : NAN);
  j.add("average_velocity_error", r.has_plateau ? r.average_velocity_error : NAN);
  j.add("has_plateau", r.has_plateau);
  j.add("reached_floor", r.reached_floor);
  j.add("stop", std::string(experiments::to_string(r.stop)));
  j.add("bonds_broken", static_cast<double>(r.bonds_broken));
  j.add("bonds_initial", static_cast<double>(r.bonds_initial));
  j.add("volume_fraction", r.volume_fraction);
  j.add("drive_force", r.drive_force);
  j.add("cohesion_force", r.cohesion_force);
  j.add("intruder_weight", r.intruder_weight);
  j.add("depth", r.depth);
  j.add("time", r.time);
  j.add("steps", static_cast<double>(r.steps));
  j.add("mean_sweeps", r.mean_sweeps);
  j.add("seconds", r.seconds);
  return j.done();
}

void penetration_task(const StudySpec& spec, const fs::path& out, const DensitySpec& d,
                      std::uint64_t seed, std::size_t xi, std::size_t fi, const fs::path& folder) {
  World sample = read_world(density_folder(out, seed, d) / "sample.qsc");
  // Each run its own sweep-order stream, derived from (seed, density, position, force).
  std::uint64_t label_hash = 0;
  for (char c : d.label)
    label_hash = mix64(label_hash ^ static_cast<unsigned char>(c));
  sample.mutable_state().rng =
      Rng(derive_seed(derive_seed(seed, label_hash, xi), 0x70656e65ULL, fi));  // "pene"
  experiments::PenetrationParams pp = spec.penetration;
  pp.force_over_cohesion = spec.forces[fi];
  pp.intruder.x_fraction = spec.intruder_x[xi];
  const experiments::PenetrationResult r = experiments::run_penetration(sample, pp);

  std::string series = "time,y,vy,depth_weight_fraction,bonds_broken,dt,sweeps\n";
  for (const experiments::PenetrationSample& s : r.series) {
    series += number(s.time) + "," + number(s.y) + "," + number(s.vy) + "," +
              number(s.depth_weight_fraction) + "," + std::to_string(s.bonds_broken) + "," +
              number(s.dt) + "," + std::to_string(s.sweeps) + "\n";
  }
  io::write_file_atomic(folder / "series.csv", series);
  io::write_png(folder / "final.png", r.world, io::ImageField::bonds, 700,
                io::automatic_view(r.world));
  io::write_file_atomic(folder / "summary.json", run_summary(r, d, seed, spec.intruder_x[xi]));
  const std::string target = d.removal == prep::Removal::to_target ? number(d.target) : "";
  io::write_file_atomic(folder / "run.row",
                        d.label + "," + target + "," + number(r.volume_fraction) + "," +
                            std::to_string(seed) + "," + number(spec.intruder_x[xi]) + "," +
                            number(r.force_over_cohesion) + "," + number(r.depth_weight_fraction) +
                            "," + (r.has_plateau ? number(r.average_velocity) : std::string()) +
                            "," + (r.has_plateau ? "1" : "0") + "," +
                            (r.reached_floor ? "1" : "0") + "," + std::to_string(r.bonds_broken) +
                            "," + fs::relative(folder, out).string() + "\n");
}

}  // namespace

fs::path sample_folder(const fs::path& out, std::uint64_t seed) {
  return out / "samples" / ("seed_" + std::to_string(seed));
}

fs::path density_folder(const fs::path& out, std::uint64_t seed, const DensitySpec& density) {
  return out / "samples" / ("seed_" + std::to_string(seed) + "_" + density.label);
}

fs::path run_folder(const fs::path& out, const DensitySpec& density, std::uint64_t seed,
                    std::size_t x_index, double force) {
  return out / "runs" / density.label /
         ("seed_" + std::to_string(seed) + "_x" + std::to_string(x_index)) / force_label(force);
}

StudyOutcome run_study(const StudySpec& spec, const fs::path& out, const StudyOptions& options) {
  StudyOutcome outcome;
  const Ranks* ranks = options.ranks;
  SweepOptions sweep;
  sweep.jobs = options.jobs;
  sweep.rank = ranks ? ranks->rank() : 0;
  sweep.ranks = ranks ? ranks->size() : 1;
  sweep.kill_after_tasks = options.kill_after_tasks;
  const std::uint64_t first = spec.prepare.deposition.seed;

  std::vector<Task> samples;
  for (int k = 0; k < spec.seeds; ++k) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
    samples.push_back({"seed_" + std::to_string(seed), sample_folder(out, seed),
                       [&spec, seed, &out](const fs::path& folder) {
                         prepare_seed_task(spec, seed, out, folder);
                       }});
  }
  if (options.progress) {
    sweep.progress = [&](const SweepProgress& p) { options.progress("samples", p); };
  }
  SweepOutcome s = run_tasks(samples, sweep);
  if (sweep.kill_after_tasks >= 0)
    sweep.kill_after_tasks = std::max(0, sweep.kill_after_tasks - s.ran);
  outcome.failures = s.failures;
  outcome.samples = static_cast<int>(samples.size());
  // A failed sample cannot feed its runs: stop every rank.
  if (ranks) {
    ranks->barrier();
    if (ranks->any(!outcome.failures.empty())) return outcome;
  } else if (!outcome.failures.empty()) {
    return outcome;
  }

  std::vector<Task> runs;
  for (const DensitySpec& d : spec.densities) {
    for (int k = 0; k < spec.seeds; ++k) {
      const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
      for (std::size_t xi = 0; xi < spec.intruder_x.size(); ++xi) {
        for (std::size_t fi = 0; fi < spec.forces.size(); ++fi) {
          const fs::path folder = run_folder(out, d, seed, xi, spec.forces[fi]);
          runs.push_back({fs::relative(folder, out).string(), folder,
                          [&spec, &out, &d, seed, xi, fi](const fs::path& f) {
                            penetration_task(spec, out, d, seed, xi, fi, f);
                          }});
        }
      }
    }
  }
  if (options.progress) {
    sweep.progress = [&](const SweepProgress& p) { options.progress("runs", p); };
  }
  const SweepOutcome r = run_tasks(runs, sweep);
  outcome.runs = static_cast<int>(runs.size());
  outcome.runs_found_complete = r.found_complete;
  outcome.failures.insert(outcome.failures.end(), r.failures.begin(), r.failures.end());
  if (ranks) ranks->barrier();
  if (sweep.rank != 0) return outcome;

  // Gather in grid order. Only complete tasks count: a failed run is missing, not half-counted.
  std::string runs_csv =
      "density_label,target_volume_fraction,volume_fraction,sample_seed,intruder_x,"
      "force_over_cohesion,depth_weight_fraction,average_velocity,has_plateau,reached_floor,"
      "bonds_broken,run_dir\n";
  for (const Task& t : runs) {
    if (task_complete(t.folder)) runs_csv += read_all(t.folder / "run.row");
  }
  std::string samples_csv = "sample_seed,volume_fraction_max,volume_fraction_min,bond_number\n";
  std::string densities_csv =
      "sample_seed,density_label,volume_fraction,particles,removed,stable\n";
  for (const Task& t : samples) {
    if (!task_complete(t.folder)) continue;
    samples_csv += read_all(t.folder / "sample.row");
    densities_csv += read_all(t.folder / "densities.row");
  }
  io::write_file_atomic(out / "runs.csv", runs_csv);
  io::write_file_atomic(out / "samples.csv", samples_csv);
  io::write_file_atomic(out / "densities.csv", densities_csv);
  return outcome;
}

}  // namespace qs::study
