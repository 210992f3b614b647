// The run folder of an experiment command (`penetrate`, `pullout`, `shear`;
// docs/experiment-runs.md): the same kind of folder as `quicksand run` writes (summary.json,
// series.csv, ParaView frames, PNG images, manifest.json, checkpoint.qsc) and the same guarantees:
// everything is checked before anything is written, a kill or Ctrl-C leaves a checkpoint that
// `quicksand resume` continues bit for bit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiment_spec.h"
#include "progress.h"
#include "qs/experiments/penetration.h"
#include "qs/world.h"
#include "text/json.h"

namespace quicksand {

struct ExperimentOptions {
  ProgressMode progress = ProgressMode::log;
  // Testing: right after this step's outputs and checkpoint the process kills itself (SIGKILL).
  // The shear counts its profile points as steps.
  std::optional<std::uint64_t> kill_after_step;
  std::vector<std::string> command_line;  // for the manifest
};

// The world of a sample folder as `quicksand prepare` writes it (sample.qsc and summary.json).
// Throws InputError naming the folder or the file and what is wrong.
qs::World load_sample(const std::filesystem::path& folder);

// The finished penetration of a `quicksand penetrate` run folder, from its final checkpoint.
// Throws InputError when the folder holds no complete penetration.
qs::experiments::PenetrationResult load_penetration(const std::filesystem::path& folder);

// The summary.json of a run: the experiment, its source, and the experiment's summary
// (experiments::summary_json, include/qs/experiments/penetration.h).
qs::text::Json penetration_run_summary(const ExperimentSpec& spec,
                                       const qs::experiments::PenetrationResult& result);
qs::text::Json pullout_run_summary(const ExperimentSpec& spec,
                                   const qs::experiments::PulloutResult& result,
                                   double force_over_cohesion);

// Everything an experiment needs, read and checked before anything is written.
struct ExperimentSetup {
  ExperimentSpec spec;
  std::filesystem::path folder;
  std::optional<qs::World> sample;                                // penetration, shear
  std::optional<qs::experiments::PenetrationResult> penetration;  // pullout
};

// Reads the source (the sample or the penetration run) of `spec`. Throws InputError.
ExperimentSetup prepare_experiment(ExperimentSpec spec, const std::filesystem::path& folder);

// Creates the folder and runs the experiment to its end. Returns the exit status.
int execute_experiment(ExperimentSetup& setup, const ExperimentOptions& options);

// True when the manifest in `folder` (a run's or an experiment's) says "complete".
bool manifest_complete(const std::filesystem::path& folder);
// True when `folder` holds an experiment's run (its experiment.toml).
bool is_experiment_folder(const std::filesystem::path& folder);
// Continues the experiment in `folder` from its checkpoint (nothing to do when it is complete).
// Throws InputError before writing anything when the folder or its checkpoint is damaged.
int resume_experiment(const std::filesystem::path& folder, const ExperimentOptions& options);

// The default output folder of an experiment command: out/<source folder name><suffix>.
std::filesystem::path default_experiment_folder(const std::filesystem::path& source,
                                                const std::string& suffix);

}  // namespace quicksand
