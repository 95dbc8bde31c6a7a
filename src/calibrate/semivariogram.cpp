#include "rftaxis/calibrate/semivariogram.hpp"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

void SemivariogramOptions::validate() const {
  if (!(std::isfinite(bin_width_m) && bin_width_m > 0.0))
    throw Error("semivariogram bin_width_m: must be > 0, got " + std::to_string(bin_width_m));
  if (!std::isfinite(max_lag_m)) throw Error("semivariogram max_lag_m: must be finite");
}

double effective_max_lag_m(const std::vector<Vec3>& position, const SemivariogramOptions& o) {
  if (o.max_lag_m > 0.0) return o.max_lag_m;
  if (position.empty()) return o.bin_width_m;
  Vec3 lo = position.front(), hi = position.front();
  for (const auto& p : position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // Half the bounding box diagonal: about half the largest pair distance.
  return std::max(o.bin_width_m, 0.5 * (hi - lo).norm());
}

std::vector<SemivariogramBin> empirical_semivariogram(const std::vector<Vec3>& position, const Eigen::VectorXd& value,
                                                      const std::vector<std::uint32_t>& group,
                                                      const SemivariogramOptions& o) {
  o.validate();
  const std::size_t n = position.size();
  if (static_cast<std::size_t>(value.size()) != n || group.size() != n)
    throw Error("empirical_semivariogram: positions, values and groups differ in length");
  const double max_lag = effective_max_lag_m(position, o);
  const auto nbins = static_cast<std::size_t>(std::ceil(max_lag / o.bin_width_m));
  std::vector<double> sum_sq(nbins, 0.0), sum_lag(nbins, 0.0);
  std::vector<std::uint64_t> count(nbins, 0);
  const double max2 = max_lag * max_lag;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& pi = position[i];
    const double vi = value[static_cast<Eigen::Index>(i)];
    for (std::size_t j = i + 1; j < n; ++j) {
      if (group[j] != group[i]) continue;
      const double d2 = (position[j] - pi).squaredNorm();
      if (d2 >= max2) continue;
      const double d = std::sqrt(d2);
      const auto b = std::min(nbins - 1, static_cast<std::size_t>(d / o.bin_width_m));
      const double diff = value[static_cast<Eigen::Index>(j)] - vi;
      sum_sq[b] += diff * diff;
      sum_lag[b] += d;
      ++count[b];
    }
  }
  std::vector<SemivariogramBin> bins;
  for (std::size_t b = 0; b < nbins; ++b)
    if (count[b] > 0) {
      const double c = static_cast<double>(count[b]);
      bins.push_back({sum_lag[b] / c, 0.5 * sum_sq[b] / c, count[b]});
    }
  return bins;
}

double ExponentialVariogram::gamma_db2(double h) const {
  if (h <= 0.0) return 0.0;
  return nugget_db2 + partial_sill_db2 * (1.0 - std::exp(-h / range_m));
}
double ExponentialVariogram::covariance_db2(double h) const { return partial_sill_db2 * std::exp(-h / range_m); }
double ExponentialVariogram::sigma_db() const { return std::sqrt(partial_sill_db2); }
double ExponentialVariogram::nugget_sd_db() const { return std::sqrt(nugget_db2); }

namespace {

// Cressie's weighted residuals r_k = sqrt(N_k) (g_hat_k / g(h_k) - 1) over u = (sqrt c0, sqrt c1, ln a).
// The model at a bin uses the bin's mean lag; a bin at lag 0 (pairs at one position) has g = c0.
struct CressieFunctor : Eigen::DenseFunctor<double> {
  CressieFunctor(const std::vector<SemivariogramBin>& bins, double min_range, double max_range)
      : Eigen::DenseFunctor<double>(3, static_cast<int>(bins.size())), bins_(bins), min_range_(min_range), max_range_(max_range) {}

  ExponentialVariogram model(const InputType& u) const {
    ExponentialVariogram m;
    m.nugget_db2 = u[0] * u[0];
    m.partial_sill_db2 = u[1] * u[1];
    m.range_m = std::clamp(std::exp(u[2]), min_range_, max_range_);
    return m;
  }
  static double g(const ExponentialVariogram& m, double h) {
    return m.nugget_db2 + m.partial_sill_db2 * (1.0 - std::exp(-h / m.range_m));
  }
  int operator()(const InputType& u, ValueType& f) const {
    const auto m = model(u);
    for (std::size_t k = 0; k < bins_.size(); ++k) {
      const double gk = std::max(g(m, bins_[k].lag_m), 1e-12);
      f[static_cast<Eigen::Index>(k)] = std::sqrt(static_cast<double>(bins_[k].pairs)) * (bins_[k].gamma_db2 / gk - 1.0);
    }
    ++evaluations;
    return 0;
  }
  int df(const InputType& u, JacobianType& J) const {
    const auto m = model(u);
    const double a = m.range_m;
    const bool range_free = std::exp(u[2]) > min_range_ && std::exp(u[2]) < max_range_;
    for (std::size_t k = 0; k < bins_.size(); ++k) {
      const double h = bins_[k].lag_m, e = std::exp(-h / a);
      const double gk = std::max(g(m, h), 1e-12);
      const double w = std::sqrt(static_cast<double>(bins_[k].pairs));
      const double dr_dg = -w * bins_[k].gamma_db2 / (gk * gk);
      const auto row = static_cast<Eigen::Index>(k);
      J(row, 0) = dr_dg * 2.0 * u[0];
      J(row, 1) = dr_dg * 2.0 * u[1] * (1.0 - e);
      // dg/d ln a = c1 * d/d ln a (1 - e^{-h/a}) = -c1 e^{-h/a} h / a
      J(row, 2) = range_free ? dr_dg * (-m.partial_sill_db2 * e * h / a) : 0.0;
    }
    return 0;
  }
  const std::vector<SemivariogramBin>& bins_;
  double min_range_, max_range_;
  mutable int evaluations = 0;
};

}  // namespace

VariogramFit fit_exponential(const std::vector<SemivariogramBin>& bins, double min_range_m) {
  if (bins.size() < 4) throw Error("semivariogram fit: need at least 4 non-empty lag bins, got " + std::to_string(bins.size()));
  double max_lag = 0.0;
  for (const auto& b : bins) max_lag = std::max(max_lag, b.lag_m);
  // Starting values: nugget from the first bin, sill from the mean of the last third of the bins,
  // range from the first lag whose gamma passes c0 + (1 - 1/e) c1.
  const double c0 = std::max(bins.front().gamma_db2, 1e-6);
  double tail = 0.0;
  std::size_t tail_n = 0;
  for (std::size_t k = bins.size() * 2 / 3; k < bins.size(); ++k) tail += bins[k].gamma_db2, ++tail_n;
  tail /= static_cast<double>(std::max<std::size_t>(1, tail_n));
  const double c1 = std::max(tail - c0, 0.1 * tail + 1e-6);
  double a = max_lag / 3.0;
  for (const auto& b : bins)
    if (b.gamma_db2 >= c0 + (1.0 - std::exp(-1.0)) * c1) {
      a = std::max(b.lag_m, min_range_m * 2.0);
      break;
    }
  const double max_range = 10.0 * max_lag;
  CressieFunctor f(bins, min_range_m, max_range);
  Eigen::VectorXd u(3);
  u << std::sqrt(c0), std::sqrt(c1), std::log(std::clamp(a, min_range_m, max_range));
  Eigen::LevenbergMarquardt<CressieFunctor> lm(f);
  lm.setMaxfev(2000);
  const auto status = lm.minimize(u);
  VariogramFit fit;
  fit.model = f.model(u);
  fit.lm_status = static_cast<int>(status);
  fit.evaluations = f.evaluations;
  fit.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::XtolTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::FtolTooSmall ||
                  status == Eigen::LevenbergMarquardtSpace::GtolTooSmall;
  Eigen::VectorXd r(static_cast<Eigen::Index>(bins.size()));
  f(u, r);
  double weight = 0.0;
  for (const auto& b : bins) weight += static_cast<double>(b.pairs);
  fit.rms_relative_error = std::sqrt(r.squaredNorm() / weight);
  if (fit.model.range_m >= max_range * 0.999)
    fit.message = "range at its bound (10 x max lag): no decorrelation within the lags used";
  else if (fit.model.range_m <= min_range_m * 1.001)
    fit.message = "range at its lower bound: no correlation beyond the first lag bin";
  else if (!fit.converged)
    fit.message = "Levenberg-Marquardt did not converge (status " + std::to_string(fit.lm_status) + ")";
  return fit;
}

}  // namespace rftaxis::calibrate
