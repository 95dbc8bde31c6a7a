#include "rftaxis/calibrate/intervals.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

std::string to_string(IntervalMethod m) {
  switch (m) {
    case IntervalMethod::kModel: return "model";
    case IntervalMethod::kPathBlocks: return "path_blocks";
    case IntervalMethod::kTiles: return "tiles";
  }
  return "?";
}

Eigen::MatrixXd model_covariance(const RegressionProblem& pr, const OlsResult& fit,
                                 const std::vector<ExponentialVariogram>& variograms) {
  const std::size_t n = pr.rows();
  const Eigen::Index p = pr.X.cols();
  if (variograms.size() < pr.groups()) throw Error("model_covariance: one variogram per group is needed");
  // A = X (X'X)^-1: Cov = A' Sigma A = sum_g sum_{i,j in g} a_i a_j' Sigma_ij.
  const Eigen::MatrixXd A = pr.X * fit.xtx_inverse;
  std::vector<std::vector<std::size_t>> rows(pr.groups());
  for (std::size_t i = 0; i < n; ++i) rows[pr.group[i]].push_back(i);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd w(p);
  for (std::size_t g = 0; g < rows.size(); ++g) {
    const auto& m = variograms[g];
    const double inv_range = 1.0 / m.range_m;
    for (const std::size_t i : rows[g]) {
      w = (m.partial_sill_db2 + m.nugget_db2) * A.row(static_cast<Eigen::Index>(i)).transpose();
      const Vec3& xi = pr.position[i];
      for (const std::size_t j : rows[g]) {
        if (j == i) continue;
        const double c = m.partial_sill_db2 * std::exp(-(pr.position[j] - xi).norm() * inv_range);
        w.noalias() += c * A.row(static_cast<Eigen::Index>(j)).transpose();
      }
      V.noalias() += A.row(static_cast<Eigen::Index>(i)).transpose() * w.transpose();
    }
  }
  return 0.5 * (V + V.transpose());
}

std::vector<Interval> normal_intervals(const Eigen::VectorXd& beta, const Eigen::MatrixXd& cov, double confidence) {
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  std::vector<Interval> out;
  for (Eigen::Index k = 0; k < beta.size(); ++k) {
    const double sd = std::sqrt(std::max(0.0, cov(k, k)));
    out.push_back({beta[k] - z * sd, beta[k] + z * sd});
  }
  return out;
}

void BootstrapOptions::validate() const {
  if (method == IntervalMethod::kModel) throw Error("bootstrap: method must be path_blocks or tiles");
  if (!(std::isfinite(block_m) && block_m > 0.0)) throw Error("bootstrap block_m: must be > 0, got " + std::to_string(block_m));
  if (resamples < 20) throw Error("bootstrap resamples: must be >= 20, got " + std::to_string(resamples));
  if (!(confidence > 0.0 && confidence < 1.0)) throw Error("bootstrap confidence: must be in (0, 1)");
}

namespace {

// Sufficient statistics of a set of rows: X'X and X'y. A refit sums those of its blocks.
struct Moments {
  Eigen::MatrixXd xtx;
  Eigen::VectorXd xty;
  std::size_t rows = 0;
};

Moments moments_of(const RegressionProblem& pr, const std::vector<std::size_t>& rows) {
  const Eigen::Index p = pr.X.cols();
  Moments m{Eigen::MatrixXd::Zero(p, p), Eigen::VectorXd::Zero(p), rows.size()};
  for (const std::size_t i : rows) {
    const auto x = pr.X.row(static_cast<Eigen::Index>(i)).transpose();
    m.xtx.noalias() += x * x.transpose();
    m.xty.noalias() += x * pr.y[static_cast<Eigen::Index>(i)];
  }
  return m;
}

}  // namespace

BootstrapResult block_bootstrap(const RegressionProblem& pr, const BootstrapOptions& o, Rng& rng) {
  o.validate();
  const std::size_t n = pr.rows();
  const Eigen::Index p = pr.X.cols();
  std::vector<Moments> blocks;
  if (o.method == IntervalMethod::kTiles) {
    std::map<std::pair<long, long>, std::vector<std::size_t>> tiles;
    for (std::size_t i = 0; i < n; ++i)
      tiles[{static_cast<long>(std::floor(pr.position[i].x() / o.block_m)),
             static_cast<long>(std::floor(pr.position[i].y() / o.block_m))}]
          .push_back(i);
    for (const auto& [key, rows] : tiles) blocks.push_back(moments_of(pr, rows));
  } else {
    // Moving blocks: for every survey stop that starts a full block, the rows of the stops whose
    // path distance lies in [s, s + block_m). Rows are sorted by stop.
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pr.stop[a] < pr.stop[b]; });
    // Prefix sums over rows in path order make every block's moments O(p^2).
    std::vector<Eigen::MatrixXd> cxx(n + 1, Eigen::MatrixXd::Zero(p, p));
    std::vector<Eigen::VectorXd> cxy(n + 1, Eigen::VectorXd::Zero(p));
    for (std::size_t k = 0; k < n; ++k) {
      const auto x = pr.X.row(static_cast<Eigen::Index>(order[k])).transpose();
      cxx[k + 1] = cxx[k] + x * x.transpose();
      cxy[k + 1] = cxy[k] + x * pr.y[static_cast<Eigen::Index>(order[k])];
    }
    const double total = n ? pr.path_m[order[n - 1]] : 0.0;
    std::size_t end = 0;
    for (std::size_t begin = 0; begin < n; ++begin) {
      if (begin > 0 && pr.stop[order[begin]] == pr.stop[order[begin - 1]]) continue;  // blocks start at a stop
      const double s0 = pr.path_m[order[begin]];
      if (s0 + o.block_m > total && !blocks.empty()) break;  // a full block no longer fits
      end = std::max(end, begin);
      while (end < n && pr.path_m[order[end]] < s0 + o.block_m) ++end;
      blocks.push_back({cxx[end] - cxx[begin], cxy[end] - cxy[begin], end - begin});
    }
  }
  if (blocks.size() < 2)
    throw Error("bootstrap: only " + std::to_string(blocks.size()) + " block(s) of " + std::to_string(o.block_m) +
                " m; the survey is too short for this block length");
  BootstrapResult r;
  r.blocks = blocks.size();
  r.samples.resize(o.resamples, p);
  int kept = 0;
  Eigen::MatrixXd xtx(p, p);
  Eigen::VectorXd xty(p);
  for (int b = 0; b < o.resamples; ++b) {
    xtx.setZero();
    xty.setZero();
    std::size_t rows = 0;
    if (o.method == IntervalMethod::kTiles) {
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        const Moments& m = blocks[rng.below(blocks.size())];
        xtx += m.xtx, xty += m.xty, rows += m.rows;
      }
    } else {
      while (rows < n) {
        const Moments& m = blocks[rng.below(blocks.size())];
        xtx += m.xtx, xty += m.xty, rows += m.rows;
      }
    }
    Eigen::LDLT<Eigen::MatrixXd> ldlt(xtx);
    const double dmin = ldlt.vectorD().minCoeff(), dmax = ldlt.vectorD().maxCoeff();
    if (ldlt.info() != Eigen::Success || !(dmin > 1e-10 * dmax)) {
      ++r.skipped;
      continue;
    }
    r.samples.row(kept++) = ldlt.solve(xty).transpose();
  }
  r.samples.conservativeResize(kept, p);
  if (kept < 20) throw Error("bootstrap: fewer than 20 resamples had a regular design");
  const double alpha = 1.0 - o.confidence;
  r.sd.resize(p);
  for (Eigen::Index k = 0; k < p; ++k) {
    std::vector<double> v(r.samples.col(k).data(), r.samples.col(k).data() + kept);
    r.intervals.push_back({quantile(v, 0.5 * alpha), quantile(v, 1.0 - 0.5 * alpha)});
    const double mean = r.samples.col(k).mean();
    r.sd[k] = std::sqrt((r.samples.col(k).array() - mean).square().sum() / std::max(1, kept - 1));
  }
  return r;
}

double normal_quantile(double q) {
  if (!(q > 0.0 && q < 1.0)) throw Error("normal_quantile: q must be in (0, 1), got " + std::to_string(q));
  // Acklam (2003) rational approximations, relative error < 1.15e-9, then one Halley step on erfc.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  const double lo = 0.02425;
  double x = 0.0;
  if (q < lo) {
    const double t = std::sqrt(-2.0 * std::log(q));
    x = (((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) / ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1.0);
  } else if (q <= 1.0 - lo) {
    const double t = q - 0.5, r = t * t;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * t /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double t = std::sqrt(-2.0 * std::log(1.0 - q));
    x = -(((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) / ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - q;
  const double u = e * std::sqrt(2.0 * 3.14159265358979323846) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) throw Error("quantile: no values");
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace rftaxis::calibrate
