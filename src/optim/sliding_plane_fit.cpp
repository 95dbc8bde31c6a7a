#include "rftaxis/optim/sliding_plane_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "rftaxis/core/simd.hpp"

namespace rftaxis::optim {

namespace detail {
// The plane y = c + g . (x - centroid) a tracking pass starts from: with it, weight_deficit also
// computes every |r_j| of that plane into abs_r (instead of reading them), in the same loop.
struct PassPlane {
  double c = 0.0;
  std::array<double, kMaxSpatialDim> g{};
};

}  // namespace detail

namespace {
using detail::PassPlane;
using Spatial = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxSpatialDim, kMaxSpatialDim>;
// Four doubles as one value (core/simd.hpp): lane sums in a fixed order, the same bits in the
// SSE2 and the AVX2 clone of each loop.
using simd::combine4;
using simd::Lanes4;
using simd::load4;
using simd::splat4;
using simd::store4;
using Counts4 = long __attribute__((vector_size(32)));  // a comparison gives -1 (true) or 0 per lane

// The four lanes' counts added up.
[[gnu::always_inline]] inline std::size_t lane_total(const Counts4& v) {
  return static_cast<std::size_t>((v[0] + v[1]) + (v[2] + v[3]));
}

// The Huber weight deficit of the samples: with lack_j = max(0, 1 - k / |r_j|) (0 where
// |r_j| <= k), the sums of lack, lack y, lack u_i, lack y u_i and lack u_i u_m (u = x - centroid),
// in that order (u_i u_m at 2 + 2P + the index of (i, m <= i) in the lower triangle), in four lanes
// each (the accumulators of a pass fit in AVX2's 16 registers for P = 2; 3 spills a little).
template <int P>
constexpr int deficit_sums() {
  return 2 + 2 * P + P * (P + 1) / 2;
}
template <int P>
[[gnu::always_inline]] inline void weight_deficit(const double* const* x, const double* y, double* abs_r,
                                                  std::size_t n, double k,
                                                  const std::array<double, kMaxSpatialDim>& centroid, double* out,
                                                  PassPlane* plane) {
  constexpr int kSums = deficit_sums<P>();
  const Lanes4 zero = {0, 0, 0, 0}, one = {1, 1, 1, 1}, kk = {k, k, k, k};
  Lanes4 c[P], g[P], c0 = zero;
  for (int i = 0; i < P; ++i) c[i] = Lanes4{centroid[i], centroid[i], centroid[i], centroid[i]};
  if (plane != nullptr) {
    for (int i = 0; i < P; ++i) g[i] = Lanes4{plane->g[i], plane->g[i], plane->g[i], plane->g[i]};
    c0 = Lanes4{plane->c, plane->c, plane->c, plane->c};
  }
  Lanes4 s[kSums];
  for (auto& v : s) v = zero;
  const std::size_t whole = n / 4 * 4;
  for (std::size_t j = 0; j < whole; j += 4) {
    Lanes4 r, v, u[P];
    load4(v, y + j);
    for (int i = 0; i < P; ++i) load4(u[i], x[i] + j), u[i] -= c[i];
    if (plane != nullptr) {
      r = v - c0;
      for (int i = 0; i < P; ++i) r -= g[i] * u[i];
      r = r < zero ? -r : r;
      store4(abs_r + j, r);
    } else {
      load4(r, abs_r + j);
    }
    Lanes4 lack = one - kk / r;
    lack = lack > zero ? lack : zero;
    s[0] += lack;
    s[1] += lack * v;
    int t = 2 + 2 * P;
    for (int i = 0; i < P; ++i) {
      const Lanes4 lu = lack * u[i];
      s[2 + i] += lu;
      s[2 + P + i] += lu * v;
      for (int m = 0; m <= i; ++m) s[t++] += lu * u[m];
    }
  }
  for (int a = 0; a < kSums; ++a) out[a] = combine4(s[a]);
  for (std::size_t j = whole; j < n; ++j) {
    double u[P];
    for (int i = 0; i < P; ++i) u[i] = x[i][j] - centroid[i];
    if (plane != nullptr) {
      double r = y[j] - plane->c;
      for (int i = 0; i < P; ++i) r -= plane->g[i] * u[i];
      abs_r[j] = std::abs(r);
    }
    const double lack = std::max(0.0, 1.0 - k / abs_r[j]);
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

// The loop for each dimension, in an SSE2 and an AVX2 copy.
RFTAXIS_SIMD_CLONES
void weight_deficit_1(const double* const* x, const double* y, double* abs_r, std::size_t n, double k,
                      const std::array<double, kMaxSpatialDim>& centroid, double* out, PassPlane* plane) {
  weight_deficit<1>(x, y, abs_r, n, k, centroid, out, plane);
}
RFTAXIS_SIMD_CLONES
void weight_deficit_2(const double* const* x, const double* y, double* abs_r, std::size_t n, double k,
                      const std::array<double, kMaxSpatialDim>& centroid, double* out, PassPlane* plane) {
  weight_deficit<2>(x, y, abs_r, n, k, centroid, out, plane);
}
RFTAXIS_SIMD_CLONES
void weight_deficit_3(const double* const* x, const double* y, double* abs_r, std::size_t n, double k,
                      const std::array<double, kMaxSpatialDim>& centroid, double* out, PassPlane* plane) {
  weight_deficit<3>(x, y, abs_r, n, k, centroid, out, plane);
}

// The element of rank k of a[0, m) (what std::nth_element puts at a + k), for the few residuals
// inside a median's guess: the one with at most k others below it and more than k not above it,
// found by counting (m^2 / 2 comparisons on average, four at a time, no data-dependent branch but
// the last), which beats introselect's mispredicted branches on a dozen values.
[[gnu::always_inline]] inline double select_by_counting(const double* a, std::size_t m, std::size_t k) {
  const std::size_t whole = m / 4 * 4;
  for (std::size_t i = 0; i + 1 < m; ++i) {
    Lanes4 v;
    splat4(v, a[i]);
    Counts4 less4 = {0, 0, 0, 0}, not_above4 = {0, 0, 0, 0};
    for (std::size_t j = 0; j < whole; j += 4) {
      Lanes4 b;
      load4(b, a + j);
      less4 -= b < v;
      not_above4 -= b <= v;
    }
    std::size_t less = lane_total(less4), not_above = lane_total(not_above4);
    for (std::size_t j = whole; j < m; ++j) less += a[j] < a[i] ? 1 : 0, not_above += a[j] <= a[i] ? 1 : 0;
    if (less <= k && k < not_above) return a[i];
  }
  return a[m - 1];  // the only one left
}

// |r_j| = |y_j - c - g . (x_j - centroid)| of every sample into abs_r (P axes), and the element
// of rank n / 2 (as std::nth_element puts there) of them, given a guess [lo, hi] of where it lies:
// the residual loop (four lanes) counts the residuals below lo and not above hi and copies those
// inside into scratch (every lane is stored, only those inside advance the end: no branch); when
// the rank falls inside, the median is selected from those few, otherwise from all of them. The
// same value either way (an order statistic does not depend on how it is found).
template <int P>
[[gnu::always_inline]] inline double residuals_and_median(const double* const* x, const double* y, std::size_t n,
                                                          double c, const std::array<double, kMaxSpatialDim>& g,
                                                          const std::array<double, kMaxSpatialDim>& centroid,
                                                          double lo, double hi, double* abs_r, double* scratch) {
  Lanes4 lo4, hi4, c4, zero, g4[P], m4[P];
  splat4(lo4, lo), splat4(hi4, hi), splat4(c4, c), splat4(zero, 0.0);
  for (int i = 0; i < P; ++i) splat4(g4[i], g[i]), splat4(m4[i], centroid[i]);
  Counts4 below4 = {0, 0, 0, 0}, not_above4 = {0, 0, 0, 0};
  double* inside = scratch;  // past the last residual copied
  const std::size_t whole = n / 4 * 4;
  for (std::size_t j = 0; j < whole; j += 4) {
    Lanes4 r, u;
    load4(r, y + j);
    r -= c4;
    for (int i = 0; i < P; ++i) load4(u, x[i] + j), r -= g4[i] * (u - m4[i]);
    r = r < zero ? -r : r;
    store4(abs_r + j, r);
    const Counts4 under = r < lo4, within = r <= hi4;
    below4 -= under;
    not_above4 -= within;
    // Lane l goes to inside[number of lanes before it that are inside]: the offsets do not wait
    // on each other's stores, only the end pointer moves once per block.
    const Counts4 in = within & ~under;
    const long a0 = in[0] & 1, a01 = a0 + (in[1] & 1), a012 = a01 + (in[2] & 1);
    inside[0] = r[0], inside[a0] = r[1], inside[a01] = r[2], inside[a012] = r[3];
    inside += a012 + (in[3] & 1);
  }
  std::size_t below = lane_total(below4), not_above = lane_total(not_above4);
  for (std::size_t j = whole; j < n; ++j) {
    double r = y[j] - c;
    for (int i = 0; i < P; ++i) r -= g[i] * (x[i][j] - centroid[i]);
    r = std::abs(r);
    abs_r[j] = r;
    below += r < lo ? 1 : 0;
    not_above += r <= hi ? 1 : 0;
    *inside = r, inside += (r >= lo) & (r <= hi) ? 1 : 0;
  }
  const std::size_t rank = n / 2;
  if (below <= rank && rank < not_above) {
    const auto m = static_cast<std::size_t>(inside - scratch);
    if (m <= 48) return select_by_counting(scratch, m, rank - below);
    std::nth_element(scratch, scratch + (rank - below), inside);
    return scratch[rank - below];
  }
  std::copy(abs_r, abs_r + n, scratch);
  std::nth_element(scratch, scratch + rank, scratch + n);
  return scratch[rank];
}

// The residual loop for each dimension, in an SSE2 and an AVX2 copy.
RFTAXIS_SIMD_CLONES
double residuals_and_median_1(const double* const* x, const double* y, std::size_t n, double c,
                              const std::array<double, kMaxSpatialDim>& g,
                              const std::array<double, kMaxSpatialDim>& centroid, double lo, double hi, double* abs_r,
                              double* scratch) {
  return residuals_and_median<1>(x, y, n, c, g, centroid, lo, hi, abs_r, scratch);
}
RFTAXIS_SIMD_CLONES
double residuals_and_median_2(const double* const* x, const double* y, std::size_t n, double c,
                              const std::array<double, kMaxSpatialDim>& g,
                              const std::array<double, kMaxSpatialDim>& centroid, double lo, double hi, double* abs_r,
                              double* scratch) {
  return residuals_and_median<2>(x, y, n, c, g, centroid, lo, hi, abs_r, scratch);
}
RFTAXIS_SIMD_CLONES
double residuals_and_median_3(const double* const* x, const double* y, std::size_t n, double c,
                              const std::array<double, kMaxSpatialDim>& g,
                              const std::array<double, kMaxSpatialDim>& centroid, double lo, double hi, double* abs_r,
                              double* scratch) {
  return residuals_and_median<3>(x, y, n, c, g, centroid, lo, hi, abs_r, scratch);
}

// The smallest eigenvalue of a symmetric p x p scatter (p <= 3): closed form for p <= 2 (the
// ground robot's every control step), Eigen's solver for 3.
template <class Matrix>
double smallest_eigenvalue(const Matrix& a) {
  if (a.rows() == 1) return a(0, 0);
  if (a.rows() == 2) {
    const double mean = 0.5 * (a(0, 0) + a(1, 1)), half_gap = 0.5 * (a(0, 0) - a(1, 1));
    return mean - std::hypot(half_gap, a(0, 1));
  }
  return Eigen::SelfAdjointEigenSolver<Matrix>(a, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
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
  // At the fixed dimension (unrolled: every packet comes in and goes out once).
  const auto at = [&]<int P>() {
    sums_.n += sign;
    sums_.y += sign * y;
    for (int i = 0; i < P; ++i) {
      const double di = x[i] - anchor_[i];
      sums_.d[i] += sign * di;
      sums_.yd[i] += sign * y * di;
      for (int k = 0; k < P; ++k) sums_.dd[i][k] += sign * di * (x[k] - anchor_[k]);
    }
  };
  if (p_ == 1) at.template operator()<1>();
  if (p_ == 2) at.template operator()<2>();
  if (p_ == 3) at.template operator()<3>();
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
  ++since_warm_;
  ++changes_;
}

void SlidingPlaneFit::pop_front() {
  if (empty()) return;
  std::array<double, kMaxSpatialDim> x{};
  for (int i = 0; i < kMaxSpatialDim; ++i) x[i] = axis_[i].front(), axis_[i].pop_front();
  add(x.data(), value_.front(), -1.0);
  value_.pop_front();
  ++updates_;
  ++since_warm_;
  ++changes_;
  if (empty()) sums_ = Moments{}, warm_ = false;
}

void SlidingPlaneFit::clear() {
  for (auto& a : axis_) a.clear();
  value_.clear();
  sums_ = Moments{};
  updates_ = 0;
  warm_ = false;
  ++changes_;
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

// The window's centroid, the unweighted normal equations of (c, g) about it and the degeneracy
// check, from the running sums alone.
bool SlidingPlaneFit::prepare(Prepared& w) {
  const std::size_t count = size();
  const int p = p_;
  if (count == 0 || count < static_cast<std::size_t>(p) + 2) return false;
  if (updates_ >= count) resum();  // the window has turned over since the last exact sums
  const double n = static_cast<double>(count);
  w.count = count;
  // Unweighted sums about the centroid: sum u u' and sum y u (u = x - centroid; sum u = 0).
  std::array<double, kMaxSpatialDim> m{};
  w.centroid = {};
  for (int i = 0; i < p; ++i) m[i] = sums_.d[i] / n, w.centroid[i] = anchor_[i] + m[i];
  Spatial uu(p, p);
  SmallVector yu(p);
  for (int i = 0; i < p; ++i) {
    yu[i] = sums_.yd[i] - m[i] * sums_.y;
    for (int k = 0; k < p; ++k) uu(i, k) = sums_.dd[i][k] - sums_.d[i] * m[k];
  }
  const Spatial scatter = uu / n;
  w.min_eig = smallest_eigenvalue(scatter);
  if (!(w.min_eig > options_.min_spread2)) return false;
  // The unweighted normal equations of (c, g); a Huber pass subtracts its weight deficit.
  w.full = Small::Zero(p + 1, p + 1);
  w.full_rhs.resize(p + 1);
  w.full(0, 0) = n;
  w.full.bottomRightCorner(p, p) = uu;
  w.full_rhs[0] = sums_.y;
  w.full_rhs.tail(p) = yu;
  abs_residuals_.resize(count);
  select_.resize(count);
  return true;
}

// The normal equations less the weight deficit d (as weight_deficit lays it out), at their fixed
// size (P + 1 unknowns; solved by Eigen's fixed-size Cholesky, unrolled: every weight is positive
// and the spread check passed, so they are positive definite).
template <int P>
void SlidingPlaneFit::subtract_deficit(const Prepared& w, const double* d, Normal<P>& normal,
                                       UnknownVector<P>& rhs) const {
  normal = w.full.template topLeftCorner<P + 1, P + 1>();
  rhs = w.full_rhs.template head<P + 1>();
  normal(0, 0) -= d[0];
  rhs[0] -= d[1];
  int t = 2 + 2 * P;
  for (int i = 0; i < P; ++i) {
    normal(0, 1 + i) -= d[2 + i];
    normal(1 + i, 0) -= d[2 + i];
    rhs[1 + i] -= d[2 + P + i];
    for (int a = 0; a < i; ++a, ++t) normal(1 + i, 1 + a) -= d[t], normal(1 + a, 1 + i) -= d[t];
    normal(1 + i, 1 + i) -= d[t++];
  }
}

// The weight deficit of the window's samples for residuals abs_residuals_ and threshold k (with
// `plane`: the residuals of that plane, computed into abs_residuals_ in the same loop).
void SlidingPlaneFit::deficit_sums_of(const Prepared& w, double k, double* d, PassPlane* plane) {
  const double* axes[kMaxSpatialDim] = {axis_[0].begin(), axis_[1].begin(), axis_[2].begin()};
  const double* y = value_.begin();
  double* r = abs_residuals_.data();
  if (p_ == 1) weight_deficit_1(axes, y, r, w.count, k, w.centroid, d, plane);
  if (p_ == 2) weight_deficit_2(axes, y, r, w.count, k, w.centroid, d, plane);
  if (p_ == 3) weight_deficit_3(axes, y, r, w.count, k, w.centroid, d, plane);
}

// |residual| of every sample against the plane (c at the centroid, g), into abs_residuals_, and
// their median, sought first within 5 % of `guess` (updated).
double SlidingPlaneFit::median_abs_residual(const Prepared& w, double c, const std::array<double, kMaxSpatialDim>& g,
                                            double& guess) {
  const double* axes[kMaxSpatialDim] = {axis_[0].begin(), axis_[1].begin(), axis_[2].begin()};
  const double lo = 0.95 * guess, hi = 1.05 * guess;
  double* r = abs_residuals_.data();
  double* scratch = select_.data();
  if (p_ == 1) guess = residuals_and_median_1(axes, value_.begin(), w.count, c, g, w.centroid, lo, hi, r, scratch);
  if (p_ == 2) guess = residuals_and_median_2(axes, value_.begin(), w.count, c, g, w.centroid, lo, hi, r, scratch);
  if (p_ == 3) guess = residuals_and_median_3(axes, value_.begin(), w.count, c, g, w.centroid, lo, hi, r, scratch);
  return guess;
}

template <int P>
void SlidingPlaneFit::finish(const Prepared& w, const Eigen::LLT<Normal<P>>& normal, const UnknownVector<P>& beta,
                             double scale, PlaneFit& out) const {
  // The gradient block of the inverse: the solves for the gradient's unit vectors only.
  const Eigen::Matrix<double, P + 1, P> gradient_columns =
      normal.solve(Normal<P>::Identity().template rightCols<P>());
  out.gradient = beta.template tail<P>();
  out.covariance = scale * scale * gradient_columns.template bottomRows<P>();
  out.intercept = beta[0];
  out.centroid.resize(P);
  for (int i = 0; i < P; ++i) out.centroid[i] = w.centroid[i];
  out.residual_scale = scale;
  out.min_spread2 = w.min_eig;
  out.samples = static_cast<int>(w.count);
}

bool SlidingPlaneFit::fit_into(PlaneFit& out, Scale scale) {
  deferred_.pending = false;
  Prepared w;
  if (!prepare(w)) return false;
  if (median_guess_.size() < static_cast<std::size_t>(options_.robust_iterations) + 1)
    median_guess_.resize(static_cast<std::size_t>(options_.robust_iterations) + 1, 0.0);
  if (p_ == 1) return robust_passes<1>(w, out, scale);
  if (p_ == 2) return robust_passes<2>(w, out, scale);
  return robust_passes<3>(w, out, scale);
}

// fit_plane's Huber IRLS from the least-squares start, each pass one residual loop (the scale)
// and, but the last, one weight-deficit loop; the last pass's residual loop (the reported scale)
// waits for complete_scale when deferred.
template <int P>
bool SlidingPlaneFit::robust_passes(const Prepared& w, PlaneFit& out, Scale when) {
  Normal<P> normal = w.full.template topLeftCorner<P + 1, P + 1>();
  UnknownVector<P> rhs = w.full_rhs.template head<P + 1>(), beta = UnknownVector<P>::Zero();
  Eigen::LLT<Normal<P>> cholesky;
  double scale = 0.0;
  for (int it = 0; it <= options_.robust_iterations; ++it) {
    cholesky.compute(normal);
    if (cholesky.info() != Eigen::Success) return false;  // not positive definite: no fit
    const UnknownVector<P> step = -beta;
    beta = cholesky.solve(rhs);
    // Converged (PlaneFitOptions::step_tolerance_se): this pass moved the gradient by less than
    // the tolerance in standard errors at the last pass's scale; it is the last.
    const Eigen::Matrix<double, P, 1> moved = (step + beta).template tail<P>();
    const bool last =
        it == options_.robust_iterations ||
        (it > 1 && options_.step_tolerance_se > 0.0 &&
         std::sqrt(moved.dot(normal.template bottomRightCorner<P, P>() * moved)) < options_.step_tolerance_se * scale);
    if (last && when == Scale::kDeferred) {
      if (!beta.allFinite()) return false;
      finish<P>(w, cholesky, beta, std::numeric_limits<double>::quiet_NaN(), out);
      deferred_ = {true, changes_, it, w, normal};
      return true;
    }
    // Every residual, for the scale (axes beyond P hold zeros: their terms are exactly 0).
    std::array<double, kMaxSpatialDim> g{};
    for (int i = 0; i < P; ++i) g[i] = beta[1 + i];
    // robust_scale: 1.4826 times the median, sought first within 5 % of this pass's last one.
    scale = 1.4826 * median_abs_residual(w, beta[0], g, median_guess_[static_cast<std::size_t>(it)]);
    if (last || scale <= 0.0) break;
    // Huber: w_j = k / |r_j| where |r_j| > k; the deficit 1 - w_j of those samples comes off.
    double d[deficit_sums<kMaxSpatialDim>()] = {};
    deficit_sums_of(w, options_.huber_k * scale, d);
    subtract_deficit<P>(w, d, normal, rhs);
  }
  if (!beta.allFinite()) return false;
  finish<P>(w, cholesky, beta, scale, out);
  return true;
}

void SlidingPlaneFit::complete_scale(PlaneFit& out) {
  if (!deferred_.pending) return;
  if (deferred_.changes != changes_)
    throw std::logic_error("SlidingPlaneFit::complete_scale: the window changed since the deferred fit");
  deferred_.pending = false;
  if (p_ == 1) return complete_scale_at<1>(out);
  if (p_ == 2) return complete_scale_at<2>(out);
  complete_scale_at<3>(out);
}

// The last pass's residual loop, and the covariance from its normal equations (factorised again:
// the same bits as the factorisation the pass solved with).
template <int P>
void SlidingPlaneFit::complete_scale_at(PlaneFit& out) {
  const Prepared& w = deferred_.w;
  std::array<double, kMaxSpatialDim> g{};
  for (int i = 0; i < P; ++i) g[i] = out.gradient[i];
  const auto pass = static_cast<std::size_t>(deferred_.pass);
  const double scale = 1.4826 * median_abs_residual(w, out.intercept, g, median_guess_[pass]);
  const Eigen::LLT<Normal<P>> cholesky(Normal<P>(deferred_.normal.template topLeftCorner<P + 1, P + 1>()));
  UnknownVector<P> beta;
  beta[0] = out.intercept;
  beta.template tail<P>() = out.gradient;
  finish<P>(w, cholesky, beta, scale, out);
}

bool SlidingPlaneFit::track_into(PlaneFit& out) {
  deferred_.pending = false;
  const bool cold = !warm_ || since_warm_ * 2 > size();
  if (cold) {
    if (!fit_into(out)) return false;
    remember(out);
    return true;
  }
  Prepared w;
  if (!prepare(w)) return false;
  const bool fitted = p_ == 1 ? tracking_pass<1>(w, out) : p_ == 2 ? tracking_pass<2>(w, out) : tracking_pass<3>(w, out);
  if (fitted) remember(out);
  return fitted;
}

template <int P>
bool SlidingPlaneFit::tracking_pass(const Prepared& w, PlaneFit& out) {
  // The last tracked plane, its intercept carried to this window's centroid, and its scale.
  double c = warm_intercept_, scale = warm_scale_;
  std::array<double, kMaxSpatialDim> g{};
  for (int i = 0; i < P; ++i) g[i] = warm_gradient_[i], c += g[i] * (w.centroid[i] - warm_centroid_[i]);
  // One Huber pass in one loop over the window: the weights of the plane's residuals at its scale
  // (none below one without a scale).
  PassPlane plane{c, g};
  double d[deficit_sums<kMaxSpatialDim>()] = {};
  const double k = scale > 0.0 ? options_.huber_k * scale : std::numeric_limits<double>::infinity();
  deficit_sums_of(w, k, d, &plane);
  Normal<P> normal;
  UnknownVector<P> rhs;
  subtract_deficit<P>(w, d, normal, rhs);
  const Eigen::LLT<Normal<P>> cholesky(normal);
  if (cholesky.info() != Eigen::Success) return false;
  const UnknownVector<P> beta = cholesky.solve(rhs);
  if (!beta.allFinite()) return false;
  c = beta[0];
  for (int i = 0; i < P; ++i) g[i] = beta[1 + i];
  // The scale of the new plane's residuals (the reported one, and the next step's).
  scale = 1.4826 * median_abs_residual(w, c, g, track_guess_);
  finish<P>(w, cholesky, beta, scale, out);
  return true;
}

void SlidingPlaneFit::remember(const PlaneFit& fit) {
  warm_ = true;
  since_warm_ = 0;
  warm_intercept_ = fit.intercept;
  warm_scale_ = fit.residual_scale;
  for (int i = 0; i < p_; ++i) warm_gradient_[i] = fit.gradient[i], warm_centroid_[i] = fit.centroid[i];
}

}  // namespace rftaxis::optim
