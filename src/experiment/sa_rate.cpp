#include "rftaxis/experiment/sa_rate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/optim/central_difference.hpp"
#include "rftaxis/optim/run.hpp"
#include "rftaxis/optim/test_problems.hpp"

namespace rftaxis::experiment {
namespace {

void validate(const SaRateOptions& o) {
  o.sa.validate();
  auto bad = [](const std::string& what) { throw Error("sa_rate: " + what); };
  if (o.x0.size() < 1) bad("x0 is empty");
  if (!(o.lambda > 0)) bad("lambda: must be > 0, got " + std::to_string(o.lambda));
  if (!(o.sigma >= 0)) bad("sigma: must be >= 0, got " + std::to_string(o.sigma));
  if (o.runs < 2) bad("runs: must be >= 2, got " + std::to_string(o.runs));
  if (o.jackknife_groups == 1 || o.jackknife_groups < 0 || o.jackknife_groups > o.runs)
    bad("jackknife_groups: must be 0 or in [2, runs], got " + std::to_string(o.jackknife_groups));
  if (o.checkpoints.size() < 2) bad("needs at least 2 checkpoints");
  for (std::size_t j = 0; j < o.checkpoints.size(); ++j) {
    const int k = o.checkpoints[j];
    if (k < 1 || k > o.sa.iterations || (j > 0 && k <= o.checkpoints[j - 1]))
      bad("checkpoints: must increase within [1, iterations], got " + std::to_string(k) + " at " + std::to_string(j));
  }
}

}  // namespace

double log_log_slope(const std::vector<int>& k, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (std::size_t j = 0; j < k.size(); ++j) {
    lx.push_back(std::log(static_cast<double>(k[j])));
    ly.push_back(std::log(y[j]));
  }
  return ols_slope(lx, ly);
}

std::vector<int> log_spaced_checkpoints(int from, int to, int points) {
  if (from < 1 || to < from || points < 2)
    throw Error("log_spaced_checkpoints: needs 1 <= from <= to and points >= 2, got " + std::to_string(from) + ", " +
                std::to_string(to) + ", " + std::to_string(points));
  std::vector<int> ks;
  const double lo = std::log10(from), hi = std::log10(to);
  for (int j = 0; j < points; ++j) {
    const double t = static_cast<double>(j) / (points - 1);
    const int k = static_cast<int>(std::lround(std::pow(10.0, lo + t * (hi - lo))));
    if (ks.empty() || k != ks.back()) ks.push_back(k);
  }
  return ks;
}

SaRateResult measure_sa_rate(const SaRateOptions& o) {
  validate(o);
  const optim::NoisyQuadratic f{Eigen::VectorXd::Zero(o.x0.size()), o.lambda, 0.0, o.sigma};
  const std::size_t m = o.checkpoints.size();
  SaRateResult r;
  r.checkpoints = o.checkpoints;
  r.squared_error.assign(static_cast<std::size_t>(o.runs), std::vector<double>(m, 0.0));
  for (int run = 0; run < o.runs; ++run) {
    Rng rng(derive_seed(o.seed, static_cast<std::uint64_t>(run)));
    auto& row = r.squared_error[static_cast<std::size_t>(run)];
    std::size_t next = 0;
    optim::run(f, o.x0, o.sa, optim::CentralDifference{1}, rng,
               [&](const optim::Step&, const optim::StochasticApproximation& sa) {
                 while (next < m && sa.k() == o.checkpoints[next]) row[next++] = sa.iterate().squaredNorm();
               });
    if (next != m) throw Error("sa_rate: run " + std::to_string(run) + " ended before checkpoint " + std::to_string(next));
  }
  std::vector<double> sum(m, 0.0);
  for (const auto& row : r.squared_error)
    for (std::size_t j = 0; j < m; ++j) sum[j] += row[j];
  r.mse.resize(m);
  for (std::size_t j = 0; j < m; ++j) r.mse[j] = sum[j] / o.runs;
  r.slope = log_log_slope(o.checkpoints, r.mse);

  // Jackknife: the slope without each group; se^2 = (g - 1)/g sum (slope_(i) - mean)^2.
  const int groups = o.jackknife_groups == 0 ? o.runs : o.jackknife_groups;
  std::vector<std::vector<double>> group_sum(static_cast<std::size_t>(groups), std::vector<double>(m, 0.0));
  std::vector<int> group_count(static_cast<std::size_t>(groups), 0);
  for (int run = 0; run < o.runs; ++run) {
    const auto g = static_cast<std::size_t>(run % groups);
    for (std::size_t j = 0; j < m; ++j) group_sum[g][j] += r.squared_error[static_cast<std::size_t>(run)][j];
    ++group_count[g];
  }
  std::vector<double> loo(static_cast<std::size_t>(groups));
  double loo_mean = 0.0;
  for (std::size_t g = 0; g < loo.size(); ++g) {
    std::vector<double> mse(m);
    for (std::size_t j = 0; j < m; ++j) mse[j] = (sum[j] - group_sum[g][j]) / (o.runs - group_count[g]);
    loo[g] = log_log_slope(o.checkpoints, mse);
    loo_mean += loo[g] / groups;
  }
  double ss = 0.0;
  for (double s : loo) ss += (s - loo_mean) * (s - loo_mean);
  r.slope_se = std::sqrt((groups - 1.0) / groups * ss);
  return r;
}

std::vector<double> exact_sa_mse(const SaRateOptions& o) {
  validate(o);
  std::vector<double> out(o.checkpoints.size());
  std::vector<double> s(static_cast<std::size_t>(o.x0.size()));
  for (Eigen::Index i = 0; i < o.x0.size(); ++i) s[static_cast<std::size_t>(i)] = o.x0(i) * o.x0(i);
  std::size_t next = 0;
  for (int k = 0; k < o.sa.iterations && next < out.size(); ++k) {
    const double ak = o.sa.gains.a_k(k), hk = o.sa.gains.h_k(k);
    for (double& v : s)
      v = (1 - ak * o.lambda) * (1 - ak * o.lambda) * v + ak * ak * o.sigma * o.sigma / (2 * hk * hk);
    if (k + 1 == o.checkpoints[next]) {
      double total = 0.0;
      for (double v : s) total += v;
      out[next++] = total;
    }
  }
  return out;
}

SaRateTheory sa_rate_theory(const SaRateOptions& o) {
  validate(o);
  const optim::GainSchedule& g = o.sa.gains;
  const double beta = g.alpha - 2.0 * g.gamma;
  SaRateTheory t;
  t.slope = -beta;
  t.applies = beta > 0.0;
  if (!t.applies) t.why_not = "beta = alpha - 2 gamma <= 0: no rate";
  double s0 = 0.0;
  for (Eigen::Index i = 0; i < o.x0.size(); ++i) s0 += o.x0(i) * o.x0(i);
  const auto components = static_cast<double>(o.x0.size());
  double log_product_q = 0.0;  // ln prod_{j < k} q_j
  bool product_zero = false;   // a q_j = 0 (a_j lambda = 1): the start is forgotten exactly
  std::size_t next = 0;
  for (int k = 0; k < o.sa.iterations && next < o.checkpoints.size(); ++k) {
    const double qj = (1.0 - g.a_k(k) * o.lambda) * (1.0 - g.a_k(k) * o.lambda);
    if (qj == 0.0) product_zero = true;
    else log_product_q += std::log(qj);
    if (k + 1 != o.checkpoints[next]) continue;
    ++next;
    const double kk = k + 1.0, ak = g.a_k(k + 1), hk = g.h_k(k + 1), r = kk / (kk + 1.0 + g.A);
    const double y_gain = o.lambda * ak / 2.0, y_drift = beta / (2.0 * o.lambda * ak * kk), y = y_gain + y_drift;
    if (!(y < 0.5) && t.applies) {
      t.applies = false;
      t.why_not = "y_k = lambda a_k / 2 + beta / (2 lambda a_k k) = " + std::to_string(y) + " >= 1/2 at k = " +
                  std::to_string(k + 1) + " (the steps are too small for the rate at this horizon)";
    }
    const double dy = -y_gain * g.alpha * r + y_drift * (g.alpha * r - 1.0);
    const double delta = g.alpha * (1.0 + g.A) / (kk + 1.0 + g.A) - 2.0 * g.gamma / (kk + 1.0) + dy / (1.0 - y);
    t.first_order = std::max(t.first_order, std::abs(delta));
    const double b = ak * ak * o.sigma * o.sigma / (2.0 * hk * hk);
    const double stationary = components * b / (2.0 * o.lambda * ak * (1.0 - y));
    const double share = product_zero ? 0.0 : std::exp(log_product_q) * s0 / stationary;
    const double qk = (1.0 - ak * o.lambda) * (1.0 - ak * o.lambda);
    const double transient = share > 0.0 ? share * (kk * std::abs(std::log(qk)) + beta) : 0.0;
    t.transient = std::max(t.transient, transient);
    if (!(share <= 0.05) && t.applies) {
      t.applies = false;
      t.why_not = "the start's share of the MSE is " + std::to_string(share) + " > 0.05 at k = " + std::to_string(k + 1) +
                  " (the transient has not died out)";
    }
  }
  t.bound = t.applies ? 2.0 * t.first_order + t.transient : std::numeric_limits<double>::infinity();
  return t;
}

}  // namespace rftaxis::experiment
