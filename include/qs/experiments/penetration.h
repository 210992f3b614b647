// Intruder penetration and pull-out in a living-quicksand sample (docs/experiments.md sections 2
// and 3; [QS11]; docs/model.md sections 4 and 5). The sample is a World in CohesionMode::bonded, as
// prep::prepare_sample returns it.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "qs/experiments/analysis.h"
#include "qs/experiments/living.h"
#include "qs/world.h"
#include "text/json.h"

namespace qs::experiments {

// The intruder: a disc with no bonds (can_bond = false), free to translate and rotate.
struct IntruderParams {
  double radius_factor = 5.0;   // R_I / <r>; 2.5 for grains of mean radius 0.5 [docs/model.md §4]
  double density_factor = 1.0;  // rho_I / <rho>: the grain material
  double x_fraction = 0.5;      // x = x_min + x_fraction (x_max - x_min): mid-width
};

// Adds the intruder resting on the surface at x (touching the highest grain under it, or the
// floor) and returns its index (the last disc).
int add_intruder(World& world, const IntruderParams& params);

struct PenetrationParams {
  double force_over_cohesion = 1.0;  // F_d / F_c
  // true: F_d is the total downward force, the intruder's buoyant weight included (docs/model.md
  // section 4 reads the paper's run names that way): the push is F_d - W_I. false: push F_d plus
  // weight.
  bool force_includes_weight = true;
  IntruderParams intruder;
  TimeStepParams time_step;
  // At rest (eq. E6): |v_I| < rest_speed sqrt(g_eff <r>) for rest_time sqrt(<r> / g_eff).
  double rest_speed = 1e-3;
  double rest_time = 10.0;
  // On the floor: the intruder's lowest point within floor_margin <d> of the floor (less than
  // one grain layer left under it).
  double floor_margin = 1.0;
  double max_time = 500.0;        // time cap
  double record_interval = 0.01;  // time between samples of y(t), v(t)
  double fluid_viscosity = 0.0;   // Stokes drag eta on every disc (section 5); 0 = off
  // The solver's global criterion eq. (14) during the run; 0 keeps the sample's.
  double tolerance = 0.0;
  // tau_bond during the run (time): a grain-grain contact closed this long bonds (docs/theory.md
  // section 3.2). Infinite (the default): no bond forms during a penetration.
  double bond_time = std::numeric_limits<double>::infinity();
  PlateauParams plateau;
};

// Where the work of a penetration went (docs/experiments.md section 2.5, eqs. E11-E12), summed
// over its steps from the work of every force (docs/theory.md section 2.1). Sources are the work
// done on the system; every other entry is energy taken out of the motion (>= 0 when dissipated),
// so that input() = drive + grain_gravity equals their sum up to residual() (round-off).
struct EnergyBudget {
  double drive = 0.0;          // the driving force on the intruder (push and weight), int F_d v dt
  double grain_gravity = 0.0;  // gravity on the grains: their fall as the network gives way
  double kinetic_intruder = 0.0;  // the intruder's kinetic energy now minus at the start
  double kinetic_grains = 0.0;    // the grains' likewise
  double bond_breaking = 0.0;     // F_c d_c for every bond broken
  // The rest of the work against cohesion: bonds pulled open that did not break (or closed again,
  // returning it), and the overshoot of the steps that carried a bond past d_c.
  double cohesion_other = 0.0;
  double rolling = 0.0;  // rolling friction at the contacts, sum |M omega_rel| dt
  double sliding = 0.0;  // Coulomb friction, sum |R_t V_t| dt
  double impact = 0.0;   // normal contact and impact forces (perfectly inelastic collisions)
  double drag = 0.0;     // Stokes drag on the grains and the intruder
  double input() const { return drive + grain_gravity; }
  double residual() const {
    return input() - (kinetic_intruder + kinetic_grains + bond_breaking + cohesion_other + rolling +
                      sliding + impact + drag);
  }
};

struct PenetrationSample {
  double time = 0.0;
  double y = 0.0;   // intruder centre height (length)
  double vy = 0.0;  // its vertical velocity (length / time)
  double depth_weight_fraction = 0.0;
  long bonds_broken = 0;  // cumulative
  double dt = 0.0;
  int sweeps = 0;
  EnergyBudget energy;  // from the start to this sample
};

enum class StopReason : std::uint8_t { at_rest = 0, reached_floor = 1, max_time = 2 };
const char* to_string(StopReason reason);

struct PenetrationResult {
  // Summary (docs/experiments.md section 2.5).
  double force_over_cohesion = 0.0;
  double drive_force = 0.0;  // F_d (force)
  double cohesion_force = 0.0;
  double intruder_weight = 0.0;  // W_I, buoyant (force)
  double intruder_radius = 0.0;
  double depth_weight_fraction = 0.0;  // w / w_T at the end (eq. E1)
  double depth = 0.0;                  // y_start - y_end (length)
  double average_velocity = 0.0;       // plateau sinking speed, > 0 downwards (length / time)
  double average_velocity_error = 0.0;
  bool has_plateau = false;
  Plateau plateau;
  bool reached_floor = false;
  StopReason stop = StopReason::max_time;
  long bonds_broken = 0;
  long bonds_formed = 0;
  int bonds_initial = 0;
  EnergyBudget energy;                 // over the whole run
  double volume_fraction = 0.0;        // bulk fraction of the sample (docs/preparation.md)
  double volume_fraction_whole = 0.0;  // whole-height fraction
  double time = 0.0;
  long steps = 0;
  long steps_capped = 0;
  double mean_sweeps = 0.0;
  double seconds = 0.0;  // wall clock
  // Time series and sites.
  std::vector<PenetrationSample> series;
  std::vector<Vec2> broken_bond_sites;  // where broken bonds were (pair midpoint at the start)
  double x_start = 0.0;
  double y_start = 0.0;
  // The world at the end (sample plus intruder), for pull-out and shear.
  World world{WorldDef{}};
  int intruder = -1;
};

PenetrationResult run_penetration(const World& sample, const PenetrationParams& params);

// An initial bond of the sample and where it was (the pair's midpoint, minimum image in x).
struct BondSite {
  std::uint64_t key = 0;  // ContactMemory::key()
  Vec2 site;
};

// The running sums of an EnergyBudget over a penetration's steps (eq. E11): before_step and
// after_step around every step, budget() for the budget from the start to now. The kinetic
// entries come from the states, so that the residual checks the steps' work against them. Every
// field is state a checkpoint keeps (apps/quicksand/experiment_state.cpp).
struct BudgetAccumulator {
  BudgetAccumulator() = default;
  BudgetAccumulator(const World& world, int intruder_disc);
  void before_step(const World& world);  // the intruder's velocity at the step's start
  void after_step(const World& world);   // the step's work (StepStats::work) into the sums
  EnergyBudget budget(const World& world) const;

  int intruder = -1;
  double bond_energy = 0.0;       // F_c d_c
  double kinetic_intruder = 0.0;  // at the start
  double kinetic_grains = 0.0;    // at the start
  Vec2 velocity;                  // the intruder's at the start of the current step
  double spin = 0.0;
  EnergyBudget sum;       // the work sums (kinetic and bond entries unused)
  double cohesion = 0.0;  // work against cohesion
  long broken = 0;        // bonds broken
};

// The same penetration advanced one step at a time, so that a command can checkpoint it between
// two steps and continue it bit for bit (apps/quicksand/experiment_state.cpp saves every field):
//   PenetrationRun run = start_penetration(sample, params);
//   while (!step_penetration(run)) {}
//   PenetrationResult result = finish_penetration(std::move(run));
// is run_penetration. Everything the loop carries from one step to the next is here.
struct PenetrationRun {
  PenetrationParams params;
  // The summary and series so far; result.world is the world being stepped (sample + intruder).
  PenetrationResult result;
  // Fixed at the start, from the sample (docs/experiments.md eq. E6 and the floor margin).
  double push = 0.0;             // force added on the intruder, downwards (force)
  double rest_speed = 0.0;       // length / time
  double rest_time = 0.0;        // time
  double floor_level = 0.0;      // intruder centre height that counts as on the floor (length)
  double start_time = 0.0;       // the sample's time at the start
  SolverSettings sample_solver;  // the sample's settings, given back at the end
  std::vector<BondSite> initial_bonds;  // sorted by key
  BudgetAccumulator budget;             // the energy budget so far
  // Derived from the world's model (disc_weights), not saved: (discs x 1) force.
  std::vector<double> weights;
  // The loop's counters.
  double next_record = 0.0;  // time of the next series sample
  double rest_since = 0.0;   // time since which the intruder has been slower than rest_speed
  double sweeps = 0.0;       // sweeps summed over the steps
  bool ended = false;
  // Wall clock of this process's part of the run; result.seconds holds the earlier parts.
  std::chrono::steady_clock::time_point clock_start = std::chrono::steady_clock::now();
};

// Adds the intruder to a copy of `sample` and records the first series sample.
PenetrationRun start_penetration(const World& sample, const PenetrationParams& params);
// One step with the push and eq. (E5)'s time step; true once the run has ended (and from then
// on, without stepping).
bool step_penetration(PenetrationRun& run);
// The result of an ended run: final sample, plateau, depth, broken-bond sites, and the world
// with the push removed and the sample's solver settings back.
PenetrationResult finish_penetration(PenetrationRun&& run);
// Wall-clock seconds of the run so far, every process's part included.
double run_seconds(const PenetrationRun& run);

// The run's time series as a CSV table (header and rows: time, y, vy, depth_weight_fraction,
// bonds_broken, dt, sweeps, and the energy budget so far: energy_drive, energy_grain_gravity,
// energy_kinetic, energy_bond_breaking, energy_cohesion_other, energy_rolling, energy_sliding,
// energy_impact, energy_drag) by the project's CSV rule (src/text/csv.h): the series.csv of every
// penetration run.
std::string series_csv(const PenetrationResult& result);

// The run's summary (docs/experiments.md section 2.5) as the JSON object of its summary.json:
// the force, the depth, the plateau with its window, bonds, the sample's volume fraction, the
// energy budget with its shares of the input and its closure, and the cost.
text::Json summary_json(const PenetrationResult& result);

// Pull-out with restored cohesion (docs/experiments.md section 3): release the push, bond every
// closed contact (World::bond_closed_contacts), relax, then pull upwards with a force that
// doubles every `doubling_time` from `start_over_weight` W_I until the intruder has risen by
// `escape_distance` <d> from where it rested.
struct PulloutParams {
  double relax_time = 10.0;  // relaxation after the restore (time)
  double start_over_weight = 1.0;
  double doubling_time = 5.0;
  double escape_distance = 1.0;            // in mean grain diameters
  double max_force_over_cohesion = 100.0;  // give up beyond this pull
  // "Completely restored" cohesion: also bond the intruder's closed contacts (the worst case;
  // false keeps the penetration rule that intruder contacts never bond).
  bool bond_intruder = true;
  // false: the control without restored cohesion (no contact is re-bonded; the bonds the
  // penetration left intact stay), which must need about the intruder's buoyant weight.
  bool restore_cohesion = true;
  TimeStepParams time_step;
  double record_interval = 0.05;
};

struct PulloutSample {
  double time = 0.0;
  double force = 0.0;  // upward pull (force)
  double rise = 0.0;   // y - y_rest (length)
};

struct PulloutResult {
  bool escaped = false;
  double pull_force = 0.0;  // the upward pull at escape (force), the intruder's weight acting too
  double pull_force_over_drive = 0.0;   // F_pull / F_d
  double pull_force_over_weight = 0.0;  // F_pull / W_I
  double pull_force_over_cohesion = 0.0;
  int bonds_restored = 0;
  long bonds_broken = 0;
  double relax_displacement = 0.0;  // largest displacement during the relaxation
  double time = 0.0;
  long steps = 0;
  double seconds = 0.0;
  std::vector<PulloutSample> series;
  World world{WorldDef{}};
};

PulloutResult run_pullout(const PenetrationResult& penetration, const PulloutParams& params);

// The pull-out's summary (docs/experiments.md section 3) as the JSON object of its summary.json.
text::Json summary_json(const PulloutResult& result);

// The pull-out's series as a CSV table (time, force, rise) by the project's CSV rule.
std::string series_csv(const PulloutResult& result);

// The pull-out advanced one step of its ramp at a time, as PenetrationRun is for the
// penetration: start_pullout releases the push, restores cohesion and relaxes (in one go), and
// each step_pullout is one step of the ramp (eq. E7). run_pullout is start, step until true,
// finish.
struct PulloutRun {
  PulloutParams params;
  PulloutResult result;  // result.world is the world being stepped
  int intruder = -1;
  // From the penetration.
  double force_over_cohesion = 0.0;  // F_d / F_c
  double drive_force = 0.0;          // F_d (force)
  double intruder_weight = 0.0;      // W_I (force)
  double cohesion_force = 0.0;       // F_c (force)
  // Fixed once relaxed.
  double y_rest = 0.0;       // the intruder's height after the relaxation (length)
  double escape = 0.0;       // rise that counts as out (length)
  double max_force = 0.0;    // give up above this pull (force)
  double start_force = 0.0;  // F_0 (force)
  double start_time = 0.0;   // the ramp's t = 0
  SolverSettings base_solver;
  // The ramp's counters.
  double next_record = 0.0;
  double force = 0.0;  // the pull of the last step (force)
  bool ended = false;
  std::chrono::steady_clock::time_point clock_start = std::chrono::steady_clock::now();
};

PulloutRun start_pullout(const PenetrationResult& penetration, const PulloutParams& params);
bool step_pullout(PulloutRun& run);
PulloutResult finish_pullout(PulloutRun&& run);
double run_seconds(const PulloutRun& run);

}  // namespace qs::experiments
