// libFuzzer target: a prepared sample's folder (io/sample_folder.h). The bytes before the first
// NUL are summary.json; the rest is sample.qsc's payload, wrapped in a valid header and checksum
// (and, when the first byte is odd, taken as the whole file, header included). Either reads back
// or gives an InputError, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/checkpoint.h"
#include "io/error.h"
#include "io/sample_folder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = bytes.find('\0');
  const std::string_view summary = bytes.substr(0, nul);
  const std::string_view rest = nul == std::string_view::npos ? "" : bytes.substr(nul + 1);
  const bool whole = size > 0 && (data[0] & 1u) != 0;
  const std::string checkpoint =
      whole ? std::string(rest) : qs::io::checkpoint_file_of_payload(rest);
  try {
    const qs::io::SampleFolder s = qs::io::parse_sample_folder(checkpoint, summary, "fuzz");
    if (static_cast<std::size_t>(s.particles) != s.checkpoint.model.radius.size()) {
      __builtin_trap();
    }
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
