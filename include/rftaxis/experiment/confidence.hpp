#pragma once
// Confidence intervals for the summaries of a sweep (docs/sweep.md), beside experiment/statistics:
//  - a success rate k / n: the Wilson score interval (Wilson 1927; Brown, Cai & DasGupta 2001
//    recommend it over the Wald interval for small n and rates near 0 or 1);
//  - a median (or any quantile): the percentile bootstrap (Efron & Tibshirani 1993, ch. 13) from an
//    explicit seed, so the interval is reproducible. +inf values (never arrived) are valid.
#include <cstdint>
#include <span>

namespace rftaxis::experiment {

struct ConfidenceInterval {
  double lo = 0.0, hi = 0.0;
};

/// Wilson score interval of a binomial proportion, successes of n (n >= 1), at `confidence`.
ConfidenceInterval wilson_interval(std::uint64_t successes, std::uint64_t n, double confidence = 0.95);

/// Percentile bootstrap interval of the q-quantile (Hyndman-Fan 7, as Quantiles) of `values`
/// (non-empty): `resamples` resamples drawn from Rng(seed).
ConfidenceInterval bootstrap_quantile_interval(std::span<const double> values, double q, std::uint64_t seed,
                                               int resamples = 2000, double confidence = 0.95);

/// The standard normal quantile Phi^-1(p), 0 < p < 1: calibrate::normal_quantile (one
/// implementation for the calibration's and the sweep's intervals).
double normal_quantile(double p);

}  // namespace rftaxis::experiment
