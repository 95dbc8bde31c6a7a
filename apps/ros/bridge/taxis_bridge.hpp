#pragma once
// The taxis loop as the ROS adapter sees it, through a C++17-clean header.
//
// Debian's ROS 1 headers do not compile as C++20 with g++ 12 (allocator rebind in the generated
// messages, ros/serialization.h), and most of rftaxis's public headers need C++20 (concepts,
// std::span). So the nodes are built as C++17 and reach the library only through this facade,
// which is itself compiled as C++20 in its own target (rftaxis_ros_bridge). It includes only the
// C++17-clean headers robot/interfaces.hpp and core/vec.hpp; everything else stays behind a pimpl.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/robot/interfaces.hpp"

namespace rftaxis::ros_bridge {

/// What the node needs to know of the scenario, read once.
struct TaxisSettings {
  std::string source;                        ///< the scenario file
  std::uint64_t seed = 1;                    ///< the scenario's seed
  std::vector<std::string> node_names;       ///< index = RssiReading::node
  std::vector<std::string> objective_nodes;  ///< the nodes the objective uses (seek: one, bridge: two)
  std::string algorithm;                     ///< fdsa, spsa, rdsa, chemotaxis or continuous
  bool goto_style = false;                   ///< fdsa/spsa/rdsa: moves to discrete probe points
  double speed_mps = 0.5;                    ///< robot.speed_mps
  double packet_rate_hz = 30.0;              ///< radio.packet_rate_hz: the node's packet rate
  double success_radius_m = 1.0;
  double max_step_m = 2.0;  ///< taxis.max_step_m
  /// The longest single move the algorithm makes in a clear world [m]: SA, the step guard plus
  /// two probe half-widths (calibration: 2 m each); chemotaxis, a run; continuous, its final move
  /// to its estimate: escape_m + 4/3 prominence_radius_m (+ the peak fit's 1.5 m search radius with
  /// fit_peak), at most the world's diagonal; each + 0.5 m. The node's default step guard.
  double longest_move_m = 4.0;
};

/// What the loop reported (seek::EpisodeSummary, C++17).
struct LoopReport {
  int iterations = 0, holds = 0;
  long packets_used = 0;
  double time_s = 0.0;
  VecN estimate;  ///< odometry frame of the Drive
  std::string termination;
  bool arrived = false;
  double uncertainty_m = 0;  ///< continuous: radius of the estimate
};

struct LoopObserver {
  std::function<void(int k, const VecN& iterate_odometry)> on_iterate;
  std::function<void(const robot::RssiReading&, const VecN& odometry)> on_reading;
};

/// A scenario's taxis, objective and robot sections, ready to run on a Drive and an RssiSource.
class TaxisLoop {
 public:
  /// Reads `scenario_file`: a full scenario (the same file the fake robot simulates), or one with
  /// only the sections the loop uses (taxis, objective, robot, and radio for packet_rate_hz,
  /// frequency_hz and sensitivity_dbm); absent nodes are named after the objective's (or
  /// `node_names` when given) and absent world bounds are wide. Throws rftaxis::ConfigError
  /// (file, line, key), also for a 3D world or a flying platform (the node drives a ground base).
  explicit TaxisLoop(const std::string& scenario_file, const std::vector<std::string>& node_names = {});
  ~TaxisLoop();
  TaxisLoop(TaxisLoop&&) noexcept;
  TaxisLoop& operator=(TaxisLoop&&) noexcept;

  const TaxisSettings& settings() const;
  /// The speed the loop plans with (> 0): the node's speed limit when it is below robot.speed_mps.
  void set_speed_mps(double speed_mps);

  /// One episode (seek::run_episode) with perturbations from `seed`. Blocks until it ends;
  /// exceptions from the Drive or the source propagate.
  LoopReport run(robot::Drive& drive, robot::RssiSource& source, std::uint64_t seed,
                 const LoopObserver& observer = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// "aa:bb:cc:dd:ee:ff" in lower case from either case and ':' or '-' separators; nullopt when
/// malformed.
std::optional<std::string> canonical_mac(const std::string& text);

/// Live radiotap frames from a monitor-mode interface as an RssiSource (robot::CaptureRssiSource),
/// on the robot's clock: a frame stamped at Unix time u has robot time u - epoch_unix_s, and
/// poll(until_s) waits until the steady-clock instant of until_s (from `now_s`, the robot's clock
/// now) plus 50 ms. `macs` maps canonical transmitter addresses to node indices. Throws
/// rftaxis::Error (CaptureError: no such interface, not radiotap, no permission).
std::unique_ptr<robot::RssiSource> open_monitor_source(const std::string& interface,
                                                       const std::vector<std::pair<std::string, std::uint32_t>>& macs,
                                                       double epoch_unix_s, std::function<double()> now_s);

}  // namespace rftaxis::ros_bridge
