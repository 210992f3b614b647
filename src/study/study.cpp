#include "qs/study/study.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "analysis/runs_table.h"
#include "io/checkpoint.h"
#include "io/error.h"
#include "io/image.h"
#include "io/run_files.h"
#include "io/sample_folder.h"
#include "io/viewer.h"
#include "io/vtk.h"
#include "qs/diagnostics.h"
#include "text/csv.h"
#include "text/files.h"
#include "text/json.h"
#include "text/numbers.h"

namespace qs::study {
namespace fs = std::filesystem;

std::string force_label(double f) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "F%.4f", f);
  return buffer;
}

namespace {

void write_world(const fs::path& file, const World& world, const StudySpec& spec) {
  io::Checkpoint c;
  c.scene_file = spec.source_name;
  c.scene_text = spec.source_text;
  c.overrides = spec.overrides;
  io::write_checkpoint(file, c, world.inputs(), world.state());
}

// A density's sample, read back and checked (sample.qsc against its summary.json).
World read_sample(const fs::path& folder) {
  return io::restore_world(io::read_sample_folder(folder).checkpoint);
}

// The rows of a table file the study wrote (run.row, sample.row), read back under `header`.
// Throws (TableError, InputError) naming the file and the line when they do not parse.
std::size_t count_rows(const fs::path& file, const std::string& header, bool runs) {
  const std::string text = header + text::read_file(file);
  return runs ? analysis::parse_runs_csv(text, file.string()).size()
              : analysis::parse_samples_csv(text, file.string()).size();
}

// The densities table: its header, the one both the rows and densities.csv follow.
std::string densities_csv_header() {
  return text::csv_header(
      {"sample_seed", "density_label", "volume_fraction", "particles", "removed", "stable"});
}

// The bulk fraction each (seed, density label) of a densities table reached. Throws InputError
// naming `name` and the line for a row that does not parse.
struct DensityReached {
  std::uint64_t seed = 0;
  std::string label;
  double volume_fraction = 0.0;
};
std::vector<DensityReached> parse_densities(const std::string& text, const std::string& name) {
  std::vector<DensityReached> out;
  for (const text::CsvRecord& row : text::read_csv(text)) {
    if (row.line == 1) continue;  // the header
    const auto seed = row.fields.size() == 6 ? text::parse_double(row.fields[0]) : std::nullopt;
    const auto nu = row.fields.size() == 6 ? text::parse_double(row.fields[2]) : std::nullopt;
    if (!seed || !nu || *seed < 0.0) {
      throw io::InputError(name + " line " + std::to_string(row.line) +
                           ": expected sample_seed, density_label, volume_fraction, particles, "
                           "removed, stable");
    }
    out.push_back({static_cast<std::uint64_t>(*seed), row.fields[1], *nu});
  }
  return out;
}

// What a sample task's densities.row (in `folder`) says its seed reached.
std::vector<DensityReached> read_densities_row(const fs::path& folder) {
  const fs::path rows = folder / "densities.row";
  return parse_densities(densities_csv_header() + text::read_file(rows), rows.string());
}

// The (density label, seed) pairs of `reached` that do not stand for their density of `spec`
// (reaches_density), with the note that says so for each, in the table's order.
struct LeftOut {
  std::vector<std::string> notes;
  std::set<std::pair<std::string, std::uint64_t>> pairs;
};
LeftOut left_out(const StudySpec& spec, const std::vector<DensityReached>& reached) {
  LeftOut out;
  for (const DensityReached& r : reached) {
    for (const DensitySpec& d : spec.densities) {
      if (d.label != r.label || reaches_density(d, r.volume_fraction)) continue;
      out.notes.push_back(density_left_out_note(d, r.seed, r.volume_fraction));
      out.pairs.insert({d.label, r.seed});
    }
  }
  return out;
}

text::Json sample_summary(std::uint64_t seed, const prep::PrepareReport& r, double nu_min,
                          const std::string& label) {
  text::Json j = {{"seed", seed},
                  {"density_label", label},
                  {"particles", r.final_particles},
                  {"removed", r.removed},
                  {"volume_fraction", r.final.bulk},
                  {"volume_fraction_whole", r.final.whole},
                  {"volume_fraction_before_removal", r.settled.bulk},
                  {"volume_fraction_minimal", nu_min},
                  {"bond_number", r.bond_number},
                  {"cohesive_force", r.cohesion_force}};
  // The maximal sample of a seed is checked as the "max" density, in its own folder.
  if (label != "maximal") j["stable_after_removal"] = r.stable_after_removal;
  j["seconds_total"] = r.seconds_total;
  return j;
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
  text::write_json_file(folder / "summary.json", sample_summary(seed, report, nu_min, "maximal"));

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
    text::write_json_file(dir / "summary.json", sample_summary(seed, rd, nu_min, d.label));
    rows += text::CsvRow()
                .number(seed)
                .text(d.label)
                .number(rd.final.bulk)
                .number(rd.final_particles)
                .number(rd.removed)
                .number(rd.stable_after_removal ? 1 : 0)
                .line();
  }
  text::write_file_atomic(folder / "densities.row", rows);
  text::write_file_atomic(folder / "sample.row",
                          analysis::format_sample_row({.sample_seed = seed,
                                                       .volume_fraction_max = report.settled.bulk,
                                                       .volume_fraction_min = nu_min,
                                                       .bond_number = report.bond_number}));
}

text::Json run_summary(const experiments::PenetrationResult& r, const DensitySpec& d,
                       std::uint64_t seed, double x) {
  text::Json j = {{"density_label", d.label}, {"sample_seed", seed}, {"intruder_x", x}};
  j.update(experiments::summary_json(r));
  return j;
}

// Whether a run of the density's viewed seed (the first seed that reaches the density) is the one
// the report shows animated: the first intruder position and the largest force (the deepest
// penetration).
bool is_viewed_run(const StudySpec& spec, std::size_t xi, std::size_t fi) {
  const auto largest = std::max_element(spec.forces.begin(), spec.forces.end());
  return xi == 0 && fi == static_cast<std::size_t>(largest - spec.forces.begin());
}

// Simulated time between two frames of a viewed run (the experiment commands' default).
constexpr double viewer_frame_interval = 0.25;

// The penetration, with frames in `folder` every viewer_frame_interval (at a series sample) and
// at the end when `frames`; the same steps as run_penetration, so the same result.
experiments::PenetrationResult penetrate(const World& sample,
                                         const experiments::PenetrationParams& params,
                                         const fs::path& folder, bool frames) {
  experiments::PenetrationRun run = experiments::start_penetration(sample, params);
  std::vector<io::FrameRecord> written;
  double next = run.result.world.state().time;
  if (frames) fs::create_directories(folder / "frames");
  while (!run.ended) {
    const std::size_t samples = run.result.series.size();
    experiments::step_penetration(run);
    const World& world = run.result.world;
    if (frames && io::output_due(viewer_frame_interval, next, world.state().time,
                                 run.result.series.size() > samples, run.ended,
                                 written.empty() ? -1.0 : written.back().time)) {
      io::write_frame(folder, world, written);
    }
  }
  return experiments::finish_penetration(std::move(run));
}

void penetration_task(const StudySpec& spec, const fs::path& out, const DensitySpec& d,
                      std::uint64_t seed, std::size_t xi, std::size_t fi, bool viewed,
                      const fs::path& folder) {
  World sample = read_sample(density_folder(out, seed, d));
  // Each run its own sweep-order stream, derived from (seed, density, position, force).
  std::uint64_t label_hash = 0;
  for (char c : d.label)
    label_hash = mix64(label_hash ^ static_cast<unsigned char>(c));
  sample.mutable_state().rng =
      Rng(derive_seed(derive_seed(seed, label_hash, xi), 0x70656e65ULL, fi));  // "pene"
  experiments::PenetrationParams pp = spec.penetration;
  pp.force_over_cohesion = spec.forces[fi];
  pp.intruder.x_fraction = spec.intruder_x[xi];
  const experiments::PenetrationResult r = penetrate(sample, pp, folder, viewed);

  text::write_file_atomic(folder / io::series_file, experiments::series_csv(r));
  if (viewed) {
    io::ViewerRun view = io::read_viewer_run(folder);
    view.title = "density " + d.label + ", seed " + std::to_string(seed) +
                 ", F_d/F_c = " + text::format_number(r.force_over_cohesion);
    view.intruder = r.intruder;
    view.floors = io::floor_heights(r.world.model().walls);
    text::write_file_atomic(folder / "view.html", io::viewer_html(view));
  }
  io::write_png(folder / "final.png", r.world, io::ImageField::bonds, 700,
                io::automatic_view(r.world));
  text::write_json_file(folder / "summary.json", run_summary(r, d, seed, spec.intruder_x[xi]));
  analysis::RunRecord row;
  row.density_label = d.label;
  if (d.removal == prep::Removal::to_target) row.target_volume_fraction = d.target;
  row.volume_fraction = r.volume_fraction;
  row.sample_seed = seed;
  row.intruder_x = spec.intruder_x[xi];
  row.force_over_cohesion = r.force_over_cohesion;
  row.depth_weight_fraction = r.depth_weight_fraction;
  if (r.has_plateau) row.average_velocity = r.average_velocity;
  row.has_plateau = r.has_plateau;
  row.reached_floor = r.reached_floor;
  row.bonds_broken = r.bonds_broken;
  row.run_dir = fs::relative(folder, out).string();
  text::write_file_atomic(folder / "run.row", analysis::format_run_row(row));
}

// The sample the extras of a seed use: its first density.
World extras_sample(const StudySpec& spec, const fs::path& out, std::uint64_t seed,
                    std::uint64_t purpose, std::uint64_t index) {
  World sample = read_sample(density_folder(out, seed, spec.densities.front()));
  sample.mutable_state().rng = Rng(derive_seed(derive_seed(seed, purpose, 0), purpose, index));
  return sample;
}

experiments::PenetrationResult extras_penetration(const StudySpec& spec, const World& sample,
                                                  double force, double viscosity) {
  experiments::PenetrationParams pp = spec.penetration;
  pp.force_over_cohesion = force;
  pp.intruder.x_fraction = spec.intruder_x.front();
  pp.fluid_viscosity = viscosity;
  return experiments::run_penetration(sample, pp);
}

// Pull-out with restored cohesion after a penetration at the spec's force.
void pullout_task(const StudySpec& spec, const fs::path& out, std::uint64_t seed,
                  const fs::path& folder) {
  const ExtrasSpec& x = spec.extras;
  const World sample = extras_sample(spec, out, seed, 0x70756c6cULL, 0);  // "pull"
  const experiments::PenetrationResult pen =
      extras_penetration(spec, sample, x.pullout_force, spec.penetration.fluid_viscosity);
  const experiments::PulloutResult r = experiments::run_pullout(pen, x.pullout_params);
  text::write_json_file(folder / "penetration.json", experiments::summary_json(pen));
  text::write_json_file(folder / "summary.json", experiments::summary_json(r));
  text::write_file_atomic(folder / io::series_file, experiments::series_csv(r));
  text::write_file_atomic(
      folder / "extras.row",
      analysis::format_pullout_row({.sample_seed = seed,
                                    .density_label = spec.densities.front().label,
                                    .force_over_cohesion = x.pullout_force,
                                    .escaped = r.escaped,
                                    .pull_force_over_drive = r.pull_force_over_drive,
                                    .pull_force_over_weight = r.pull_force_over_weight,
                                    .pull_force_over_cohesion = r.pull_force_over_cohesion,
                                    .bonds_restored = r.bonds_restored}));
}

// The shear profile of the intact sample and of the same sample collapsed.
void shear_task(const StudySpec& spec, const fs::path& out, std::uint64_t seed,
                const fs::path& folder) {
  const ExtrasSpec& x = spec.extras;
  const World intact = extras_sample(spec, out, seed, 0x73686561ULL, 0);  // "shea"
  World collapsed = intact;
  const experiments::CollapseResult c = experiments::collapse_sample(collapsed, x.collapse_time);
  std::string rows;
  for (const bool is_intact : {true, false}) {
    const experiments::ShearProfile profile =
        experiments::measure_shear_profile(is_intact ? intact : collapsed, x.shear_params);
    for (const experiments::ShearPoint& p : profile.points) {
      rows += analysis::format_shear_row({.sample_seed = seed,
                                          .state = is_intact ? "intact" : "collapsed",
                                          .depth_fraction = p.depth_fraction,
                                          .depth = p.depth,
                                          .normal_stress = p.normal_stress,
                                          .shear_strength = p.shear_strength,
                                          .failed = p.failed,
                                          .bonds_across = p.bonds_across});
    }
  }
  text::write_json_file(folder / "collapse.json", {{"bonds_cleared", c.bonds_cleared},
                                                   {"surface_before", c.surface_before},
                                                   {"surface_after", c.surface_after},
                                                   {"time", c.time},
                                                   {"settled", c.settled}});
  text::write_file_atomic(folder / "extras.row", rows);
}

// The same penetrations with and without Stokes drag on the grains (and the intruder).
void drag_task(const StudySpec& spec, const fs::path& out, std::uint64_t seed,
               const fs::path& folder) {
  const ExtrasSpec& x = spec.extras;
  std::string rows;
  for (std::size_t fi = 0; fi < x.drag_forces.size(); ++fi) {
    // Both runs from the same sweep-order stream, so that only the drag differs.
    const World sample = extras_sample(spec, out, seed, 0x64726167ULL, fi);  // "drag"
    const double eta = experiments::scaled_viscosity(
        sample, experiments::FluidScaling{.grain_radius = x.drag_grain_radius});
    for (const bool drag : {false, true}) {
      const experiments::PenetrationResult r =
          extras_penetration(spec, sample, x.drag_forces[fi], drag ? eta : 0.0);
      char name[64];
      std::snprintf(name, sizeof name, "%s_%s", force_label(x.drag_forces[fi]).c_str(),
                    drag ? "drag" : "no_drag");
      text::write_json_file(folder / (std::string(name) + ".json"), experiments::summary_json(r));
      analysis::DragRecord row{.sample_seed = seed,
                               .density_label = spec.densities.front().label,
                               .force_over_cohesion = x.drag_forces[fi],
                               .drag = drag,
                               .viscosity = drag ? eta : 0.0,
                               .depth_weight_fraction = r.depth_weight_fraction,
                               .average_velocity = {},
                               .bonds_broken = r.bonds_broken};
      if (r.has_plateau) row.average_velocity = r.average_velocity;
      rows += analysis::format_drag_row(row);
    }
  }
  text::write_file_atomic(folder / "extras.row", rows);
}

// A sample task's outputs read back: its rows, and every density's sample folder. A folder that
// fails is redone (sweep.h).
bool sample_task_intact(const StudySpec& spec, std::uint64_t seed, const fs::path& out,
                        const fs::path& folder) {
  try {
    if (count_rows(folder / "sample.row", analysis::samples_csv_header(), false) != 1) return false;
    const std::vector<text::CsvRecord> rows =
        text::read_csv(densities_csv_header() + text::read_file(folder / "densities.row"));
    if (rows.size() != spec.densities.size() + 1) return false;
    for (const text::CsvRecord& row : rows) {
      if (row.fields.size() != 6) return false;
    }
    for (const DensitySpec& d : spec.densities)
      io::read_sample_folder(density_folder(out, seed, d));
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

// Whether a seed's sample of `density` stands for it (reaches_density), from the densities.row of
// its complete sample task.
bool seed_reaches(const fs::path& out, std::uint64_t seed, const DensitySpec& density) {
  const fs::path folder = sample_folder(out, seed);
  for (const DensityReached& r : read_densities_row(folder)) {
    if (r.label == density.label) return reaches_density(density, r.volume_fraction);
  }
  throw std::runtime_error((folder / "densities.row").string() + ": no row for density " +
                           density.label);
}

bool run_task_intact(const fs::path& folder) {
  try {
    return count_rows(folder / "run.row", analysis::runs_csv_header(), true) == 1;
  } catch (const std::runtime_error&) {
    return false;
  }
}

}  // namespace

bool reaches_density(const DensitySpec& density, double volume_fraction) {
  return density.removal != prep::Removal::to_target ||
         volume_fraction <= density.target + target_slack;
}

std::string density_left_out_note(const DensitySpec& density, std::uint64_t seed,
                                  double volume_fraction) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "density %s: seed %llu left out, its sample stops at ν = %.3f with every loose "
                "end removed, above the target %.3f + %.2f",
                density.label.c_str(), static_cast<unsigned long long>(seed), volume_fraction,
                density.target, target_slack);
  return buffer;
}

std::vector<std::string> densities_left_out(const StudySpec& spec, const fs::path& densities_csv) {
  return left_out(spec, parse_densities(text::read_file(densities_csv), densities_csv.string()))
      .notes;
}

fs::path extras_folder(const fs::path& out, std::uint64_t seed, const std::string& experiment) {
  return out / "extras" / ("seed_" + std::to_string(seed)) / experiment;
}

fs::path viewed_run_folder(const StudySpec& spec, const fs::path& out, const DensitySpec& d) {
  const double largest = *std::max_element(spec.forces.begin(), spec.forces.end());
  const std::uint64_t first = spec.prepare.deposition.seed;
  for (int k = 0; k < spec.seeds; ++k) {
    const fs::path folder = run_folder(out, d, first + static_cast<std::uint64_t>(k), 0, largest);
    if (fs::exists(folder / "view.html")) return folder;
  }
  return run_folder(out, d, first, 0, largest);
}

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
  sweep.kill_rank = options.kill_rank;
  const std::uint64_t first = spec.prepare.deposition.seed;

  // One list: the samples, then the extras, then the runs, each extra and run after its seed's
  // sample. A worker takes the first task whose sample is ready, so a seed's runs start as soon
  // as its sample is done, and the extras, the longest tasks, start first.
  const std::string samples_phase = "samples";
  std::vector<Task> tasks;
  for (int k = 0; k < spec.seeds; ++k) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
    Task t;
    t.id = "seed_" + std::to_string(seed);
    t.folder = sample_folder(out, seed);
    t.run = [&spec, seed, &out](const fs::path& folder) {
      prepare_seed_task(spec, seed, out, folder);
    };
    t.intact = [&spec, seed, &out](const fs::path& folder) {
      return sample_task_intact(spec, seed, out, folder);
    };
    t.phase = samples_phase;
    tasks.push_back(std::move(t));
  }
  const std::size_t samples = tasks.size();

  // The extras: one task per (seed, experiment).
  struct Extra {
    const char* name;
    bool enabled;
    void (*run)(const StudySpec&, const fs::path&, std::uint64_t, const fs::path&);
  };
  const Extra kinds[] = {{"pullout", spec.extras.pullout, pullout_task},
                         {"shear", spec.extras.shear, shear_task},
                         {"drag", spec.extras.drag, drag_task}};
  std::vector<const char*> extra_kind;
  const int extra_seeds = std::min(spec.extras.seeds, spec.seeds);
  for (const Extra& e : kinds) {
    if (!e.enabled) continue;
    for (int k = 0; k < extra_seeds; ++k) {
      const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
      const fs::path folder = extras_folder(out, seed, e.name);
      const auto run = e.run;
      Task t;
      t.id = fs::relative(folder, out).string();
      t.folder = folder;
      t.run = [&spec, &out, seed, run](const fs::path& f) { run(spec, out, seed, f); };
      t.needs = {static_cast<std::size_t>(k)};
      t.phase = "extras";
      tasks.push_back(std::move(t));
      extra_kind.push_back(e.name);
    }
  }
  const std::size_t first_run = tasks.size();

  // The runs, in grid order. A density whose target a seed cannot reach gets no runs of that
  // seed (reaches_density), which its sample tells; the viewed run is the first reaching seed's.
  std::vector<std::pair<std::string, std::uint64_t>> run_pair;  // (density, seed) of each run
  for (const DensitySpec& d : spec.densities) {
    for (int k = 0; k < spec.seeds; ++k) {
      const std::uint64_t seed = first + static_cast<std::uint64_t>(k);
      for (std::size_t xi = 0; xi < spec.intruder_x.size(); ++xi) {
        for (std::size_t fi = 0; fi < spec.forces.size(); ++fi) {
          const fs::path folder = run_folder(out, d, seed, xi, spec.forces[fi]);
          const bool may_view = is_viewed_run(spec, xi, fi);
          Task t;
          t.id = fs::relative(folder, out).string();
          t.folder = folder;
          t.run = [&spec, &out, &d, first, k, xi, fi, may_view](const fs::path& f) {
            bool viewed = may_view;
            for (int j = 0; viewed && j < k; ++j)
              viewed = !seed_reaches(out, first + static_cast<std::uint64_t>(j), d);
            penetration_task(spec, out, d, first + static_cast<std::uint64_t>(k), xi, fi, viewed,
                             f);
          };
          t.intact = run_task_intact;
          // The viewed run also needs the seeds before it, to know it is the first to reach.
          for (int j = may_view ? 0 : k; j <= k; ++j)
            t.needs.push_back(static_cast<std::size_t>(j));
          t.wanted = [&out, &d, seed] { return seed_reaches(out, seed, d); };
          t.phase = "runs";
          tasks.push_back(std::move(t));
          run_pair.emplace_back(d.label, seed);
        }
      }
    }
  }

  if (options.progress) sweep.progress = options.progress;
  outcome.samples = static_cast<int>(samples);
  outcome.extras = static_cast<int>(first_run - samples);
  if (ranks && ranks->size() > 1) {
    // A run's sample may lie with another rank: every rank prepares its samples first, and a
    // failed sample stops every rank.
    const std::vector<Task> seeds(tasks.begin(), tasks.begin() + static_cast<long>(samples));
    const SweepOutcome s = run_tasks(seeds, sweep);
    if (sweep.kill_after_tasks >= 0)
      sweep.kill_after_tasks = std::max(0, sweep.kill_after_tasks - s.ran);
    ranks->barrier();
    outcome.failures = s.failures;
    if (ranks->any(!outcome.failures.empty())) return outcome;
    // The samples' progress is told: the rest of the list does not tell it again.
    if (sweep.progress) {
      sweep.progress = [tell = sweep.progress, samples_phase](const std::string& phase,
                                                              const SweepProgress& p) {
        if (phase != samples_phase) tell(phase, p);
      };
    }
  }
  const SweepOutcome r = run_tasks(tasks, sweep);
  outcome.failures.insert(outcome.failures.end(), r.failures.begin(), r.failures.end());
  for (std::size_t i = first_run; i < tasks.size(); ++i)
    outcome.runs_found_complete += r.states[i] == TaskState::found_complete;
  if (ranks) ranks->barrier();
  // A failed sample leaves its seed out of the tables: nothing is gathered until it is redone.
  for (std::size_t i = 0; i < samples; ++i) {
    if (r.states[i] == TaskState::failed) return outcome;
  }

  // What each seed's samples reached, for the notes and the count of runs.
  std::vector<DensityReached> reached;
  for (std::size_t i = 0; i < samples; ++i) {
    for (DensityReached& dr : read_densities_row(tasks[i].folder))
      reached.push_back(std::move(dr));
  }
  const LeftOut left = left_out(spec, reached);
  outcome.unreached = left.notes;
  for (const auto& pair : run_pair)
    outcome.runs += left.pairs.count(pair) == 0;
  if (sweep.rank != 0) return outcome;

  // Gather in grid order. Only complete tasks count: a failed run is missing, not half-counted.
  std::string runs_csv = analysis::runs_csv_header();
  for (std::size_t i = first_run; i < tasks.size(); ++i) {
    if (left.pairs.count(run_pair[i - first_run]) == 0 && task_complete(tasks[i].folder))
      runs_csv += text::read_file(tasks[i].folder / "run.row");
  }
  std::string samples_csv = analysis::samples_csv_header();
  std::string densities_csv = densities_csv_header();
  for (std::size_t i = 0; i < samples; ++i) {
    if (!task_complete(tasks[i].folder)) continue;
    samples_csv += text::read_file(tasks[i].folder / "sample.row");
    densities_csv += text::read_file(tasks[i].folder / "densities.row");
  }
  if (!extra_kind.empty()) {
    std::string pullout_csv = analysis::pullout_csv_header();
    std::string shear_csv = analysis::shear_csv_header();
    std::string drag_csv = analysis::drag_csv_header();
    for (std::size_t k = 0; k < extra_kind.size(); ++k) {
      const fs::path& folder = tasks[samples + k].folder;
      if (!task_complete(folder)) continue;
      const std::string rows = text::read_file(folder / "extras.row");
      const std::string kind = extra_kind[k];
      (kind == "pullout" ? pullout_csv : kind == "shear" ? shear_csv : drag_csv) += rows;
    }
    if (spec.extras.pullout) text::write_file_atomic(out / "pullout.csv", pullout_csv);
    if (spec.extras.shear) text::write_file_atomic(out / "shear.csv", shear_csv);
    if (spec.extras.drag) text::write_file_atomic(out / "drag.csv", drag_csv);
  }
  text::write_file_atomic(out / "runs.csv", runs_csv);
  text::write_file_atomic(out / "samples.csv", samples_csv);
  text::write_file_atomic(out / "densities.csv", densities_csv);
  return outcome;
}

namespace {

// Every leaf of `j` under its dotted key ("penetration.max_time"), as compact JSON.
void flatten(const text::Json& j, const std::string& key, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      flatten(v, key.empty() ? k : key + "." + k, out);
    return;
  }
  out[key] = j.dump();
}

// Whether the array `longer` starts with every element of `shorter`, in order.
bool extends_list(const text::Json& shorter, const text::Json& longer) {
  if (!shorter.is_array() || !longer.is_array() || longer.size() < shorter.size()) return false;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    if (shorter[i].dump() != longer[i].dump()) return false;
  }
  return true;
}

// Whether `key` is one of the lists a study may grow by at its end (the same tasks and more) and
// `now` only appends to it. Both inputs hold the key.
bool appended_list(const std::string& key, const text::Json& made, const text::Json& now) {
  for (const char* list : {"densities", "forces"}) {
    if (key == std::string("study.") + list) {
      return extends_list(made["study"][list], now["study"][list]);
    }
  }
  return false;
}

}  // namespace

void claim_study_inputs(const fs::path& out, const StudySpec& spec) {
  text::Json inputs = text::parse_json(spec.resolved_json, "the resolved study");
  if (inputs.contains("study")) inputs["study"].erase("seeds");
  const fs::path file = out / inputs_file;
  if (fs::exists(file)) {
    const text::Json made = text::parse_json(text::read_file(file), file.string());
    std::map<std::string, std::string> was, now;
    flatten(made, "", was);
    flatten(inputs, "", now);
    std::set<std::string> keys;
    for (const auto& [k, v] : was)
      keys.insert(k);
    for (const auto& [k, v] : now)
      keys.insert(k);
    for (const std::string& k : keys) {
      const auto a = was.find(k), b = now.find(k);
      const std::string before = a == was.end() ? "(absent)" : a->second;
      const std::string after = b == now.end() ? "(absent)" : b->second;
      if (before == after) continue;
      if (a != was.end() && b != now.end() && appended_list(k, made, inputs)) continue;
      throw io::InputError(out.string() + ": its tasks were made with " + k + " = " + before +
                           " (" + inputs_file + "), this study has " + after +
                           "; use another --out, or remove the folder to start again");
    }
  }
  text::write_json_file(file, inputs);
}

}  // namespace qs::study
