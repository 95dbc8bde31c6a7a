#include "rftaxis/experiment/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"

namespace rftaxis::experiment {
namespace {

// Hyndman-Fan 7 on sorted values, as Quantiles::quantile (inf sorts last and is not interpolated).
double sorted_quantile(const std::vector<double>& v, double q) {
  const double h = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  if (v[lo] == v[hi] || std::isinf(v[hi])) return h == static_cast<double>(lo) ? v[lo] : v[hi];
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw Error("normal_quantile: p must be in (0, 1)");
  // Acklam (2003), coefficients of the central and tail rational approximations.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x = 0.0;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

ConfidenceInterval wilson_interval(std::uint64_t successes, std::uint64_t n, double confidence) {
  if (n == 0 || successes > n) throw Error("wilson_interval: need 0 <= successes <= n, n >= 1");
  const double z = normal_quantile(0.5 + 0.5 * confidence), z2 = z * z;
  const double nn = static_cast<double>(n), p = static_cast<double>(successes) / nn;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  // At k = 0 (k = n) the lower (upper) end is exactly 0 (1); say so rather than leave rounding.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == n ? 1.0 : std::min(1.0, centre + half)};
}

ConfidenceInterval bootstrap_quantile_interval(std::span<const double> values, double q, std::uint64_t seed,
                                               int resamples, double confidence) {
  if (values.empty() || resamples < 1) throw Error("bootstrap_quantile_interval: no values");
  Rng rng(seed);
  std::vector<double> resample(values.size()), stats;
  stats.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (auto& v : resample) v = values[rng.below(values.size())];
    std::sort(resample.begin(), resample.end());
    stats.push_back(sorted_quantile(resample, q));
  }
  std::sort(stats.begin(), stats.end());
  const double tail = 0.5 * (1 - confidence);
  return {sorted_quantile(stats, tail), sorted_quantile(stats, 1 - tail)};
}

}  // namespace rftaxis::experiment
