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
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "rftaxis/core/sliding_buffer.hpp"
#include "rftaxis/core/vec.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::optim {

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
  /// The same, into `out` (its storage reused: no allocation after the first); false for nullopt.
  bool fit_into(PlaneFit& out);

 private:
  // Sums over the window about anchor_: n, sum d, sum d d', sum y, sum y d (d = x - anchor_).
  struct Moments {
    double n = 0.0, y = 0.0;
    std::array<double, kMaxSpatialDim> d{}, yd{};
    std::array<std::array<double, kMaxSpatialDim>, kMaxSpatialDim> dd{};
  };
  void add(const double* x, double y, double sign);
  void resum();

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
};

}  // namespace rftaxis::optim
