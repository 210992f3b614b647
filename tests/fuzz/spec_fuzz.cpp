// libFuzzer target: any bytes as a preparation file, a study file and an experiment's document
// (penetration, pull-out, shear: what a run folder's checkpoint carries; lines starting with
// "--set " are overrides) give a spec or an InputError, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "experiment_spec.h"
#include "fuzz_input.h"
#include "io/error.h"
#include "prepare_spec.h"
#include "study_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const qs::fuzz::DocumentWithOverrides input =
      qs::fuzz::split_overrides({reinterpret_cast<const char*>(data), size});
  try {
    quicksand::parse_prepare_spec(input.document, "fuzz_prepare.toml", input.overrides);
  } catch (const qs::io::InputError&) {
  }
  try {
    quicksand::parse_study_spec(input.document, "fuzz_study.toml", input.overrides);
  } catch (const qs::io::InputError&) {
  }
  quicksand::experiment_kind_of(input.document);
  for (const quicksand::ExperimentKind kind :
       {quicksand::ExperimentKind::penetration, quicksand::ExperimentKind::pullout,
        quicksand::ExperimentKind::shear}) {
    try {
      quicksand::parse_experiment_spec(kind, "fuzz_sample", input.document, input.overrides);
    } catch (const qs::io::InputError&) {
    }
  }
  return 0;
}
