// libFuzzer target: any payload, wrapped in a valid checkpoint header and checksum (so that the
// fuzzer reaches the decoder rather than the checksum test), must decode or give an InputError,
// never a crash or a huge allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/checkpoint.h"
#include "io/error.h"

namespace {

void put(std::string& out, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k)
    out += static_cast<char>((v >> (8 * k)) & 0xffu);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string payload(reinterpret_cast<const char*>(data), size);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : payload) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  std::string file = "QSCHECK\n";
  put(file, qs::io::checkpoint_version, 4);
  put(file, 0, 4);
  put(file, payload.size(), 8);
  file += payload;
  put(file, h, 8);
  try {
    const qs::io::Checkpoint c = qs::io::decode_checkpoint(file, "fuzz.qsc");
    // A decoded checkpoint re-encodes to the same bytes.
    if (qs::io::encode_checkpoint(c) != file) __builtin_trap();
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
