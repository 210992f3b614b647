// The project's own random number generator and distributions.
//
// Standard-library distributions are implementation-defined and differ between libstdc++ and
// libc++, so every random number that reaches the state comes from here: PCG32 (O'Neill 2014,
// "PCG: a family of simple fast space-efficient statistically good algorithms", XSH-RR variant)
// with our own bounded-integer and uniform-real draws. Seeds for independent purposes are
// derived by hashing (base seed, purpose, index) with splitmix64.
#pragma once

#include <cstdint>

namespace qs {

// splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A seed for one purpose (a "stream"), derived from a base seed. Different (purpose, index)
// pairs give statistically independent generators.
constexpr std::uint64_t derive_seed(std::uint64_t base, std::uint64_t purpose,
                                    std::uint64_t index = 0) {
  return mix64(mix64(mix64(base) ^ purpose) ^ index);
}

class Rng {
 public:
  Rng() : Rng(0) {}
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0x14057b7ef767814fULL) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }

  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform integer in [0, bound), bound >= 1, without modulo bias (Lemire 2019,
  // "Fast random integer generation in an interval", with rejection).
  std::uint32_t uniform_below(std::uint32_t bound) {
    std::uint64_t m = std::uint64_t{next_u32()} * bound;
    auto low = static_cast<std::uint32_t>(m);
    if (low < bound) {
      const std::uint32_t threshold = (0u - bound) % bound;
      while (low < threshold) {
        m = std::uint64_t{next_u32()} * bound;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32u);
  }

  // Uniform double in [0, 1) with 53 random bits.
  double uniform() {
    const std::uint64_t hi = next_u32();
    const std::uint64_t lo = next_u32();
    const std::uint64_t bits = ((hi << 32u) | lo) >> 11u;
    return static_cast<double>(bits) * (1.0 / 9007199254740992.0);
  }

  // Uniform double in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  // Raw generator words, for checkpoints.
  std::uint64_t state_word() const { return state_; }
  std::uint64_t increment_word() const { return inc_; }
  void restore(std::uint64_t state, std::uint64_t increment) {
    state_ = state;
    inc_ = increment;
  }

  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  std::uint64_t state_;
  std::uint64_t inc_;
};

}  // namespace qs
