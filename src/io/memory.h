// Limits checked before anything is allocated (docs/reliability.md, "Limits up front"): a scene is
// refused when its discs would need more memory than the machine has.
#pragma once

#include <cstdint>
#include <string>

namespace qs::io {

// Bytes a disc needs while a run steps, with its contacts, the solver's rows and the checkpoint
// being written: 1.3 to 1.5 KiB measured on lattices of 10^5 and 10^6 discs with 0.3 to 1
// contacts a disc (bench/memory.sh, bench/results/vm/memory.md), rounded up for the three or so
// contacts a disc of a dense random packing has.
inline constexpr std::uint64_t memory_per_disc = 2048;

// Physical memory, or the control group's limit when lower (bytes).
std::uint64_t machine_memory();

// Throws InputError "WHERE: N discs need about X of memory (2 KiB a disc), more than this
// machine's Y" when discs * memory_per_disc exceeds machine_memory().
void check_memory(std::uint64_t discs, const std::string& where);

// "1.5 GiB", "812 MiB": bytes for a message.
std::string format_bytes(double bytes);

}  // namespace qs::io
