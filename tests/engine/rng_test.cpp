#include <gtest/gtest.h>

#include <vector>

#include "../../src/engine/solver.h"
#include "qs/rng.h"

namespace qs {
namespace {

// Reference output of the PCG32 demo program (pcg32_srandom_r(&rng, 42, 54)) from the PCG
// paper's distribution: the first six 32-bit words.
TEST(Rng, MatchesPcg32ReferenceSequence) {
  Rng rng(42, 54);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                    0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected)
    EXPECT_EQ(rng.next_u32(), e);
}

TEST(Rng, UniformBelowIsUnbiased) {
  // 7 bins, 70000 draws: each count is binomial(70000, 1/7), sd ~ 92.6. Five sd either way.
  Rng rng(7);
  int bins[7] = {};
  for (int i = 0; i < 70000; ++i)
    ++bins[rng.uniform_below(7)];
  for (int b : bins)
    EXPECT_NEAR(b, 10000, 463);
}

TEST(Rng, UniformRealIsInUnitIntervalWithMeanOneHalf) {
  Rng rng(3);
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // The mean of n uniforms has sd 1/sqrt(12 n) ~ 9.1e-4; five sd.
  EXPECT_NEAR(sum / n, 0.5, 4.6e-3);
}

TEST(Rng, ShuffleIsAPermutationAndSeedDetermined) {
  std::vector<std::uint32_t> a(100), b(100);
  for (std::uint32_t i = 0; i < 100; ++i)
    a[i] = b[i] = i;
  Rng r1(11), r2(11);
  detail::shuffle(a, r1);
  detail::shuffle(b, r2);
  EXPECT_EQ(a, b);
  std::vector<int> seen(100, 0);
  for (auto v : a)
    ++seen[v];
  for (int s : seen)
    EXPECT_EQ(s, 1);
  // Every position is equally likely to receive element 0: over 7000 shuffles of 7 elements,
  // each position count is binomial(7000, 1/7), sd ~ 29.3.
  int where[7] = {};
  Rng r3(5);
  for (int k = 0; k < 7000; ++k) {
    std::vector<std::uint32_t> p = {0, 1, 2, 3, 4, 5, 6};
    detail::shuffle(p, r3);
    for (int i = 0; i < 7; ++i) {
      if (p[i] == 0) ++where[i];
    }
  }
  for (int w : where)
    EXPECT_NEAR(w, 1000, 147);
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(derive_seed(1, 1, 0), derive_seed(1, 1, 1));
  EXPECT_NE(derive_seed(1, 1, 0), derive_seed(1, 2, 0));
}

// The seeds every stream is drawn from must not change between versions (results are reproduced
// from a seed): mix64 is splitmix64's output function, whose first value from state 0 is the
// published 0xe220a8397b1dcdaf, and derive_seed(9, 4, 2) = mix64(mix64(mix64(9) ^ 4) ^ 2), computed
// with an independent implementation of the same formula.
TEST(Rng, SeedsAreTheSplitmix64Values) {
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(derive_seed(9, 4, 2), 0x124e1fcf0ffccc80ULL);
}

}  // namespace
}  // namespace qs
