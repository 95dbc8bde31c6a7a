#include "rftaxis/seek/continuous.hpp"

#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <optional>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::seek {

void ContinuousOptions::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0.0 && std::isfinite(v))) throw Error(std::string("taxis.continuous.") + key + ": must be > 0");
  };
  positive(speed_mps, "speed_mps");
  positive(window_m, "window_m");
  positive(min_window_m, "min_window_m");
  positive(weave_period_m, "weave_period_m");
  positive(max_turn_rate_radps, "max_turn_rate_radps");
  positive(arrival_radius_m, "arrival_radius_m");
  positive(control_period_s, "control_period_s");
  if (!(weave_amplitude_m >= 0.0)) throw Error("taxis.continuous.weave_amplitude_m: must be >= 0");
  if (!(alpha_c > 0.0 && alpha_c <= 1.0)) throw Error("taxis.continuous.alpha_c: must be in (0, 1]");
  if (!(min_prominence_db >= 0.0)) throw Error("taxis.continuous.min_prominence_db: must be >= 0 dB");
  positive(prominence_radius_m, "prominence_radius_m");
  positive(history_m, "history_m");
  positive(escape_m, "escape_m");
  if (min_ring_packets < 1) throw Error("taxis.continuous.min_ring_packets: must be >= 1");
}

namespace {

// An orthonormal basis of the directions perpendicular to unit vector h (p - 1 vectors).
std::vector<VecN> perpendiculars(const VecN& h) {
  std::vector<VecN> out;
  if (h.size() == 2) {
    VecN n(2);
    n << -h.y(), h.x();
    out.push_back(n);
    return out;
  }
  VecN a = VecN::Zero(3);
  a[std::abs(h.x()) < 0.9 ? 0 : 1] = 1.0;
  VecN n = a - a.dot(h) * h;
  n.normalize();
  VecN b(3);
  b << h.y() * n.z() - h.z() * n.y(), h.z() * n.x() - h.x() * n.z(), h.x() * n.y() - h.y() * n.x();
  out.push_back(n);
  out.push_back(b);
  return out;
}

// Rotates unit h toward unit target by at most max_angle (in their common plane).
VecN turn_toward(const VecN& h, const VecN& target, double max_angle) {
  const double c = std::clamp(h.dot(target), -1.0, 1.0);
  const double angle = std::acos(c);
  if (angle <= max_angle) return target;
  VecN ortho = target - c * h;
  if (ortho.norm() < 1e-9) ortho = perpendiculars(h).front();  // exactly behind: turn either way
  ortho.normalize();
  VecN out = std::cos(max_angle) * h + std::sin(max_angle) * ortho;
  return out / out.norm();
}

VecN random_unit(int p, Rng& rng) {
  VecN v(p);
  double norm2 = 0.0;  // summed by hand: GCC 12 misreads Eigen's vectorised norm of a max-3 vector
  do {
    norm2 = 0.0;
    for (int i = 0; i < p; ++i) {
      v[i] = rng.normal();
      norm2 += v[i] * v[i];
    }
  } while (norm2 < 1e-18);
  return v / std::sqrt(norm2);
}

struct WindowSample {
  double path_m;
  optim::PlaneSample sample;
};

// A candidate peak the check looked at.
struct Peak {
  VecN centre;
  double prominence_db;  // NaN: no ring data
};

// The direction of an escape leg from `from`: of 16 random directions, the one whose end point is
// farthest from every position in the remembered path (toward where the robot has not been).
VecN escape_direction(const std::deque<WindowSample>& history, const VecN& from, double leg_m, Rng& rng) {
  const int p = static_cast<int>(from.size());
  VecN best;
  double best_score = -1.0;
  for (int i = 0; i < 16; ++i) {
    const VecN d = random_unit(p, rng);
    const VecN end = from + leg_m * d;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < history.size(); j += 8)
      nearest = std::min(nearest, (history[j].sample.position - end).norm());
    if (nearest > best_score) best_score = nearest, best = d;
  }
  return best;
}

VecN centroid_of(const std::deque<std::pair<double, VecN>>& points, int p) {
  VecN c = VecN::Zero(p);
  for (const auto& r : points) c += r.second;
  return c / static_cast<double>(std::max<std::size_t>(points.size(), 1));
}

}  // namespace

std::optional<double> peak_prominence_db(std::span<const optim::PlaneSample> samples, const VecN& centre,
                                         double radius_m, int min_sector, double ascend) {
  constexpr int kSectors = 6;
  double inner = 0.0;
  long n_inner = 0;
  std::array<double, kSectors> sum{};
  std::array<long, kSectors> count{};
  for (const auto& h : samples) {
    const VecN d = h.position - centre;
    const double r = d.norm();
    if (r <= radius_m / 3.0) {
      inner += ascend * h.value, ++n_inner;
    } else if (r >= 2.0 * radius_m / 3.0 && r <= 4.0 * radius_m / 3.0) {
      const double azimuth = std::atan2(d.y(), d.x()) + kPi;  // [0, 2 pi]
      const int s = std::min(kSectors - 1, static_cast<int>(azimuth / (2.0 * kPi) * kSectors));
      sum[s] += ascend * h.value, ++count[s];
    }
  }
  if (n_inner < min_sector) return std::nullopt;
  int covered = 0;
  double highest = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < kSectors; ++s)
    if (count[s] >= min_sector) ++covered, highest = std::max(highest, sum[s] / static_cast<double>(count[s]));
  if (covered < 4) return std::nullopt;
  return inner / static_cast<double>(n_inner) - highest;
}

ContinuousResult run_continuous(const Objective& objective, const ContinuousOptions& o, robot::Drive& drive,
                                robot::RssiSource& source, Rng& rng, const std::function<void(const VecN&)>& on_position) {
  o.validate();
  const int p = drive.dimensions();
  const double ascend = sense(objective) == optim::Sense::kMaximize ? 1.0 : -1.0;
  const bool check_peaks = o.min_prominence_db > 0.0;
  const bool remember = check_peaks || o.fit_peak;  // keep the last history_m of samples
  VecN heading = random_unit(p, rng);
  std::deque<WindowSample> window, history;
  std::vector<robot::RssiReading> readings;
  std::vector<optim::Observation> obs;
  ContinuousResult out;
  out.prominence_db = std::numeric_limits<double>::quiet_NaN();
  double path = 0.0, phase = 0.0, last_pass_path = 0.0;
  VecN last_pass_position = VecN::Zero(p);
  int k = 0;
  // Seek: follow the gradient. Orbit: declared arrival, orbiting on to estimate the peak.
  // Scripted: drive through `waypoints` without weaving (the ring of a peak check, an escape leg).
  enum class Mode { kSeek, kOrbit, kScripted } mode = Mode::kSeek;
  std::deque<VecN> waypoints;
  bool verifying = false;  // the scripted leg is a ring around `candidate`
  VecN candidate;
  std::vector<Peak> rejected;
  double arrival_path = 0.0;
  std::deque<std::pair<double, VecN>> recent;  // (path, position) orbited after arrival
  std::deque<std::pair<double, VecN>> trail;   // the last window of path (no arrival: the estimate)
  bool accepted = false;
  auto restart_from = [&](const VecN& from) {  // reject the peak at `from`: escape, then seek anew
    const VecN d = escape_direction(history, from, o.escape_m, rng);
    waypoints = {from + o.escape_m * d};
    verifying = false;
    mode = Mode::kScripted;
    k = 0;
    recent.clear();
  };
  // The orbit centred on `centre` is done (or its ring was driven): accept or reject the peak.
  auto heard_samples = [&] {
    std::vector<optim::PlaneSample> heard;
    heard.reserve(history.size());
    for (const auto& h : history) heard.push_back(h.sample);
    return heard;
  };
  // Accept the peak at `candidate`: the estimate is the fitted node position where the fit holds.
  auto accept = [&](std::span<const optim::PlaneSample> heard) {
    if (o.fit_peak) {
      PeakFitOptions fo;
      fo.core_radii_m = o.peak_core_radii_m;
      fo.radius_m = 4.0 * o.prominence_radius_m / 3.0;
      if (const auto fit = fit_log_distance_peak(heard, candidate, fo)) candidate = fit->position;
    }
    return accepted = true;
  };
  auto judge = [&](const VecN& centre) {
    const auto heard = heard_samples();
    if (!check_peaks) return accept(heard);
    const auto prom = peak_prominence_db(heard, centre, o.prominence_radius_m, o.min_ring_packets, ascend);
    if (!prom && !verifying) {  // too little heard around it: drive the ring, then judge again
      candidate = centre;
      // A horizontal ring (x-y plane; at the centre's altitude in 3D), entered along the heading.
      const double start = std::atan2(heading.y(), heading.x());
      waypoints.clear();
      for (int i = 0; i <= 24; ++i) {
        const double a = start + 2.0 * kPi * i / 24.0;
        VecN w = centre;
        w.x() += o.prominence_radius_m * std::cos(a);
        w.y() += o.prominence_radius_m * std::sin(a);
        waypoints.push_back(w);
      }
      waypoints.push_back(centre);
      verifying = true;
      mode = Mode::kScripted;
      return false;
    }
    const double value = prom.value_or(-std::numeric_limits<double>::infinity());
    if (value >= o.min_prominence_db) {
      out.prominence_db = value;
      candidate = centre;
      return accept(heard);
    }
    rejected.push_back({centre, prom ? value : std::numeric_limits<double>::quiet_NaN()});
    ++out.rejected_peaks;
    restart_from(centre);
    return false;
  };
  for (;;) {
    const double c = std::max(std::pow(static_cast<double>(k + 1), -o.alpha_c), o.min_scale);
    const double v = o.speed_mps * c, amplitude = o.weave_amplitude_m * c, period = o.weave_period_m * c;
    const double window_m = std::max(o.window_m * c, o.min_window_m);
    const VecN before = drive.odometry();
    if (mode == Mode::kScripted) {
      // Straight toward the next waypoint at cruise speed; a waypoint the robot cannot reach
      // (it was stopped: odometry did not follow the command) is dropped.
      const double ds = o.speed_mps * o.control_period_s;
      const VecN to = waypoints.front() - before;
      const double step = std::min(ds, to.norm());
      if (step > 1e-9) {
        heading = to / to.norm();
        drive.move_by(step * heading);
        path += step;
      }
      const double moved = (drive.odometry() - before).norm();
      if (to.norm() <= ds || moved < 0.5 * step) waypoints.pop_front();
    } else {
      // Drive one control step: heading plus the derivative of the lateral weave.
      const double ds = v * o.control_period_s;
      const auto perp = perpendiculars(heading);
      VecN dir = heading;
      const double slope = 2.0 * kPi * amplitude / period;
      dir += slope * std::cos(phase) * perp[0];
      if (perp.size() > 1) dir += slope * std::sin(phase) * perp[1];  // helix in 3D
      dir /= dir.norm();
      drive.move_by(ds * dir);
      phase += 2.0 * kPi * ds / period;
      path += ds;
    }
    const VecN here = drive.odometry();
    if (on_position) on_position(here);
    // Every packet heard on the way is an observation at its odometry position.
    readings.clear();
    source.poll(drive.now_s(), readings);
    obs.clear();
    append_observations(objective, readings, 0, 1.0 / o.packet_rate_hz,
                        [&](double t) { return Eigen::VectorXd(drive.odometry_at(t)); }, obs);
    for (auto& ob : obs) {
      if (remember) history.push_back({path, {ob.offset, ob.value}});
      window.push_back({path, {std::move(ob.offset), ob.value}});
    }
    out.packets_used += static_cast<long>(obs.size());
    while (!window.empty() && window.front().path_m < path - window_m) window.pop_front();
    while (!history.empty() && history.front().path_m < path - o.history_m) history.pop_front();
    trail.emplace_back(path, here);
    while (!trail.empty() && trail.front().first < path - window_m) trail.pop_front();
    const bool out_of_budget = path >= o.max_path_m || (o.time_budget_s > 0 && drive.now_s() >= o.time_budget_s);
    if (mode == Mode::kScripted) {
      if (waypoints.empty()) {
        if (verifying) {
          if (judge(candidate)) break;
        } else {
          mode = Mode::kSeek;  // escape leg done: seek anew from here, heading on
          last_pass_path = path;
        }
      }
      if (out_of_budget) break;
      continue;
    }
    if (mode == Mode::kOrbit) {
      // Orbit on for estimate_path_m, recording where it goes: the centroid of that orbit is
      // the estimate (the orbit circles the optimum; inside a flat top it wanders over it).
      recent.emplace_back(path, here);
      if (path - arrival_path >= o.estimate_path_m) {
        candidate = centroid_of(recent, p);
        if (judge(candidate)) break;
        if (out_of_budget) break;
        continue;
      }
    }
    if (static_cast<int>(window.size()) >= o.min_packets) {
      std::vector<optim::PlaneSample> samples;
      samples.reserve(window.size());
      for (const auto& w : window) samples.push_back(w.sample);
      const auto fit = optim::fit_plane(samples);
      if (fit && fit->gradient.allFinite() && fit->gradient.norm() > 0.0) {
        const VecN desired = ascend * fit->gradient / fit->gradient.norm();
        // Passed the optimum: the along-track slope (the best-determined component, the path
        // spans the whole window along it) is significantly downhill. Once per half window.
        const double along = ascend * fit->gradient.dot(heading);
        // The fit's covariance treats packets as independent; along a ground path the fading is
        // correlated over ~lambda/2, so only about path/(lambda/2) of them are: inflate the s.e.
        const double window_path = window.back().path_m - window.front().path_m;
        const double independent = std::max(1.0, window_path / o.decorrelation_m);
        const double inflation = std::sqrt(std::max(1.0, static_cast<double>(window.size()) / independent));
        const double se_along = inflation * std::sqrt(std::max(0.0, heading.dot(fit->covariance * heading)));
        if (mode == Mode::kSeek && along < -2.0 * se_along && path - last_pass_path > 0.5 * window_m) {
          // Passes around one optimum come close together; a pass far from the previous one
          // (a wall's shadow edge, a shadowing bump left behind) starts the count again.
          const bool near_last = k > 0 && (here - last_pass_position).norm() <= o.window_m;
          k = near_last ? k + 1 : 1;
          last_pass_path = path;
          last_pass_position = here;
        }
        heading = turn_toward(heading, desired, o.max_turn_rate_radps * o.control_period_s);
      }
      // Lingering: after a pass, a whole window of path driven without leaving the pass's
      // neighbourhood also counts (inside a flat top no slope is significant enough to flip).
      if (mode == Mode::kSeek && k >= 1 && path - last_pass_path >= window_m &&
          (here - last_pass_position).norm() <= window_m) {
        ++k;
        last_pass_path = path;
      }
      const double turning_radius = v / o.max_turn_rate_radps;
      if (mode == Mode::kSeek && k >= o.min_passes && turning_radius < 0.5 * o.arrival_radius_m) {
        // Back at a peak already rejected: escape again without orbiting it.
        const VecN here_centre = centroid_of(trail, p);
        bool known = false;
        for (const auto& r : rejected)
          known = known || ((r.centre - here_centre).norm() <= o.prominence_radius_m / 3.0 &&
                            !(r.prominence_db >= 0.5 * o.min_prominence_db));
        if (known) {
          restart_from(here_centre);
        } else {
          mode = Mode::kOrbit;
          arrival_path = path;
        }
      }
    }
    if (out_of_budget) break;
  }
  VecN estimate;
  if (accepted || verifying) {
    estimate = candidate;
  } else if (mode == Mode::kOrbit) {
    estimate = centroid_of(recent, p);
  } else if (!rejected.empty()) {
    // Budget spent on rejected peaks only: report the most prominent one.
    const Peak* best = &rejected.front();
    for (const auto& r : rejected)
      if (!(r.prominence_db <= best->prominence_db)) best = &r;
    estimate = best->centre;
  } else {
    estimate = centroid_of(trail, p);
  }
  const auto& spread_of = (accepted || mode == Mode::kOrbit) && !recent.empty() ? recent : trail;
  double ss = 0.0;
  for (const auto& r : spread_of) ss += (r.second - estimate).squaredNorm();
  out.arrived = accepted || (!check_peaks && mode == Mode::kOrbit);
  out.estimate = estimate;
  out.uncertainty_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(spread_of.size(), 1)));
  out.passes = k;
  // Stop on the estimate: drive there by odometry.
  drive.move_by(estimate - drive.odometry());
  readings.clear();
  source.poll(drive.now_s(), readings);
  if (on_position) on_position(drive.odometry());
  out.time_s = drive.now_s();
  out.path_m = path;
  return out;
}

}  // namespace rftaxis::seek
