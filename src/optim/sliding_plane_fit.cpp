#include "rftaxis/optim/sliding_plane_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rftaxis::optim {

namespace {
// The (p + 1) x (p + 1) normal equations at most: fixed capacity, no heap.
constexpr int kMaxUnknowns = kMaxSpatialDim + 1;
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;
using Spatial = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxSpatialDim, kMaxSpatialDim>;
// Two doubles as one value (GNU vector extension; one SSE2 register): lane sums in a fixed order.
using Lanes2 = double __attribute__((vector_size(16)));
inline void load2(Lanes2& v, const double* p) { std::memcpy(&v, p, sizeof v); }

// |y_j - c - g . (x_j - centroid)| for every sample (three axes; unused ones hold zeros).
void absolute_residuals(const double* x0, const double* x1, const double* x2, const double* y, std::size_t n, double c,
                        const std::array<double, kMaxSpatialDim>& g, const std::array<double, kMaxSpatialDim>& centroid,
                        double* out) {
  for (std::size_t j = 0; j < n; ++j)
    out[j] =
        std::abs(y[j] - c - g[0] * (x0[j] - centroid[0]) - g[1] * (x1[j] - centroid[1]) - g[2] * (x2[j] - centroid[2]));
}

// The Huber weight deficit of the samples: with lack_j = max(0, 1 - k / |r_j|) (0 where
// |r_j| <= k), the sums of lack, lack y, lack u_i, lack y u_i and lack u_i u_m (u = x - centroid),
// in that order (u_i u_m at 2 + 2P + the index of (i, m <= i) in the lower triangle), in two lanes
// each (P accumulators a pass fit in the registers for P = 2; 3 spills a little).
template <int P>
constexpr int deficit_sums() {
  return 2 + 2 * P + P * (P + 1) / 2;
}
template <int P>
void weight_deficit(const double* const* x, const double* y, const double* abs_r, std::size_t n, double k,
                    const std::array<double, kMaxSpatialDim>& centroid, double* out) {
  constexpr int kSums = deficit_sums<P>();
  const Lanes2 zero = {0, 0}, one = {1, 1}, kk = {k, k};
  Lanes2 c[P];
  for (int i = 0; i < P; ++i) c[i] = Lanes2{centroid[i], centroid[i]};
  Lanes2 s[kSums];
  for (auto& v : s) v = zero;
  const std::size_t whole = n / 2 * 2;
  for (std::size_t j = 0; j < whole; j += 2) {
    Lanes2 r, v, u[P];
    load2(r, abs_r + j), load2(v, y + j);
    for (int i = 0; i < P; ++i) load2(u[i], x[i] + j), u[i] -= c[i];
    Lanes2 lack = one - kk / r;
    lack = lack > zero ? lack : zero;
    s[0] += lack;
    s[1] += lack * v;
    int t = 2 + 2 * P;
    for (int i = 0; i < P; ++i) {
      const Lanes2 lu = lack * u[i];
      s[2 + i] += lu;
      s[2 + P + i] += lu * v;
      for (int m = 0; m <= i; ++m) s[t++] += lu * u[m];
    }
  }
  for (int a = 0; a < kSums; ++a) out[a] = s[a][0] + s[a][1];
  for (std::size_t j = whole; j < n; ++j) {
    const double lack = std::max(0.0, 1.0 - k / abs_r[j]);
    double u[P];
    for (int i = 0; i < P; ++i) u[i] = x[i][j] - centroid[i];
    out[0] += lack;
    out[1] += lack * y[j];
    int t = 2 + 2 * P;
    for (int i = 0; i < P; ++i) {
      out[2 + i] += lack * u[i];
      out[2 + P + i] += lack * u[i] * y[j];
      for (int m = 0; m <= i; ++m) out[t++] += lack * u[i] * u[m];
    }
  }
}

// The element of rank k (0-based, as std::nth_element puts at k) of v, given a guess [lo, hi] of
// where it lies: a pass the compiler vectorises counts the elements below lo and inside; when rank
// k falls inside, only those few are gathered and selected from, otherwise all of v. The same
// value either way (an order statistic does not depend on how it is found).
double select_rank(const std::vector<double>& v, std::size_t k, double lo, double hi, std::vector<double>& scratch) {
  const std::size_t n = v.size();
  // Two lanes: a comparison gives -1 (true) or 0 per lane.
  using Counts2 = long __attribute__((vector_size(16)));
  const Lanes2 lo2 = {lo, lo}, hi2 = {hi, hi};
  Counts2 below2 = {0, 0}, not_above2 = {0, 0};
  const std::size_t whole = n / 2 * 2;
  for (std::size_t j = 0; j < whole; j += 2) {
    Lanes2 x;
    load2(x, v.data() + j);
    below2 -= x < lo2;
    not_above2 -= x <= hi2;
  }
  long below = below2[0] + below2[1], not_above = not_above2[0] + not_above2[1];
  for (std::size_t j = whole; j < n; ++j) below += v[j] < lo ? 1 : 0, not_above += v[j] <= hi ? 1 : 0;
  const auto rank = static_cast<long>(k);
  if (below <= rank && rank < not_above) {
    std::size_t inside = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (v[j] >= lo && v[j] <= hi) scratch[inside++] = v[j];
    const auto at = scratch.begin() + (rank - below);
    std::nth_element(scratch.begin(), at, scratch.begin() + static_cast<std::ptrdiff_t>(inside));
    return *at;
  }
  std::copy(v.begin(), v.end(), scratch.begin());
  const auto at = scratch.begin() + rank;
  std::nth_element(scratch.begin(), at, scratch.end());
  return *at;
}

}  // namespace

SlidingPlaneFit::SlidingPlaneFit(int dimensions, PlaneFitOptions options)
    : p_(dimensions),
      options_(options),
      median_guess_(static_cast<std::size_t>(std::max(0, options.robust_iterations)) + 1, 0.0) {
  if (dimensions < 1 || dimensions > kMaxSpatialDim)
    throw std::invalid_argument("SlidingPlaneFit: dimensions must be 1 to kMaxSpatialDim");
}

void SlidingPlaneFit::add(const double* x, double y, double sign) {
  sums_.n += sign;
  sums_.y += sign * y;
  for (int i = 0; i < p_; ++i) {
    const double di = x[i] - anchor_[i];
    sums_.d[i] += sign * di;
    sums_.yd[i] += sign * y * di;
    for (int k = 0; k < p_; ++k) sums_.dd[i][k] += sign * di * (x[k] - anchor_[k]);
  }
}

void SlidingPlaneFit::push_back(const VecN& position, double value) {
  std::array<double, kMaxSpatialDim> x{};
  for (int i = 0; i < p_; ++i) x[i] = position[i];
  if (empty()) {
    sums_ = Moments{};
    anchor_ = x;
    updates_ = 0;
  }
  for (int i = 0; i < kMaxSpatialDim; ++i) axis_[i].push_back(x[i]);
  value_.push_back(value);
  add(x.data(), value, 1.0);
  ++updates_;
}

void SlidingPlaneFit::pop_front() {
  if (empty()) return;
  std::array<double, kMaxSpatialDim> x{};
  for (int i = 0; i < kMaxSpatialDim; ++i) x[i] = axis_[i].front(), axis_[i].pop_front();
  add(x.data(), value_.front(), -1.0);
  value_.pop_front();
  ++updates_;
  if (empty()) sums_ = Moments{};
}

void SlidingPlaneFit::clear() {
  for (auto& a : axis_) a.clear();
  value_.clear();
  sums_ = Moments{};
  updates_ = 0;
}

// The sums afresh, about the window's centroid.
void SlidingPlaneFit::resum() {
  const std::size_t n = size();
  std::array<double, kMaxSpatialDim> mean{};
  for (int i = 0; i < p_; ++i) {
    for (std::size_t j = 0; j < n; ++j) mean[i] += axis_[i][j];
    mean[i] /= static_cast<double>(n);
  }
  anchor_ = mean;
  sums_ = Moments{};
  for (std::size_t j = 0; j < n; ++j) {
    std::array<double, kMaxSpatialDim> x{};
    for (int i = 0; i < p_; ++i) x[i] = axis_[i][j];
    add(x.data(), value_[j], 1.0);
  }
  updates_ = 0;
}

std::optional<PlaneFit> SlidingPlaneFit::fit() {
  PlaneFit out;
  if (!fit_into(out)) return std::nullopt;
  return out;
}

bool SlidingPlaneFit::fit_into(PlaneFit& out) {
  const std::size_t count = size();
  const int p = p_;
  if (count == 0 || count < static_cast<std::size_t>(p) + 2) return false;
  if (updates_ >= count) resum();  // the window has turned over since the last exact sums
  const double n = static_cast<double>(count);

  // Unweighted sums about the centroid: sum u u' and sum y u (u = x - centroid; sum u = 0).
  std::array<double, kMaxSpatialDim> m{}, centroid{};
  for (int i = 0; i < p; ++i) m[i] = sums_.d[i] / n, centroid[i] = anchor_[i] + m[i];
  Spatial uu(p, p);
  SmallVector yu(p);
  for (int i = 0; i < p; ++i) {
    yu[i] = sums_.yd[i] - m[i] * sums_.y;
    for (int k = 0; k < p; ++k) uu(i, k) = sums_.dd[i][k] - sums_.d[i] * m[k];
  }
  const Spatial scatter = uu / n;
  const double min_eig =
      Eigen::SelfAdjointEigenSolver<Spatial>(scatter, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (!(min_eig > options_.min_spread2)) return false;

  // The unweighted normal equations of (c, g); each pass subtracts its weight deficit.
  Small full = Small::Zero(p + 1, p + 1);
  SmallVector full_rhs(p + 1);
  full(0, 0) = n;
  full.bottomRightCorner(p, p) = uu;
  full_rhs[0] = sums_.y;
  full_rhs.tail(p) = yu;

  const double* x0 = axis_[0].begin();
  const double* x1 = axis_[1].begin();
  const double* x2 = axis_[2].begin();
  const double* y = value_.begin();
  if (median_guess_.size() < static_cast<std::size_t>(options_.robust_iterations) + 1)
    median_guess_.resize(static_cast<std::size_t>(options_.robust_iterations) + 1, 0.0);
  Small normal = full;
  SmallVector rhs = full_rhs, beta(p + 1);
  abs_residuals_.resize(count);
  select_.resize(count);
  double scale = 0.0;
  for (int it = 0; it <= options_.robust_iterations; ++it) {
    const Eigen::LDLT<Small> ldlt(normal);
    beta = ldlt.solve(rhs);
    // Every residual, for the scale (axes beyond p hold zeros: their terms are exactly 0).
    std::array<double, kMaxSpatialDim> g{};
    for (int i = 0; i < p; ++i) g[i] = beta[1 + i];
    absolute_residuals(x0, x1, x2, y, count, beta[0], g, centroid, abs_residuals_.data());
    // robust_scale: 1.4826 times the median, sought first within 3 % of this pass's last one.
    double& guess = median_guess_[static_cast<std::size_t>(it)];
    const double median = select_rank(abs_residuals_, count / 2, 0.97 * guess, 1.03 * guess, select_);
    guess = median;
    scale = 1.4826 * median;
    if (it == options_.robust_iterations || scale <= 0.0) break;
    // Huber: w_j = k / |r_j| where |r_j| > k; the deficit 1 - w_j of those samples comes off.
    double d[deficit_sums<kMaxSpatialDim>()] = {};
    const double* axes[kMaxSpatialDim] = {x0, x1, x2};
    const double k = options_.huber_k * scale;
    if (p == 1) weight_deficit<1>(axes, y, abs_residuals_.data(), count, k, centroid, d);
    if (p == 2) weight_deficit<2>(axes, y, abs_residuals_.data(), count, k, centroid, d);
    if (p == 3) weight_deficit<3>(axes, y, abs_residuals_.data(), count, k, centroid, d);
    Small deficit(p + 1, p + 1);
    SmallVector deficit_rhs(p + 1);
    deficit(0, 0) = d[0];
    deficit_rhs[0] = d[1];
    int t = 2 + 2 * p;
    for (int i = 0; i < p; ++i) {
      deficit(0, 1 + i) = deficit(1 + i, 0) = d[2 + i];
      deficit_rhs[1 + i] = d[2 + p + i];
      for (int a = 0; a <= i; ++a, ++t) deficit(1 + i, 1 + a) = deficit(1 + a, 1 + i) = d[t];
    }
    normal = full - deficit;
    rhs = full_rhs - deficit_rhs;
  }
  if (!beta.allFinite()) return false;
  const Small inverse = Eigen::LDLT<Small>(normal).solve(Small::Identity(p + 1, p + 1));
  out.gradient = beta.tail(p);
  out.covariance = scale * scale * inverse.bottomRightCorner(p, p);
  out.intercept = beta[0];
  out.centroid.resize(p);
  for (int i = 0; i < p; ++i) out.centroid[i] = centroid[i];
  out.residual_scale = scale;
  out.min_spread2 = min_eig;
  out.samples = static_cast<int>(count);
  return true;
}

}  // namespace rftaxis::optim
