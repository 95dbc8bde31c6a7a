#include "rftaxis/calibrate/correlated_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <thread>
#include <tuple>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/shadowing.hpp"

namespace rftaxis::calibrate {

void CorrelatedFitOptions::validate() const {
  semivariogram.validate();
  if (!(confidence > 0.0 && confidence < 1.0)) throw Error("confidence: must be in (0, 1), got " + std::to_string(confidence));
  if (max_pairs < 1000) throw Error("max_pairs: must be >= 1000");
  if (bootstrap_resamples != 0 && (bootstrap_resamples < 50 || bootstrap_resamples > 100000))
    throw Error("bootstrap_resamples: must be 0 or in [50, 100000], got " + std::to_string(bootstrap_resamples));
}

namespace {
constexpr double kFineBin_m = 0.01;
constexpr std::uint8_t kBeyond = 255;
}  // namespace

// Everything about one group that does not depend on y.
struct CorrelatedRegression::Pairs {
  std::vector<std::size_t> rows;       // problem rows of the group
  std::vector<Eigen::Index> columns;   // columns of X nonzero in the group
  std::vector<std::uint32_t> site;     // per row: index into sites
  std::vector<Vec3> sites;             // distinct positions
  std::vector<std::uint8_t> bin;       // per used pair (every stride-th i < j, row order): bin or kBeyond
  std::size_t stride = 1;
  std::vector<double> bin_lag;         // mean lag of each semivariogram bin
  std::vector<std::uint64_t> bin_pairs;
  // Sandwich in the group's columns: D = sum_i x_i x_i', Q_b = sum_{pairs in fine bin b} (x_i x_j' + x_j x_i').
  Eigen::MatrixXd diagonal;
  std::vector<Eigen::MatrixXd> fine;
  std::vector<double> fine_distance;   // mean distance per fine bin
  std::vector<std::uint64_t> fine_count;
};

CorrelatedRegression::~CorrelatedRegression() = default;

CorrelatedRegression::CorrelatedRegression(RegressionProblem problem, const CorrelatedFitOptions& options)
    : problem_(std::move(problem)), options_(options) {
  options.validate();
  const RegressionProblem& pr = problem_;
  design_ = ols(pr.X, pr.y);
  const double max_lag = effective_max_lag_m(pr.position, options.semivariogram);
  const double width = options.semivariogram.bin_width_m;
  const auto nbins = static_cast<std::size_t>(std::ceil(max_lag / width));
  if (nbins >= kBeyond) throw Error("semivariogram: at most 254 lag bins (raise bin_width_m or lower max_lag_m)");
  for (std::size_t g = 0; g < pr.groups(); ++g) pairs_.push_back(std::make_unique<Pairs>());
  for (std::size_t i = 0; i < pr.rows(); ++i) pairs_[pr.group[i]]->rows.push_back(i);
  for (auto& pp : pairs_) {
    Pairs& P = *pp;
    for (Eigen::Index c = 0; c < pr.X.cols(); ++c)
      for (const std::size_t i : P.rows)
        if (pr.X(static_cast<Eigen::Index>(i), c) != 0.0) {
          P.columns.push_back(c);
          break;
        }
    const auto q = static_cast<Eigen::Index>(P.columns.size());
    std::map<std::tuple<double, double, double>, std::uint32_t> index;
    for (const std::size_t i : P.rows) {
      const Vec3& x = pr.position[i];
      const auto [it, added] = index.emplace(std::make_tuple(x.x(), x.y(), x.z()), static_cast<std::uint32_t>(P.sites.size()));
      if (added) P.sites.push_back(x);
      P.site.push_back(it->second);
    }
    Eigen::MatrixXd Xg(static_cast<Eigen::Index>(P.rows.size()), q);
    for (std::size_t k = 0; k < P.rows.size(); ++k)
      for (Eigen::Index c = 0; c < q; ++c) Xg(static_cast<Eigen::Index>(k), c) = pr.X(static_cast<Eigen::Index>(P.rows[k]), P.columns[static_cast<std::size_t>(c)]);
    P.diagonal = Xg.transpose() * Xg;
    double dmax = 0.0;
    for (const Vec3& a : P.sites)
      for (const Vec3& b : P.sites) dmax = std::max(dmax, (a - b).squaredNorm());
    const auto nfine = static_cast<std::size_t>(std::sqrt(dmax) / kFineBin_m) + 2;
    P.fine.assign(nfine, Eigen::MatrixXd::Zero(q, q));
    P.fine_distance.assign(nfine, 0.0);
    P.fine_count.assign(nfine, 0);
    P.bin_lag.assign(nbins, 0.0);
    P.bin_pairs.assign(nbins, 0);
    const std::size_t n = P.rows.size();
    const std::size_t all_pairs = n * (n - 1) / 2;
    P.stride = std::max<std::size_t>(1, (all_pairs + options.max_pairs - 1) / std::max<std::size_t>(1, options.max_pairs));
    P.bin.reserve(all_pairs / P.stride + 1);
    std::size_t pair = 0;
    const double max2 = max_lag * max_lag;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& xi = pr.position[P.rows[i]];
      const auto ri = Xg.row(static_cast<Eigen::Index>(i));
      for (std::size_t j = i + 1; j < n; ++j) {
        const double d2 = (pr.position[P.rows[j]] - xi).squaredNorm();
        const double d = std::sqrt(d2);
        if (pair++ % P.stride == 0) {
          if (d2 < max2) {
            const auto b = std::min(nbins - 1, static_cast<std::size_t>(d / width));
            P.bin.push_back(static_cast<std::uint8_t>(b));
            P.bin_lag[b] += d;
            ++P.bin_pairs[b];
          } else {
            P.bin.push_back(kBeyond);
          }
        }
        const auto f = std::min(nfine - 1, static_cast<std::size_t>(d / kFineBin_m));
        const auto rj = Xg.row(static_cast<Eigen::Index>(j));
        Eigen::MatrixXd& F = P.fine[f];
        for (Eigen::Index a = 0; a < q; ++a)
          for (Eigen::Index c = 0; c < q; ++c) F(a, c) += ri[a] * rj[c] + rj[a] * ri[c];
        P.fine_distance[f] += d;
        ++P.fine_count[f];
      }
    }
    for (std::size_t b = 0; b < nbins; ++b)
      if (P.bin_pairs[b]) P.bin_lag[b] /= static_cast<double>(P.bin_pairs[b]);
    for (std::size_t f = 0; f < nfine; ++f)
      P.fine_distance[f] = P.fine_count[f] ? P.fine_distance[f] / static_cast<double>(P.fine_count[f]) : (static_cast<double>(f) + 0.5) * kFineBin_m;
  }
}

Eigen::MatrixXd CorrelatedRegression::sandwich(const std::vector<ExponentialVariogram>& models) const {
  const Eigen::MatrixXd& G = design_.xtx_inverse;
  const Eigen::Index p = G.rows();
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(p, p);
  for (std::size_t g = 0; g < pairs_.size(); ++g) {
    const Pairs& P = *pairs_[g];
    const auto& m = models[g];
    Eigen::MatrixXd inner = (m.nugget_db2 + m.partial_sill_db2) * P.diagonal;
    for (std::size_t f = 0; f < P.fine.size(); ++f)
      if (P.fine_count[f]) inner += m.covariance_db2(P.fine_distance[f]) * P.fine[f];
    Eigen::MatrixXd Gc(p, static_cast<Eigen::Index>(P.columns.size()));
    for (std::size_t c = 0; c < P.columns.size(); ++c) Gc.col(static_cast<Eigen::Index>(c)) = G.col(P.columns[c]);
    V += Gc * inner * Gc.transpose();
  }
  return 0.5 * (V + V.transpose());
}

CorrelatedFit CorrelatedRegression::refit(const Eigen::VectorXd& y) const {
  CorrelatedFit out = raw_fit(y);
  finish(out);
  return out;
}

CorrelatedFit CorrelatedRegression::raw_fit(const Eigen::VectorXd& y) const {
  const RegressionProblem& pr = problem_;
  CorrelatedFit out;
  out.ols = design_;
  out.ols.beta = design_.xtx_inverse * (pr.X.transpose() * y);
  out.ols.residuals = y - pr.X * out.ols.beta;
  const double s2 = out.ols.residuals.squaredNorm() / static_cast<double>(pr.rows() - static_cast<std::size_t>(pr.X.cols()));
  out.ols.iid_covariance = s2 * design_.xtx_inverse;
  std::vector<double> r;
  for (const auto& pp : pairs_) {
    const Pairs& P = *pp;
    r.resize(P.rows.size());
    for (std::size_t k = 0; k < P.rows.size(); ++k) r[k] = out.ols.residuals[static_cast<Eigen::Index>(P.rows[k])];
    std::vector<double> sum(P.bin_lag.size(), 0.0);
    std::size_t idx = 0, pair = 0;
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double ri = r[i];
      // The first j > i whose pair index is a multiple of the stride.
      std::size_t j = i + 1 + (P.stride - pair % P.stride) % P.stride;
      pair += n - i - 1;
      for (; j < n; j += P.stride) {
        const std::uint8_t b = P.bin[idx++];
        if (b != kBeyond) {
          const double diff = r[j] - ri;
          sum[b] += diff * diff;
        }
      }
    }
    std::vector<SemivariogramBin> bins;
    for (std::size_t b = 0; b < sum.size(); ++b)
      if (P.bin_pairs[b]) bins.push_back({P.bin_lag[b], 0.5 * sum[b] / static_cast<double>(P.bin_pairs[b]), P.bin_pairs[b]});
    out.variograms.push_back(fit_exponential(bins));
    out.semivariograms.push_back(std::move(bins));
  }
  return out;
}

void CorrelatedRegression::finish(CorrelatedFit& out) const {
  out.models.clear();
  out.effective_readings.clear();
  for (std::size_t g = 0; g < pairs_.size(); ++g) {
    const Pairs& P = *pairs_[g];
    out.models.push_back(out.variograms[g].model);
    // n_eff = n^2 / (n + 2 sum_pairs rho)
    const auto& m = out.models.back();
    const double total = m.nugget_db2 + m.partial_sill_db2;
    double rho = 0.0;
    for (std::size_t f = 0; f < P.fine.size(); ++f)
      if (P.fine_count[f]) rho += static_cast<double>(P.fine_count[f]) * m.covariance_db2(P.fine_distance[f]);
    const double nn = static_cast<double>(P.rows.size());
    out.effective_readings.push_back(total > 0 ? nn * nn / (nn + 2.0 * rho / total) : nn);
  }
  out.covariance = sandwich(out.models);
  out.normal = normal_intervals(out.ols.beta, out.covariance, options_.confidence);
  out.intervals = out.normal;
}

CorrelatedFit CorrelatedRegression::fit(std::uint64_t seed) const {
  const RegressionProblem& pr = problem_;
  CorrelatedFit out = refit(pr.y);
  const int B = options_.bootstrap_resamples;
  if (B == 0) return out;
  // Draws of S at each group's sites under the fitted model.
  std::vector<Eigen::MatrixXd> factor(pairs_.size());  // lower Cholesky factors
  std::vector<bool> exact(pairs_.size(), true);
  for (std::size_t g = 0; g < pairs_.size(); ++g) {
    const Pairs& P = *pairs_[g];
    const auto& m = out.variograms[g].model;
    if (P.sites.size() > options_.max_cholesky_sites) {
      exact[g] = false;
      continue;
    }
    const auto n = static_cast<Eigen::Index>(P.sites.size());
    Eigen::MatrixXd K(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j <= i; ++j)
        K(i, j) = K(j, i) = m.covariance_db2((P.sites[static_cast<std::size_t>(i)] - P.sites[static_cast<std::size_t>(j)]).norm());
    K.diagonal().array() += 1e-9 * std::max(m.partial_sill_db2, 1e-12);
    Eigen::LLT<Eigen::MatrixXd> llt(K);
    if (llt.info() != Eigen::Success) throw Error("bootstrap: the fitted site covariance is not positive definite");
    factor[g] = llt.matrixL();
  }
  const Eigen::VectorXd mean = pr.X * out.ols.beta;
  const Eigen::Index p = pr.X.cols();
  // Replicate b's raw refit (beta*, theta*); empty where it could not be refitted.
  std::vector<std::optional<CorrelatedFit>> star(static_cast<std::size_t>(B));
  auto replicate = [&](int b) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(b)));
    Eigen::VectorXd y = mean;
    for (std::size_t g = 0; g < pairs_.size(); ++g) {
      const Pairs& P = *pairs_[g];
      const auto& m = out.variograms[g].model;
      Eigen::VectorXd s(static_cast<Eigen::Index>(P.sites.size()));
      if (exact[g]) {
        Eigen::VectorXd z(s.size());
        for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = rng.normal();
        s = factor[g].triangularView<Eigen::Lower>() * z;
      } else {
        radio::ShadowingSpec spec{m.sigma_db(), m.range_m, 4096};
        spec.min_scale_m = 0.0;
        const auto field = radio::CorrelatedShadowing::realize(spec, 3, rng);
        for (std::size_t i = 0; i < P.sites.size(); ++i) s[static_cast<Eigen::Index>(i)] = field.value_db(P.sites[i]);
      }
      const double tau = m.nugget_sd_db();
      for (std::size_t k = 0; k < P.rows.size(); ++k)
        y[static_cast<Eigen::Index>(P.rows[k])] += s[P.site[k]] + tau * rng.normal();
    }
    try {
      star[static_cast<std::size_t>(b)] = raw_fit(y);
    } catch (const Error&) {
      // a replicate whose semivariogram could not be fitted: left out (counted by bootstrap_used)
    }
  };
  const int threads = std::clamp(options_.threads, 1, B);
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      for (int b = w; b < B; b += threads) replicate(b);
    });
  for (auto& th : pool) th.join();
  for (const auto& f : star) out.bootstrap_used += f ? 1 : 0;
  out.bootstrap_resamples = B;
  for (std::size_t g = 0; g < pairs_.size(); ++g) out.bootstrap_draws.push_back(exact[g] ? "cholesky" : "spectral");
  // t*_k = (beta*_k - beta_hat_k) / sd*_k.
  std::vector<std::vector<double>> tk(static_cast<std::size_t>(p));
  for (auto& f : star)
    if (f) {
      finish(*f);
      for (Eigen::Index k = 0; k < p; ++k)
        tk[static_cast<std::size_t>(k)].push_back((f->ols.beta[k] - out.ols.beta[k]) /
                                                  std::sqrt(std::max(f->covariance(k, k), 1e-300)));
    }
  if (out.bootstrap_used < B / 2) throw Error("bootstrap: fewer than half of the replicates could be refitted");
  const double alpha = 1.0 - options_.confidence;
  for (Eigen::Index k = 0; k < p; ++k) {
    const double sd = std::sqrt(std::max(out.covariance(k, k), 0.0));
    const auto& tkk = tk[static_cast<std::size_t>(k)];
    out.intervals[static_cast<std::size_t>(k)] = {out.ols.beta[k] - quantile(tkk, 1.0 - 0.5 * alpha) * sd,
                                                  out.ols.beta[k] - quantile(tkk, 0.5 * alpha) * sd};
  }
  return out;
}

}  // namespace rftaxis::calibrate
