// libFuzzer target: any payload, wrapped in a valid checkpoint header and checksum (so that the
// fuzzer reaches the decoder rather than the checksum test), must decode or give an InputError,
// never a crash or a huge allocation.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/checkpoint.h"
#include "io/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file =
      qs::io::checkpoint_file_of_payload({reinterpret_cast<const char*>(data), size});
  try {
    const qs::io::Checkpoint c = qs::io::decode_checkpoint(file, "fuzz.qsc");
    // A decoded checkpoint re-encodes to the same bytes.
    if (qs::io::encode_checkpoint(c) != file) __builtin_trap();
  } catch (const qs::io::InputError&) {
  }
  return 0;
}
