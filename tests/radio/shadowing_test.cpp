// Gudmundson shadowing: statistics over independent realisations at fixed points.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/radio/shadowing.hpp"

namespace rftaxis::radio {
namespace {

struct PairStats {
  double var_a, var_b, corr;
};

PairStats ensemble(const ShadowingSpec& spec, int dims, const Vec3& a, const Vec3& b, int realisations,
                   std::uint64_t seed) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int r = 0; r < realisations; ++r) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(r)));
    const auto s = CorrelatedShadowing::realize(spec, dims, rng);
    const double x = s.value_db(a), y = s.value_db(b);
    sa += x; sb += y; saa += x * x; sbb += y * y; sab += x * y;
  }
  const double n = realisations;
  const double va = saa / n - (sa / n) * (sa / n), vb = sbb / n - (sb / n) * (sb / n);
  const double cov = sab / n - (sa / n) * (sb / n);
  return {va, vb, cov / std::sqrt(va * vb)};
}

// Radial law of r = |k| d_c for the multivariate Cauchy spectrum, and the isotropic average of
// cos(k.d) at fixed r: J0 in 2D, sinc in 3D.
double radial_density(int dims, double r) {
  return dims == 2 ? r / std::pow(1 + r * r, 1.5) : (4 / kPi) * r * r / ((1 + r * r) * (1 + r * r));
}
double isotropic_cos(int dims, double x) {
  if (dims == 2) return std::cyl_bessel_j(0.0, x);
  return x == 0 ? 1.0 : std::sin(x) / x;
}
double tail_probability(int dims, double R) {
  return dims == 2 ? 1 / std::sqrt(1 + R * R) : 1 - (2 / kPi) * (std::atan(R) - R / (1 + R * R));
}
// T(m) = int_R^inf p(r) cos-average(r m) dr by Simpson's rule to r = 4000 (the rest is < 1e-4).
double tail_covariance(int dims, double R, double m) {
  const double hi = 4000, step = 0.01;
  const int n = 2 * static_cast<int>((hi - R) / step / 2);
  const double h = (hi - R) / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = R + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * radial_density(dims, r) * isotropic_cos(dims, r * m);
  }
  return sum * h / 3;
}

// Theory: Var S = sigma^2; corr(m d_c) = (e^{-m} - T(m)) / (1 - P) with the band limit R (exactly
// e^{-m} without one). Tolerances: 5 standard errors. s.e.(sample variance) = sigma^2 sqrt(2/(n-1))
// for a Gaussian; s.e.(Pearson r) = (1 - rho^2)/sqrt(n - 1) (Fisher).
void expect_gudmundson(int dims, const Vec3& direction, double min_scale_m) {
  ShadowingSpec spec{6.0, 3.0, 256};
  spec.min_scale_m = min_scale_m;
  const double scale = spec.effective_min_scale_m();
  const double R = scale > 0 ? 2 * kPi * spec.correlation_m / scale : 0.0;
  const double P = R > 0 ? tail_probability(dims, R) : 0.0;
  const int n = 4000;
  const Vec3 origin(1.7, -2.3, dims == 3 ? 0.9 : 0.0);
  for (double multiple : {1.0, 2.0}) {
    const Vec3 other = origin + multiple * spec.correlation_m * direction.normalized();
    const auto st = ensemble(spec, dims, origin, other, n, 77 + static_cast<std::uint64_t>(multiple));
    const double var = spec.sigma_db * spec.sigma_db;
    EXPECT_NEAR(st.var_a, var, 5 * var * std::sqrt(2.0 / (n - 1)));
    EXPECT_NEAR(st.var_b, var, 5 * var * std::sqrt(2.0 / (n - 1)));
    const double rho = R > 0 ? (std::exp(-multiple) - tail_covariance(dims, R, multiple)) / (1 - P) : std::exp(-multiple);
    EXPECT_NEAR(st.corr, rho, 5 * (1 - rho * rho) / std::sqrt(n - 1.0)) << "at " << multiple << " x d_c";
  }
}

TEST(Shadowing, ExactGudmundsonSigmaAndCorrelation2D) { expect_gudmundson(2, Vec3(1, 0.5, 0), 0.0); }
TEST(Shadowing, ExactGudmundsonSigmaAndCorrelation3D) { expect_gudmundson(3, Vec3(0.3, -1, 0.8), 0.0); }
TEST(Shadowing, BandLimitedSigmaAndCorrelation2D) { expect_gudmundson(2, Vec3(1, 0.5, 0), -1.0); }
TEST(Shadowing, BandLimitedSigmaAndCorrelation3D) { expect_gudmundson(3, Vec3(0.3, -1, 0.8), -1.0); }

// The band limit removes the sub-scale roughness: over min_scale/20 the field changes by far less
// than the exact model's, whose increments have variance 2 sigma^2 (1 - e^{-d/d_c}) ~ 2 sigma^2 d/d_c.
TEST(Shadowing, BandLimitMakesTheLocalMeanSmooth) {
  ShadowingSpec exact{6.0, 3.0, 256}, limited{6.0, 3.0, 256};
  exact.min_scale_m = 0.0;
  const double d = limited.effective_min_scale_m() / 20;
  double sum_exact = 0, sum_limited = 0;
  const int n = 2000;
  for (int r = 0; r < n; ++r) {
    Rng a(derive_seed(9, static_cast<std::uint64_t>(r))), b(derive_seed(9, static_cast<std::uint64_t>(r)));
    const auto se = CorrelatedShadowing::realize(exact, 2, a), sl = CorrelatedShadowing::realize(limited, 2, b);
    const Vec3 x(1, 1, 0), y(1 + d, 1, 0);
    sum_exact += std::pow(se.value_db(x) - se.value_db(y), 2);
    sum_limited += std::pow(sl.value_db(x) - sl.value_db(y), 2);
  }
  EXPECT_LT(sum_limited, 0.25 * sum_exact);
}

TEST(Shadowing, DeterministicInSpaceAndSeed) {
  const ShadowingSpec spec{4.0, 2.0, 128};
  Rng r1(5), r2(5), r3(6);
  const auto a = CorrelatedShadowing::realize(spec, 2, r1);
  const auto b = CorrelatedShadowing::realize(spec, 2, r2);
  const auto c = CorrelatedShadowing::realize(spec, 2, r3);
  const Vec3 x(3.3, 4.4, 0);
  // In space: the value at x is a function of x alone, whatever was asked for before (no hidden
  // state between evaluations) and in a copy of the realisation.
  const double first = a.value_db(x);
  for (double t = 0; t < 10; t += 0.7) (void)a.value_db(Vec3(t, 10 - t, 0));
  EXPECT_EQ(a.value_db(x), first);
  const CorrelatedShadowing copy = a;
  EXPECT_EQ(copy.value_db(x), first);
  // In seed: the same seed gives the same field, another seed another one.
  EXPECT_EQ(b.value_db(x), first);
  EXPECT_NE(c.value_db(x), first);
}

// The grid evaluation (angle addition per component) against value_db point by point, to rounding:
// per component the arguments differ by at most 4 eps (|k_x x| + |k_y y| + |k_z z| + |phi|) (their
// sums rounded in another grouping) and each sine and cosine is within 2.3e-16 of the exact value
// (fast_math.hpp), the product formula adding 4 of those and 3 roundings; the two sums of M terms
// of magnitude <= 1 differ by at most 2 M^2 eps more. A sign slip in the formula is off by O(sigma).
void expect_grid_equals_points(int dims, double z) {
  Rng rng(41);
  const ShadowingSpec spec{4.0, 5.0, 256};
  const auto s = CorrelatedShadowing::realize(spec, dims, rng);
  std::vector<double> xs, ys;
  for (double x = -3.0; x <= 31.0; x += 0.37) xs.push_back(x);
  for (double y = 0.0; y <= 17.0; y += 0.53) ys.push_back(y);
  std::vector<double> grid(xs.size() * ys.size());
  s.values_on_grid_db(xs, ys, z, grid);
  const double eps = std::numeric_limits<double>::epsilon();
  const auto m = static_cast<double>(s.phase().size());
  double worst = 0.0;
  for (std::size_t j = 0; j < ys.size(); ++j)
    for (std::size_t i = 0; i < xs.size(); ++i) {
      double bound = 2.0 * m * m * eps;
      for (std::size_t c = 0; c < s.phase().size(); ++c)
        bound += 4.0 * eps * (std::abs(s.kx()[c] * xs[i]) + std::abs(s.ky()[c] * ys[j]) + std::abs(s.kz()[c] * z) +
                              std::abs(s.phase()[c])) +
                 6.0 * 2.3e-16 + 3.0 * eps;
      bound *= s.amplitude_db();
      const double diff = std::abs(grid[j * xs.size() + i] - s.value_db(Vec3(xs[i], ys[j], z)));
      EXPECT_LE(diff, bound) << "at (" << xs[i] << ", " << ys[j] << ", " << z << ")";
      worst = std::max(worst, diff / bound);
    }
  std::printf("%dD grid of %zu points: worst difference %.3g of the bound\n", dims, grid.size(), worst);
}

TEST(Shadowing, GridEvaluationEqualsPointsUpToRounding2D) { expect_grid_equals_points(2, 0.0); }
TEST(Shadowing, GridEvaluationEqualsPointsUpToRounding3D) { expect_grid_equals_points(3, 2.5); }

// The ascent's central-difference probes (angle addition with cos and sin of k h per component)
// against value_db at x +- h e_i, to the same kind of rounding bound as the grid (the arguments
// grouped differently, |k h| added, every sine and cosine within 2.3e-16).
TEST(Shadowing, ProbesEqualPointsUpToRounding) {
  for (const int dims : {2, 3}) {
    Rng rng(43);
    const auto s = CorrelatedShadowing::realize(ShadowingSpec{4.0, 5.0, 256}, dims, rng);
    const double h = 0.025, eps = std::numeric_limits<double>::epsilon();
    const auto steps = s.probe_steps(h, dims);
    const auto m = static_cast<double>(s.phase().size());
    for (const Vec3& x : {Vec3(1.0, 2.0, 0.0), Vec3(25.3, 14.9, dims == 3 ? 1.7 : 0.0), Vec3(-7.5, 0.3, 0.0)}) {
      std::vector<double> out(2 * static_cast<std::size_t>(dims));
      s.probes_db(x, steps, out);
      for (int i = 0; i < dims; ++i)
        for (const double sign : {1.0, -1.0}) {
          Vec3 p = x;
          p[i] += sign * h;
          double bound = 2.0 * m * m * eps;
          for (std::size_t c = 0; c < s.phase().size(); ++c) {
            const double k[3] = {s.kx()[c], s.ky()[c], s.kz()[c]};
            bound += 4.0 * eps *
                         (std::abs(k[0] * p.x()) + std::abs(k[1] * p.y()) + std::abs(k[2] * p.z()) +
                          std::abs(s.phase()[c]) + std::abs(k[i] * h)) +
                     6.0 * 2.3e-16 + 3.0 * eps;
          }
          bound *= s.amplitude_db();
          const double got = out[static_cast<std::size_t>(2 * i + (sign > 0 ? 0 : 1))];
          EXPECT_NEAR(got, s.value_db(p), bound) << dims << "D, axis " << i << ", sign " << sign;
        }
    }
  }
}

TEST(Shadowing, NoShadowingIsZero) {
  const CorrelatedShadowing none;
  EXPECT_EQ(none.value_db(Vec3(1, 2, 3)), 0.0);
}

}  // namespace
}  // namespace rftaxis::radio
