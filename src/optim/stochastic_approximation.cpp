#include "rftaxis/optim/stochastic_approximation.hpp"

#include "rftaxis/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace rftaxis::optim {

std::string_view to_string(Termination t) {
  switch (t) {
    case Termination::kRunning: return "running";
    case Termination::kIterationLimit: return "iteration limit reached";
    case Termination::kTooManyHolds: return "too many consecutive holds";
    case Termination::kStalled: return "stalled (iterates stopped drifting)";
  }
  return "unknown";
}

void SaOptions::validate() const {
  gains.validate();
  const auto fail = [](const char* key, const char* rule, double value) {
    std::ostringstream os;
    os << key << ": must be " << rule << ", got " << value;
    throw Error(os.str());
  };
  if (!(max_step > 0.0)) fail("optim.max_step", "> 0 (infinity: no clipping)", max_step);
  if (min_packets < 0) fail("optim.min_packets", ">= 0", min_packets);
  if (iterations < 0) fail("optim.iterations", ">= 0", iterations);
  if (max_consecutive_holds < 1) fail("optim.max_consecutive_holds", ">= 1", max_consecutive_holds);
  if (stop_window < 0) fail("taxis.stop_window", ">= 0 (0: no stopping rule)", stop_window);
  if (!(stop_drift_ratio > 0.0 && stop_drift_ratio < 1.0)) fail("taxis.stop_drift_ratio", "in (0, 1)", stop_drift_ratio);
}

StochasticApproximation::StochasticApproximation(Estimator estimator, Options options,
                                                 Eigen::VectorXd x0)
    : estimator_(std::move(estimator)), options_(std::move(options)), x_(std::move(x0)) {
  options_.validate();
  if (x_.size() < 1) throw Error("optim.x0: dimension must be >= 1, got 0");
  if (!x_.allFinite()) throw Error("optim.x0: must be finite");
  sum_x_ = Eigen::VectorXd::Zero(x_.size());
  if (options_.stop_window > 0) {
    recent_x_.assign(static_cast<std::size_t>(options_.stop_window) + 1, x_);
    recent_step_.assign(static_cast<std::size_t>(options_.stop_window), 0.0);
  }
}

ProbePlan StochasticApproximation::propose(Rng& rng) {
  pending_ = plan(estimator_, static_cast<int>(x_.size()), options_.gains.h_k(k_), rng);
  return *pending_;
}

Step StochasticApproximation::hold(Step step, std::string_view reason) {
  step.held = true;
  step.hold_reason = reason;
  step.displacement = Eigen::VectorXd::Zero(x_.size());
  ++summary_.holds;
  ++consecutive_holds_;
  return step;
}

Step StochasticApproximation::update(std::span<const Observation> observations) {
  if (!pending_) throw Error("optim: update() called without a pending propose()");
  const ProbePlan plan_k = std::move(*pending_);
  pending_.reset();

  Step step;
  step.k = k_;
  step.a_k = options_.gains.a_k(k_);
  step.h_k = plan_k.h;
  step.estimate = estimate(estimator_, plan_k, observations);
  summary_.packets_used += step.estimate.packets;

  if (!step.estimate.valid) {
    const std::string_view why = step.estimate.reason;
    return hold(std::move(step), why);
  }
  if (step.estimate.packets < options_.min_packets) {
    return hold(std::move(step), "fewer packets than Options::min_packets");
  }
  if (step.estimate.gradient.size() != x_.size()) {
    return hold(std::move(step), "gradient of the wrong dimension");
  }
  if (!step.estimate.gradient.allFinite()) return hold(std::move(step), "non-finite gradient");

  const double sign = options_.sense == Sense::kMaximize ? 1.0 : -1.0;
  Eigen::VectorXd d = (sign * step.a_k) * step.estimate.gradient;
  double length = d.norm();
  if (!std::isfinite(length)) return hold(std::move(step), "non-finite step");
  if (length > options_.max_step) {
    d *= options_.max_step / length;
    length = options_.max_step;
    step.clipped = true;
    ++summary_.clipped_steps;
  }
  x_ += d;
  sum_x_ += x_;
  ++k_;
  consecutive_holds_ = 0;
  summary_.iterations = k_;
  summary_.step_distance += length;
  if (options_.stop_window > 0) {  // the drift of the last m steps, from the robot's own iterates
    const auto m = static_cast<std::size_t>(options_.stop_window);
    const auto k = static_cast<std::size_t>(k_);
    recent_x_[k % (m + 1)] = x_;
    recent_step_[k % m] = length;
    if (k >= m) {
      double path = 0.0;
      for (const double l : recent_step_) path += l;
      const double net = (x_ - recent_x_[(k - m) % (m + 1)]).norm();
      stalled_ = path > 0.0 && net < options_.stop_drift_ratio * path;
    }
  }
  step.displacement = std::move(d);
  return step;
}

Eigen::VectorXd StochasticApproximation::average() const {
  if (!options_.average_iterates || k_ == 0) return x_;
  return sum_x_ / static_cast<double>(k_);
}

Termination StochasticApproximation::termination() const {
  if (k_ >= options_.iterations) return Termination::kIterationLimit;
  if (consecutive_holds_ >= options_.max_consecutive_holds) return Termination::kTooManyHolds;
  if (stalled_) return Termination::kStalled;
  return Termination::kRunning;
}

Summary StochasticApproximation::summary() const {
  Summary s = summary_;
  s.termination = termination();
  return s;
}

std::string Summary::brief_report() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "SA: %d iterations, %d holds, %ld packets, %.4g moved, %s",
                iterations, holds, packets_used, step_distance,
                std::string(to_string(termination)).c_str());
  return buf;
}

std::string Summary::full_report() const {
  std::ostringstream os;
  os << "Stochastic approximation summary\n"
     << "  iterations (accepted steps)  " << iterations << "\n"
     << "  holds                        " << holds << "\n"
     << "  clipped steps                " << clipped_steps << "\n"
     << "  packets used                 " << packets_used << "\n"
     << "  step distance                " << step_distance << "\n"
     << "  termination                  " << to_string(termination) << "\n";
  return os.str();
}

}  // namespace rftaxis::optim
