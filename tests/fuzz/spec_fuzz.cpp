// libFuzzer target: any bytes as a preparation file and as a study file (lines starting with
// "--set " are overrides) give a spec or an InputError, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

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
  return 0;
}
