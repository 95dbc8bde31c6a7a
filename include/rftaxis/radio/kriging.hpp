#pragma once
// Local simple kriging: the Gaussian-process posterior of a zero-mean residual field S from noisy
// samples (Cressie 1993, sec. 3.4; Rasmussen & Williams 2006, eq. 2.19), with the exponential
// covariance of correlated shadowing (Gudmundson 1991) plus a nugget:
//   Cov(S(x), S(x')) = sigma^2 exp(-|x - x'| / d_c),    a sample is y_i = S(x_i) + e_i,  e_i ~ N(0, tau^2).
// At x, with the k nearest sample sites (a nanoflann KD-tree):
//   mean(x) = c' (K + N)^-1 y,   var(x) = sigma^2 - c' (K + N)^-1 c,
// c_i = Cov(S(x), S(x_i)), K_ij = Cov(S(x_i), S(x_j)), N = diag(tau^2 / m_i).
// Readings at one site are first averaged (m_i of them; their mean has noise tau^2 / m_i), which
// is exactly what simple kriging does with repeated sites and keeps K regular. With tau = 0 the
// predictor interpolates: mean(x_i) = y_i and var(x_i) = 0 (up to a relative jitter of 1e-10 on
// the diagonal, which keeps K factorable when sites nearly coincide).
// "Local": only the k nearest sites condition the prediction (a Vecchia-type approximation); the
// exponential model's screening is imperfect, so k trades speed for accuracy (docs/calibrate.md
// shows the cost against the global predictor). Beyond max_distance_m from every site the
// prediction is the prior: mean 0, sd sigma.
#include <cstddef>
#include <memory>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::radio {

/// The exponential covariance with nugget.
struct ExponentialCovariance {
  double sigma_db = 4.0;       ///< sqrt of the partial sill [dB]
  double correlation_m = 2.0;  ///< d_c [m]
  double nugget_db = 0.0;      ///< tau [dB]: sd of the white part of each sample
  void validate() const;
  double covariance_db2(double distance_m) const;  ///< sigma^2 exp(-h / d_c) (no nugget)
};

struct KrigingOptions {
  int neighbours = 32;          ///< k
  double max_distance_m = 0.0;  ///< <= 0: 5 d_c (correlation e^-5 = 0.7 %)
  void validate() const;
};

struct KrigingPrediction {
  double mean_db = 0.0;  ///< posterior mean of S(x)
  double sd_db = 0.0;    ///< posterior sd of S(x) (the nugget excluded: a new reading adds tau^2)
  int sites = 0;         ///< sites used (0: the prior)
  /// The kriging system could not be solved (its Cholesky factorisation failed, or the solution is
  /// not finite): mean_db and sd_db are the prior's (0, sigma), sites 0. Issue 26: it was not checked.
  bool failed = false;
};

class LocalKriging {
 public:
  /// `positions` and `values`: the samples (equal length, >= 1). Throws rftaxis::Error.
  LocalKriging(const std::vector<Vec3>& positions, const std::vector<double>& values, const ExponentialCovariance& cov,
               const KrigingOptions& options = {});
  ~LocalKriging();
  LocalKriging(LocalKriging&&) noexcept;
  LocalKriging& operator=(LocalKriging&&) noexcept;

  /// Thread-safe (const; allocates a k x k system per call).
  KrigingPrediction predict(const Vec3& x) const;
  /// The global predictor over every site (O(sites^3) once, then O(sites) a point): for tests and
  /// for measuring what the local approximation costs. Throws when there are more than 20000 sites.
  std::vector<KrigingPrediction> predict_global(const std::vector<Vec3>& points) const;

  std::size_t sites() const;
  const ExponentialCovariance& covariance() const { return cov_; }
  const KrigingOptions& options() const { return options_; }

 private:
  struct Index;
  std::unique_ptr<Index> index_;
  ExponentialCovariance cov_;
  KrigingOptions options_;
};

}  // namespace rftaxis::radio
