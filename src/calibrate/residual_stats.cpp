#include "rftaxis/calibrate/residual_stats.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/calibrate/intervals.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

ResidualStats residual_stats(const std::vector<double>& r) {
  if (r.size() < 8) throw Error("residual_stats: need at least 8 residuals, got " + std::to_string(r.size()));
  ResidualStats s;
  s.count = r.size();
  const double n = static_cast<double>(r.size());
  double sum = 0;
  for (const double v : r) sum += v;
  s.mean_db = sum / n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (const double v : r) {
    const double d = v - s.mean_db, d2 = d * d;
    m2 += d2, m3 += d2 * d, m4 += d2 * d2;
  }
  m2 /= n, m3 /= n, m4 /= n;
  s.sd_db = std::sqrt(m2 * n / (n - 1.0));
  s.skewness = m2 > 0 ? m3 / std::pow(m2, 1.5) : 0.0;
  s.excess_kurtosis = m2 > 0 ? m4 / (m2 * m2) - 3.0 : 0.0;
  s.jarque_bera = n / 6.0 * (s.skewness * s.skewness + 0.25 * s.excess_kurtosis * s.excess_kurtosis);
  std::vector<double> sorted = r;
  std::sort(sorted.begin(), sorted.end());
  // A^2 = -n - (1/n) sum (2i - 1) [ln F(z_i) + ln(1 - F(z_{n+1-i}))], z standardised.
  const double sd = s.sd_db > 0 ? s.sd_db : 1.0;
  auto log_cdf = [](double z) { return std::log(std::max(0.5 * std::erfc(-z / std::sqrt(2.0)), 1e-300)); };
  auto log_sf = [](double z) { return std::log(std::max(0.5 * std::erfc(z / std::sqrt(2.0)), 1e-300)); };
  double a = 0;
  const std::size_t m = sorted.size();
  for (std::size_t i = 0; i < m; ++i) {
    const double zi = (sorted[i] - s.mean_db) / sd, zr = (sorted[m - 1 - i] - s.mean_db) / sd;
    a += (2.0 * static_cast<double>(i) + 1.0) * (log_cdf(zi) + log_sf(zr));
  }
  const double a2 = -n - a / n;
  s.anderson_darling = a2 * (1.0 + 0.75 / n + 2.25 / (n * n));
  s.p01_db = quantile(sorted, 0.01);
  s.p05_db = quantile(sorted, 0.05);
  s.p50_db = quantile(sorted, 0.50);
  s.p95_db = quantile(sorted, 0.95);
  s.p99_db = quantile(sorted, 0.99);
  std::vector<double> dev;
  for (const double v : r) dev.push_back(std::abs(v - s.p50_db));
  s.mad_sd_db = 1.4826 * quantile(dev, 0.5);
  return s;
}

}  // namespace rftaxis::calibrate
