#include "qs/experiments/prepare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <span>

namespace qs::prep {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double mean_grain_weight(const World& world) {
  const Model& m = world.model();
  double w = 0.0;
  for (std::size_t i = 0; i < m.disc_count(); ++i) {
    w += m.mass[i] * m.gravity_scale[i] * length(m.def.gravity);
  }
  return m.disc_count() > 0 ? w / static_cast<double>(m.disc_count()) : 0.0;
}

// The project's volume fraction of these discs: bins 2 <d> wide, margin 5 <d>, <d> their mean
// diameter.
VolumeFraction measure_project_fraction(std::span<const Vec2> position,
                                        std::span<const double> radius, double width) {
  double d = 0.0;
  for (double r : radius)
    d += 2.0 * r;
  d = radius.empty() ? 1.0 : d / static_cast<double>(radius.size());
  return measure_volume_fraction(position, radius, width, 2.0 * d, 5.0 * d);
}

}  // namespace

VolumeFraction measure_volume_fraction(const World& world) {
  const WorldDef& def = world.model().def;
  return measure_project_fraction(world.state().position, world.model().radius,
                                  def.x_max - def.x_min);
}

World make_deposit_world(const PrepareParams& p, const std::vector<DiscDef>& discs) {
  WorldDef def;
  def.gravity = {0.0, -p.gravity};
  def.fluid_density = p.fluid_density;
  def.periodic_x = true;
  def.x_min = 0.0;
  def.x_max = p.deposition.width;
  def.material.friction = p.friction;
  def.material.rolling_friction = p.rolling_friction;
  def.material.rolling_length = p.rolling_length;
  def.material.bond_moment = p.bond_moment;
  def.material.cohesion_range = p.cohesion_range;
  def.cohesion = CohesionMode::all_in_range;
  def.solver.dt = p.dt;
  def.solver.tolerance = p.tolerance;
  def.solver.velocity_tolerance = p.velocity_tolerance;
  def.solver.min_sweeps = 1;
  def.solver.max_sweeps = p.max_sweeps;
  def.solver.seed = derive_seed(p.deposition.seed, 0x736f6c766572ULL);  // "solver"
  World world(def);
  world.add_wall({WallShape::half_plane, {0.0, 0.0}, {0.0, 1.0}, {}});
  for (const DiscDef& d : discs)
    world.add_disc(d);
  world.set_cohesion_force(p.settle_bond_number * mean_grain_weight(world));
  return world;
}

TrialRecord test_stability(const World& sample, double fc, double time,
                           double avalanche_displacement, int max_sweeps) {
  const auto start = Clock::now();
  World trial = sample;
  trial.set_cohesion_force(fc);
  if (max_sweeps > 0) {
    SolverSettings& s = trial.mutable_def().solver;
    s.max_sweeps = std::max(s.min_sweeps, max_sweeps);
  }
  RelaxParams rp;
  rp.max_time = time;
  rp.window = std::min(1.0, time);
  rp.displacement_tolerance = 0.0;  // never "settled": run the whole test time
  rp.energy_tolerance = 0.0;
  rp.avalanche_displacement = avalanche_displacement;
  const RelaxResult r = relax(trial, rp);
  TrialRecord rec;
  rec.cohesion_force = fc;
  rec.bonds_broken = r.bonds_broken;
  rec.max_displacement = r.max_displacement;
  rec.stable = !r.avalanche && r.bonds_broken == 0;
  rec.time = r.time;
  rec.mean_sweeps = r.mean_sweeps;
  rec.steps_capped = r.steps_capped;
  rec.seconds = seconds_since(start);
  return rec;
}

int remove_loose_ends_from(World& world, Removal removal, double target, std::uint64_t seed) {
  if (removal == Removal::none) return 0;
  VolumeFraction vf = measure_volume_fraction(world);
  if (removal == Removal::to_target && vf.bulk <= target) return 0;
  const WorldDef& def = world.model().def;
  const double width = def.x_max - def.x_min;
  const auto& pos = world.state().position;
  const auto& rad = world.model().radius;
  // The band's area is updated grain by grain while the band stays where it was measured; when
  // that estimate reaches the target, the grains left are measured as the sample will be (the
  // surface, and so the band, moves as top grains go), and the removal goes on from the new band
  // until the measured fraction reaches the target.
  double band = (vf.band_high - vf.band_low) * width;
  double band_area = vf.bulk * band;
  std::vector<std::uint8_t> gone(pos.size(), 0);
  auto measure_left = [&] {
    std::vector<Vec2> p;
    std::vector<double> r;
    for (std::size_t i = 0; i < pos.size(); ++i) {
      if (gone[i]) continue;
      p.push_back(pos[i]);
      r.push_back(rad[i]);
    }
    return measure_project_fraction(p, r, width);
  };
  std::function<bool(int)> keep_going;
  if (removal == Removal::to_target) {
    keep_going = [&](int node) {
      gone[node] = 1;
      band_area -= disc_area_in_band(pos[node].y, rad[node], vf.band_low, vf.band_high);
      if (band_area / band > target) return true;
      vf = measure_left();
      if (vf.bulk <= target) return false;
      band = (vf.band_high - vf.band_low) * width;
      band_area = vf.bulk * band;
      return true;
    };
  }
  const std::vector<int> removed = remove_loose_ends(closed_contact_graph(world), seed, keep_going);
  world.remove_discs(removed);
  return static_cast<int>(removed.size());
}

World prepare_maximal(const PrepareParams& p, PrepareReport& report, const Progress& progress) {
  const auto start = Clock::now();
  auto say = [&](const char* phase, double f) {
    if (progress) progress(phase, f);
  };
  say("deposit", 0.0);
  std::vector<DiscDef> grains = draw_grains(p.deposition);
  const std::size_t n = grains.size();
  const std::size_t layers = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::max(p.deposition.layers, 1)), 1, std::max<std::size_t>(n, 1));
  auto layer_end = [&](std::size_t k) { return n * (k + 1) / layers; };
  land_grains({}, {}, p.deposition.width, std::span(grains).first(layer_end(0)));
  // Every grain sets the settling F_c (its mean weight), whichever layers are down yet.
  World world = make_deposit_world(p, grains);
  report.grains_deposited = static_cast<int>(n);
  report.mean_grain_weight = mean_grain_weight(world);
  auto t = Clock::now();
  if (layers > 1) {
    std::vector<int> later(n - layer_end(0));
    for (std::size_t i = 0; i < later.size(); ++i)
      later[i] = static_cast<int>(layer_end(0) + i);
    world.remove_discs(later);
    // Each layer settles under the global criterion before the next one lands on it.
    world.mutable_def().solver.velocity_tolerance = 0.0;
    for (std::size_t k = 1; k < layers; ++k) {
      say("deposit", static_cast<double>(k) / static_cast<double>(layers));
      relax(world, p.collapse);
      const std::span<DiscDef> layer =
          std::span(grains).subspan(layer_end(k - 1), layer_end(k) - layer_end(k - 1));
      land_grains(world.state().position, world.model().radius, p.deposition.width, layer);
      for (const DiscDef& d : layer)
        world.add_disc(d);
    }
  }
  report.deposit = measure_volume_fraction(world);

  // Settling under gravity with cohesion on every pair within d_c.
  say("settle", 0.0);
  world.mutable_def().solver.velocity_tolerance = 0.0;
  report.collapse = relax(world, p.collapse);
  world.mutable_def().solver.velocity_tolerance = p.velocity_tolerance;
  report.settle = relax(world, p.settle);
  report.seconds_settle = seconds_since(t);
  report.settled = measure_volume_fraction(world);

  // From here on the living-quicksand rules: only bonded contacts are cohesive.
  world.mutable_def().cohesion = CohesionMode::bonded;
  world.bond_closed_contacts();
  double f_hi = world.model().def.material.cohesion_force;
  if (p.tune_cohesion) {
    // Downward search: halve until unstable, then bisect the bracket to p.bracket.
    say("tune", 0.0);
    t = Clock::now();
    double f_lo = 0.0;
    const double floor = 1e-4 * f_hi;
    for (double f = 0.5 * f_hi; f >= floor; f *= 0.5) {
      const TrialRecord rec =
          test_stability(world, f, p.test_time, p.avalanche_displacement, p.trial_max_sweeps);
      report.trials.push_back(rec);
      if (!rec.stable) {
        f_lo = f;
        break;
      }
      f_hi = f;
    }
    while (f_lo > 0.0 && f_hi - f_lo > p.bracket * f_hi) {
      const double f = 0.5 * (f_lo + f_hi);
      const TrialRecord rec =
          test_stability(world, f, p.test_time, p.avalanche_displacement, p.trial_max_sweeps);
      report.trials.push_back(rec);
      (rec.stable ? f_hi : f_lo) = f;
      say("tune", std::min(1.0, p.bracket * f_hi / (f_hi - f_lo)));
    }
    report.seconds_tune = seconds_since(t);
  }
  world.set_cohesion_force(f_hi);
  report.cohesion_force = f_hi;
  report.bond_number = f_hi / report.mean_grain_weight;
  report.final = measure_volume_fraction(world);
  report.seconds_total = seconds_since(start);
  return world;
}

void finish_sample(World& world, const PrepareParams& p, PrepareReport& report,
                   const Progress& progress) {
  const auto t = Clock::now();
  if (p.removal != Removal::none) {
    if (progress) progress("remove", 0.0);
    report.removed =
        remove_loose_ends_from(world, p.removal, p.target_volume_fraction,
                               derive_seed(p.deposition.seed, 0x6c6f6f7365ULL));  // "loose"
  }
  report.final = measure_volume_fraction(world);
  report.final_particles = static_cast<int>(world.model().disc_count());
  const TrialRecord check = test_stability(world, report.cohesion_force, p.check_time,
                                           p.avalanche_displacement, p.trial_max_sweeps);
  report.stable_after_removal = check.stable;
  report.check.bonds_broken = check.bonds_broken;
  report.check.max_displacement = check.max_displacement;
  report.seconds_remove = seconds_since(t);
  report.seconds_total += report.seconds_remove;
  if (progress) progress("done", 1.0);
}

World prepare_sample(const PrepareParams& p, PrepareReport& report, const Progress& progress) {
  World world = prepare_maximal(p, report, progress);
  finish_sample(world, p, report, progress);
  return world;
}

}  // namespace qs::prep
