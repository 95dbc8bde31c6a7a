#include "rftaxis/seek/continuous.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <optional>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/sliding_buffer.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/optim/plane_fit.hpp"
#include "rftaxis/optim/sliding_plane_fit.hpp"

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
  positive(follow_limit_m, "follow_limit_m");
  positive(follow_turn_radius_m, "follow_turn_radius_m");
  if (!(follow_press_rad >= 0.0 && follow_press_rad < 1.5))
    throw Error("taxis.continuous.follow_press_rad: must be in [0, 1.5) rad");
  if (min_ring_packets < 1) throw Error("taxis.continuous.min_ring_packets: must be >= 1");
  if (!(fit_tolerance_se >= 0.0 && fit_tolerance_se <= 1.0))
    throw Error("taxis.continuous.fit_tolerance_se: must be in [0, 1] standard errors");
}

namespace {

// The peak fit's search ball around an orbit that met a wall (the open floor's is
// PeakFitOptions::search_radius_m, 1.5 m). Chosen on the rooms tuning worlds (bench/tuning/rooms,
// seed 1000) from 1.5, 2.5 and 3.5 m (docs/continuous.md, "Rooms").
constexpr double kWallPeakSearchRadius_m = 2.5;

// Stopped on its estimate by a wall, the robot backs off this far from it (a contact ends 5 cm
// clear of the wall in the simulator; a real base does not stay pressed into a wall).
constexpr double kWallBackOff_m = 0.1;

// An orthonormal basis of the directions perpendicular to unit vector h (p - 1 vectors).
struct Perpendiculars {
  std::array<VecN, 2> v;
  int count = 0;
  const VecN& front() const { return v[0]; }
  const VecN& operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
  int size() const { return count; }
  void push_back(const VecN& n) { v[static_cast<std::size_t>(count++)] = n; }
};

Perpendiculars perpendiculars(const VecN& h) {
  Perpendiculars out;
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

// a . b summed by hand: GCC 12 misreads Eigen's vectorised dot product of max-3 vectors (-Warray-bounds).
double dot_of(const VecN& a, const VecN& b) {
  double sum = 0.0;
  for (int i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

double norm_of(const VecN& a) { return std::sqrt(dot_of(a, a)); }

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

// The window fit: fit_plane's defaults, stopped early at the controller's tolerance.
optim::PlaneFitOptions window_fit_options(const ContinuousOptions& o) {
  optim::PlaneFitOptions f;
  f.step_tolerance_se = o.fit_tolerance_se;
  return f;
}

// A candidate peak the check looked at.
struct Peak {
  VecN centre;
  double prominence_db;  // NaN: no ring data
};

// The direction of an escape leg from `from`: of 16 random directions, the one whose end point is
// farthest from every position in the remembered path (toward where the robot has not been).
VecN escape_direction(std::span<const optim::PlaneSample> history, const VecN& from, double leg_m, Rng& rng) {
  const int p = static_cast<int>(from.size());
  VecN best;
  double best_score = -1.0;
  for (int i = 0; i < 16; ++i) {
    const VecN d = random_unit(p, rng);
    const VecN end = from + leg_m * d;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < history.size(); j += 8) nearest = std::min(nearest, (history[j].position - end).norm());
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
                                         double radius_m, int min_sector, double ascend, int min_sectors) {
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
  if (covered < min_sectors) return std::nullopt;
  return inner / static_cast<double>(n_inner) - highest;
}

namespace {

// The continuous-taxis controller of one run (docs/continuous.md), its state in members. Each
// control period run() moves one step (weaving while it seeks or orbits, straight along a scripted
// leg), hears the packets of that step and slides its windows, then acts on its phase:
//   seek:     fit the window's plane, steer toward its gradient, count passes over the optimum,
//             declare arrival once the turning circle is small enough;
//   orbit:    orbit on for estimate_path_m, then judge the orbit's centroid;
//   scripted: a ring driven around a candidate (then judge it again), or an escape leg;
//   follow:   the heading met an obstacle: follow its boundary until the way is open again.
// judge() is the peak check: accept the candidate, drive its ring, or reject it and escape.
// Every move slides along what it touches (step_by); only a seek blocked head-on follows.
class ContinuousTaxis {
 public:
  ContinuousTaxis(const Objective& objective, const ContinuousOptions& options, robot::Drive& drive,
                  robot::RssiSource& source, Rng& rng, const std::function<void(const VecN&)>& on_position,
                  const std::function<void(const robot::RssiReading&, const VecN&)>& on_reading);

  ContinuousResult run();

 private:
  // Seek: follow the gradient. Orbit: declared arrival, orbiting on to estimate the peak.
  // Scripted: drive through `waypoints_` without weaving (the ring of a peak check, an escape leg).
  // Follow: along an obstacle's boundary (the heading pointed into it).
  enum class Mode { kSeek, kOrbit, kScripted, kFollow };

  // A move and what it did: slid along the obstacle after a contact.
  struct Step {
    VecN moved;
    bool blocked = false;
    VecN normal;  // of the last contact
  };

  // The control step.
  void schedule();
  void move();
  void drive_weave();
  void drive_scripted();
  void drive_follow();
  Step step_by(const VecN& displacement);
  // Obstacles.
  bool meet_obstacle(const VecN& normal, const VecN& preferred);
  bool follow_done();
  void leave_wall();
  void unstick();
  bool pressed_uphill() const;
  void pinned();
  void record_pass();
  bool pressing_into_wall(const VecN& direction) const;
  bool follow_false_peak();
  VecN along_track() const;
  void hear();
  void update_window();
  bool out_of_budget() const;
  // The phases.
  bool end_scripted_leg();
  bool orbit();
  void fit_and_steer();
  void count_passes(optim::PlaneFit& fit);
  void count_lingering();
  void maybe_arrive();
  bool near_rejected(const VecN& centre) const;
  // The peak check and its outcomes.
  bool judge();
  void plan_ring();
  bool accept(std::span<const optim::PlaneSample> heard);
  void escape_from(const VecN& from);
  // The end of the run.
  VecN final_estimate() const;
  void stop_at(const VecN& estimate);
  VecN go_straight(const VecN& target);
  void back_off(VecN normals);
  ContinuousResult report();

  // Fixed for the run.
  const Objective& objective_;
  const ContinuousOptions& o_;
  robot::Drive& drive_;
  robot::RssiSource& source_;
  Rng& rng_;
  const std::function<void(const VecN&)>& on_position_;
  const std::function<void(const robot::RssiReading&, const VecN&)>& on_reading_;
  void report_readings() const;  // to on_reading_, for traces
  const int p_;                  // dimensions
  const double ascend_;          // +1 maximise, -1 minimise
  const bool check_peaks_;       // min_prominence_db > 0
  const bool remember_;          // keep the last history_m of samples (peak check, peak fit)

  // This step's scale c_k = max((k+1)^-alpha_c, min_scale), from k at the step's start.
  double speed_mps_ = 0.0, amplitude_m_ = 0.0, period_m_ = 0.0, window_m_ = 0.0;

  // Motion.
  Mode mode_ = Mode::kSeek;
  VecN heading_;                // unit, odometry frame
  VecN here_;                   // odometry after this step's move
  double path_ = 0.0;           // odometry path driven
  double phase_ = 0.0;          // of the weave [rad]
  std::deque<VecN> waypoints_;  // of the scripted leg

  // What was heard.
  std::vector<robot::RssiReading> readings_;
  optim::SlidingPlaneFit window_;              // the last window_m_ of path: the plane fit's samples
  SlidingBuffer<double> window_path_;          // the path driven when each of them was heard
  optim::PlaneFit fit_;                        // the window's last fit (storage reused)
  SlidingBuffer<optim::PlaneSample> history_;  // the last history_m (when remember_): the peak check's samples
  SlidingBuffer<double> history_path_;         // the path driven when each of them was heard
  std::deque<std::pair<double, VecN>> trail_;  // (path, position) of the last window (no arrival: the estimate)

  // Passes over the optimum.
  int k_ = 0;
  double last_pass_path_ = 0.0;
  VecN last_pass_position_;

  // Arrival and the peak check.
  double arrival_path_ = 0.0;
  double arrival_commanded_m_ = 0.0;
  std::deque<std::pair<double, VecN>> recent_;  // (path, position) orbited after arrival
  VecN candidate_;                              // the peak being judged (accepted: the estimate)
  bool verifying_ = false;                      // the scripted leg is a ring around candidate_
  bool ring_cut_ = false;                       // a wall stopped the robot short of a ring waypoint
  bool accepted_ = false;
  std::vector<Peak> rejected_;

  // Boundary following.
  VecN preferred_;     // the heading when it met the obstacle
  VecN wall_normal_;   // of the last contact (x-y, unit)
  double side_ = 1.0;  // follows along side_ * perp(normal)
  VecN hit_point_;     // where it met the obstacle
  double follow_from_path_ = 0.0;
  bool left_hit_ = false;  // has been 1 m away from hit_point_ since
  struct Hit {
    VecN at;
    double side;
    int count;
  };
  std::vector<Hit> hits_;
  VecN desired_;              // the last fitted ascent direction (empty before the first fit)
  VecN last_normal_;          // of the last contact
  double contact_path_ = -1e9;  // path_ at the last contact
  struct Touch {
    VecN at, normal;  // odometry where a move was stopped, and the contact normal
  };
  std::deque<Touch> touches_;  // the last 256
  int contacts_at_arrival_ = 0;  // out_.contacts when the orbit began: did the orbit or ring meet a wall?
  int stalled_ = 0;           // consecutive steps that moved under a fifth of their command
  double commanded_m_ = 0.0;  // path commanded (bounds the run even when pressed against a wall)

  ContinuousResult out_;
};

ContinuousTaxis::ContinuousTaxis(const Objective& objective, const ContinuousOptions& options, robot::Drive& drive,
                                 robot::RssiSource& source, Rng& rng,
                                 const std::function<void(const VecN&)>& on_position,
                                 const std::function<void(const robot::RssiReading&, const VecN&)>& on_reading)
    : objective_(objective),
      o_(options),
      drive_(drive),
      source_(source),
      rng_(rng),
      on_position_(on_position),
      on_reading_(on_reading),
      p_(drive.dimensions()),
      ascend_(sense(objective) == optim::Sense::kMaximize ? 1.0 : -1.0),
      check_peaks_(options.min_prominence_db > 0.0),
      remember_(check_peaks_ || options.fit_peak),
      heading_(random_unit(p_, rng)),
      window_(p_, window_fit_options(options)),
      last_pass_position_(VecN::Zero(p_)) {
  out_.prominence_db = std::numeric_limits<double>::quiet_NaN();
}

ContinuousResult ContinuousTaxis::run() {
  for (;;) {
    schedule();
    move();
    if (stalled_ >= 10) pressed_uphill() ? pinned() : unstick();
    hear();
    update_window();
    const bool spent = out_of_budget();
    if (mode_ == Mode::kScripted) {
      if (waypoints_.empty() && end_scripted_leg()) break;  // the ring's candidate accepted
    } else if (mode_ == Mode::kFollow) {
      if (follow_done()) mode_ = Mode::kSeek, heading_ = preferred_;
    } else if (mode_ == Mode::kOrbit && orbit()) {
      if (judge()) break;
    } else if (static_cast<int>(window_.size()) >= o_.min_packets) {
      fit_and_steer();
      count_lingering();
      maybe_arrive();
    }
    if (spent) break;
  }
  return report();
}

// ---- The control step.

void ContinuousTaxis::schedule() {
  const double c = std::max(std::pow(static_cast<double>(k_ + 1), -o_.alpha_c), o_.min_scale);
  speed_mps_ = o_.speed_mps * c;
  amplitude_m_ = o_.weave_amplitude_m * c;
  period_m_ = o_.weave_period_m * c;
  window_m_ = std::max(o_.window_m * c, o_.min_window_m);
}

void ContinuousTaxis::move() {
  if (mode_ == Mode::kScripted) {
    drive_scripted();
  } else if (mode_ == Mode::kFollow) {
    drive_follow();
  } else {
    drive_weave();
  }
  here_ = drive_.odometry();
  if (on_position_) on_position_(here_);
}

VecN rotated_xy(const VecN& v, double a);

// One control step: heading plus the derivative of the lateral weave (a helix in 3D).
void ContinuousTaxis::drive_weave() {
  const double ds = speed_mps_ * o_.control_period_s;
  const auto perp = perpendiculars(heading_);
  VecN dir = heading_;
  const double slope = 2.0 * kPi * amplitude_m_ / period_m_;
  dir += slope * std::cos(phase_) * perp[0];
  if (perp.size() > 1) dir += slope * std::sin(phase_) * perp[1];
  dir /= dir.norm();
  // Against a wall (touched within the last half metre, 2D) a command nearly head-on into it
  // slides along it at speed, on the side of its own tangential part: projected ascent, the wall
  // a constraint of the climb (a node on or behind the wall has its peak there).
  if (pressing_into_wall(dir)) {
    const VecN along = rotated_xy(last_normal_, kPi / 2);
    const double t = dir.dot(along);
    if (std::abs(t) < 0.2) dir = (t >= 0.0 ? 1.0 : -1.0) * along;
  }
  const Step step = step_by(ds * dir);
  phase_ += 2.0 * kPi * step.moved.norm() / period_m_;
}

// Moves by `displacement`; stopped by contact, slides on by the rest of it projected on the
// obstacle's tangent plane (a bumper-guided holonomic base). The odometry path grows by what moved.
ContinuousTaxis::Step ContinuousTaxis::step_by(const VecN& displacement) {
  robot::MoveResult m = drive_.move_by(displacement);
  commanded_m_ += displacement.norm();
  Step out{m.displacement_m, m.blocked, m.contact_normal};
  if (m.blocked) {
    ++out_.contacts;
    VecN rest = displacement - m.displacement_m;
    rest -= rest.dot(m.contact_normal) * m.contact_normal;
    if (rest.norm() > 1e-6) {
      const robot::MoveResult slide = drive_.move_by(rest);
      out.moved += slide.displacement_m;
      if (slide.blocked) ++out_.contacts, out.normal = slide.contact_normal;
    }
  }
  path_ += out.moved.norm();
  if (out.blocked) {
    last_normal_ = out.normal, contact_path_ = path_;
    touches_.push_back({drive_.odometry(), out.normal});
    if (touches_.size() > 256) touches_.pop_front();
  }
  stalled_ = out.moved.norm() < 0.2 * displacement.norm() ? stalled_ + 1 : 0;
  return out;
}

// Straight toward the next waypoint at cruise speed; a waypoint the robot cannot reach (it was
// stopped: odometry did not follow the command) is dropped.
void ContinuousTaxis::drive_scripted() {
  const VecN before = drive_.odometry();
  const double ds = o_.speed_mps * o_.control_period_s;
  const VecN to = waypoints_.front() - before;
  const double step = std::min(ds, to.norm());
  if (step > 1e-9) {
    heading_ = to / to.norm();
    step_by(step * heading_);
  }
  const double moved = (drive_.odometry() - before).norm();
  const bool unreachable = moved < 0.5 * step;
  if (unreachable && verifying_) ring_cut_ = true;
  if (to.norm() <= ds || unreachable) waypoints_.pop_front();
}

// Every packet heard on the way is an observation at its odometry position.
void ContinuousTaxis::report_readings() const {
  if (on_reading_)
    for (const auto& r : readings_) on_reading_(r, drive_.odometry_at(r.time_s));
}

void ContinuousTaxis::hear() {
  readings_.clear();
  source_.poll(drive_.now_s(), readings_);
  report_readings();
  for_each_observation(objective_, readings_, 1.0 / o_.packet_rate_hz, [this](double t, double value) {
    const VecN at = drive_.odometry_at(t);
    if (remember_) history_.push_back({at, value}), history_path_.push_back(path_);
    window_.push_back(at, value);
    window_path_.push_back(path_);
    ++out_.packets_used;
  });
}

void ContinuousTaxis::update_window() {
  while (!window_path_.empty() && window_path_.front() < path_ - window_m_)
    window_.pop_front(), window_path_.pop_front();
  while (!history_.empty() && history_path_.front() < path_ - o_.history_m)
    history_.pop_front(), history_path_.pop_front();
  trail_.emplace_back(path_, here_);
  while (!trail_.empty() && trail_.front().first < path_ - window_m_) trail_.pop_front();
}

bool ContinuousTaxis::out_of_budget() const {
  return path_ >= o_.max_path_m || commanded_m_ >= 2.0 * o_.max_path_m ||
         (o_.time_budget_s > 0 && drive_.now_s() >= o_.time_budget_s);
}

// ---- Obstacles.

// x-y rotation of v by angle a (z kept).
VecN rotated_xy(const VecN& v, double a) {
  VecN out = v;
  out.x() = std::cos(a) * v.x() - std::sin(a) * v.y();
  out.y() = std::sin(a) * v.x() + std::cos(a) * v.y();
  return out;
}

// The climb ended on a wall that holds no peak (its candidate was rejected while the robot touched
// the wall with contact normal `normal`) and the field points into it: follow the boundary toward
// `preferred` on the side turning least from it, or the other side when it met this place before;
// a third time there, leave the wall at once. False: the field does not point into the wall.
bool ContinuousTaxis::meet_obstacle(const VecN& normal, const VecN& preferred) {
  if (p_ != 2 || !(preferred.dot(normal) < 0.0)) return false;
  preferred_ = preferred;
  wall_normal_ = normal / normal.norm();
  hit_point_ = drive_.odometry();
  const VecN along = rotated_xy(wall_normal_, kPi / 2);
  side_ = along.dot(preferred_) >= 0.0 ? 1.0 : -1.0;
  Hit* before = nullptr;
  for (auto& h : hits_)
    if ((h.at - hit_point_).norm() <= 1.0) before = &h;
  if (before != nullptr) {
    if (++before->count >= 3) {
      leave_wall();
      return true;
    }
    side_ = -before->side;
    before->side = side_;
  } else {
    hits_.push_back({hit_point_, side_, 1});
  }
  follow_from_path_ = path_;
  left_hit_ = false;
  ++out_.walls_followed;
  mode_ = Mode::kFollow;
  return true;
}

// One step along the boundary: heading along it, pressed into it by follow_press_rad; contact
// gives the surface's normal, no contact (a corner, a door jamb) arcs the normal around toward it.
void ContinuousTaxis::drive_follow() {
  const double ds = o_.speed_mps * o_.control_period_s;
  const VecN along = side_ * rotated_xy(wall_normal_, kPi / 2);
  const VecN dir = std::cos(o_.follow_press_rad) * along - std::sin(o_.follow_press_rad) * wall_normal_;
  const Step step = step_by(ds * dir);
  if (step.blocked && step.normal.head<2>().norm() > 0.5) {
    wall_normal_ = step.normal / step.normal.norm();
  } else {
    wall_normal_ = rotated_xy(wall_normal_, side_ * std::max(step.moved.norm(), 0.5 * ds) / o_.follow_turn_radius_m);
  }
  heading_ = along;
  const VecN here = drive_.odometry();
  if ((here - hit_point_).norm() > 1.0) left_hit_ = true;
}

// Following ends when the surface no longer faces the preferred direction (seek on along it), or
// leaves the wall when it has followed too long or come back around to where it met it.
bool ContinuousTaxis::follow_done() {
  if (preferred_.dot(wall_normal_) > 0.0) return true;
  const bool circled = left_hit_ && (drive_.odometry() - hit_point_).norm() < 0.5;
  if (circled || path_ - follow_from_path_ > o_.follow_limit_m) leave_wall();
  return false;
}

// A straight leg away from the wall along its normal (then seek anew).
void ContinuousTaxis::leave_wall() {
  waypoints_ = {drive_.odometry() + o_.escape_m * wall_normal_};
  verifying_ = false;
  mode_ = Mode::kScripted;
}

// Ten steps in a row that hardly moved (wedged in a corner, or pressing where no slide helps): a
// straight leg in a random direction away from the last contact, then seek anew.
void ContinuousTaxis::unstick() {
  VecN d = random_unit(p_, rng_);
  if (last_normal_.size() == p_ && dot_of(d, last_normal_) < 0.0) d -= 2.0 * dot_of(d, last_normal_) * last_normal_;
  waypoints_ = {drive_.odometry() + o_.escape_m * d};
  verifying_ = false;
  mode_ = Mode::kScripted;
  stalled_ = 0;
}

// The fitted ascent points into the wall last touched (2D): the robot presses on a constrained
// maximum of the climb, not a trap of the geometry.
bool ContinuousTaxis::pressed_uphill() const {
  return p_ == 2 && (mode_ == Mode::kSeek || mode_ == Mode::kOrbit) && desired_.size() == p_ &&
         last_normal_.size() == p_ && dot_of(desired_, last_normal_) < 0.0;
}

// Wedged against walls the field climbs into (a node in a corner): a pass of the optimum while
// seeking (it cannot go further up), nothing while orbiting (the orbit ends on commanded path).
void ContinuousTaxis::pinned() {
  stalled_ = 0;
  if (mode_ == Mode::kSeek) record_pass();
}

// A pass here. Passes around one optimum come close together; a pass far from the previous one (a
// wall's shadow edge, a shadowing bump left behind) starts the count again.
void ContinuousTaxis::record_pass() {
  const bool near_last = k_ > 0 && (here_ - last_pass_position_).norm() <= o_.window_m;
  k_ = near_last ? k_ + 1 : 1;
  last_pass_path_ = path_;
  last_pass_position_ = here_;
}

// `direction` points into the wall touched within the last half metre of path (2D).
bool ContinuousTaxis::pressing_into_wall(const VecN& direction) const {
  return p_ == 2 && path_ - contact_path_ <= 0.5 && dot_of(direction, last_normal_) < 0.0;
}

// The direction the robot makes way in: its heading, or against a wall it presses into, the
// heading's part along the wall (empty when it presses head-on).
VecN ContinuousTaxis::along_track() const {
  if (!pressing_into_wall(heading_)) return heading_;
  VecN t = heading_ - dot_of(heading_, last_normal_) * last_normal_;
  if (t.norm() < 0.2) return VecN();
  return t / t.norm();
}

// ---- The phases.

// The scripted leg is driven. A ring: judge its candidate again (true: accepted). An escape leg:
// seek anew from here, heading on.
bool ContinuousTaxis::end_scripted_leg() {
  if (verifying_) return judge();
  mode_ = Mode::kSeek;
  last_pass_path_ = path_;
  return false;
}

// Orbit on for estimate_path_m, recording where it goes: the centroid of that orbit is the
// candidate (the orbit circles the optimum; inside a flat top it wanders over it). True when done.
bool ContinuousTaxis::orbit() {
  recent_.emplace_back(path_, here_);
  if (path_ - arrival_path_ < o_.estimate_path_m && commanded_m_ - arrival_commanded_m_ < 2.0 * o_.estimate_path_m)
    return false;
  candidate_ = centroid_of(recent_, p_);
  return true;
}

// Fit a plane to the window and turn toward its gradient at the bounded rate (no usable fit: hold
// the heading). While seeking, the fit also says whether the robot has passed the optimum.
void ContinuousTaxis::fit_and_steer() {
  // The residual scale (the fit's last pass over the window) only matters to the pass test, which
  // asks for it when it can count (count_passes).
  const bool fitted = o_.tracked_fit ? window_.track_into(fit_) : window_.fit_into(fit_, optim::SlidingPlaneFit::Scale::kDeferred);
  if (!fitted || !fit_.gradient.allFinite() || !(fit_.gradient.norm() > 0.0)) return;
  const VecN desired = ascend_ * fit_.gradient / fit_.gradient.norm();
  desired_.resize(p_);  // element by element: GCC 12 misreads Eigen's vectorised copy of a max-3 vector
  for (int i = 0; i < p_; ++i) desired_[i] = desired[i];
  if (mode_ == Mode::kSeek) count_passes(fit_);
  heading_ = turn_toward(heading_, desired, o_.max_turn_rate_radps * o_.control_period_s);
}

// Passed the optimum: the along-track slope (the best-determined component, the path spans the
// whole window along it) is significantly downhill. Once per half window.
void ContinuousTaxis::count_passes(optim::PlaneFit& fit) {
  const VecN track = along_track();
  if (track.size() != p_) return;
  const double along = ascend_ * dot_of(fit.gradient, track);
  // Uphill, or too soon after the last pass: no pass, whatever the scale (s.e. >= 0).
  if (!(along < 0.0) || !(path_ - last_pass_path_ > 0.5 * window_m_)) return;
  window_.complete_scale(fit);
  // The fit's covariance treats packets as independent; along a ground path the fading is
  // correlated over ~lambda/2, so only about path/(lambda/2) of them are: inflate the s.e.
  const double window_path = window_path_.back() - window_path_.front();
  const double independent = std::max(1.0, window_path / o_.decorrelation_m);
  const double inflation = std::sqrt(std::max(1.0, static_cast<double>(window_.size()) / independent));
  double variance = 0.0;  // track' C track, by hand: GCC 12 misreads Eigen's vectorised product of max-3 vectors
  for (int i = 0; i < p_; ++i)
    for (int j = 0; j < p_; ++j) variance += track[i] * fit.covariance(i, j) * track[j];
  const double se_along = inflation * std::sqrt(std::max(0.0, variance));
  if (along < -2.0 * se_along) record_pass();
}

// Lingering: after a pass, a whole window of path driven without leaving the pass's neighbourhood
// also counts (inside a flat top no slope is significant enough to flip).
void ContinuousTaxis::count_lingering() {
  if (mode_ == Mode::kSeek && k_ >= 1 && path_ - last_pass_path_ >= window_m_ &&
      (here_ - last_pass_position_).norm() <= window_m_) {
    ++k_;
    last_pass_path_ = path_;
  }
}

// Enough passes and a turning circle below half the arrival radius: orbit (or, back at a peak
// already rejected, escape again without orbiting it).
void ContinuousTaxis::maybe_arrive() {
  const double turning_radius = speed_mps_ / o_.max_turn_rate_radps;
  if (!(mode_ == Mode::kSeek && k_ >= o_.min_passes && turning_radius < 0.5 * o_.arrival_radius_m)) return;
  const VecN here_centre = centroid_of(trail_, p_);
  if (near_rejected(here_centre)) {
    // Back on a wall's false peak: follow the wall again (the other side at a second meeting
    // there, leave it at a third), without orbiting it again.
    if (path_ - contact_path_ <= window_m_ && follow_false_peak()) return;
    escape_from(here_centre);
  } else {
    mode_ = Mode::kOrbit;
    arrival_path_ = path_;
    arrival_commanded_m_ = commanded_m_;
    contacts_at_arrival_ = out_.contacts;
  }
}

// A rejected peak within R/3 of `centre` that was not nearly prominent enough.
bool ContinuousTaxis::near_rejected(const VecN& centre) const {
  return std::any_of(rejected_.begin(), rejected_.end(), [&](const Peak& r) {
    return (r.centre - centre).norm() <= o_.prominence_radius_m / 3.0 &&
           !(r.prominence_db >= 0.5 * o_.min_prominence_db);
  });
}

// ---- The peak check and its outcomes.

// The orbit around candidate_ is done (or its ring was driven): accept the peak (true), drive the
// ring first, or reject it and escape.
bool ContinuousTaxis::judge() {
  const std::span<const optim::PlaneSample> heard = history_.view();
  if (!check_peaks_) return accept(heard);
  // A wall stopped the ring short of a waypoint: once it was driven, the sectors it could reach (at
  // least two) are the evidence, the free side of a node on a wall or in a corner. Walls met since
  // the orbit began also widen the fit's ball (accept) and send a rejected climb round the wall.
  const bool walled = p_ == 2 && out_.contacts > contacts_at_arrival_;
  const bool cut = verifying_ && ring_cut_;
  const int sectors = cut ? 2 : 4;
  auto prom = peak_prominence_db(heard, candidate_, o_.prominence_radius_m, o_.min_ring_packets, ascend_, sectors);
  // A room smaller than the ring: the ring of half the radius (the drop from R/6 to R/3 of a node
  // at the centre is the same 10 gamma log10 2; a shadowing bump's shrinks with the radius).
  if (!prom && cut)
    prom = peak_prominence_db(heard, candidate_, 0.5 * o_.prominence_radius_m, o_.min_ring_packets, ascend_, sectors);
  if (!prom && !verifying_) {  // too little heard around it: drive the ring, then judge again
    plan_ring();
    return false;
  }
  const double value = prom.value_or(-std::numeric_limits<double>::infinity());
  if (value >= o_.min_prominence_db) {
    out_.prominence_db = value;
    return accept(heard);
  }
  rejected_.push_back({candidate_, prom ? value : std::numeric_limits<double>::quiet_NaN()});
  ++out_.rejected_peaks;
  // A wall holds the false peak and the field points into it: go round it (the gradient bug).
  if (!(walled && follow_false_peak())) escape_from(candidate_);
  return false;
}

// A horizontal ring of radius R around candidate_ (x-y plane; at its altitude in 3D), entered
// along the heading, then back to the centre.
void ContinuousTaxis::plan_ring() {
  const double start = std::atan2(heading_.y(), heading_.x());
  waypoints_.clear();
  for (int i = 0; i <= 24; ++i) {
    const double a = start + 2.0 * kPi * i / 24.0;
    VecN w = candidate_;
    w.x() += o_.prominence_radius_m * std::cos(a);
    w.y() += o_.prominence_radius_m * std::sin(a);
    waypoints_.push_back(w);
  }
  waypoints_.push_back(candidate_);
  verifying_ = true;
  ring_cut_ = false;
  mode_ = Mode::kScripted;
}

// Accept the peak at candidate_: the estimate is the fitted node position where the fit holds.
bool ContinuousTaxis::accept(std::span<const optim::PlaneSample> heard) {
  if (o_.fit_peak) {
    PeakFitOptions fo;
    fo.core_radii_m = o_.peak_core_radii_m;
    fo.radius_m = 4.0 * o_.prominence_radius_m / 3.0;
    // A peak against a wall: its orbit circles the free side only, so its centroid lies farther from
    // the node (on or behind the wall) than the open-floor ball of 1.5 m allows.
    if (p_ == 2 && out_.contacts > contacts_at_arrival_) fo.search_radius_m = kWallPeakSearchRadius_m;
    if (const auto fit = fit_log_distance_peak(heard, candidate_, fo)) candidate_ = fit->position;
  }
  return accepted_ = true;
}

// A false peak on the wall last touched, where the field points into it: follow the wall toward the
// fitted ascent (meet_obstacle) and seek afresh after it. False: the field does not point into it.
bool ContinuousTaxis::follow_false_peak() {
  if (desired_.size() != p_ || !meet_obstacle(last_normal_, desired_)) return false;
  k_ = 0;
  recent_.clear();
  return true;
}

// Reject the peak at `from`: a straight leg toward the least-visited direction, then seek anew.
void ContinuousTaxis::escape_from(const VecN& from) {
  const VecN d = escape_direction(history_.view(), from, o_.escape_m, rng_);
  waypoints_ = {from + o_.escape_m * d};
  verifying_ = false;
  mode_ = Mode::kScripted;
  k_ = 0;
  recent_.clear();
}

// ---- The end of the run.

VecN ContinuousTaxis::final_estimate() const {
  if (accepted_ || verifying_) return candidate_;
  if (mode_ == Mode::kOrbit) return centroid_of(recent_, p_);
  if (!rejected_.empty()) {
    // Budget spent on rejected peaks only: report the most prominent one.
    const Peak* best = &rejected_.front();
    for (const auto& r : rejected_)
      if (!(r.prominence_db <= best->prominence_db)) best = &r;
    return best->centre;
  }
  return centroid_of(trail_, p_);
}

// Stop on the estimate: drive there by odometry.
// Straight to `target`; stopped by a wall on the way (a target on or behind it), slides on along
// the wall toward the target's foot, the reachable point nearest to it. Returns the sum of the
// normals of the walls that stopped it (two in a corner), empty when the way was free.
VecN ContinuousTaxis::go_straight(const VecN& target) {
  VecN rest = target - drive_.odometry();
  VecN normals;
  for (int i = 0; i < 3 && norm_of(rest) > 1e-6; ++i) {
    const robot::MoveResult m = drive_.move_by(rest);
    if (!m.blocked || m.contact_normal.size() != p_) break;
    const VecN& n = m.contact_normal;
    if (normals.size() != p_) normals = n;
    else if (dot_of(normals, n) < 0.99 * norm_of(normals)) normals += n;  // another wall
    rest = target - drive_.odometry();
    rest -= dot_of(rest, n) * n;
  }
  return normals;
}

// The robot does not stay pressed against a wall: from the walls that stopped its last move
// (`normals`, summed) and those it remembers touching where it stands now (a touch within 1 m
// along the wall, and no farther out along its normal than kWallBackOff_m), it backs off by
// kWallBackOff_m along their summed normal.
void ContinuousTaxis::back_off(VecN normals) {
  const VecN here = drive_.odometry();
  for (const auto& t : touches_) {
    const double out = dot_of(here - t.at, t.normal);
    if (out >= kWallBackOff_m || norm_of(here - t.at - out * t.normal) > 1.0) continue;
    if (normals.size() != p_) normals = t.normal;
    else if (dot_of(normals, t.normal) < 0.99 * norm_of(normals)) normals += t.normal;
  }
  if (normals.size() == p_ && norm_of(normals) > 0.1) drive_.move_by(kWallBackOff_m * normals / norm_of(normals));
}

// Stop on the estimate. The straight way to an accepted peak is blocked (the ring around it went
// through a door): back along the robot's own remembered path (at most history_m) to where it
// passed nearest to the estimate, and straight from there.
void ContinuousTaxis::stop_at(const VecN& estimate) {
  const VecN from = drive_.odometry();
  VecN touched = go_straight(estimate);
  if (accepted_ && touched.size() == p_ && norm_of(drive_.odometry() - estimate) > 0.5 && !history_.empty()) {
    go_straight(from);
    const auto path = history_.view();
    std::size_t nearest = path.size() - 1;
    for (std::size_t j = 0; j < path.size(); ++j)
      if (norm_of(path[j].position - estimate) < norm_of(path[nearest].position - estimate)) nearest = j;
    VecN last = drive_.odometry();
    for (std::size_t j = path.size(); j-- > nearest;)
      if (norm_of(path[j].position - last) >= 0.25) go_straight(path[j].position), last = path[j].position;
    touched = go_straight(estimate);
  }
  back_off(touched);
  readings_.clear();
  source_.poll(drive_.now_s(), readings_);
  report_readings();
  if (on_position_) on_position_(drive_.odometry());
}

ContinuousResult ContinuousTaxis::report() {
  const VecN estimate = final_estimate();
  const auto& spread_of = (accepted_ || mode_ == Mode::kOrbit) && !recent_.empty() ? recent_ : trail_;
  double ss = 0.0;
  for (const auto& r : spread_of) ss += (r.second - estimate).squaredNorm();
  out_.arrived = accepted_ || (!check_peaks_ && mode_ == Mode::kOrbit);
  out_.estimate = estimate;
  out_.uncertainty_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(spread_of.size(), 1)));
  out_.passes = k_;
  stop_at(estimate);
  out_.time_s = drive_.now_s();
  out_.path_m = path_;
  return out_;
}

}  // namespace

ContinuousResult run_continuous(const Objective& objective, const ContinuousOptions& o, robot::Drive& drive,
                                robot::RssiSource& source, Rng& rng,
                                const std::function<void(const VecN&)>& on_position,
                                const std::function<void(const robot::RssiReading&, const VecN&)>& on_reading) {
  o.validate();
  return ContinuousTaxis(objective, o, drive, source, rng, on_position, on_reading).run();
}

}  // namespace rftaxis::seek
