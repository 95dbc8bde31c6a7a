#include "rftaxis/radio/kriging.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <nanoflann.hpp>
#include <string>
#include <tuple>

#include "rftaxis/core/error.hpp"

namespace rftaxis::radio {

void ExponentialCovariance::validate() const {
  if (!(std::isfinite(sigma_db) && sigma_db >= 0.0)) throw Error("kriging sigma_db: must be >= 0, got " + std::to_string(sigma_db));
  if (!(std::isfinite(correlation_m) && correlation_m > 0.0))
    throw Error("kriging correlation_m: must be > 0, got " + std::to_string(correlation_m));
  if (!(std::isfinite(nugget_db) && nugget_db >= 0.0)) throw Error("kriging nugget_db: must be >= 0, got " + std::to_string(nugget_db));
}

double ExponentialCovariance::covariance_db2(double h) const { return sigma_db * sigma_db * std::exp(-h / correlation_m); }

void KrigingOptions::validate() const {
  if (neighbours < 1 || neighbours > 1024) throw Error("kriging neighbours: must be in [1, 1024], got " + std::to_string(neighbours));
  if (!std::isfinite(max_distance_m)) throw Error("kriging max_distance_m: must be finite");
}

namespace {

struct Cloud {
  std::vector<Vec3> sites;
  std::size_t kdtree_get_point_count() const { return sites.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return sites[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t>;

}  // namespace

struct LocalKriging::Index {
  Cloud cloud;
  std::vector<double> mean;   // site mean of the values
  std::vector<double> noise;  // tau^2 / m_i
  std::unique_ptr<Tree> tree;
  double max_distance_m = 0.0;
};

LocalKriging::LocalKriging(const std::vector<Vec3>& positions, const std::vector<double>& values,
                           const ExponentialCovariance& cov, const KrigingOptions& options)
    : index_(std::make_unique<Index>()), cov_(cov), options_(options) {
  cov.validate();
  options.validate();
  if (positions.size() != values.size() || positions.empty())
    throw Error("LocalKriging: need equally many positions and values (>= 1), got " + std::to_string(positions.size()) +
                " and " + std::to_string(values.size()));
  // Average the readings of each site (exact positions).
  std::map<std::tuple<double, double, double>, std::pair<double, int>> sites;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite() || !std::isfinite(values[i])) throw Error("LocalKriging: samples must be finite");
    auto& s = sites[{positions[i].x(), positions[i].y(), positions[i].z()}];
    s.first += values[i];
    s.second += 1;
  }
  const double tau2 = cov.nugget_db * cov.nugget_db;
  for (const auto& [key, s] : sites) {
    index_->cloud.sites.emplace_back(std::get<0>(key), std::get<1>(key), std::get<2>(key));
    index_->mean.push_back(s.first / s.second);
    index_->noise.push_back(tau2 / s.second);
  }
  index_->max_distance_m = options.max_distance_m > 0.0 ? options.max_distance_m : 5.0 * cov.correlation_m;
  index_->tree = std::make_unique<Tree>(3, index_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  index_->tree->buildIndex();
}

LocalKriging::~LocalKriging() = default;
LocalKriging::LocalKriging(LocalKriging&&) noexcept = default;
LocalKriging& LocalKriging::operator=(LocalKriging&&) noexcept = default;

std::size_t LocalKriging::sites() const { return index_->cloud.sites.size(); }

KrigingPrediction LocalKriging::predict(const Vec3& x) const {
  const Index& ix = *index_;
  const auto k = static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(options_.neighbours), ix.cloud.sites.size()));
  std::uint32_t idx[1024];
  double d2[1024];
  const double q[3] = {x.x(), x.y(), x.z()};
  const std::size_t found = ix.tree->knnSearch(q, k, idx, d2);
  // Only sites within max_distance_m condition the prediction.
  std::size_t m = 0;
  const double max2 = ix.max_distance_m * ix.max_distance_m;
  while (m < found && d2[m] <= max2) ++m;
  const double s2 = cov_.sigma_db * cov_.sigma_db;
  if (m == 0 || s2 == 0.0) return {0.0, cov_.sigma_db, 0};
  const auto n = static_cast<Eigen::Index>(m);
  Eigen::MatrixXd K(n, n);
  Eigen::VectorXd c(n), y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3& si = ix.cloud.sites[idx[i]];
    c[i] = cov_.covariance_db2(std::sqrt(d2[i]));
    y[i] = ix.mean[idx[i]];
    K(i, i) = s2 * (1.0 + 1e-10) + ix.noise[idx[i]];
    for (Eigen::Index j = 0; j < i; ++j) K(i, j) = K(j, i) = cov_.covariance_db2((si - ix.cloud.sites[idx[j]]).norm());
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  const Eigen::VectorXd w = llt.solve(c);
  const double mean = w.dot(y), var = std::max(0.0, s2 - c.dot(w));
  // A failed factorisation (or a non-finite one: LLT reports NaN pivots as success) gives the
  // prior, flagged, never NaN.
  if (llt.info() != Eigen::Success || !std::isfinite(mean) || !std::isfinite(var)) return {0.0, cov_.sigma_db, 0, true};
  return {mean, std::sqrt(var), static_cast<int>(m)};
}

std::vector<KrigingPrediction> LocalKriging::predict_global(const std::vector<Vec3>& points) const {
  const Index& ix = *index_;
  const auto n = static_cast<Eigen::Index>(ix.cloud.sites.size());
  if (n > 20000) throw Error("LocalKriging::predict_global: " + std::to_string(n) + " sites is too many (max 20000)");
  const double s2 = cov_.sigma_db * cov_.sigma_db;
  Eigen::MatrixXd K(n, n);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    y[i] = ix.mean[static_cast<std::size_t>(i)];
    K(i, i) = s2 * (1.0 + 1e-10) + ix.noise[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < i; ++j)
      K(i, j) = K(j, i) = cov_.covariance_db2((ix.cloud.sites[static_cast<std::size_t>(i)] - ix.cloud.sites[static_cast<std::size_t>(j)]).norm());
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  const Eigen::VectorXd alpha = llt.solve(y);
  if (llt.info() != Eigen::Success || !alpha.allFinite())
    throw Error("LocalKriging::predict_global: the covariance matrix of " + std::to_string(n) +
                " sites could not be factorised (not positive definite in floating point)");
  std::vector<KrigingPrediction> out;
  Eigen::VectorXd c(n);
  for (const Vec3& x : points) {
    for (Eigen::Index i = 0; i < n; ++i) c[i] = cov_.covariance_db2((x - ix.cloud.sites[static_cast<std::size_t>(i)]).norm());
    const Eigen::VectorXd v = llt.matrixL().solve(c);
    out.push_back({c.dot(alpha), std::sqrt(std::max(0.0, s2 - v.squaredNorm())), static_cast<int>(n)});
  }
  return out;
}

}  // namespace rftaxis::radio
