// libFuzzer target: any bytes as a scene file (and, from the first byte, as --set overrides and
// a particle file) must give a Scene or an InputError, never a crash, hang or leak.
// Build: cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DQS_FUZZ=ON; run:
// build-fuzz/tests/fuzz/qs_scene_fuzz -max_total_time=20 examples/
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_input.h"
#include "io/error.h"
#include "io/particles.h"
#include "io/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    qs::io::parse_particle_text(text, "fuzz.txt");
  } catch (const qs::io::InputError&) {
  }
  // Lines starting with "--set " become overrides; the rest is the scene.
  const qs::fuzz::DocumentWithOverrides input = qs::fuzz::split_overrides(text);
  std::vector<qs::io::Override> overrides;
  for (const std::string& o : input.overrides)
    overrides.push_back({o});
  try {
    const qs::io::Scene s = qs::io::parse_scene(input.document, "fuzz.toml", overrides);
    // Make the discs only when that is cheap, so that the fuzzer explores the parser.
    std::int64_t discs = 0;
    for (const auto& b : s.particles) {
      if (b.kind == qs::io::ParticleKind::file) return 0;
      discs += b.count * (b.kind == qs::io::ParticleKind::box_fill ? b.max_attempts / 10 + 1 : 1);
    }
    if (discs <= 2000) qs::io::build_world(s, qs::io::make_discs(s));
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
