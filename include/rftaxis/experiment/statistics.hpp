#pragma once
// Statistics for experiments and for the tolerances of statistical checks (tests, `rftaxis paper`):
// sample moments with their standard errors, the binomial standard error of a difference of two
// success rates, an ordinary least-squares slope, and streaming quantiles.
#include <concepts>
#include <cstdint>
#include <span>
#include <vector>

#include "rftaxis/core/rng.hpp"

namespace rftaxis::experiment {

/// Moments of a sample x_1..x_N (N >= 2) and their standard errors.
struct SampleMoments {
  std::size_t count = 0;      ///< N
  double mean = 0.0;          ///< xbar
  double variance = 0.0;      ///< unbiased sample variance s^2 = sum (x - xbar)^2 / (N - 1)
  double se_mean = 0.0;       ///< s.e. of the mean, sqrt(s^2 / N)
  double se_var_gauss = 0.0;  ///< s.e. of s^2 for Gaussian data: s^2 sqrt(2 / (N - 1))
  double se_var = 0.0;        ///< s.e. of s^2 for any distribution: sqrt((m4 - s^4) / N), m4 central
};
/// Throws Error when fewer than two values are given.
SampleMoments sample_moments(std::span<const double> x);

/// Binomial standard error of the difference of two independent success rates,
/// sqrt(p1 (1 - p1) / n1 + p2 (1 - p2) / n2), floored at 1e-6 so that a difference between two
/// rates of 0 or 1 is still compared with something positive. Throws Error when n1 or n2 is 0.
double success_rate_se_difference(double p1, std::uint64_t n1, double p2, std::uint64_t n2);

/// Anything with a success rate over a number of runs (MonteCarloSummary).
template <class T>
concept SuccessRateSummary = requires(const T& t) {
  { t.success_rate() } -> std::convertible_to<double>;
  { t.runs } -> std::convertible_to<std::uint64_t>;
};
/// success_rate_se_difference of two Monte Carlo summaries.
template <SuccessRateSummary S>
double success_rate_se_difference(const S& a, const S& b) {
  return success_rate_se_difference(a.success_rate(), static_cast<std::uint64_t>(a.runs), b.success_rate(),
                                    static_cast<std::uint64_t>(b.runs));
}

/// Ordinary least-squares slope of y on x (same length >= 2, x not all equal; throws Error else).
double ols_slope(std::span<const double> x, std::span<const double> y);

/// Streaming order statistics with bounded memory: exact quantiles while fewer than `capacity`
/// values have been added; beyond, a uniform reservoir of `capacity` values (Vitter's algorithm R,
/// with its own fixed seed, so the result depends only on the sequence of values). +inf is a valid
/// value (an episode that never arrived) and sorts last.
class Quantiles {
 public:
  explicit Quantiles(std::size_t capacity = 1u << 16);
  void add(double value);
  /// The q-quantile (0 <= q <= 1), linear interpolation between order statistics (Hyndman-Fan 7);
  /// NaN when empty.
  double quantile(double q) const;
  double median() const { return quantile(0.5); }
  std::uint64_t count() const { return count_; }
  bool exact() const { return count_ <= capacity_; }

 private:
  std::vector<double> values_;
  std::size_t capacity_;
  std::uint64_t count_ = 0;
  Rng rng_{0x5eed5eedULL};
};

}  // namespace rftaxis::experiment
