// CaptureRssiSource and ScriptedDrive: unit tests on small captures written here (every field
// known), and an end-to-end replay of a real capture (../shared/data/captures/aircrack_test1.pcap)
// through the taxis loop (seek::run_episode, central-difference FDSA).
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/io/capture_reader.hpp"
#include "rftaxis/robot/capture_source.hpp"
#include "rftaxis/robot/scripted_drive.hpp"
#include "rftaxis/seek/episode.hpp"

namespace rftaxis::robot {
namespace {

namespace fs = std::filesystem;

const io::MacAddress kA = *io::MacAddress::parse("02:00:00:00:00:0a");
const io::MacAddress kB = *io::MacAddress::parse("02:00:00:00:00:0b");
const io::MacAddress kOther = *io::MacAddress::parse("02:00:00:00:00:0c");
constexpr double kT0 = 1700000000.0;  // Unix time of the first synthetic frame

// ---- a minimal pcap writer (LINKTYPE_IEEE802_11_RADIOTAP, microsecond stamps) ----

struct SyntheticFrame {
  double time_s;                    ///< Unix seconds (microsecond resolution in the file)
  std::optional<io::MacAddress> ta;  ///< none: an ACK (no addr2)
  std::optional<std::int8_t> dbm;    ///< none: radiotap without the dBm signal field
};

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::vector<std::uint8_t> record(const SyntheticFrame& f) {
  std::vector<std::uint8_t> r;
  // Radiotap: version 0, pad, it_len, it_present (bit 5: dBm antenna signal, one signed byte).
  r.push_back(0);
  r.push_back(0);
  put_le(r, f.dbm ? 9 : 8, 2);
  put_le(r, f.dbm ? 0x20 : 0, 4);
  if (f.dbm) r.push_back(static_cast<std::uint8_t>(*f.dbm));
  const std::array<std::uint8_t, 6> ra{0xff, 0xff, 0xff, 0xff, 0xff, 0xff};
  if (f.ta) {  // data frame (type 2, subtype 0), no DS bits: addr1 RA, addr2 TA, addr3 BSSID
    r.insert(r.end(), {0x08, 0x00, 0x00, 0x00});
    r.insert(r.end(), ra.begin(), ra.end());
    r.insert(r.end(), f.ta->octets().begin(), f.ta->octets().end());
    r.insert(r.end(), f.ta->octets().begin(), f.ta->octets().end());
    r.insert(r.end(), {0x00, 0x00});
  } else {  // ACK (type 1, subtype 13): addr1 only
    r.insert(r.end(), {0xd4, 0x00, 0x00, 0x00});
    r.insert(r.end(), ra.begin(), ra.end());
  }
  return r;
}

fs::path write_pcap(const std::string& name, const std::vector<SyntheticFrame>& frames) {
  std::vector<std::uint8_t> bytes;
  put_le(bytes, 0xa1b2c3d4, 4);  // magic: microsecond pcap, written little-endian
  put_le(bytes, 2, 2);
  put_le(bytes, 4, 2);
  put_le(bytes, 0, 4);      // thiszone
  put_le(bytes, 0, 4);      // sigfigs
  put_le(bytes, 65535, 4);  // snaplen
  put_le(bytes, 127, 4);    // LINKTYPE_IEEE802_11_RADIOTAP
  for (const auto& f : frames) {
    const auto sec = static_cast<std::uint64_t>(std::floor(f.time_s));
    const auto usec = static_cast<std::uint64_t>(std::llround((f.time_s - std::floor(f.time_s)) * 1e6));
    const auto rec = record(f);
    put_le(bytes, sec, 4);
    put_le(bytes, usec, 4);
    put_le(bytes, rec.size(), 4);
    put_le(bytes, rec.size(), 4);
    bytes.insert(bytes.end(), rec.begin(), rec.end());
  }
  fs::path path = fs::temp_directory_path() / ("rftaxis_capture_replay_" + name + ".pcap");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
  return path;
}

CaptureSourceOptions two_nodes() {
  CaptureSourceOptions o;
  o.nodes = {{kA, 0}, {kB, 1}};
  return o;
}

CaptureRssiSource source_for(const std::string& name, const std::vector<SyntheticFrame>& frames,
                             CaptureSourceOptions options = two_nodes()) {
  return CaptureRssiSource(io::CaptureReader::open_file(write_pcap(name, frames)), std::move(options));
}

std::vector<RssiReading> poll_all(CaptureRssiSource& s, double until_s = 1e9) {
  std::vector<RssiReading> out;
  s.poll(until_s, out);
  return out;
}

// ---- CaptureRssiSource ----

TEST(CaptureRssiSource, KeepsMappedTransmittersWithDbmAndCountsTheRest) {
  auto s = source_for("filter", {{kT0 + 0.0, kOther, -40},
                                 {kT0 + 0.1, kA, -50},
                                 {kT0 + 0.2, std::nullopt, -45},  // ACK: no TA
                                 {kT0 + 0.3, kB, -60},
                                 {kT0 + 0.4, kA, std::nullopt},   // no dBm
                                 {kT0 + 0.5, kA, -52}});
  const auto r = poll_all(s);
  ASSERT_EQ(r.size(), 3U);
  EXPECT_EQ(r[0].node, 0U);
  EXPECT_EQ(r[0].rssi_dbm, -50.0);
  EXPECT_EQ(r[1].node, 1U);
  EXPECT_EQ(r[1].rssi_dbm, -60.0);
  EXPECT_EQ(r[2].node, 0U);
  EXPECT_EQ(r[2].rssi_dbm, -52.0);
  EXPECT_EQ(s.stats().frames, 6U);
  EXPECT_EQ(s.stats().delivered, 3U);
  EXPECT_EQ(s.stats().dropped_other_transmitter, 2U);
  EXPECT_EQ(s.stats().dropped_no_dbm, 1U);
}

TEST(CaptureRssiSource, TimeIsRelativeToTheFirstFrameReadWhateverItsTransmitter) {
  auto s = source_for("first_frame", {{kT0, kOther, -40}, {kT0 + 1.5, kA, -50}});
  const auto r = poll_all(s);
  ASSERT_EQ(r.size(), 1U);
  EXPECT_NEAR(r[0].time_s, 1.5, 1e-6);
  ASSERT_TRUE(s.epoch_s());
  EXPECT_NEAR(*s.epoch_s(), kT0, 1e-6);
}

TEST(CaptureRssiSource, ScaleAndOffsetMapCaptureTimeOntoTheLoopClock) {
  CaptureSourceOptions o = two_nodes();
  o.time.scale = 0.5;
  o.time.offset_s = 10.0;
  auto s = source_for("scale", {{kT0, kA, -50}, {kT0 + 1.5, kA, -51}}, o);
  const auto r = poll_all(s);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_NEAR(r[0].time_s, 10.0, 1e-6);
  EXPECT_NEAR(r[1].time_s, 10.75, 1e-6);
}

TEST(CaptureRssiSource, AGivenEpochIsUsedInsteadOfTheFirstFrame) {
  CaptureSourceOptions o = two_nodes();
  o.time.epoch_s = kT0 - 2.0;
  auto s = source_for("epoch", {{kT0 + 1.5, kA, -50}}, o);
  EXPECT_NEAR(s.to_robot_s(kT0), 2.0, 1e-6);
  const auto r = poll_all(s);
  ASSERT_EQ(r.size(), 1U);
  EXPECT_NEAR(r[0].time_s, 3.5, 1e-6);
}

TEST(CaptureRssiSource, PollHandsOutReadingsUpToUntilInOrderAndKeepsTheNextOne) {
  std::vector<SyntheticFrame> frames;
  for (int i = 0; i < 5; ++i) frames.push_back({kT0 + 0.5 * i, i % 2 == 0 ? kA : kB, static_cast<std::int8_t>(-50 - i)});
  auto s = source_for("order", frames);
  std::vector<RssiReading> r;
  s.poll(0.99, r);
  ASSERT_EQ(r.size(), 2U);  // 0.0, 0.5
  EXPECT_EQ(r[1].rssi_dbm, -51.0);
  s.poll(1.0, r);  // until is inclusive
  ASSERT_EQ(r.size(), 3U);
  EXPECT_NEAR(r[2].time_s, 1.0, 1e-6);
  s.poll(1.0, r);  // nothing new
  EXPECT_EQ(r.size(), 3U);
  EXPECT_FALSE(s.exhausted());
  s.poll(10.0, r);
  ASSERT_EQ(r.size(), 5U);
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_NEAR(r[i].time_s, 0.5 * static_cast<double>(i), 1e-6);
    EXPECT_EQ(r[i].rssi_dbm, -50.0 - static_cast<double>(i));
  }
}

TEST(CaptureRssiSource, AFrameStampedBeforeTheLastReadingIsDropped) {
  auto s = source_for("reorder", {{kT0, kA, -50}, {kT0 + 1.0, kA, -51}, {kT0 + 0.5, kA, -52}, {kT0 + 2.0, kA, -53}});
  const auto r = poll_all(s);
  ASSERT_EQ(r.size(), 3U);
  EXPECT_EQ(r[2].rssi_dbm, -53.0);
  EXPECT_EQ(s.stats().dropped_out_of_order, 1U);
  for (std::size_t i = 1; i < r.size(); ++i) EXPECT_LE(r[i - 1].time_s, r[i].time_s);
}

TEST(CaptureRssiSource, AtTheEndOfTheFileItIsExhaustedAndPollsAddNothing) {
  auto s = source_for("eof", {{kT0, kA, -50}, {kT0 + 1.0, kA, -51}});
  EXPECT_EQ(poll_all(s, 0.5).size(), 1U);
  EXPECT_FALSE(s.exhausted());
  EXPECT_EQ(poll_all(s, 5.0).size(), 1U);
  EXPECT_TRUE(s.exhausted());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(poll_all(s, 100.0 + i).empty());
  EXPECT_EQ(s.stats().delivered, 2U);
}

TEST(CaptureRssiSource, AnEmptyCaptureGivesNothingAndNoEpoch) {
  auto s = source_for("empty", {});
  EXPECT_TRUE(poll_all(s).empty());
  EXPECT_TRUE(s.exhausted());
  EXPECT_FALSE(s.epoch_s());
  EXPECT_THROW((void)s.to_robot_s(kT0), Error);
}

// The live path (deadlines on the steady clock via next_until), exercised on a file: the same
// readings, and poll returns although the deadline of until_s = 0 has long passed.
TEST(CaptureRssiSource, TheDeadlinePathDeliversTheSameReadings) {
  const RealTimeClock clock;
  CaptureSourceOptions o = two_nodes();
  o.steady_at = [&clock](double t) { return clock.steady_at(t); };
  auto s = source_for("deadline", {{kT0, kA, -50}, {kT0 + 0.2, kB, -51}}, o);
  const auto start = std::chrono::steady_clock::now();
  const auto r = poll_all(s, 1.0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[1].node, 1U);
  EXPECT_FALSE(s.exhausted());  // a live source never ends
}

TEST(CaptureRssiSource, RejectsBadOptions) {
  const fs::path path = write_pcap("options", {{kT0, kA, -50}});
  EXPECT_THROW(CaptureRssiSource(io::CaptureReader::open_file(path), CaptureSourceOptions{}), Error);
  CaptureSourceOptions o = two_nodes();
  o.time.scale = 0.0;
  EXPECT_THROW(CaptureRssiSource(io::CaptureReader::open_file(path), o), Error);
  o = two_nodes();
  o.live_grace_s = -1.0;
  EXPECT_THROW(CaptureRssiSource(io::CaptureReader::open_file(path), o), Error);
}

TEST(NodeMapFromMacs, TheIthAddressIsNodeI) {
  const std::vector<std::string> macs{"02:00:00:00:00:0b", "02:00:00:00:00:0A"};
  const auto m = node_map_from_macs(macs);
  ASSERT_EQ(m.size(), 2U);
  EXPECT_EQ(m.at(kB), 0U);
  EXPECT_EQ(m.at(kA), 1U);
  const std::vector<std::string> bad{"02:00:00:00:00"};
  EXPECT_THROW((void)node_map_from_macs(bad), ConfigError);
  const std::vector<std::string> twice{"02:00:00:00:00:0a", "02-00-00-00-00-0A"};
  EXPECT_THROW((void)node_map_from_macs(twice), ConfigError);
}

// ---- ScriptedDrive ----

VecN v2(double x, double y) {
  VecN v(2);
  v << x, y;
  return v;
}

TEST(ScriptedDrive, MovesExactlyAtItsSpeedAndInterpolatesOdometry) {
  ScriptedDrive d({.speed_mps = 0.5, .dimensions = 2}, v2(1, 1));
  d.move_by(v2(3, 4));  // 5 m at 0.5 m/s: 10 s
  EXPECT_DOUBLE_EQ(d.now_s(), 10.0);
  EXPECT_EQ(d.odometry(), v2(4, 5));
  d.hold(2.0);
  EXPECT_DOUBLE_EQ(d.now_s(), 12.0);
  EXPECT_EQ(d.odometry_at(5.0), v2(2.5, 3.0));
  EXPECT_EQ(d.odometry_at(11.0), v2(4, 5));   // holding
  EXPECT_EQ(d.odometry_at(-1.0), v2(1, 1));   // before the first knot
  EXPECT_EQ(d.odometry_at(99.0), v2(4, 5));   // after the last
  EXPECT_EQ(d.moves(), 1);
  EXPECT_EQ(d.holds(), 1);
  EXPECT_DOUBLE_EQ(d.distance_m(), 5.0);
}

TEST(ScriptedDrive, RefusesUndefinedCommands) {
  ScriptedDrive d;
  EXPECT_THROW(d.move_by(v2(std::nan(""), 0)), Error);
  EXPECT_THROW(d.move_by(v2(INFINITY, 0)), Error);
  VecN three(3);
  three << 1, 0, 0;
  EXPECT_THROW(d.move_by(three), Error);
  EXPECT_THROW(d.hold(-1.0), Error);
  EXPECT_THROW(ScriptedDrive({.speed_mps = 0.0}), Error);
  EXPECT_THROW(ScriptedDrive({.dimensions = 4}), Error);
  d.move_by(v2(0, 0));  // a zero move is a no-op
  EXPECT_EQ(d.moves(), 0);
  EXPECT_DOUBLE_EQ(d.now_s(), 0.0);
}

TEST(ScriptedDrive, ForgetsOdometryOlderThanItsHistory) {
  ScriptedDrive d({.speed_mps = 1.0, .dimensions = 2, .history_s = 5.0});
  for (int i = 0; i < 20; ++i) d.move_by(v2(1, 0));  // 1 s each
  EXPECT_EQ(d.odometry_at(19.5), v2(19.5, 0));
  EXPECT_EQ(d.odometry_at(0.0), v2(15, 0));  // the oldest knot kept: 5 s back
}

TEST(ScriptedDrive, TheObserverSeesEveryCommand) {
  ScriptedDrive d;
  std::vector<DriveCommand> log;
  d.set_command_observer([&](const DriveCommand& c) { log.push_back(c); });
  d.move_by(v2(1, 0));
  d.hold(1.0);
  ASSERT_EQ(log.size(), 2U);
  EXPECT_EQ(log[0].kind, DriveCommand::Kind::kMove);
  EXPECT_DOUBLE_EQ(log[0].end_s, 2.0);
  EXPECT_EQ(log[1].kind, DriveCommand::Kind::kHold);
  EXPECT_DOUBLE_EQ(log[1].start_s, 2.0);
  EXPECT_EQ(log[1].odometry_end, v2(1, 0));
}

TEST(ScriptedDrive, WithARealTimeClockCommandsTakeTheirTime) {
  const RealTimeClock clock;
  ScriptedDrive d({.speed_mps = 10.0, .dimensions = 2, .clock = &clock});
  const double t0 = d.now_s();
  d.move_by(v2(0.3, 0.4));  // 0.05 s
  d.hold(0.05);
  EXPECT_GE(d.now_s() - t0, 0.1);
  EXPECT_LT(d.now_s() - t0, 2.0);
  EXPECT_NEAR(clock.now_s(), d.now_s(), 0.01);
  EXPECT_EQ(d.odometry(), v2(0.3, 0.4));
}

// ---- end to end: a real capture through the taxis loop ----

fs::path aircrack_capture() {
  fs::path path = fs::path(RFTAXIS_SHARED_DIR) / "data" / "captures" / "aircrack_test1.pcap";
  if (!fs::is_regular_file(path))
    ADD_FAILURE() << "shared test data missing: " << path << " (the ../shared folder must sit beside the checkout)";
  return path;
}

// 28:10:7b:94:bb:29 sends 84 of the capture's dBm frames (README there), mostly beacons ~1.02 s
// apart, over ~92 s. Replayed at scale 0.2 they come ~0.2 s apart (the loop's packet_rate_hz = 5)
// and span ~18 s of loop time: about what 5 FDSA iterations in 2D take (4 probe holds of
// (2 + 0.5) / 5 = 0.5 s, and ~1.5 m of moves at 2 m/s, each). Frames heard while moving are
// drained, as on a robot. The capture and the loop are fixed and deterministic (no random draw
// reaches central-difference FDSA), so the counts are exact, recorded from a run and asserted: 5
// iterations, 1 hold (an empty probe in a gap of the recording), 52 packets used of 72 read,
// 16.3112 s; run to the end of the recording: 6 iterations, 6 holds (that one and the 5 in a row
// that stop it), 63 packets used, all 84 frames delivered.
constexpr const char* kNodeMac = "28:10:7b:94:bb:29";
constexpr double kScale = 0.2;

seek::EpisodeOptions replay_options(int iterations) {
  seek::EpisodeOptions o;
  o.algorithm = seek::Algorithm::kFdsa;
  o.linear_fit = false;
  o.gains.a = 0.02;  // [m^2/dB]: a 5 dB/m gradient gives a 0.1 m first step
  o.gains.A = 1.0;
  o.gains.h = 0.2;
  o.max_step_m = 0.5;
  o.iterations = iterations;
  o.packets_per_probe = 2;
  o.min_packets = 2;
  o.packet_rate_hz = 5.0;
  o.max_consecutive_holds = 5;
  return o;
}

struct Replay {
  seek::EpisodeSummary summary;
  std::vector<RssiReading> readings;  // everything the loop polled, in order
  std::vector<DriveCommand> commands;
  CaptureSourceStats stats;
  bool exhausted = false;
};

Replay replay(int iterations) {
  CaptureSourceOptions copt;
  copt.nodes = {{*io::MacAddress::parse(kNodeMac), 0}};
  copt.time.scale = kScale;
  CaptureRssiSource source(io::CaptureReader::open_file(aircrack_capture()), copt);
  ScriptedDrive drive({.speed_mps = 2.0, .dimensions = 2});
  Replay out;
  drive.set_command_observer([&](const DriveCommand& c) { out.commands.push_back(c); });
  seek::EpisodeObserver observer;
  observer.on_reading = [&](const RssiReading& r, const VecN&) { out.readings.push_back(r); };
  Rng rng(7);
  out.summary = seek::run_episode(seek::SeekObjective{0}, replay_options(iterations), drive, source, rng, observer);
  out.stats = source.stats();
  out.exhausted = source.exhausted();
  return out;
}

TEST(CaptureReplay, ARealCaptureDrivesFdsaEndToEnd) {
  const Replay r = replay(5);
  ::testing::Test::RecordProperty("iterations", r.summary.iterations);
  ::testing::Test::RecordProperty("holds", r.summary.holds);
  ::testing::Test::RecordProperty("packets_used", static_cast<int>(r.summary.packets_used));
  ::testing::Test::RecordProperty("readings", static_cast<int>(r.readings.size()));
  ::testing::Test::RecordProperty("time_s", std::to_string(r.summary.time_s));
  ::testing::Test::RecordProperty("termination", r.summary.termination);
  // The recorded counts (see above): exact, since the data and the loop are fixed.
  EXPECT_EQ(r.summary.iterations, 5);
  EXPECT_EQ(r.summary.holds, 1);
  EXPECT_EQ(r.summary.packets_used, 52);
  EXPECT_EQ(r.readings.size(), 72U);
  EXPECT_NEAR(r.summary.time_s, 16.3112, 1e-4);
  EXPECT_EQ(r.summary.termination, "iteration limit reached");
  EXPECT_TRUE(r.summary.estimate.allFinite());
  ASSERT_FALSE(r.commands.empty());
  for (const auto& c : r.commands) {
    EXPECT_TRUE(c.displacement_m.allFinite());
    // Probe to probe: <= 2h; last probe to the new iterate: <= max_step + h.
    EXPECT_LE(c.displacement_m.norm(), 0.5 + 0.2 + 1e-9);
  }
  // The readings the loop saw are the capture's frames of that transmitter, in order, with the
  // capture's dBm (read here directly, without the source) at the mapped times.
  io::ReadOptions only_node;
  only_node.transmitter = io::MacAddress::parse(kNodeMac);
  io::CaptureReader direct = io::CaptureReader::open_file(aircrack_capture(), only_node);
  std::optional<double> epoch;
  std::vector<io::RssiFrame> frames;
  {
    io::CaptureReader all = io::CaptureReader::open_file(aircrack_capture());
    if (auto f = all.next()) epoch = f->time_s;  // the source's epoch: the first frame read
  }
  while (auto f = direct.next())
    if (f->signal_dbm) frames.push_back(*f);
  ASSERT_EQ(frames.size(), 84U);
  ASSERT_TRUE(epoch);
  ASSERT_FALSE(r.readings.empty());
  ASSERT_LE(r.readings.size(), frames.size());
  EXPECT_EQ(r.readings.front().rssi_dbm, -76.0);  // frame 2 of the capture (its oracle says -76)
  for (std::size_t i = 0; i < r.readings.size(); ++i) {
    EXPECT_EQ(r.readings[i].rssi_dbm, *frames[i].signal_dbm) << "reading " << i;
    EXPECT_NEAR(r.readings[i].time_s, kScale * (frames[i].time_s - *epoch), 1e-6) << "reading " << i;
    EXPECT_EQ(r.readings[i].node, 0U);
  }
  EXPECT_EQ(r.stats.delivered, r.readings.size());
  EXPECT_LE(r.readings.back().time_s, r.summary.time_s);
}

// A loop that outlasts the recording: the readings stop, the loop holds and ends cleanly.
TEST(CaptureReplay, WhenTheRecordingRunsOutTheLoopHoldsAndStops) {
  const Replay r = replay(200);
  ::testing::Test::RecordProperty("iterations", r.summary.iterations);
  ::testing::Test::RecordProperty("holds", r.summary.holds);
  ::testing::Test::RecordProperty("packets_used", static_cast<int>(r.summary.packets_used));
  EXPECT_TRUE(r.exhausted);
  EXPECT_EQ(r.stats.delivered, 84U);
  EXPECT_EQ(r.summary.termination, "too many consecutive holds");
  EXPECT_EQ(r.summary.holds, 6);  // the gap's hold, then max_consecutive_holds = 5 in a row
  EXPECT_EQ(r.summary.iterations, 6);
  EXPECT_EQ(r.summary.packets_used, 63);
  for (const auto& c : r.commands) EXPECT_TRUE(c.displacement_m.allFinite());
}

}  // namespace
}  // namespace rftaxis::robot
