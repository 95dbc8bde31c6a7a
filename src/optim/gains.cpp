#include "rftaxis/optim/gains.hpp"

#include "rftaxis/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace rftaxis::optim {
namespace {

[[noreturn]] void fail(const char* key, const char* rule, double value) {
  std::ostringstream os;
  os << key << ": must be " << rule << ", got " << value;
  throw Error(os.str());
}

}  // namespace

double GainSchedule::a_k(int k) const {
  return a / std::pow(static_cast<double>(k) + 1.0 + A, alpha);
}

double GainSchedule::h_k(int k) const { return h / std::pow(static_cast<double>(k) + 1.0, gamma); }

void GainSchedule::validate() const {
  if (!(a > 0.0) || !std::isfinite(a)) fail("optim.gains.a", "> 0 and finite", a);
  if (!(A >= 0.0) || !std::isfinite(A)) fail("optim.gains.A", ">= 0 and finite", A);
  if (!(alpha > 0.0) || !std::isfinite(alpha)) fail("optim.gains.alpha", "> 0", alpha);
  if (!(h > 0.0) || !std::isfinite(h)) fail("optim.gains.h", "> 0 and finite", h);
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) fail("optim.gains.gamma", ">= 0", gamma);
}

void GainCalibration::validate() const {
  if (iterations <= 0) fail("optim.calibration.iterations", "> 0", iterations);
  if (!(noise_sigma >= 0.0) || !std::isfinite(noise_sigma)) {
    fail("optim.calibration.noise_sigma", ">= 0", noise_sigma);
  }
  if (!(gradient_magnitude > 0.0) || !std::isfinite(gradient_magnitude)) {
    fail("optim.calibration.gradient_magnitude", "> 0 and finite", gradient_magnitude);
  }
  if (!(first_step > 0.0) || !std::isfinite(first_step)) {
    fail("optim.calibration.first_step", "> 0 and finite", first_step);
  }
  if (!(min_probe > 0.0)) fail("optim.calibration.min_probe", "> 0", min_probe);
  if (!(max_probe >= min_probe) || !std::isfinite(max_probe)) {
    fail("optim.calibration.max_probe", ">= min_probe and finite", max_probe);
  }
  if (packets_per_point < 1) fail("optim.calibration.packets_per_point", ">= 1", packets_per_point);
  if (!(snr > 0.0)) fail("optim.calibration.snr", "> 0", snr);
  if (!(alpha > 0.0)) fail("optim.calibration.alpha", "> 0", alpha);
  if (!(gamma >= 0.0)) fail("optim.calibration.gamma", ">= 0", gamma);
}

GainSchedule calibrate_gains(const GainCalibration& c) {
  c.validate();
  GainSchedule g;
  g.alpha = c.alpha;
  g.gamma = c.gamma;
  g.A = 0.1 * c.iterations;
  const double difference_sd = c.noise_sigma * std::sqrt(2.0 / c.packets_per_point);
  g.h = std::clamp(c.snr * difference_sd / (2.0 * c.gradient_magnitude), c.min_probe, c.max_probe);
  g.a = c.first_step * std::pow(g.A + 1.0, g.alpha) / c.gradient_magnitude;
  g.validate();
  return g;
}

double sweep_noise_sigma(const ProbePlan& plan, std::span<const Observation> observations) {
  double rss = 0.0;
  long dof = 0;
  for (std::size_t l = 0; l < plan.legs.size(); ++l) {
    const ProbeLeg& leg = plan.legs[l];
    if (!leg.sweep) continue;
    const Eigen::VectorXd axis = leg.to - leg.from;
    if (!(axis.norm() > 0.0)) continue;
    const Eigen::VectorXd u = axis / axis.norm();
    double n = 0, ss = 0, sy = 0, sss = 0, ssy = 0, syy = 0;
    for (const Observation& o : observations) {
      if (o.leg != static_cast<int>(l) || o.offset.size() != u.size()) continue;
      const double s = o.offset.dot(u);
      n += 1, ss += s, sy += o.value, sss += s * s, ssy += s * o.value, syy += o.value * o.value;
    }
    if (n < 3) continue;
    const double sxx = sss - ss * ss / n, sxy = ssy - ss * sy / n, tyy = syy - sy * sy / n;
    rss += std::max(0.0, sxx > 0.0 ? tyy - sxy * sxy / sxx : tyy);
    dof += static_cast<long>(n) - 2;
  }
  return dof > 0 ? std::sqrt(rss / static_cast<double>(dof)) : std::numeric_limits<double>::quiet_NaN();
}

double gradient_magnitude(std::span<const GradientEstimate> estimates) {
  Eigen::VectorXd sum;
  int n = 0;
  for (const GradientEstimate& e : estimates) {
    if (!e.valid || !e.gradient.allFinite()) continue;
    if (n == 0) {
      sum = e.gradient;
    } else if (e.gradient.size() == sum.size()) {
      sum += e.gradient;
    } else {
      throw Error("optim.gradient_magnitude: estimates of different dimensions");
    }
    ++n;
  }
  if (n == 0) throw Error("optim.gradient_magnitude: no valid gradient estimate");
  const double magnitude = sum.norm() / n;
  if (!(magnitude > 0.0)) throw Error("optim.gradient_magnitude: the mean gradient is zero");
  return magnitude;
}

}  // namespace rftaxis::optim
