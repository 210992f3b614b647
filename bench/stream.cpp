// A STREAM-like measurement of this machine's memory bandwidth (McCalpin's copy and triad on
// arrays much larger than the caches), for the solver's roofline (bench/README.md).
// usage: qs_stream [MiB per array, default 256] [repetitions, default 10]
// Prints the best copy and triad bandwidth in GB/s (bytes counted as STREAM does: 16 per copy
// element, 24 per triad element; write-allocate traffic not counted).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 10;
  const std::size_t n = mib * 1024 * 1024 / sizeof(double);
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.0);
  const double s = 3.0;
  double best_copy = 1e300, best_triad = 1e300;
  using Clock = std::chrono::steady_clock;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i)
      c[i] = a[i];
    auto t1 = Clock::now();
    for (std::size_t i = 0; i < n; ++i)
      a[i] = b[i] + s * c[i];
    auto t2 = Clock::now();
    best_copy = std::min(best_copy, std::chrono::duration<double>(t1 - t0).count());
    best_triad = std::min(best_triad, std::chrono::duration<double>(t2 - t1).count());
  }
  double check = 0.0;
  for (std::size_t i = 0; i < n; i += 4096)
    check += a[i] + c[i];
  std::printf("array_mib %zu\ncopy_gb_per_s %.2f\ntriad_gb_per_s %.2f\ncheck %.1f\n", mib,
              16.0 * static_cast<double>(n) / best_copy * 1e-9,
              24.0 * static_cast<double>(n) / best_triad * 1e-9, check);
  return 0;
}
