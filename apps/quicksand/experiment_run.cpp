#include "experiment_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "experiment_state.h"
#include "io/build_info.h"
#include "io/checkpoint.h"
#include "io/error.h"
#include "io/image.h"
#include "io/run_files.h"
#include "io/sample_folder.h"
#include "io/vtk.h"
#include "qs/experiments/prepare.h"
#include "runner.h"
#include "text/files.h"
#include "text/message.h"

namespace quicksand {
namespace fs = std::filesystem;
namespace ex = qs::experiments;
using qs::io::InputError;
using qs::text::Json;

namespace {

constexpr const char* spec_name = "experiment.toml";
constexpr const char* summary_name = "summary.json";

template <class... T>
std::string format(const char* pattern, T... values) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, values...);
  return buffer;
}

// ---- The experiments behind one interface (one virtual call per step) --------------------------

class Driver {
 public:
  virtual ~Driver() = default;
  virtual const qs::World& world() const = 0;
  // The solver settings a checkpoint keeps: the run's own, which it sets again before each step.
  virtual qs::SolverSettings base_solver() const = 0;
  virtual bool ended() const = 0;
  virtual void step() = 0;
  virtual long steps() const = 0;
  virtual std::size_t records() const = 0;  // series samples so far
  virtual std::string status() const = 0;   // the progress line
  virtual std::string encode() = 0;         // banks the wall clock, then saves the state
  virtual void finish() = 0;                // the result, once ended
  virtual std::string series_csv() const = 0;
  virtual Json summary() const = 0;        // after finish
  virtual std::string result() const = 0;  // one line for the terminal, after finish
  virtual int intruder() const = 0;
};

class PenetrationDriver final : public Driver {
 public:
  PenetrationDriver(ex::PenetrationRun run, const ExperimentSpec& spec)
      : run_(std::move(run)), spec_(spec) {}
  const qs::World& world() const override { return result_ ? result_->world : run_.result.world; }
  qs::SolverSettings base_solver() const override { return run_.sample_solver; }
  bool ended() const override { return run_.ended; }
  void step() override { ex::step_penetration(run_); }
  long steps() const override { return run_.result.steps; }
  std::size_t records() const override { return run_.result.series.size(); }
  std::string status() const override {
    const ex::PenetrationSample& s = run_.result.series.back();
    return format(
        "penetrate: t = %.4g (at most %g)  depth %.3g  v = %.3g  w/w_T = %.3f  bonds broken %ld  "
        "step %ld",
        s.time - run_.start_time, spec_.penetration.max_time, run_.result.y_start - s.y, s.vy,
        s.depth_weight_fraction, s.bonds_broken, run_.result.steps);
  }
  std::string encode() override {
    bank_seconds(run_);
    return encode_penetration_run(run_);
  }
  void finish() override { result_ = ex::finish_penetration(std::move(run_)); }
  std::string series_csv() const override {
    return ex::series_csv(result_ ? *result_ : run_.result);
  }
  Json summary() const override { return penetration_run_summary(spec_, *result_); }
  std::string result() const override {
    const ex::PenetrationResult& r = *result_;
    return format(
        "F_d/F_c = %g: w/w_T = %.4f, depth %.3g, v_avg %s, %s, %ld of %d bonds broken, t = %.4g",
        r.force_over_cohesion, r.depth_weight_fraction, r.depth,
        r.has_plateau ? format("%.4g +- %.2g", r.average_velocity, r.average_velocity_error).c_str()
                      : "none (no plateau)",
        ex::to_string(r.stop), r.bonds_broken, r.bonds_initial, r.time);
  }
  int intruder() const override { return run_.result.intruder; }

 private:
  ex::PenetrationRun run_;
  std::optional<ex::PenetrationResult> result_;
  const ExperimentSpec& spec_;
};

class PulloutDriver final : public Driver {
 public:
  PulloutDriver(ex::PulloutRun run, const ExperimentSpec& spec)
      : run_(std::move(run)), spec_(spec) {}
  const qs::World& world() const override { return result_ ? result_->world : run_.result.world; }
  qs::SolverSettings base_solver() const override { return run_.base_solver; }
  bool ended() const override { return run_.ended; }
  void step() override { ex::step_pullout(run_); }
  long steps() const override { return run_.result.steps; }
  std::size_t records() const override { return run_.result.series.size(); }
  std::string status() const override {
    const double rise =
        world().state().position[static_cast<std::size_t>(run_.intruder)].y - run_.y_rest;
    return format("pullout: t = %.4g  pull %.4g F_c  rise %.3g of %.3g  bonds broken %ld  step %ld",
                  world().state().time - run_.start_time, run_.force / run_.cohesion_force, rise,
                  run_.escape, run_.result.bonds_broken, run_.result.steps);
  }
  std::string encode() override {
    bank_seconds(run_);
    return encode_pullout_run(run_);
  }
  void finish() override { result_ = ex::finish_pullout(std::move(run_)); }
  std::string series_csv() const override {
    return ex::series_csv(result_ ? *result_ : run_.result);
  }
  Json summary() const override {
    return pullout_run_summary(spec_, *result_, run_force_over_cohesion_);
  }
  std::string result() const override {
    const ex::PulloutResult& r = *result_;
    return format(
        "pull-out: %s at F_pull = %.4g F_d = %.4g W_I = %.4g F_c; %d bonds restored, %ld broken",
        r.escaped ? "escaped" : "did not escape", r.pull_force_over_drive, r.pull_force_over_weight,
        r.pull_force_over_cohesion, r.bonds_restored, r.bonds_broken);
  }
  int intruder() const override { return run_.intruder; }

 private:
  ex::PulloutRun run_;
  std::optional<ex::PulloutResult> result_;
  const ExperimentSpec& spec_;
  double run_force_over_cohesion_ = run_.force_over_cohesion;  // run_ is moved by finish
};

// ---- The run folder
// ------------------------------------------------------------------------------

class ExperimentFolder {
 public:
  ExperimentFolder(const fs::path& folder, const ExperimentSpec& spec,
                   const ExperimentOptions& options)
      : folder_(folder), spec_(spec), options_(options), started_(Clock::now()) {}

  OutputProgress progress;

  void start_fresh(const qs::World& world) {
    // The manifest first: from then on the folder is recognisably this run's, and --replace may
    // replace it whatever a kill left (the driver writes it again with the intruder).
    fs::create_directories(folder_);
    write_manifest("running", world, -1, Json());
    fs::create_directories(at("frames"));
    fs::create_directories(at("images"));
    qs::text::write_file_atomic(at(spec_name), spec_.resolved_toml);
    const double t = world.state().time;
    progress.view = qs::io::automatic_view(world);
    progress.next_frame = t;
    progress.next_image = t;
    progress.next_checkpoint = t + spec_.output.checkpoint_interval;
  }

  void start_resumed(const OutputProgress& saved, std::uint64_t step) {
    progress = saved;
    resumed_from_ = step;
    std::error_code ec;
    qs::io::trim_frames(folder_, progress.frames);
    for (std::uint64_t i = progress.images; fs::remove(at(qs::io::image_file_name(i)), ec); ++i) {
    }
  }

  // A frame and an image when due: at a new series sample once their interval has passed, and
  // at the end.
  void after_step(const qs::World& world, bool recorded, bool last) {
    const double t = world.state().time;
    const ExperimentOutput& o = spec_.output;
    if (qs::io::output_due(o.frame_interval, progress.next_frame, t, recorded, last,
                           progress.frames.empty() ? -1.0 : progress.frames.back().time)) {
      qs::io::write_frame(folder_, world, progress.frames);
    }
    if (qs::io::output_due(o.image_interval, progress.next_image, t, recorded, last,
                           last_image_time_)) {
      write_image(world);
    }
  }

  void write_image(const qs::World& world) {
    qs::io::write_png(at(qs::io::image_file_name(progress.images)), world, spec_.output.image_field,
                      spec_.output.image_width, progress.view);
    ++progress.images;
    last_image_time_ = world.state().time;
  }

  bool checkpoint_due(double time) const { return time >= progress.next_checkpoint; }

  void write_checkpoint(const qs::World& world, const qs::SolverSettings& solver,
                        const std::string& experiment, const std::string& series) {
    while (progress.next_checkpoint <= world.state().time)
      progress.next_checkpoint += spec_.output.checkpoint_interval;
    qs::text::write_file_atomic(at(qs::io::series_file), series);
    qs::ModelInputs model = world.inputs();
    model.def.solver = solver;
    qs::io::Checkpoint c;
    c.scene_file = spec_.source.string();
    c.scene_text = spec_.text;
    c.overrides = spec_.overrides;
    OutputProgress saved = progress;
    saved.wall_seconds = wall_seconds();
    c.run_data = join_run_data(saved, experiment);
    qs::io::write_checkpoint(at(qs::io::checkpoint_file), c, model, world.state());
  }

  void write_results(const std::string& series, const Json& summary) {
    qs::text::write_file_atomic(at(qs::io::series_file), series);
    qs::text::write_json_file(at(summary_name), summary);
  }

  void write_manifest(const std::string& status, const qs::World& world, int intruder,
                      const Json& summary) {
    Json j;
    j["quicksand"] = qs::io::build_info_json();
    j["status"] = status;
    j["experiment"] = to_string(spec_.kind);
    j["command"] = options_.command_line;
    j[spec_.kind == ExperimentKind::pullout ? "penetration_run" : "sample"] = spec_.source.string();
    j["overrides"] = spec_.overrides;
    j["discs"] = world.model().disc_count();
    j["solver_kernel"] = solver_kernel_json(world.model().def);
    j["intruder"] = intruder >= 0 ? Json(intruder) : Json(nullptr);
    j["session_started_utc"] = started_utc_;
    j["resumed_from_step"] = resumed_from_ ? Json(*resumed_from_) : Json(nullptr);
    j["wall_seconds"] = wall_seconds();
    j["outputs"] = {{"summary", summary_name},   {"series", qs::io::series_file},
                    {"pvd", "series.pvd"},       {"frames", progress.frames.size()},
                    {"images", progress.images}, {"checkpoint", qs::io::checkpoint_file},
                    {"parameters", spec_name}};
    j["parameters"] = qs::text::parse_json(spec_.resolved_json, "the experiment's parameters");
    if (!summary.is_null()) j["summary"] = summary;
    qs::text::write_json_file(at(qs::io::manifest_file), j);
  }

  double wall_seconds() const {
    return progress.wall_seconds + std::chrono::duration<double>(Clock::now() - started_).count();
  }

  const fs::path& folder() const { return folder_; }

 private:
  using Clock = std::chrono::steady_clock;
  fs::path at(const std::string& name) const { return folder_ / name; }

  fs::path folder_;
  const ExperimentSpec& spec_;
  const ExperimentOptions& options_;
  Clock::time_point started_;
  std::string started_utc_ = utc_now();
  std::optional<std::uint64_t> resumed_from_;
  double last_image_time_ = -1.0;
};

// The stepping loop of a penetration or a pull-out, from wherever the driver stands.
int drive(Driver& driver, ExperimentFolder& out, const ExperimentOptions& options) {
  StatusLine status(options.progress);
  catch_interrupts();
  out.write_manifest("running", driver.world(), driver.intruder(), Json());
  while (!driver.ended()) {
    const std::size_t records = driver.records();
    driver.step();
    const qs::World& world = driver.world();
    out.after_step(world, driver.records() > records, driver.ended());
    if (driver.ended() || out.checkpoint_due(world.state().time)) {
      out.write_checkpoint(world, driver.base_solver(), driver.encode(), driver.series_csv());
    }
    status.update(driver.status());
    if (options.kill_after_step &&
        static_cast<std::uint64_t>(driver.steps()) >= *options.kill_after_step) {
      status.finish();
      kill_self();
    }
    if (caught_interrupt() != 0) {
      status.finish();
      out.write_checkpoint(world, driver.base_solver(), driver.encode(), driver.series_csv());
      out.write_manifest("interrupted", world, driver.intruder(), Json());
      std::fprintf(stderr,
                   "quicksand: interrupted at step %ld; continue with: quicksand resume %s\n",
                   driver.steps(), qs::text::one_line(out.folder().string()).c_str());
      return 128 + caught_interrupt();
    }
  }
  status.finish();
  driver.finish();
  const Json summary = driver.summary();
  out.write_results(driver.series_csv(), summary);
  out.write_manifest("complete", driver.world(), driver.intruder(), summary);
  if (options.progress != ProgressMode::quiet) {
    std::printf("quicksand: %s: %s; %zu frames, %llu images; %.1f s\n",
                qs::text::one_line(out.folder().string()).c_str(), driver.result().c_str(),
                out.progress.frames.size(), static_cast<unsigned long long>(out.progress.images),
                out.wall_seconds());
  }
  return 0;
}

// ---- The shear profile: one profile point (or the collapse) per step ----------------------------

// Pictures of a world as it stands; a world just read from a file has no solved contacts, so the
// pictures show a copy after one step (bonds and forces drawn), which the measurement never sees.
void write_pictures(ExperimentFolder& out, const qs::World& world) {
  qs::World shown = world;
  if (shown.solved_contact_count() == 0 && shown.model().disc_count() > 0) shown.step();
  qs::io::write_frame(out.folder(), shown, out.progress.frames);
  out.write_image(shown);
}

std::string shear_series(const ShearProgress& p) {
  std::string csv = ex::shear_csv_header();
  for (const ex::ShearPoint& point : p.intact)
    csv += ex::shear_csv_row("intact", point);
  for (const ex::ShearPoint& point : p.collapsed)
    csv += ex::shear_csv_row("collapsed", point);
  return csv;
}

Json shear_summary(const ExperimentSpec& spec, const ShearProgress& p) {
  Json intact = Json::array(), collapsed = Json::array();
  for (const ex::ShearPoint& point : p.intact)
    intact.push_back(ex::summary_json(point));
  for (const ex::ShearPoint& point : p.collapsed)
    collapsed.push_back(ex::summary_json(point));
  return {{"experiment", "shear"},
          {"sample", spec.source.string()},
          {"surface", p.surface},
          {"depth_fractions", spec.shear.depth_fractions},
          {"intact", intact},
          {"collapse",
           {{"bonds_cleared", p.collapse.bonds_cleared},
            {"surface_before", p.collapse.surface_before},
            {"surface_after", p.collapse.surface_after},
            {"time", p.collapse.time},
            {"settled", p.collapse.settled}}},
          {"collapsed", collapsed}};
}

int drive_shear(qs::World base, ShearProgress p, const ExperimentSpec& spec, ExperimentFolder& out,
                const ExperimentOptions& options) {
  StatusLine status(options.progress);
  catch_interrupts();
  const std::size_t n = spec.shear.depth_fractions.size();
  auto steps = [&] { return p.intact.size() + (p.is_collapsed ? 1 : 0) + p.collapsed.size(); };
  auto save = [&] {
    out.write_checkpoint(base, base.model().def.solver, encode_shear_progress(p), shear_series(p));
  };
  out.write_manifest("running", base, -1, Json());
  if (steps() == 0 && out.progress.frames.empty()) {
    write_pictures(out, base);
    save();
  }
  while (p.collapsed.size() < n) {
    if (p.intact.size() < n) {
      const double f = spec.shear.depth_fractions[p.intact.size()];
      status.update(format("shear: intact sample, depth fraction %g (%zu of %zu)", f,
                           p.intact.size() + 1, n));
      p.intact.push_back(ex::measure_shear_at(base, spec.shear, f));
    } else if (!p.is_collapsed) {
      status.update("shear: collapsing the sample (every bond cleared, relaxed to rest)");
      p.collapse = ex::collapse_sample(base, spec.collapse_time);
      p.is_collapsed = true;
      write_pictures(out, base);
    } else {
      const double f = spec.shear.depth_fractions[p.collapsed.size()];
      status.update(format("shear: collapsed sample, depth fraction %g (%zu of %zu)", f,
                           p.collapsed.size() + 1, n));
      p.collapsed.push_back(ex::measure_shear_at(base, spec.shear, f));
    }
    save();
    if (options.kill_after_step && steps() >= *options.kill_after_step) {
      status.finish();
      kill_self();
    }
    if (caught_interrupt() != 0) {
      status.finish();
      out.write_manifest("interrupted", base, -1, Json());
      std::fprintf(stderr, "quicksand: interrupted; continue with: quicksand resume %s\n",
                   qs::text::one_line(out.folder().string()).c_str());
      return 128 + caught_interrupt();
    }
  }
  status.finish();
  const Json summary = shear_summary(spec, p);
  out.write_results(shear_series(p), summary);
  out.write_manifest("complete", base, -1, summary);
  if (options.progress != ProgressMode::quiet) {
    std::printf("quicksand: %s: shear strength at %zu depths, intact and collapsed:\n",
                qs::text::one_line(out.folder().string()).c_str(), n);
    for (std::size_t k = 0; k < n; ++k) {
      const ex::ShearPoint& a = p.intact[k];
      const ex::ShearPoint& b = p.collapsed[k];
      std::printf("  depth %.3g (fraction %g): sigma_v %.4g; tau intact %.4g%s, collapsed %.4g%s\n",
                  a.depth, a.depth_fraction, a.normal_stress, a.shear_strength,
                  a.failed ? "" : " (no failure)", b.shear_strength,
                  b.failed ? "" : " (no failure)");
    }
  }
  return 0;
}

qs::io::Checkpoint read_experiment_checkpoint(const fs::path& folder, ExperimentKind& kind) {
  const fs::path file = folder / qs::io::checkpoint_file;
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw InputError(folder.string() + ": no " + qs::io::checkpoint_file +
                     " here (expected the folder of a quicksand run)");
  }
  qs::io::Checkpoint c = qs::io::read_checkpoint(file);
  const std::optional<ExperimentKind> k = experiment_kind_of(c.scene_text);
  if (!k) throw InputError(file.string() + ": not the checkpoint of an experiment");
  kind = *k;
  return c;
}

}  // namespace

Json penetration_run_summary(const ExperimentSpec& spec, const ex::PenetrationResult& result) {
  Json j = {{"experiment", "penetration"},
            {"sample", spec.source.string()},
            {"intruder_x", spec.penetration.intruder.x_fraction}};
  j.update(ex::summary_json(result));
  return j;
}

Json pullout_run_summary(const ExperimentSpec& spec, const ex::PulloutResult& result,
                         double force_over_cohesion) {
  Json j = {{"experiment", "pullout"},
            {"penetration_run", spec.source.string()},
            {"force_over_cohesion", force_over_cohesion}};
  j.update(ex::summary_json(result));
  return j;
}

qs::World load_sample(const fs::path& folder) {
  std::error_code ec;
  const std::string name = folder.string();
  const std::string hint = " (expected a sample folder: quicksand prepare PREP.toml --out DIR)";
  if (!fs::exists(folder, ec)) throw InputError(name + ": no such folder" + hint);
  if (!fs::is_directory(folder, ec)) throw InputError(name + ": not a folder" + hint);
  for (const char* file : {"sample.qsc", "summary.json"}) {
    if (!fs::exists(folder / file, ec)) {
      throw InputError(name + ": not a sample folder: no " + file + hint);
    }
  }
  // sample.qsc checked against its summary.json: two files of one sample (io/sample_folder.h).
  const qs::io::Checkpoint c = qs::io::read_sample_folder(folder).checkpoint;
  if (c.model.radius.empty()) throw InputError((folder / "sample.qsc").string() + ": no grains");
  return qs::io::restore_world(c);
}

qs::experiments::PenetrationResult load_penetration(const fs::path& folder) {
  ExperimentKind kind{};
  qs::io::Checkpoint c = read_experiment_checkpoint(folder, kind);
  const std::string file = (folder / qs::io::checkpoint_file).string();
  if (kind != ExperimentKind::penetration) {
    throw InputError(folder.string() + ": a " + to_string(kind) +
                     " run, not a penetration (expected a folder of quicksand penetrate)");
  }
  const ExperimentSpec spec = parse_experiment_spec(kind, c.scene_file, c.scene_text, c.overrides);
  const RunData data = split_run_data(c.run_data, file);
  ex::PenetrationRun run;
  run.params = spec.penetration;
  run.result.world = qs::io::restore_world(c);
  decode_penetration_run(data.experiment, file, run);
  if (!run.ended) {
    throw InputError(folder.string() + ": the penetration has not ended (finish it with: " +
                     "quicksand resume " + folder.string() + ")");
  }
  return ex::finish_penetration(std::move(run));
}

ExperimentSetup prepare_experiment(ExperimentSpec spec, const fs::path& folder) {
  ExperimentSetup setup{std::move(spec), folder, std::nullopt, std::nullopt};
  if (setup.spec.kind == ExperimentKind::pullout) {
    setup.penetration = load_penetration(setup.spec.source);
  } else {
    setup.sample = load_sample(setup.spec.source);
  }
  return setup;
}

int execute_experiment(ExperimentSetup& setup, const ExperimentOptions& options) {
  const ExperimentSpec& spec = setup.spec;
  ExperimentFolder out(setup.folder, spec, options);
  const bool talk = options.progress != ProgressMode::quiet;
  if (spec.kind == ExperimentKind::penetration) {
    PenetrationDriver driver(ex::start_penetration(*setup.sample, spec.penetration), spec);
    out.start_fresh(driver.world());
    out.write_checkpoint(driver.world(), driver.base_solver(), driver.encode(),
                         driver.series_csv());
    return drive(driver, out, options);
  }
  if (spec.kind == ExperimentKind::pullout) {
    if (talk) {
      std::fprintf(stderr, "pullout: restoring cohesion and relaxing for %g time units\n",
                   spec.pullout.relax_time);
    }
    PulloutDriver driver(ex::start_pullout(*setup.penetration, spec.pullout), spec);
    out.start_fresh(driver.world());
    out.write_checkpoint(driver.world(), driver.base_solver(), driver.encode(),
                         driver.series_csv());
    return drive(driver, out, options);
  }
  ShearProgress progress;
  progress.surface = qs::prep::measure_volume_fraction(*setup.sample).surface_height;
  out.start_fresh(*setup.sample);
  return drive_shear(*setup.sample, std::move(progress), spec, out, options);
}

bool manifest_complete(const fs::path& folder) {
  try {
    const Json m =
        qs::text::parse_json(qs::text::read_file(folder / qs::io::manifest_file), "manifest");
    return m.value("status", "") == "complete";
  } catch (const std::exception&) {
    return false;
  }
}

bool is_experiment_folder(const fs::path& folder) {
  std::error_code ec;
  return fs::exists(folder / spec_name, ec);
}

int resume_experiment(const fs::path& folder, const ExperimentOptions& options) {
  ExperimentKind kind{};
  qs::io::Checkpoint c = read_experiment_checkpoint(folder, kind);
  const std::string file = (folder / qs::io::checkpoint_file).string();
  const ExperimentSpec spec = parse_experiment_spec(kind, c.scene_file, c.scene_text, c.overrides);
  const RunData data = split_run_data(c.run_data, file);
  if (manifest_complete(folder)) {
    std::printf("quicksand: %s is complete; nothing to resume\n",
                qs::text::one_line(folder.string()).c_str());
    return 0;
  }
  qs::World world = qs::io::restore_world(c);
  const std::uint64_t step = world.state().step;
  if (options.progress != ProgressMode::quiet) {
    std::fprintf(stderr, "quicksand: resuming the %s in %s from step %llu\n", to_string(kind),
                 qs::text::one_line(folder.string()).c_str(),
                 static_cast<unsigned long long>(step));
  }
  ExperimentFolder out(folder, spec, options);
  if (kind == ExperimentKind::penetration) {
    ex::PenetrationRun run;
    run.params = spec.penetration;
    run.result.world = std::move(world);
    decode_penetration_run(data.experiment, file, run);
    PenetrationDriver driver(std::move(run), spec);
    out.start_resumed(data.outputs, step);
    return drive(driver, out, options);
  }
  if (kind == ExperimentKind::pullout) {
    ex::PulloutRun run;
    run.params = spec.pullout;
    run.result.world = std::move(world);
    decode_pullout_run(data.experiment, file, run);
    PulloutDriver driver(std::move(run), spec);
    out.start_resumed(data.outputs, step);
    return drive(driver, out, options);
  }
  ShearProgress progress = decode_shear_progress(data.experiment, file);
  out.start_resumed(data.outputs, step);
  return drive_shear(std::move(world), std::move(progress), spec, out, options);
}

fs::path default_experiment_folder(const fs::path& source, const std::string& suffix) {
  fs::path p = source.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") {
    name = fs::absolute(source).lexically_normal().parent_path().filename().string();
  }
  return fs::path("out") / (name + suffix);
}

}  // namespace quicksand
