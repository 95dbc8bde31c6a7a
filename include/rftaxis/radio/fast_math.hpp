#pragma once
// Branch-free sin/cos and log kernels that GCC and Clang auto-vectorise at -O2/-O3 without
// -ffast-math: only +, -, *, /, comparisons and selects, no table look-ups and no calls, so a loop
// that applies them element-wise compiles to SIMD code (SSE2, or AVX2 in a target_clones clone).
// Every operation is an IEEE operation in a fixed order, so a result does not depend on the vector
// width the compiler picked (as long as it does not contract a*b+c into an FMA: the default
// x86-64 targets have none, and the AVX2 clones below do not enable it).
//
// fast_sincos (Cody & Waite 1980 reduction; Cephes minimax polynomials, Moshier 1989):
//   n = round(theta 2/pi),  r = theta - n pi/2 with pi/2 split in three parts of 33, 33 and 53 bits
//   (fdlibm's pio2_1, pio2_2, pio2_3), so n * pio2_1 and n * pio2_2 are exact for |n| < 2^20 and
//   r carries an error below 2^-52 |r| + |n| 2^-140;  |r| <= pi/4 (a little more when the rounding
//   of theta 2/pi moves n by one, where the polynomials are still accurate).
//   sin r = r + r z P(z), cos r = 1 - z/2 + z^2 Q(z), z = r^2, degree 13 / 14 (Cephes sin.c).
//   Error: |fast - exact sin/cos of the double theta| <= 2.3e-16 (about 1 ulp) for
//   |theta| <= kFastSincosMaxPhase; tests check it against std::sin/std::cos.
// fast_ln (fdlibm e_log.c, Sun 1993): x = 2^e m, m in [sqrt(2)/2, sqrt(2)), f = m - 1,
//   s = f/(2+f), ln(1+f) = f - f^2/2 + s (f^2/2 + R(s^2)), R a degree-14 minimax polynomial;
//   ln x = e ln2_hi + (ln(1+f) + e ln2_lo). Error below 1 ulp for finite normal x > 0; the callers
//   never pass 0, subnormals, infinities or NaN.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "rftaxis/core/simd.hpp"

namespace rftaxis::radio {

/// Largest |theta| [rad] for which fast_sincos keeps its error bound (2^20 pi/2 is the hard limit).
inline constexpr double kFastSincosMaxPhase = 1.0e6;

/// s = sin(theta), c = cos(theta) to about 1 ulp for |theta| <= kFastSincosMaxPhase.
inline void fast_sincos(double theta, double& s, double& c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: x + kRound - kRound = rint(x), |x| < 2^51
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;  // next 53 bits
  const double t = theta * kTwoOverPi + kRound;
  const double n = t - kRound;
  // The low mantissa bits of t hold n in two's complement: bit 0 and bit 1 give the quadrant.
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(t);
  const double r = ((theta - n * kPio2_1) - n * kPio2_2) - n * kPio2_3;
  const double z = r * r;
  const double sin_r =
      r + r * z *
              (-1.66666666666666307295e-01 +
               z * (8.33333333332211858878e-03 +
                    z * (-1.98412698295895385996e-04 +
                         z * (2.75573136213857245213e-06 +
                              z * (-2.50507477628578072866e-08 + z * 1.58962301576546568060e-10)))));
  const double cos_r =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666665929218e-02 +
           z * (-1.38888888888730564116e-03 +
                z * (2.48015872888517045348e-05 +
                     z * (-2.75573141792967388112e-07 +
                          z * (2.08757008419747316778e-09 + z * -1.13585365213876817300e-11)))));
  // Quadrant n mod 4:  0: (sin r, cos r)   1: (cos r, -sin r)   2: (-sin r, -cos r)   3: (-cos r, sin r).
  // Selected and signed with integer masks (SSE2 has 64-bit and/or/xor/shift), so the compiler
  // sees no branch even where only one of s, c is used.
  const std::uint64_t odd = 0 - (quadrant & 1);  // all ones in quadrants 1 and 3
  const std::uint64_t sin_bits = std::bit_cast<std::uint64_t>(sin_r);
  const std::uint64_t cos_bits = std::bit_cast<std::uint64_t>(cos_r);
  const std::uint64_t a = (cos_bits & odd) | (sin_bits & ~odd);
  const std::uint64_t b = (sin_bits & odd) | (cos_bits & ~odd);
  s = std::bit_cast<double>(a ^ ((quadrant & 2) << 62));
  c = std::bit_cast<double>(b ^ (((quadrant + 1) & 2) << 62));
}

/// Natural logarithm of a finite normal x > 0, to below 1 ulp.
inline double fast_ln(double x) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, high 32 bits (e * kLn2Hi exact)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  constexpr double kSqrt2 = 1.41421356237309514547;
  constexpr double kTwo52 = 4503599627370496.0;  // 2^52
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // Biased exponent as a double without an int64 -> double conversion (SSE2/AVX2 have none):
  // the bit pattern of 2^52 + e is 0x4330000000000000 | e.
  const double biased = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ULL) - kTwo52;
  const std::uint64_t mantissa = (bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL;  // m in [1, 2)
  // m > sqrt 2: halve m (exponent field - 1, exact) and add 1 to e. Masks, not branches.
  const std::uint64_t high = 0 - static_cast<std::uint64_t>(std::bit_cast<double>(mantissa) > kSqrt2);
  const double m = std::bit_cast<double>(mantissa - (high & 0x0010000000000000ULL));
  const double e = (biased - 1023.0) + std::bit_cast<double>(high & 0x3FF0000000000000ULL);  // + 1 or + 0
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double t1 = w * (3.999999999940941908e-01 + w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
  const double t2 = z * (6.666666666666735130e-01 +
                         w * (2.857142874366239149e-01 + w * (1.818357216161805012e-01 + w * 1.479819860511658591e-01)));
  const double r = t2 + t1;
  const double hfsq = 0.5 * f * f;
  return e * kLn2Hi - ((hfsq - (s * (hfsq + r) + e * kLn2Lo)) - f);
}

/// 10 log10(x) [dB] of a finite normal x > 0; error below 2 ulp of the result plus 1e-16 dB.
inline double fast_ratio_to_db(double x) {
  constexpr double kTenOverLn10 = 4.34294481903251827651;  // 10 / ln 10
  return kTenOverLn10 * fast_ln(x);
}

// Lanes4, load4, store4 and combine4 (core/simd.hpp), here as the kernels above always named them.
using simd::combine4;
using simd::Lanes4;
using simd::load4;
using simd::store4;

/// sum_i v[i] over n = 4m values, in four running sums (v[i] into lane i mod 4) combined by
/// combine4: a fixed order, hence the same bits whatever the SIMD width.
inline double sum_in_four_lanes(const double* v, std::size_t n) {
  Lanes4 acc = {0.0, 0.0, 0.0, 0.0}, x;
  for (std::size_t b = 0; b < n; b += 4) {
    load4(x, v + b);
    acc += x;
  }
  return combine4(acc);
}

}  // namespace rftaxis::radio

