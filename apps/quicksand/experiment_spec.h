// The inputs of the experiment commands `penetrate`, `pullout` and `shear`
// (docs/experiment-runs.md): an experiment document of TOML tables, [penetration], [pullout] or
// [shear], and [output], built from the command line (--force, --depths and every --set, in
// order) and checked key by key as a scene is. The run's checkpoint keeps the document and its
// overrides, so that `quicksand resume` reads exactly the same parameters again.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/scene.h"
#include "io/toml_reader.h"
#include "qs/experiments/penetration.h"
#include "qs/experiments/shear.h"

namespace quicksand {

enum class ExperimentKind { penetration, pullout, shear };
// "penetration", "pullout", "shear": the [experiment] kind and the name of its table.
const char* to_string(ExperimentKind kind);
// The command that runs it: "penetrate", "pullout", "shear".
const char* command_name(ExperimentKind kind);

// When the run folder's outputs are written, in simulated time (0 turns frames or images off).
struct ExperimentOutput {
  double frame_interval = 0.25;
  double image_interval = 5.0;
  double checkpoint_interval = 2.0;
  int image_width = 800;  // pixels
  qs::io::ImageField image_field = qs::io::ImageField::bonds;
};

struct ExperimentSpec {
  ExperimentKind kind = ExperimentKind::penetration;
  // The sample folder (penetration, shear) or the penetration's run folder (pullout).
  std::filesystem::path source;
  std::string text;                    // the document before the overrides
  std::vector<std::string> overrides;  // KEY=VALUE, the command's own first
  qs::experiments::PenetrationParams penetration;
  qs::experiments::PulloutParams pullout;
  qs::experiments::ShearParams shear;
  double collapse_time = 100.0;  // shear: relaxation after the collapse, at most (time)
  ExperimentOutput output;
  std::string resolved_toml;  // every key with its value, defaults included
  std::string resolved_json;
};

// Reads and checks the document; throws qs::io::InputError naming the key (or the --set).
ExperimentSpec parse_experiment_spec(ExperimentKind kind, const std::filesystem::path& source,
                                     const std::string& text,
                                     const std::vector<std::string>& overrides);
// The document an experiment command starts from: its [experiment] table.
std::string experiment_document(ExperimentKind kind);
// The kind an experiment document names, when `text` is one (a run folder's checkpoint).
std::optional<ExperimentKind> experiment_kind_of(const std::string& text);

// The keys of [penetration] that the study file shares (docs/study.md): everything but the
// force and the intruder's position, which its grid gives.
void read_penetration_keys(qs::io::TableReader& table, qs::experiments::PenetrationParams& p);

}  // namespace quicksand
