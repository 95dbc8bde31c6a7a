#include "rftaxis/optim/chemotaxis.hpp"

#include "rftaxis/core/error.hpp"
#include "rftaxis/optim/perturbation.hpp"

#include <cmath>
#include <sstream>

namespace rftaxis::optim {

void ChemotaxisOptions::validate() const {
  const auto fail = [](const char* key, const char* rule, double value) {
    std::ostringstream os;
    os << key << ": must be " << rule << ", got " << value;
    throw Error(os.str());
  };
  if (dimension < 1) fail("chemotaxis.dimension", ">= 1", dimension);
  if (!(run_length > 0.0) || !std::isfinite(run_length)) {
    fail("chemotaxis.run_length", "> 0 and finite", run_length);
  }
  if (!(hysteresis >= 0.0)) fail("chemotaxis.hysteresis", ">= 0", hysteresis);
}

Chemotaxis::Chemotaxis(ChemotaxisOptions options) : options_(options) { options_.validate(); }

Eigen::VectorXd Chemotaxis::next_move(double value, Rng& rng) {
  bool tumble = false;
  if (!previous_) {
    heading_ = unit_sphere_vector(options_.dimension, rng);
    if (std::isfinite(value)) previous_ = value;
  } else if (!std::isfinite(value)) {
    tumble = true;
  } else {
    const double sign = options_.sense == Sense::kMaximize ? 1.0 : -1.0;
    tumble = sign * (value - *previous_) < -options_.hysteresis;
    previous_ = value;
  }
  if (tumble) {
    heading_ = unit_sphere_vector(options_.dimension, rng);
    ++tumbles_;
  }
  ++moves_;
  return options_.run_length * heading_;
}

void Chemotaxis::bump(const Eigen::VectorXd& normal, Rng& rng) {
  if (normal.size() != options_.dimension || !(normal.norm() > 0.0)) return;
  heading_ = unit_sphere_vector(options_.dimension, rng);
  if (heading_.dot(normal) < 0.0) heading_ -= 2.0 * heading_.dot(normal) / normal.squaredNorm() * normal;  // mirror
  ++tumbles_;
}

}  // namespace rftaxis::optim
