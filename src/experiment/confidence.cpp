#include "rftaxis/experiment/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "rftaxis/calibrate/intervals.hpp"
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

double normal_quantile(double p) { return calibrate::normal_quantile(p); }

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
