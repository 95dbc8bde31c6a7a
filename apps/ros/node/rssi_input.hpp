#pragma once
// RSSI from the `rssi` topic (wifi_sensor/RssiMulti) as the loop's RssiSource.
//
// Conversion (RssiConverter): every entry of `data` whose their_mac_addr (any case, ':' or '-')
// is one of ~target_macs gives one reading per value of its `rssi` array. The entry's header stamp
// is the time of its last value (the message's stamp when the entry's is zero, the receipt time
// when both are); k values are taken to have arrived one packet period apart, the last at the
// stamp. Dropped, counted and logged: non-finite values; entries of other or malformed MACs;
// messages with an empty `data` and entries with an empty `rssi`; values outside the stated range
// (RssiRange: drivers publish 0 or +127 dBm when they have no value); readings stamped before the
// last accepted reading (out of order) or more than future_tolerance_s after their receipt (bad stamp).
// Within one message, readings are taken in time order.
//
// Delivery (RosRssiSource::poll(until_s)): every accepted reading stamped <= until_s, in order.
// Readings travel a little after they are stamped, so poll waits until one stamped after until_s
// has arrived, or until the clock passes until_s + grace_s (grace: 1.5 packet periods by default).
#include <ros/time.h>
#include <wifi_sensor/RssiMulti.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/robot/interfaces.hpp"
#include "robot_clock.hpp"

namespace rftaxis::ros_adapter {

/// The RSSI values accepted, dBm (~rssi_min_dbm, ~rssi_max_dbm); a value outside is dropped and
/// counted, as the survey reader refuses one outside [-200, 50] dBm. The defaults: a receiver beside
/// its node reads about -20 dBm and none decodes below about -100 dBm, while 0 and +127 are the
/// placeholders drivers publish when they have no reading (radiotap's "no value").
struct RssiRange {
  double min_dbm = -120.0;
  double max_dbm = -1.0;
  bool contains(double v) const { return v >= min_dbm && v <= max_dbm; }
};

struct RssiCounts {
  std::uint64_t messages = 0;              ///< RssiMulti messages received
  std::uint64_t accepted = 0;              ///< readings accepted
  std::uint64_t dropped_non_finite = 0;    ///< NaN / inf values
  std::uint64_t dropped_out_of_range = 0;  ///< values outside the RssiRange (placeholders: 0, +127)
  std::uint64_t dropped_unknown_mac = 0;   ///< values of entries whose MAC is not a target (or malformed)
  std::uint64_t dropped_empty = 0;         ///< messages with no data + entries with no values
  std::uint64_t dropped_out_of_order = 0;  ///< values stamped before the last accepted reading
  std::uint64_t dropped_bad_stamp = 0;     ///< values stamped too far after their receipt
  std::uint64_t dropped() const {
    return dropped_non_finite + dropped_out_of_range + dropped_unknown_mac + dropped_empty + dropped_out_of_order + dropped_bad_stamp;
  }
};

class RssiConverter {
 public:
  /// mac_to_node: canonical MAC ("aa:bb:cc:dd:ee:ff") -> node index.
  RssiConverter(std::map<std::string, std::uint32_t> mac_to_node, const RobotClock& clock, double packet_period_s,
                double future_tolerance_s = 1.0, RssiRange range = {});
  /// Appends the readings of `msg` received at `received`; counts what it drops.
  void convert(const wifi_sensor::RssiMulti& msg, const ros::Time& received, std::vector<robot::RssiReading>& out);
  const RssiCounts& counts() const { return counts_; }
  /// MACs dropped for the first time since the last call (to log each once).
  std::vector<std::string> take_new_unknown();

 private:
  std::optional<std::uint32_t> node_of(const std::string& mac);

  std::map<std::string, std::uint32_t> mac_to_node_;
  std::map<std::string, std::optional<std::uint32_t>> seen_;  // as written in messages -> node
  std::vector<std::string> new_unknown_;
  const RobotClock& clock_;
  double period_s_, future_tolerance_s_;
  RssiRange range_;
  double last_time_s_ = -std::numeric_limits<double>::infinity();
  RssiCounts counts_;
  std::vector<robot::RssiReading> batch_;
};

class RosRssiSource final : public robot::RssiSource {
 public:
  /// `log_csv`: when not empty, every accepted reading is appended there: a line "# origin SEC.NSEC"
  /// (the ROS time of robot time 0), a header "time_s,node,rssi_dbm", then one row per reading in
  /// round-trip precision. Throws rftaxis::ConfigError when it cannot be opened.
  RosRssiSource(RssiConverter converter, const RobotClock& clock, double grace_s, const std::atomic<bool>& stop,
                const std::string& log_csv = "");
  ~RosRssiSource() override;
  RosRssiSource(const RosRssiSource&) = delete;
  RosRssiSource& operator=(const RosRssiSource&) = delete;

  /// The subscriber's callback.
  void on_message(const wifi_sensor::RssiMulti& msg);
  void poll(double until_s, std::vector<robot::RssiReading>& out) override;

  /// Robot time of the receipt of the last message that gave a reading (-inf: none yet).
  double last_accepted_rx_s() const;
  RssiCounts counts() const;
  std::uint64_t delivered() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  RssiConverter converter_;
  const RobotClock& clock_;
  double grace_s_;
  const std::atomic<bool>& stop_;
  std::deque<robot::RssiReading> queue_;
  double latest_s_ = -std::numeric_limits<double>::infinity();  // stamp of the latest accepted
  double last_rx_s_ = -std::numeric_limits<double>::infinity();
  std::uint64_t delivered_ = 0;
  std::vector<robot::RssiReading> scratch_;
  std::FILE* log_ = nullptr;
};

}  // namespace rftaxis::ros_adapter
