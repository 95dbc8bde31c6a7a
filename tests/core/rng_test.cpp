#include "rftaxis/core/rng.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

namespace rftaxis {
namespace {

// ---- known outputs: the "bit-identical on every platform" claim of rng.hpp ----
// A reference implementation written out from the authors' public C code (prng.di.unimi.it:
// splitmix64.c, xoshiro256starstar.c), checked first against published test vectors, then used to
// check Rng. The hex literals for seeds 0 and 42 below were computed with an independent Python
// transcription of the same two algorithms (which reproduces the published vectors), not by
// printing Rng; the reference implementation checks them again here.
std::uint64_t ref_splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
struct RefXoshiro256ss {
  std::array<std::uint64_t, 4> s;
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
  static RefXoshiro256ss seeded(std::uint64_t seed) {  // rng.hpp: state = 4 SplitMix64 outputs
    RefXoshiro256ss r{};
    for (auto& w : r.s) w = ref_splitmix64(seed);
    return r;
  }
};

TEST(RngKnownOutputs, ReferenceMatchesPublishedVectors) {
  // SplitMix64 from 1234567 (the vector of the Rust rand_xoshiro crate's SplitMix64 test).
  std::uint64_t x = 1234567;
  for (std::uint64_t want : {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                             4593380528125082431ULL, 16408922859458223821ULL})
    EXPECT_EQ(ref_splitmix64(x), want);
  // xoshiro256** from the state {1, 2, 3, 4} (the same crate's Xoshiro256StarStar test).
  RefXoshiro256ss r{{1, 2, 3, 4}};
  for (std::uint64_t want : {11520ULL, 0ULL, 1509978240ULL, 1215971899390074240ULL, 1216172134540287360ULL,
                             607988272756665600ULL})
    EXPECT_EQ(r.next(), want);
}

TEST(RngKnownOutputs, EngineIsSplitMixSeededXoshiro256StarStar) {
  // mix64 is SplitMix64's output function: mix64(x) = the next SplitMix64 output from state x.
  for (std::uint64_t v : {0ULL, 1ULL, 1234567ULL, ~0ULL}) {
    std::uint64_t state = v;
    EXPECT_EQ(mix64(v), ref_splitmix64(state));
  }
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  // Seed 0 and 42: the first outputs, literally and against the reference for a longer stretch.
  const std::array<std::uint64_t, 4> seed0{0x99ec5f36cb75f2b4ULL, 0xbf6e1f784956452aULL, 0x1a5f849d4933e6e0ULL,
                                           0x6aa594f1262d2d2cULL};
  const std::array<std::uint64_t, 4> seed42{0x15780b2e0c2ec716ULL, 0x6104d9866d113a7eULL, 0xae17533239e499a1ULL,
                                            0xecb8ad4703b360a1ULL};
  for (auto [seed, want] : {std::pair{0ULL, seed0}, std::pair{42ULL, seed42}}) {
    Rng rng(seed);
    RefXoshiro256ss ref = RefXoshiro256ss::seeded(seed);
    for (std::uint64_t w : want) {
      EXPECT_EQ(ref.next(), w) << "seed " << seed;
      EXPECT_EQ(rng(), w) << "seed " << seed;
    }
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(rng(), ref.next()) << "seed " << seed << ", output " << i + 4;
  }
}

TEST(RngKnownOutputs, UniformNormalAndBelowTransforms) {
  // uniform() = (x >> 11) 2^-53: exact in binary64, so these are the engine's outputs, shifted.
  {
    Rng rng(42);
    RefXoshiro256ss ref = RefXoshiro256ss::seeded(42);
    for (double want : {0x1.5780b2e0c2ec0p-4, 0x1.84136619b444ep-2, 0x1.5c2ea66473c93p-1, 0x1.d9715a8e0766cp-1}) {
      EXPECT_EQ(static_cast<double>(ref.next() >> 11) * 0x1.0p-53, want);
      EXPECT_EQ(rng.uniform(), want);
    }
  }
  // normal() = sqrt(-2 ln(1 - U1)) cos(2 pi U2), two engine outputs each. Expected values computed
  // with 200-bit arithmetic (mpmath), rounding to binary64 after each operation as C++ does
  // (log and cos correctly rounded; sqrt, *, - are exactly rounded by IEEE 754). The bit pattern
  // therefore holds wherever std::log and std::cos round these arguments correctly (glibc does);
  // a libm that is off by an ulp here would change the last bit, which this test would report.
  {
    Rng rng(42);
    for (double want : {-0x1.368a97c38507cp-2, 0x1.58040c37f1762p+0, 0x1.88aa35330a92cp-2, 0x1.dfb989fa22575p-1})
      EXPECT_EQ(rng.normal(), want);
  }
  // below(10) by Lemire's method: floor(x * 10 / 2^64) when no rejection is needed.
  {
    Rng rng(42);
    for (std::uint64_t want : {0, 3, 6, 9, 9, 7}) EXPECT_EQ(rng.below(10), want);
  }
}

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a(), b());
}

TEST(Rng, DerivedSeedsDiffer) {
  EXPECT_NE(derive_seed(1, std::uint64_t{0}), derive_seed(1, std::uint64_t{1}));
  EXPECT_NE(derive_seed(1, Stream::kMotor), derive_seed(1, Stream::kSensor));
  EXPECT_NE(derive_seed(1, "node:a"), derive_seed(1, "node:b"));
}

// Moments of N(0,1): mean 0 (s.e. 1/sqrt(n)), variance 1 (s.e. sqrt(2/n)); 5 standard errors.
TEST(Rng, NormalMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
}

// U[0,1): mean 1/2 (s.e. sqrt(1/12/n)), and below(n) hits every value with frequency 1/n.
TEST(Rng, UniformAndBelow) {
  Rng rng(9);
  const int n = 120000;
  double sum = 0;
  int counts[6] = {};
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    ++counts[rng.below(6)];
  }
  EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  const double p = 1.0 / 6.0, se = std::sqrt(p * (1 - p) / n);
  for (int c : counts) EXPECT_NEAR(static_cast<double>(c) / n, p, 5 * se);
}

}  // namespace
}  // namespace rftaxis
