#pragma once
// The robust plane fit of fit_plane (plane_fit.hpp) over a window that slides along a path
// (issue 16; docs/performance.md): samples enter at the back and leave at the front, and fit()
// gives what fit_plane gives on the window's samples in the same order, up to rounding.
//  - Moments of the window (count, sums of the positions, of their outer products, of the values
//    and of value times position, all about an anchor near the window) are running sums, O(1) per
//    sample in and out. Every time as many samples have gone in and out as the window holds, they
//    are summed afresh about the window's centroid, so rounding cannot accumulate.
//  - The ordinary least-squares start and the position scatter (the degeneracy check) come from
//    these sums alone.
//  - Each Huber IRLS pass needs every residual (for the scale, 1.4826 MAD) but changes the normal
//    equations only where a weight is below one: the pass subtracts the weight deficit
//    (1 - w_j) z_j z_j' of the down-weighted samples (|r_j| > k s) from the unweighted sums.
// No heap allocation once the window's storage and scratch have grown to the largest window.
//
// track_into() is a cheaper fit for a controller that fits every control step (opt-in,
// taxis.continuous.tracked_fit; docs/performance.md): the window moves by a few samples between
// steps, so instead of three Huber passes from the plain least-squares start it makes one pass from
// the last tracked plane (its intercept carried to the new centroid): the weights of that plane's
// residuals at its scale, one solve, and the scale of the new plane's residuals (the reported
// residual_scale and the covariance's s). On a window that stands still the tracked
// fit converges to the fixed point of Huber IRLS with the MAD scale, the point fit() approaches
// with its passes; as the window slides it follows it, one IRLS step per control step. It refits
// from scratch, as fit() does, when it has no tracked plane or more than half the window has
// turned over since the last one (after a leg without fits).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "rftaxis/core/sliding_buffer.hpp"
#include "rftaxis/core/vec.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::optim {

namespace detail {
struct PassPlane;  // a tracking pass's starting plane (sliding_plane_fit.cpp)
}

class SlidingPlaneFit {
 public:
  /// dimensions: of the positions (1 to kMaxSpatialDim).
  explicit SlidingPlaneFit(int dimensions, PlaneFitOptions options = {});

  void push_back(const VecN& position, double value);
  void pop_front();
  void clear();
  std::size_t size() const { return value_.size(); }
  bool empty() const { return value_.empty(); }

  /// fit_plane of the window (nullopt: fewer than p + 2 samples, degenerate spread, non-finite).
  std::optional<PlaneFit> fit();
  /// When fit_into gives the last pass's residual scale (and with it the covariance): at once, or
  /// only when complete_scale asks for it. That scale is the median |residual| of the final plane,
  /// a whole pass over the window that changes neither the plane nor the gradient; a controller
  /// that needs it only now and then (the pass test of continuous taxis) defers it.
  enum class Scale { kNow, kDeferred };
  /// The same, into `out` (its storage reused: no allocation after the first); false for nullopt.
  /// Deferred: out.residual_scale and out.covariance are NaN until complete_scale(out).
  bool fit_into(PlaneFit& out, Scale scale = Scale::kNow);
  /// The residual scale and covariance of the plane the last fit_into(out, Scale::kDeferred) gave,
  /// bit for bit those fit_into(out) gives. Nothing to do when nothing was deferred; throws
  /// std::logic_error when the window changed since.
  void complete_scale(PlaneFit& out);
  /// The tracked fit (see above): one Huber pass from the last tracked plane, or fit_into() when
  /// there is none or more than half the window turned over since; false as fit_into().
  bool track_into(PlaneFit& out);

 private:
  // Sums over the window about anchor_: n, sum d, sum d d', sum y, sum y d (d = x - anchor_).
  struct Moments {
    double n = 0.0, y = 0.0;
    std::array<double, kMaxSpatialDim> d{}, yd{};
    std::array<std::array<double, kMaxSpatialDim>, kMaxSpatialDim> dd{};
  };
  // The (p + 1) x (p + 1) normal equations at most: fixed capacity, no heap.
  static constexpr int kMaxUnknowns = kMaxSpatialDim + 1;
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxUnknowns, kMaxUnknowns>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxUnknowns, 1>;
  // What every pass over this window shares.
  struct Prepared {
    std::size_t count = 0;
    std::array<double, kMaxSpatialDim> centroid{};
    double min_eig = 0.0;  // of the position scatter per sample
    Small full;            // the unweighted normal equations of (c, g) about the centroid
    SmallVector full_rhs;
  };
  void add(const double* x, double y, double sign);
  void resum();
  bool prepare(Prepared& w);
  double median_abs_residual(const Prepared& w, double c, const std::array<double, kMaxSpatialDim>& g, double& guess);
  void deficit_sums_of(const Prepared& w, double k, double* d, detail::PassPlane* plane = nullptr);
  // The passes at the fixed size of P dimensions.
  template <int P>
  using Normal = Eigen::Matrix<double, P + 1, P + 1>;
  template <int P>
  using UnknownVector = Eigen::Matrix<double, P + 1, 1>;
  template <int P>
  bool robust_passes(const Prepared& w, PlaneFit& out, Scale scale);
  template <int P>
  void complete_scale_at(PlaneFit& out);
  template <int P>
  bool tracking_pass(const Prepared& w, PlaneFit& out);
  template <int P>
  void subtract_deficit(const Prepared& w, const double* d, Normal<P>& normal, UnknownVector<P>& rhs) const;
  template <int P>
  void finish(const Prepared& w, const Eigen::LLT<Normal<P>>& normal, const UnknownVector<P>& beta, double scale,
              PlaneFit& out) const;
  void remember(const PlaneFit& fit);

  int p_;
  PlaneFitOptions options_;
  // The window as columns (axes beyond p_ hold zeros), for loops the compiler vectorises.
  std::array<SlidingBuffer<double>, kMaxSpatialDim> axis_;
  SlidingBuffer<double> value_;
  std::array<double, kMaxSpatialDim> anchor_{};
  Moments sums_;
  std::size_t updates_ = 0;                     // pushes and pops since the last resum
  std::vector<double> abs_residuals_, select_;  // scratch
  std::vector<double> median_guess_;            // per IRLS pass, its last median |residual|
  // A deferred scale: the window it was fitted on (changes_ then) and its final normal equations.
  std::uint64_t changes_ = 0;  // pushes, pops and clears so far
  struct Deferred {
    bool pending = false;
    std::uint64_t changes = 0;
    int pass = 0;  // the last pass
    Prepared w;
    Small normal;
  } deferred_;
  // The last tracked plane: y = intercept + gradient . (x - centroid), and its residual scale.
  bool warm_ = false;
  std::size_t since_warm_ = 0;  // pushes and pops since
  double warm_intercept_ = 0.0, warm_scale_ = 0.0, track_guess_ = 0.0;  // track_guess_: its last median
  std::array<double, kMaxSpatialDim> warm_gradient_{}, warm_centroid_{};
};

}  // namespace rftaxis::optim
