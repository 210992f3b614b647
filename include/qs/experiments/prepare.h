// The whole preparation pipeline of [QS11] (docs/preparation.md): ballistic deposition, settling
// with cohesion on every contact, the barely-stable cohesive force, loose-end removal to a chosen
// density, and a final stability check.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "qs/experiments/sample.h"
#include "qs/world.h"

namespace qs::prep {

enum class Removal : std::uint8_t {
  none = 0,       // keep the maximal density
  to_target = 1,  // stop as soon as the bulk volume fraction reaches target_volume_fraction
  all = 2,        // remove every loose end (the minimal density)
};

struct PrepareParams {
  DepositionParams deposition;
  double gravity = 1.0;               // |g| (length / time^2)
  double fluid_density = 0.0;         // buoyancy: g_eff = g (1 - rho_f / rho)
  double friction = 0.3;              // mu
  double rolling_friction = 0.3;      // mu_r (docs/decisions/0010)
  double rolling_length = 0.0;        // l_r (length); 0: the reduced radius (Material)
  double bond_moment = 0.0;           // beta of eq. (11b): a bond's moment capacity (Material)
  double cohesion_range = 0.005;      // d_c (length): 0.01 <r>
  double settle_bond_number = 650.0;  // F_c / (m g_eff) while settling: sets the density
  double dt = 0.002;                  // time step (time)
  double tolerance = 1e-4;            // eq. (14)
  double velocity_tolerance = 1e-5;   // eq. (14b) (length / time)
  int max_sweeps = 20000;
  // Settling runs in two phases: the collapse under the global criterion alone (cheap while
  // grains fly), then the approach to rest with the velocity criterion too (eq. 14b), which the
  // rigidity of a tall tenuous network needs (docs/preparation.md section 2).
  RelaxParams collapse{.max_time = 30.0,
                       .window = 1.0,
                       .displacement_tolerance = 1e-2,
                       .energy_tolerance = 1e-4,
                       .avalanche_displacement = 0.0};
  RelaxParams settle{.max_time = 60.0,
                     .window = 1.0,
                     .displacement_tolerance = 1e-3,
                     .energy_tolerance = 1e-7,
                     .avalanche_displacement = 0.0};
  bool tune_cohesion = true;             // search the barely-stable F_c
  double test_time = 25.0;               // relaxation of one trial (time)
  double avalanche_displacement = 0.05;  // a trial is unstable past this displacement (length)
  // Sweep cap of a trial: a structure at rest converges in a few sweeps from its warm start; one
  // that moves would take thousands per step under the velocity criterion, and only has to be
  // seen moving.
  int trial_max_sweeps = 1000;
  double bracket = 0.01;  // relative width of the final F_c bracket
  Removal removal = Removal::none;
  double target_volume_fraction = 0.0;  // bulk fraction for Removal::to_target
  double check_time = 25.0;             // stability check after removal (time)
};

struct TrialRecord {
  double cohesion_force = 0.0;
  bool stable = false;
  long bonds_broken = 0;
  double max_displacement = 0.0;
  double time = 0.0;  // relaxed (time); shorter than the test time when it failed early
  double mean_sweeps = 0.0;
  long steps_capped = 0;
  double seconds = 0.0;
};

struct PrepareReport {
  VolumeFraction deposit;  // right after deposition
  VolumeFraction settled;  // after settling (maximal density)
  VolumeFraction final;    // after removal
  RelaxResult collapse;
  RelaxResult settle;
  std::vector<TrialRecord> trials;
  double cohesion_force = 0.0;     // the sample's F_c (barely stable, or the settling value)
  double bond_number = 0.0;        // F_c / (m_mean g_eff)
  double mean_grain_weight = 0.0;  // m_mean g_eff
  int grains_deposited = 0;
  int final_particles = 0;
  int removed = 0;
  bool stable_after_removal = false;
  RelaxResult check;
  double seconds_settle = 0.0, seconds_tune = 0.0, seconds_remove = 0.0, seconds_total = 0.0;
};

// Progress callback: a phase name and a fraction in [0, 1] (coarse grain; may be empty).
using Progress = std::function<void(const std::string& phase, double fraction)>;

// Runs the pipeline. The returned world is the sample: mode bonded, every closed contact bonded,
// F_c set, at rest.
World prepare_sample(const PrepareParams& params, PrepareReport& report,
                     const Progress& progress = {});

// The first stages: deposition, settling, barely-stable F_c (the maximal-density sample).
World prepare_maximal(const PrepareParams& params, PrepareReport& report,
                      const Progress& progress = {});
// The last stages: loose-end removal per params.removal, then the stability check.
void finish_sample(World& world, const PrepareParams& params, PrepareReport& report,
                   const Progress& progress = {});

// The world of a deposit before settling (all_in_range cohesion at the settling F_c).
World make_deposit_world(const PrepareParams& params, const std::vector<DiscDef>& discs);

// Removes loose ends from a sample (closed contacts of its last step) in an order drawn from
// `seed`, until none is left (Removal::all) or the bulk fraction reaches `target`
// (Removal::to_target). Returns the number of grains removed.
int remove_loose_ends_from(World& world, Removal removal, double target, std::uint64_t seed);

// Volume fraction of a world with the project's definition (bins 2 <d>, margin 5 <d>).
VolumeFraction measure_volume_fraction(const World& world);

// Stability trial: relaxes a copy of `sample` at cohesive force fc with bonds only on the bonded
// contacts; unstable when a bond breaks or a disc moves more than avalanche_displacement.
TrialRecord test_stability(const World& sample, double fc, double time,
                           double avalanche_displacement, int max_sweeps = 0);

}  // namespace qs::prep
