// libFuzzer target: any bytes as a particle file ("x y r" lines) give discs or an InputError
// naming the line and column, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/error.h"
#include "io/particles.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::vector<std::string> origin;
    const auto discs = qs::io::parse_particle_text(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.txt", &origin);
    if (discs.empty() || origin.size() != discs.size()) __builtin_trap();
    for (const qs::DiscDef& d : discs) {
      if (!(d.radius > 0.0)) __builtin_trap();
    }
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
