#include "experiment_state.h"

#include <concepts>
#include <type_traits>

#include "io/binary.h"

namespace quicksand {
namespace {

using qs::experiments::BondSite;
using qs::experiments::BudgetAccumulator;
using qs::experiments::CollapseResult;
using qs::experiments::EnergyBudget;
using qs::experiments::PenetrationResult;
using qs::experiments::PenetrationRun;
using qs::experiments::PenetrationSample;
using qs::experiments::Plateau;
using qs::experiments::PulloutResult;
using qs::experiments::PulloutRun;
using qs::experiments::PulloutSample;
using qs::experiments::ShearPoint;

// ---- Every saved field of each record, in the format's order, each once ------------------------
// The encoder and the decoder follow these lists. A type that grows fails its static_assert, so
// that the new field is listed here rather than lost on resume. Not saved: the run's parameters
// (the checkpoint's experiment document gives them), the world (the checkpoint's model and state),
// what is derived from the world (weights, the solver settings given back at the end) and the
// wall clock's start.

template <class T, class U>
concept Is = std::same_as<std::remove_const_t<T>, U>;

template <class R, class F>
requires Is<R, qs::io::FrameRecord>
void for_each_field(R& r, F&& f) {
  f(r.step);
  f(r.time);
}

template <class R, class F>
requires Is<R, OutputProgress>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(OutputProgress) == 96, "OutputProgress changed: list the new field here");
  f(r.frames);
  f(r.images);
  f(r.view);
  f(r.next_frame);
  f(r.next_image);
  f(r.next_checkpoint);
  f(r.wall_seconds);
}

template <class R, class F>
requires Is<R, EnergyBudget>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(EnergyBudget) == 80, "EnergyBudget changed: list the new field here");
  f(r.drive);
  f(r.grain_gravity);
  f(r.kinetic_intruder);
  f(r.kinetic_grains);
  f(r.bond_breaking);
  f(r.cohesion_other);
  f(r.rolling);
  f(r.sliding);
  f(r.impact);
  f(r.drag);
}

template <class R, class F>
requires Is<R, BudgetAccumulator>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(BudgetAccumulator) - sizeof(EnergyBudget) == 72,
                "BudgetAccumulator changed: list the new field here");
  f(r.intruder);
  f(r.bond_energy);
  f(r.kinetic_intruder);
  f(r.kinetic_grains);
  f(r.velocity);
  f(r.spin);
  f(r.sum);
  f(r.cohesion);
  f(r.broken);
}

template <class R, class F>
requires Is<R, PenetrationSample>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(PenetrationSample) - sizeof(EnergyBudget) == 56,
                "PenetrationSample changed: list the new field");
  f(r.time);
  f(r.y);
  f(r.vy);
  f(r.depth_weight_fraction);
  f(r.bonds_broken);
  f(r.dt);
  f(r.sweeps);
  f(r.energy);
}

template <class R, class F>
requires Is<R, Plateau>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(Plateau) == 64, "Plateau changed: list the new field here");
  f(r.found);
  f(r.velocity);
  f(r.error);
  f(r.t_begin);
  f(r.t_end);
  f(r.bins);
  f(r.moving_time);
  f(r.fluctuation);
}

template <class R, class F>
requires Is<R, BondSite>
void for_each_field(R& r, F&& f) {
  f(r.key);
  f(r.site);
}

template <class R, class F>
requires Is<R, PenetrationResult>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(PenetrationResult) - sizeof(qs::World) - sizeof(EnergyBudget) == 304,
                "PenetrationResult changed: list the new field here");
  f(r.force_over_cohesion);
  f(r.drive_force);
  f(r.cohesion_force);
  f(r.intruder_weight);
  f(r.intruder_radius);
  f(r.depth_weight_fraction);
  f(r.depth);
  f(r.average_velocity);
  f(r.average_velocity_error);
  f(r.has_plateau);
  f(r.plateau);
  f(r.reached_floor);
  f(r.stop);
  f(r.bonds_broken);
  f(r.bonds_formed);
  f(r.bonds_initial);
  f(r.energy);
  f(r.volume_fraction);
  f(r.volume_fraction_whole);
  f(r.time);
  f(r.steps);
  f(r.steps_capped);
  f(r.mean_sweeps);
  f(r.seconds);
  f(r.series);
  f(r.broken_bond_sites);
  f(r.x_start);
  f(r.y_start);
  f(r.intruder);
}

template <class R, class F>
requires Is<R, PenetrationRun>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(PenetrationRun) - sizeof(PenetrationResult) -
                        sizeof(qs::experiments::PenetrationParams) - sizeof(BudgetAccumulator) ==
                    208,
                "PenetrationRun changed: list the new field here");
  f(r.result);
  f(r.push);
  f(r.rest_speed);
  f(r.rest_time);
  f(r.floor_level);
  f(r.start_time);
  f(r.initial_bonds);
  f(r.budget);
  f(r.next_record);
  f(r.rest_since);
  f(r.sweeps);
  f(r.ended);
}

template <class R, class F>
requires Is<R, PulloutSample>
void for_each_field(R& r, F&& f) {
  f(r.time);
  f(r.force);
  f(r.rise);
}

template <class R, class F>
requires Is<R, PulloutResult>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(PulloutResult) - sizeof(qs::World) == 112,
                "PulloutResult changed: list the new field here");
  f(r.escaped);
  f(r.pull_force);
  f(r.pull_force_over_drive);
  f(r.pull_force_over_weight);
  f(r.pull_force_over_cohesion);
  f(r.bonds_restored);
  f(r.bonds_broken);
  f(r.relax_displacement);
  f(r.time);
  f(r.steps);
  f(r.seconds);
  f(r.series);
}

template <class R, class F>
requires Is<R, PulloutRun>
void for_each_field(R& r, F&& f) {
  static_assert(
      sizeof(PulloutRun) - sizeof(PulloutResult) - sizeof(qs::experiments::PulloutParams) == 192,
      "PulloutRun changed: list the new field here");
  f(r.result);
  f(r.intruder);
  f(r.force_over_cohesion);
  f(r.drive_force);
  f(r.intruder_weight);
  f(r.cohesion_force);
  f(r.y_rest);
  f(r.escape);
  f(r.max_force);
  f(r.start_force);
  f(r.start_time);
  f(r.next_record);
  f(r.force);
  f(r.ended);
}

template <class R, class F>
requires Is<R, ShearPoint>
void for_each_field(R& r, F&& f) {
  static_assert(sizeof(ShearPoint) == 88, "ShearPoint changed: list the new field here");
  f(r.depth);
  f(r.depth_fraction);
  f(r.level);
  f(r.normal_stress);
  f(r.shear_strength);
  f(r.bonds_across);
  f(r.driven);
  f(r.fixed);
  f(r.failed);
  f(r.time);
  f(r.steps);
  f(r.bonds_broken);
  f(r.seconds);
}

template <class R, class F>
requires Is<R, CollapseResult>
void for_each_field(R& r, F&& f) {
  f(r.bonds_cleared);
  f(r.surface_before);
  f(r.surface_after);
  f(r.time);
  f(r.settled);
}

template <class R, class F>
requires Is<R, ShearProgress>
void for_each_field(R& r, F&& f) {
  f(r.intact);
  f(r.collapsed);
  f(r.is_collapsed);
  f(r.collapse);
  f(r.surface);
}

// ---- How each type is written and read ---------------------------------------------------------

struct Writer {
  qs::io::Encoder& e;
  void operator()(double v) { e.f64(v); }
  void operator()(std::uint64_t v) { e.u64(v); }
  void operator()(long v) { e.i64(v); }
  void operator()(int v) { e.i64(v); }
  void operator()(bool v) { e.u8(v ? 1 : 0); }
  void operator()(qs::experiments::StopReason v) { e.u8(static_cast<std::uint8_t>(v)); }
  void operator()(qs::Vec2 v) { e.vec2(v); }
  void operator()(const std::array<double, 4>& v) {
    for (const double x : v)
      e.f64(x);
  }
  template <class T>
  void operator()(const std::vector<T>& list) {
    e.u64(list.size());
    for (const T& item : list)
      (*this)(item);
  }
  template <class T>
  requires std::is_class_v<T>
  void operator()(const T& record) { for_each_field(record, *this); }
};

struct Reader {
  qs::io::Decoder& in;
  void operator()(double& v) { v = in.f64(); }
  void operator()(std::uint64_t& v) { v = in.u64(); }
  void operator()(long& v) { v = in.i64(); }
  void operator()(int& v) { v = in.i32_of_i64(); }
  void operator()(bool& v) {
    const std::uint8_t b = in.u8();
    if (b > 1) in.fail("a flag that is neither 0 nor 1");
    v = b == 1;
  }
  void operator()(qs::experiments::StopReason& v) {
    const std::uint8_t b = in.u8();
    if (b > static_cast<std::uint8_t>(qs::experiments::StopReason::max_time)) {
      in.fail("an unknown stop reason");
    }
    v = static_cast<qs::experiments::StopReason>(b);
  }
  void operator()(qs::Vec2& v) { v = in.vec2(); }
  void operator()(std::array<double, 4>& v) {
    for (double& x : v)
      x = in.f64();
  }
  template <class T>
  void operator()(std::vector<T>& list) {
    const std::uint64_t n = in.count(1);
    list.assign(n, T{});
    for (T& item : list)
      (*this)(item);
  }
  template <class T>
  requires std::is_class_v<T>
  void operator()(T& record) { for_each_field(record, *this); }
};

template <class T>
std::string encode(const T& record) {
  qs::io::Encoder e;
  Writer{e}(record);
  return std::move(e.out);
}

template <class T>
void decode(std::string_view bytes, const std::string& name, T& record) {
  qs::io::Decoder in(bytes, name);
  Reader{in}(record);
  if (!in.done()) in.fail("unexpected bytes after the experiment's data");
}

}  // namespace

std::string encode_output_progress(const OutputProgress& p) {
  return encode(p);
}

std::string encode_penetration_run(const PenetrationRun& run) {
  return encode(run);
}

std::string encode_pullout_run(const PulloutRun& run) {
  return encode(run);
}

std::string encode_shear_progress(const ShearProgress& p) {
  return encode(p);
}

std::string join_run_data(const OutputProgress& outputs, std::string_view experiment) {
  qs::io::Encoder e;
  e.str(encode(outputs));
  e.out.append(experiment);
  return std::move(e.out);
}

RunData split_run_data(std::string_view bytes, const std::string& name) {
  qs::io::Decoder in(bytes, name);
  RunData data;
  decode(in.str(), name, data.outputs);
  data.experiment = std::string(in.rest());
  return data;
}

void decode_penetration_run(std::string_view bytes, const std::string& name, PenetrationRun& run) {
  decode(bytes, name, run);
  const qs::World& world = run.result.world;
  if (run.result.intruder < 0 ||
      static_cast<std::size_t>(run.result.intruder) >= world.model().disc_count() ||
      run.result.series.empty()) {
    qs::io::Decoder(bytes, name).fail("the penetration does not match its world");
  }
  run.sample_solver = world.model().def.solver;
  run.weights = qs::experiments::disc_weights(world);
  run.clock_start = std::chrono::steady_clock::now();
}

void decode_pullout_run(std::string_view bytes, const std::string& name, PulloutRun& run) {
  decode(bytes, name, run);
  const qs::World& world = run.result.world;
  if (run.intruder < 0 || static_cast<std::size_t>(run.intruder) >= world.model().disc_count()) {
    qs::io::Decoder(bytes, name).fail("the pull-out does not match its world");
  }
  run.base_solver = world.model().def.solver;
  run.clock_start = std::chrono::steady_clock::now();
}

ShearProgress decode_shear_progress(std::string_view bytes, const std::string& name) {
  ShearProgress p;
  decode(bytes, name, p);
  return p;
}

}  // namespace quicksand
