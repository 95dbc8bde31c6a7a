#pragma once
// Continuous taxis (issue 6; docs/continuous.md): the robot never stops to probe. It drives at its
// speed with a lateral weave (2D; a helix in 3D) that makes the gradient observable in every
// direction, fits a robust plane to every packet heard over the last W metres of its own path in
// its local odometry frame, and steers toward the fitted gradient with a bounded turn rate.
// Each time the fitted gradient points behind it (it has passed the optimum) the scale c_k =
// (k+1)^-alpha_c shrinks speed, weave and window, so it spirals in; once its turning circle is
// smaller than the arrival radius it declares arrival, orbits on for estimate_path_m, reports an
// estimate with the orbit's RMS radius as uncertainty, and drives there. The estimate is the
// orbit's centroid, or with fit_peak (seek) the node position fitted by the log-distance law to
// what it heard around the orbit (seek::fit_log_distance_peak: the centroid sits on the up-slope
// edge of the law's flat top inside d0).
// Peak check (seek): a radio node is a sharp peak of its own RSSI (the log-distance law drops
// 10 gamma log10(3) ~ 14 dB from 1 m to 3 m at gamma = 3), a shadowing bump is not. Before it accepts
// an orbit the robot compares the mean level it heard near the orbit centroid with the highest of
// the mean levels it heard in six sectors of a ring around it (from its own recent path; it drives
// the ring when fewer than four sectors were heard; the highest sector, so that a wall's shadow
// edge, low on one side only, does not pass). Below `min_prominence_db` the peak is rejected: the robot drives a straight leg
// toward the least-visited direction and seeks again (a restart beyond the trap's basin).
// Obstacles (seek, 2D; issue 25): the robot senses only contact (a bumper: MoveResult). A wall is a
// constraint of the climb: a move stopped by contact slides on along it, a command head-on into it
// slides along it at speed (projected ascent), and the pass test uses the direction the robot makes
// way in along the wall. Wedged where the fitted ascent points into the walls (a corner) counts as
// a pass. So the climb ends at the wall's highest point, where a node on or near the wall is. The
// peak check there accepts the ring's reachable sectors (two or more) once a wall cut the ring,
// and a ring of half the radius in a room smaller than the ring. A rejected peak on a wall (the
// node is behind it) is left by following the boundary, the gradient bug's way (McGuire et al.,
// Science Robotics 2019): with the fitted ascent as its preferred direction, along the wall on the
// side that turns least from it, pressing lightly into it and arcing around corners when contact
// is lost, until the surface it touches no longer faces the preferred direction. Against endless
// circling it leaves the wall by a straight leg along the contact normal after follow_limit_m of
// following, when it comes back to where it met the wall, or on a third meeting at the same place
// (the second one follows the other side). It goes back to an accepted estimate it cannot reach
// straight (the ring went through a door) along its own remembered path, and never ends pressed
// against a wall.
#include <optional>
#include <span>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/plane_fit.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/seek/objective.hpp"
#include "rftaxis/seek/peak_fit.hpp"

namespace rftaxis::seek {

struct ContinuousOptions {
  double speed_mps = 0.5;            ///< robot cruise speed (the robot's own)
  double window_m = 3.0;             ///< W: path length of the sliding window
  double min_window_m = 0.75;        ///< W never shrinks below this (> 6 lambda at 2.4 GHz)
  double weave_amplitude_m = 0.3;    ///< A: lateral excitation amplitude
  double weave_period_m = 1.5;       ///< P: along-track period of the weave
  double max_turn_rate_radps = 1.0;  ///< omega: steering limit
  double arrival_radius_m = 0.5;     ///< declare arrival when the turning circle is below half of this
  double alpha_c = 0.602;            ///< decay exponent of the scale c_k = (k+1)^-alpha_c
  double min_scale = 0.1;            ///< c_k never below this (the robot keeps moving)
  double control_period_s = 0.1;     ///< steering update period
  double packet_rate_hz = 30.0;      ///< for the minimum-packets guard
  int min_packets = 12;              ///< fewer in the window: keep the heading (hold steering)
  double estimate_path_m = 10.0;     ///< path orbited after arrival whose centroid is the estimate
  double decorrelation_m = 0.0625;   ///< fading decorrelation length (lambda/2): effective sample size
  int min_passes = 3;                ///< passes over the optimum before arrival may be declared
  double min_prominence_db = 0.0;    ///< peak check: inner minus ring level must reach this (0 = off)
  double prominence_radius_m = 4.0;  ///< R: inner disc R/3, ring [2R/3, 4R/3] around the orbit centroid
  int min_ring_packets = 40;         ///< per sector of the ring; fewer than 4 of 6 sectors heard: drive the ring
  double history_m = 80.0;           ///< path of samples remembered for the check and the escape
  double escape_m = 8.0;             ///< straight leg driven after a rejected peak
  /// Seek: report the node position fitted by the log-distance law to the samples heard around
  /// the accepted peak (seek::fit_log_distance_peak) instead of the orbit's centroid.
  bool fit_peak = false;
  /// The fitted law's candidate core radii s [m] (the robot's near-field assumption, PeakFitOptions).
  std::vector<double> peak_core_radii_m = PeakFitOptions{}.core_radii_m;
  /// The window's fit every control step: false (the default) from scratch, two or three Huber
  /// passes from least squares (SlidingPlaneFit::fit_into, fit_tolerance_se); true one pass from
  /// the last step's plane (track_into), cheaper episodes but, on the office scenario, 1-3 points
  /// less success (docs/performance.md).
  bool tracked_fit = false;
  /// The window fit's IRLS stops once a pass moves the gradient by less than this many standard
  /// errors (PlaneFitOptions::step_tolerance_se; 0: always three passes). At 0.1 the gradient lies
  /// within about 0.03 standard errors of the three-pass one, and most fits need two passes.
  double fit_tolerance_se = 0.1;
  double follow_limit_m = 20.0;      ///< boundary following longer than this: leave the wall
  double follow_press_rad = 0.5;     ///< following: heading into the wall by this angle (keeps contact)
  double follow_turn_radius_m = 0.3; ///< following, contact lost: arc toward the wall at this radius
  double max_path_m = 400.0;         ///< give up after this much path
  double time_budget_s = 0.0;        ///< 0 = none
  void validate() const;
};

struct ContinuousResult {
  bool arrived = false;
  VecN estimate;             ///< odometry frame
  double uncertainty_m = 0;  ///< RMS distance of the recent path from the estimate
  int passes = 0;            ///< k: times it passed the optimum (since the last restart)
  int rejected_peaks = 0;    ///< orbits the peak check rejected (each followed by an escape leg)
  int contacts = 0;          ///< moves stopped by contact
  int walls_followed = 0;    ///< boundary-following episodes
  double prominence_db = 0;  ///< of the reported peak (NaN when the check is off or had no ring)
  long packets_used = 0;
  double time_s = 0.0;
  double path_m = 0.0;       ///< odometry path length
};

/// The peak check: the mean of the (ascend-signed) values within R/3 of `centre` minus the highest
/// of the means of six azimuth sectors (x-y plane) of the ring 2R/3 <= r <= 4R/3. nullopt when the
/// disc or fewer than `min_sectors` sectors hold `min_sector` samples (four in the open; the
/// controller accepts two once it has driven a ring that walls cut: a node on a wall or in a corner
/// is heard from its free side only). For a node at the centre whose level
/// falls monotonically with distance the result is at least the drop from R/3 to 2R/3 (9 dB for
/// gamma = 3); a wall's shadow edge through the centre gives about 0 (the high side's sector).
std::optional<double> peak_prominence_db(std::span<const optim::PlaneSample> samples, const VecN& centre,
                                         double radius_m, int min_sector, double ascend = 1.0, int min_sectors = 4);

/// `on_position(odometry)` is called after every control step, `on_reading(reading, odometry at
/// its time)` for every packet heard (for traces).
ContinuousResult run_continuous(const Objective& objective, const ContinuousOptions& options, robot::Drive& drive,
                                robot::RssiSource& source, Rng& rng,
                                const std::function<void(const VecN&)>& on_position = {},
                                const std::function<void(const robot::RssiReading&, const VecN&)>& on_reading = {});

}  // namespace rftaxis::seek
