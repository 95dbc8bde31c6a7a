#include "rftaxis/experiment/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::experiment {

SampleMoments sample_moments(std::span<const double> x) {
  if (x.size() < 2) throw Error("sample_moments: needs at least 2 values, got " + std::to_string(x.size()));
  const auto n = static_cast<double>(x.size());
  SampleMoments m;
  m.count = x.size();
  for (double v : x) m.mean += v;
  m.mean /= n;
  double m2 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = (v - m.mean) * (v - m.mean);
    m2 += d;
    m4 += d * d;
  }
  m.variance = m2 / (n - 1.0);
  m4 /= n;
  m.se_mean = std::sqrt(m.variance / n);
  m.se_var_gauss = m.variance * std::sqrt(2.0 / (n - 1.0));
  m.se_var = std::sqrt(std::max(m4 - m.variance * m.variance, 0.0) / n);
  return m;
}

double success_rate_se_difference(double p1, std::uint64_t n1, double p2, std::uint64_t n2) {
  if (n1 == 0 || n2 == 0) throw Error("success_rate_se_difference: a rate over 0 runs");
  const double v = p1 * (1 - p1) / static_cast<double>(n1) + p2 * (1 - p2) / static_cast<double>(n2);
  return std::max(std::sqrt(v), 1e-6);
}

double ols_slope(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size() || x.size() < 2)
    throw Error("ols_slope: needs two samples of equal length >= 2, got " + std::to_string(x.size()) + " and " +
                std::to_string(y.size()));
  const auto n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) throw Error("ols_slope: all x are equal");
  return sxy / sxx;
}

Quantiles::Quantiles(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

void Quantiles::add(double value) {
  ++count_;
  if (values_.size() < capacity_) {
    values_.push_back(value);
    return;
  }
  const std::uint64_t j = rng_.below(count_);
  if (j < capacity_) values_[j] = value;
}

double Quantiles::quantile(double q) const {
  if (values_.empty()) return std::nan("");
  std::vector<double> v = values_;
  std::sort(v.begin(), v.end());
  const double h = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  if (v[lo] == v[hi] || std::isinf(v[hi])) return h == static_cast<double>(lo) ? v[lo] : v[hi];
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace rftaxis::experiment
