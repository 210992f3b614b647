#include "io/memory.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <limits>

#include "io/error.h"

namespace qs::io {

std::uint64_t machine_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  std::uint64_t bytes = pages > 0 && page > 0
                            ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page)
                            : std::numeric_limits<std::uint64_t>::max();
  // cgroup v2: "max" or a number of bytes.
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  std::uint64_t cgroup = 0;
  if (limit >> cgroup && cgroup > 0 && cgroup < bytes) bytes = cgroup;
  return bytes;
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) {
    bytes /= 1024.0;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

void check_memory(std::uint64_t discs, const std::string& where) {
  const double need = static_cast<double>(discs) * static_cast<double>(memory_per_disc);
  const std::uint64_t have = machine_memory();
  if (need > static_cast<double>(have)) {
    throw InputError(where + ": " + std::to_string(discs) + " discs need about " +
                     format_bytes(need) +
                     " of memory (estimate: " + format_bytes(static_cast<double>(memory_per_disc)) +
                     " a disc), more than this machine's " +
                     format_bytes(static_cast<double>(have)) + " (expected fewer discs)");
  }
}

}  // namespace qs::io
