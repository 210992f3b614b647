// A study: the grid the paper ran (docs/study.md). Sample seeds are prepared once (deposition,
// settling, barely-stable F_c), each reduced by loose-end removal to every requested density, and
// every (density, seed, intruder position, force) is one penetration run. Samples, runs and extras
// are tasks of one list (sweep.h), each run and extra after its seed's sample: parallel on local
// cores, shared across MPI ranks, resumable.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "qs/experiments/penetration.h"
#include "qs/experiments/prepare.h"
#include "qs/experiments/shear.h"
#include "qs/study/ranks.h"
#include "qs/study/sweep.h"

namespace qs::study {

struct DensitySpec {
  std::string label;  // folder name and runs.csv label: "max", "min", "0.40"
  prep::Removal removal = prep::Removal::none;
  double target = 0.0;  // bulk volume fraction for Removal::to_target
};

// The other measurements of [QS11] (docs/study.md), each on the first density's sample of the
// first `seeds` seeds: the pull-out with restored cohesion after a penetration at
// `pullout_force`, the shear profile of the intact and the collapsed sample, and penetrations at
// `drag_forces` with and without Stokes drag on the grains.
struct ExtrasSpec {
  int seeds = 1;  // how many of the study's seeds (from the first); at most StudySpec::seeds
  bool pullout = false;
  double pullout_force = 1.0;  // F_d / F_c
  experiments::PulloutParams pullout_params;
  bool shear = false;
  experiments::ShearParams shear_params;
  double collapse_time = 100.0;  // relaxation after the bonds are cleared (time)
  bool drag = false;
  std::vector<double> drag_forces = {1.0};  // F_d / F_c
  double drag_grain_radius = 50e-6;         // m: the field grain the drag is scaled to (eq. E9)
  bool any() const { return pullout || shear || drag; }
};

struct StudySpec {
  prep::PrepareParams prepare;  // deposition.seed is the first seed
  int seeds = 3;
  std::vector<DensitySpec> densities;
  std::vector<double> forces;      // F_d / F_c
  std::vector<double> intruder_x;  // fractions of the width
  experiments::PenetrationParams penetration;
  ExtrasSpec extras;
  std::string source_name;  // the study file, kept in each sample's checkpoint
  std::string source_text;
  std::vector<std::string> overrides;
  // Every key of the study file with the value used, defaults included, as JSON: what a study
  // folder's finished tasks were made from (docs/study.md, "Parallelism, resume, MPI").
  std::string resolved_json;
};

struct StudyOptions {
  int jobs = 1;
  const Ranks* ranks = nullptr;  // null: one process
  // After each task: its kind ("samples", "runs" or "extras") and that kind's progress.
  std::function<void(const std::string& phase, const SweepProgress&)> progress;
  int kill_after_tasks = -1;  // testing: SIGKILL after this many tasks ran (of any kind)
  int kill_rank = -1;         // testing: only this rank kills itself (-1: every rank)
};

struct StudyOutcome {
  int samples = 0;
  int runs = 0;  // run tasks of the grid, the ones left out (below) not counted
  int extras = 0;
  int runs_found_complete = 0;
  std::vector<std::string> failures;
  std::vector<std::string> unreached;  // densities left out per seed (density_left_out_note)
};

// A pruned sample stands for its density's target when its bulk fraction lies within this of it.
// Removal stops at the first fraction at or below the target, one grain (about 1/N of it) at a
// time; a seed whose every loose end is gone above target + slack cannot reach it, and its runs
// would repeat a denser sample's, so they are left out (docs/study.md).
inline constexpr double target_slack = 0.01;

// Whether a seed's sample of `density`, at bulk fraction `volume_fraction`, stands for it: always
// for `max` and `min` (no target), else within target_slack above the target.
bool reaches_density(const DensitySpec& density, double volume_fraction);

// The sentence that says why a seed's runs at `density` are left out.
std::string density_left_out_note(const DensitySpec& density, std::uint64_t seed,
                                  double volume_fraction);

// For a densities table (densities.csv, or a seed's densities.row under its header): the notes of
// every (seed, density) of `spec` that was left out.
std::vector<std::string> densities_left_out(const StudySpec& spec,
                                            const std::filesystem::path& densities_csv);

// The file of a study folder that holds the inputs its tasks were made from.
inline constexpr const char* inputs_file = "inputs.json";

// Before a study starts in `out` (on rank 0): compares the spec's resolved inputs, less
// `study.seeds` (a study may grow or shrink by seeds) and entries appended to `study.densities`
// or `study.forces` (a study may grow at the end of those lists), with `out`/inputs.json and then
// writes them there. Throws io::InputError naming the first key whose value differs, so that no
// folder mixes tasks made from two sets of inputs; a folder without the file (new, or older than
// it) is taken as it is. Throws std::runtime_error when the file cannot be read or written.
void claim_study_inputs(const std::filesystem::path& out, const StudySpec& spec);

// Runs (or resumes) the study into `out`, then, on rank 0, gathers runs.csv and samples.csv (and
// pullout.csv, shear.csv, drag.csv for the extras) in grid order (identical whatever the jobs,
// ranks or interruptions).
StudyOutcome run_study(const StudySpec& spec, const std::filesystem::path& out,
                       const StudyOptions& options);

// The name a force F_d/F_c gives its run folder and files: "F" and four decimals. Two forces of a
// list must not share it (the spec parser refuses them).
std::string force_label(double force_over_cohesion);

// The folders of the grid, for tools and tests.
std::filesystem::path sample_folder(const std::filesystem::path& out, std::uint64_t seed);
std::filesystem::path density_folder(const std::filesystem::path& out, std::uint64_t seed,
                                     const DensitySpec& density);
std::filesystem::path run_folder(const std::filesystem::path& out, const DensitySpec& density,
                                 std::uint64_t seed, std::size_t x_index, double force);
std::filesystem::path extras_folder(const std::filesystem::path& out, std::uint64_t seed,
                                    const std::string& experiment);
// The run of `density` that the report shows animated (its folder holds frames/ and view.html):
// at the first intruder position and the largest force, of the first seed whose run wrote its
// page (the first seed that reaches the density, reaches_density).
std::filesystem::path viewed_run_folder(const StudySpec& spec, const std::filesystem::path& out,
                                        const DensitySpec& density);

}  // namespace qs::study
