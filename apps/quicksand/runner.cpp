#include "runner.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "commands.h"
#include "io/build_info.h"
#include "io/error.h"
#include "io/image.h"
#include "io/run_files.h"
#include "io/series.h"
#include "io/vtk.h"
#include "text/files.h"
#include "text/json.h"
#include "text/message.h"

namespace quicksand {
namespace fs = std::filesystem;
using qs::io::InputError;
using qs::text::Json;

namespace {

constexpr const char* pvd_name = "series.pvd";

std::size_t dynamic_count(const qs::Model& model) {
  std::size_t n = 0;
  for (const qs::Motion m : model.motion)
    n += m == qs::Motion::dynamic ? 1 : 0;
  return n;
}

// The temporaries of atomic writes (text/files.h) that a kill left in the run folder.
void remove_temporaries(const fs::path& folder) {
  std::error_code ec;
  for (const char* sub : {"", "frames", "images"}) {
    std::vector<fs::path> stray;
    for (fs::directory_iterator it(folder / sub, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() == ".tmp") stray.push_back(it->path());
    }
    for (const fs::path& p : stray)
      fs::remove(p, ec);
  }
}

// Everything the run writes, and the totals it keeps, in one place.
class RunOutputs {
 public:
  RunOutputs(RunSetup& setup, const RunOptions& options)
      : setup_(setup), options_(options), started_(std::chrono::steady_clock::now()) {}
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  void start_fresh();
  void start_resumed();
  void after_step(bool last);
  void write_checkpoint();
  // status: "running", "interrupted", "failed" (with `error`) or "complete" (with the final
  // statistics).
  void write_manifest(const std::string& status, const std::string& stop_reason,
                      const std::string& error = "");
  // The step of the checkpoint on disk; none before the first one is written.
  std::optional<std::uint64_t> checkpoint_step() const { return checkpoint_step_; }
  double wall_seconds() const {
    return setup_.progress.wall_seconds +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

 private:
  fs::path at(const std::string& name) const { return setup_.folder / name; }
  void open_series(const char* mode);
  void write_series_row();
  void write_frame();
  void write_image();

  RunSetup& setup_;
  const RunOptions& options_;
  std::chrono::steady_clock::time_point started_;
  std::optional<qs::text::AppendFile> series_;
  std::uint64_t resumed_from_ = 0;
  std::optional<std::uint64_t> checkpoint_step_;
  std::string started_utc_ = utc_now();
};

void RunOutputs::open_series(const char* mode) {
  series_.emplace(at(qs::io::series_file), mode);
}

void RunOutputs::write_series_row() {
  const std::string row =
      qs::io::series_row(setup_.world, setup_.world.last_stats(), setup_.scene, setup_.body_index);
  series_->append(row);
  setup_.progress.series_bytes += row.size();
}

void RunOutputs::write_frame() {
  qs::io::write_frame(setup_.folder, setup_.world, setup_.progress.frames);
}

void RunOutputs::write_image() {
  qs::io::write_png(at(qs::io::image_file_name(setup_.progress.images)), setup_.world,
                    setup_.scene.output.image_field, setup_.scene.output.image_width,
                    setup_.progress.view);
  ++setup_.progress.images;
}

void RunOutputs::write_checkpoint() {
  // The series rows before this point must be on disk before the checkpoint claims them.
  series_->flush();
  qs::io::Checkpoint c;
  c.scene_file = setup_.scene.file.string();
  c.scene_text = setup_.scene_text;
  c.overrides = setup_.overrides;
  c.body_index = setup_.body_index;
  RunProgress progress = setup_.progress;
  progress.wall_seconds = wall_seconds();
  c.run_data = encode_run_progress(progress);
  qs::io::write_checkpoint(at(qs::io::checkpoint_file), c, setup_.world.inputs(),
                           setup_.world.state());
  checkpoint_step_ = setup_.world.state().step;
}

void RunOutputs::start_fresh() {
  // The manifest first: from then on the folder is recognisably this run's (--force may replace
  // it, whatever a kill left).
  write_manifest("running", "");
  fs::create_directories(at("frames"));
  fs::create_directories(at("images"));
  qs::text::write_file_atomic(at("scene.toml"), setup_.scene_text);
  qs::text::write_file_atomic(at("scene.resolved.toml"), setup_.scene.resolved_toml);
  const auto& view = setup_.scene.output.view;
  setup_.progress.view = view ? *view : qs::io::automatic_view(setup_.world);
  open_series("wb");
  const std::string header = qs::io::series_header(setup_.scene);
  series_->append(header);
  setup_.progress.series_bytes = header.size();
  // Step 0: the initial state.
  const qs::io::OutputSpec& o = setup_.scene.output;
  if (o.series_every > 0) write_series_row();
  if (o.frame_every > 0) write_frame();
  if (o.image_every > 0) write_image();
  write_checkpoint();
}

void RunOutputs::start_resumed() {
  resumed_from_ = setup_.world.state().step;
  checkpoint_step_ = resumed_from_;
  const RunProgress& p = setup_.progress;
  std::error_code ec;
  remove_temporaries(setup_.folder);
  const auto size = fs::file_size(at(qs::io::series_file), ec);
  if (ec || size < p.series_bytes) {
    throw InputError(at(qs::io::series_file).string() + ": shorter than the checkpoint records (" +
                     std::to_string(p.series_bytes) + " bytes): the run folder is damaged");
  }
  // Drop what was written after the checkpoint: it is written again, identically.
  fs::resize_file(at(qs::io::series_file), p.series_bytes);
  qs::io::trim_frames(setup_.folder, p.frames);
  for (std::uint64_t i = p.images; fs::remove(at(qs::io::image_file_name(i)), ec); ++i) {
  }
  write_manifest("running", "");
  open_series("ab");
}

void RunOutputs::after_step(bool last) {
  const qs::io::OutputSpec& o = setup_.scene.output;
  const std::uint64_t step = setup_.world.state().step;
  auto due = [&](std::uint64_t every) { return every > 0 && (step % every == 0 || last); };
  if (due(o.series_every)) write_series_row();
  if (due(o.frame_every)) write_frame();
  if (due(o.image_every)) write_image();
  if (due(o.checkpoint_every) || last) write_checkpoint();
}

void RunOutputs::write_manifest(const std::string& status, const std::string& stop_reason,
                                const std::string& error) {
  const bool complete = status == "complete";
  const qs::World& world = setup_.world;
  const qs::State& state = world.state();
  const RunProgress& p = setup_.progress;
  const qs::io::OutputSpec& o = setup_.scene.output;
  const double steps = static_cast<double>(state.step);
  Json j;
  j["quicksand"] = qs::io::build_info_json();
  j["status"] = status;
  if (!error.empty()) j["error"] = error;
  j["command"] = options_.command_line;
  j["scene_file"] = setup_.scene.file.string();
  j["overrides"] = setup_.overrides;
  j["seed"] = world.model().def.solver.seed;
  j["discs"] = world.model().disc_count();
  j["walls"] = world.model().walls.size();
  j["solver_kernel"] = solver_kernel_json(world.model().def);
  j["session_started_utc"] = started_utc_;
  j["resumed_from_step"] = setup_.resumed ? Json(resumed_from_) : Json(nullptr);
  j["wall_seconds"] = wall_seconds();
  j["schedule_steps"] = {{"stop", setup_.scene.stop.steps},
                         {"series", o.series_every},
                         {"frames", o.frame_every},
                         {"images", o.image_every},
                         {"checkpoints", o.checkpoint_every}};
  j["outputs"] = {{"series", qs::io::series_file},
                  {"pvd", pvd_name},
                  {"frames", p.frames.size()},
                  {"images", p.images},
                  {"checkpoint", qs::io::checkpoint_file},
                  {"scene", "scene.toml"},
                  {"resolved_scene", "scene.resolved.toml"}};
  j["steps_at_sweep_cap"] = p.capped_steps;
  if (complete) {
    const double ke = qs::kinetic_energy(world.model(), state);
    const std::size_t dynamic = std::max<std::size_t>(1, dynamic_count(world.model()));
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(qs::hash_state(state)));
    j["final"] = {{"stop_reason", stop_reason},
                  {"time", state.time},
                  {"step", state.step},
                  {"kinetic_energy", ke},
                  {"kinetic_energy_per_grain", ke / static_cast<double>(dynamic)},
                  {"contacts", p.last_contacts},
                  {"bonds", qs::count_bonds(state)},
                  {"max_overlap_last_step", p.last_max_overlap},
                  {"max_overlap_run", p.max_overlap},
                  {"sweeps_total", p.sweeps_total},
                  {"sweeps_mean", steps > 0 ? static_cast<double>(p.sweeps_total) / steps : 0.0},
                  {"sweeps_max", p.sweeps_max},
                  {"steps_at_sweep_cap", p.capped_steps},
                  {"bonds_formed", p.bonds_formed},
                  {"bonds_broken", p.bonds_broken},
                  {"state_hash", hash}};
  }
  j["scene"] = qs::text::parse_json(setup_.scene.resolved_json, "the resolved scene");
  qs::text::write_json_file(at(qs::io::manifest_file), j);
}

std::string stop_reason(const RunSetup& setup) {
  const qs::io::StopSpec& stop = setup.scene.stop;
  if (stop.settled && setup.progress.settled_steps >= stop.settled_steps) return "settled";
  return "steps";
}

}  // namespace

namespace {
// Set by SIGINT or SIGTERM: the loop finishes the step, checkpoints and exits.
volatile std::sig_atomic_t interrupt_signal = 0;
void on_interrupt(int signal) {
  interrupt_signal = signal;
}
}  // namespace

qs::text::Json solver_kernel_json(const qs::WorldDef& def) {
  auto name = [](qs::SolverKernel k) {
    return std::string(qs::solver_kernel_names[static_cast<std::size_t>(k)]);
  };
  return {{"setting", name(def.solver.kernel)},
          {"in_use", name(qs::kernel_in_use(def.solver, def.material))}};
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void catch_interrupts() {
  interrupt_signal = 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

int caught_interrupt() {
  return static_cast<int>(interrupt_signal);
}

void kill_self() {
  std::fflush(nullptr);
  std::raise(SIGKILL);
}

RunSetup prepare_run(const fs::path& scene_file, const std::vector<std::string>& overrides,
                     const std::optional<fs::path>& out) {
  std::string text = qs::io::read_text_file(scene_file);
  std::vector<qs::io::Override> list;
  for (const std::string& o : overrides)
    list.push_back({o});
  qs::io::Scene scene = qs::io::parse_scene(text, scene_file, list);
  const qs::io::DiscList discs = qs::io::make_discs(scene);
  qs::World world = qs::io::build_world(scene, discs);
  fs::path folder = out ? *out : fs::path(scene.output.directory);
  return RunSetup{std::move(scene),
                  std::move(world),
                  discs.body_index,
                  std::move(folder),
                  std::move(text),
                  overrides,
                  {},
                  false};
}

RunSetup prepare_resume(const fs::path& folder) {
  const fs::path file = folder / qs::io::checkpoint_file;
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw InputError(folder.string() + ": no " + qs::io::checkpoint_file +
                     " here (expected the folder of a quicksand run)");
  }
  qs::io::Checkpoint c = qs::io::read_checkpoint(file);
  std::vector<qs::io::Override> list;
  for (const std::string& o : c.overrides)
    list.push_back({o});
  qs::io::Scene scene = qs::io::parse_scene(c.scene_text, c.scene_file, list);
  if (c.body_index.size() != scene.bodies.size()) {
    throw InputError(file.string() + ": the checkpoint's bodies do not match its scene");
  }
  // The scene gives the settings (fields the checkpoint format predates included); they must
  // agree with what the checkpoint recorded.
  if (!qs::io::same_settings(scene.world, c)) {
    throw InputError(file.string() + ": the checkpoint's settings differ from its scene's");
  }
  RunProgress progress = decode_run_progress(c.run_data, file.string());
  c.model.def = scene.world;
  qs::World world = qs::io::restore_world(c);
  return RunSetup{std::move(scene), std::move(world), c.body_index,        folder,
                  c.scene_text,     c.overrides,      std::move(progress), true};
}

bool run_finished(const RunSetup& setup) {
  const qs::io::StopSpec& stop = setup.scene.stop;
  if (setup.world.state().step >= stop.steps) return true;
  return stop.settled && setup.progress.settled_steps >= stop.settled_steps;
}

namespace {

// "disc 17" or "body 'intruder' (disc 17)"; for a wall, "walls[2]".
std::string name_body(const RunSetup& setup, std::uint32_t index) {
  if ((index & qs::ContactMemory::wall_flag) != 0) {
    return "walls[" + std::to_string(index & ~qs::ContactMemory::wall_flag) + "]";
  }
  for (std::size_t k = 0; k < setup.body_index.size(); ++k) {
    if (setup.body_index[k] == static_cast<int>(index)) {
      return "body '" + setup.scene.bodies[k].name + "' (disc " + std::to_string(index) + ")";
    }
  }
  return "disc " + std::to_string(index);
}

// What is left to continue from, for the end of an error message.
std::string what_is_kept(const RunSetup& setup, const std::optional<std::uint64_t>& step) {
  if (!step) return "no checkpoint was written yet: run it again with --force";
  return "its last good checkpoint (step " + std::to_string(*step) + ") is kept in " +
         (setup.folder / qs::io::checkpoint_file).string();
}

// The one-line message of a numerical fault (docs/reliability.md).
std::string describe_fault(const RunSetup& setup, const std::optional<std::uint64_t>& kept) {
  const qs::StepStats& s = setup.world.last_stats();
  const qs::State& state = setup.world.state();
  char value[32];
  std::snprintf(value, sizeof value, "%.6g", s.fault_value);
  std::string what;
  switch (s.fault) {
    case qs::StepFault::non_finite:
      what = name_body(setup, s.fault_disc) + " has a non-finite position, angle or velocity";
      break;
    case qs::StepFault::overlap:
      what = name_body(setup, s.fault_disc) + " and " + name_body(setup, s.fault_other) +
             " overlap by " + value + " (more than half the smaller radius)";
      break;
    case qs::StepFault::energy_growth:
      what = "the kinetic energy grew by " + std::string(value) +
             " more than gravity and cohesion can give an undriven world (fastest: " +
             name_body(setup, s.fault_disc) + ")";
      break;
    case qs::StepFault::none:
      break;
  }
  char when[96];
  std::snprintf(when, sizeof when, "numerical fault at step %llu (t = %.6g): ",
                static_cast<unsigned long long>(state.step), state.time);
  return when + what + "; the run stopped, " + what_is_kept(setup, kept);
}

// "; 12 of 400 steps at the sweep cap (solver.max_sweeps = 50)", or nothing.
std::string sweep_cap_note(const RunSetup& setup) {
  const std::uint64_t capped = setup.progress.capped_steps;
  if (capped == 0) return "";
  return "; " + std::to_string(capped) + " of " + std::to_string(setup.world.state().step) +
         " steps at the sweep cap (solver.max_sweeps = " +
         std::to_string(setup.world.model().def.solver.max_sweeps) + ")";
}

int step_to_the_end(RunSetup& setup, const RunOptions& options, RunOutputs& outputs) {
  qs::World& world = setup.world;
  RunProgress& p = setup.progress;
  const qs::io::StopSpec& stop = setup.scene.stop;
  const double grains = static_cast<double>(std::max<std::size_t>(1, dynamic_count(world.model())));
  Progress progress(options.progress, world.state().step, stop.steps, world.model().def.solver.dt);
  catch_interrupts();
  while (!run_finished(setup)) {
    world.step();
    const qs::StepStats& stats = world.last_stats();
    p.sweeps_total += static_cast<std::uint64_t>(stats.sweeps);
    p.sweeps_max = std::max<std::int64_t>(p.sweeps_max, stats.sweeps);
    p.capped_steps += stats.hit_cap ? 1 : 0;
    p.max_overlap = std::max(p.max_overlap, stats.max_overlap);
    p.bonds_formed += static_cast<std::uint64_t>(stats.bonds_formed);
    p.bonds_broken += static_cast<std::uint64_t>(stats.bonds_broken);
    p.last_contacts = static_cast<std::uint64_t>(stats.closed);
    p.last_max_overlap = stats.max_overlap;
    if (stats.fault != qs::StepFault::none) {
      // Nothing of this step is written: the checkpoint on disk stays the last good one.
      progress.finish();
      const std::string message = describe_fault(setup, outputs.checkpoint_step());
      print_error(message);
      try {
        outputs.write_manifest("failed", "", message);
      } catch (const std::exception&) {
      }
      return exit_failure;
    }
    const double per_grain = stats.kinetic_energy / grains;
    if (stop.settled) p.settled_steps = per_grain < stop.settled_energy ? p.settled_steps + 1 : 0;
    outputs.after_step(run_finished(setup));
    progress.update(world.state().step, world.state().time, per_grain);
    if (options.kill_after_step && world.state().step >= *options.kill_after_step) {
      progress.finish();
      kill_self();
    }
    if (options.interrupt_after_step && world.state().step == *options.interrupt_after_step) {
      std::raise(SIGINT);  // the handler records it, as an outside Ctrl-C would
    }
    if (caught_interrupt() != 0) {
      progress.finish();
      outputs.write_checkpoint();
      outputs.write_manifest("interrupted", "");
      std::fprintf(stderr,
                   "quicksand: interrupted at step %llu; continue with: quicksand resume %s\n",
                   static_cast<unsigned long long>(world.state().step),
                   qs::text::one_line(setup.folder.string()).c_str());
      return 128 + caught_interrupt();
    }
  }
  progress.finish();
  const std::string reason = stop_reason(setup);
  outputs.write_manifest("complete", reason);
  if (options.progress != ProgressMode::quiet) {
    const qs::State& state = world.state();
    std::printf(
        "quicksand: %s after %llu steps (t = %.6g, %s); %zu frames, %llu images%s; %.1f s\n",
        qs::text::one_line(setup.folder.string()).c_str(),
        static_cast<unsigned long long>(state.step), state.time,
        reason == "settled" ? "settled" : "end of run", p.frames.size(),
        static_cast<unsigned long long>(p.images), sweep_cap_note(setup).c_str(),
        outputs.wall_seconds());
  }
  return exit_ok;
}

}  // namespace

int execute_run(RunSetup& setup, const RunOptions& options) {
  RunOutputs outputs(setup, options);
  try {
    if (setup.resumed) {
      outputs.start_resumed();
    } else {
      outputs.start_fresh();
    }
    return step_to_the_end(setup, options, outputs);
  } catch (const std::exception& e) {
    // A write failed (a full disk, a folder gone read-only): the checkpoint on disk is the last
    // one written whole; `quicksand resume` continues from it once the cause is gone.
    print_error(std::string(e.what()) + "; the run stopped, " +
                what_is_kept(setup, outputs.checkpoint_step()) +
                (outputs.checkpoint_step()
                     ? " (continue with: quicksand resume " + setup.folder.string() + ")"
                     : ""));
    try {
      outputs.write_manifest("failed", "", e.what());
    } catch (const std::exception&) {
    }
    return exit_failure;
  }
}

}  // namespace quicksand
