#include "rftaxis/robot/simulated_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rftaxis/core/error.hpp"

namespace rftaxis::robot {
namespace {

radio::ChannelSpec one_node() {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.nodes = {{"n", Vec3(10, 10, 0), 20.0}};
  return spec;
}

PlatformSpec ground(double motor_noise) {
  PlatformSpec p;
  p.motor_noise = motor_noise;
  return p;
}

// The 20 m x 20 m floor, no walls, a point robot.
const world::FloorPlan& open_floor() {
  static const world::FloorPlan floor({}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, 0.0);
  return floor;
}

// Motor noise is a random walk: after a move of length L the position error per axis has variance
// motor_noise^2 L, and odometry reports the commanded move (its error is that same e).
TEST(SimulatedRobot, MotorNoiseVarianceGrowsWithDistance) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const radio::MeasurementSpec m{};
  const double sigma = 0.05, length = 4.0;
  const int n = 4000;
  double sum2 = 0;
  for (int i = 0; i < n; ++i) {
    SimulatedRobot r(ch, m, ground(sigma), open_floor(), Vec3(5, 5, 0), derive_seed(1, static_cast<std::uint64_t>(i)),
                     2);
    VecN d(2);
    d << length, 0.0;
    r.move_by(d);
    EXPECT_NEAR((r.odometry() - d).norm(), 0.0, 1e-12);
    const Vec3 err = r.truth().position - Vec3(5 + length, 5, 0);
    sum2 += err.x() * err.x();
  }
  const double var = sum2 / n, expected = sigma * sigma * length;
  EXPECT_NEAR(var, expected, 5 * expected * std::sqrt(2.0 / n));
}

// Heading drift: the heading the odometry integrates departs from the true one by a random walk,
// phi_k = sigma_h sqrt(ds) (z_1 + ... + z_k) after k moves of ds. Odometry reports the straight
// command; the true path bends: its lateral offset after n moves is sum_k ds sin(phi_k), of
// variance sigma_h^2 ds^3 n (n + 1) (2n + 1) / 6 for small angles (sin phi = phi within 0.2 % at
// phi <= 0.1 rad, the spread here), and phi_n has variance sigma_h^2 n ds. Both within 5 s.e. of a
// sample variance (relative s.e. sqrt(2 / trials)).
TEST(SimulatedRobot, HeadingDriftBendsDeadReckoning) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const double sigma_h = 0.005, ds = 0.5;
  const int n = 20, trials = 2000;
  PlatformSpec p = ground(0.0);
  p.heading_noise_rad = sigma_h;
  double lateral2 = 0, heading2 = 0;
  for (int i = 0; i < trials; ++i) {
    SimulatedRobot r(ch, radio::MeasurementSpec{}, p, open_floor(), Vec3(2, 10, 0),
                     derive_seed(7, static_cast<std::uint64_t>(i)), 2);
    VecN d(2);
    d << ds, 0.0;
    for (int k = 0; k < n; ++k) r.move_by(d);
    EXPECT_NEAR(r.odometry().x(), n * ds, 1e-9);  // it believes it drove straight
    EXPECT_NEAR(r.odometry().y(), 0.0, 1e-12);
    const double y = r.truth().position.y() - 10.0;
    lateral2 += y * y;
    heading2 += r.truth().heading_error_rad * r.truth().heading_error_rad;
  }
  const double tol = 5.0 * std::sqrt(2.0 / trials);
  const double lateral = sigma_h * sigma_h * ds * ds * ds * n * (n + 1) * (2 * n + 1) / 6.0;
  EXPECT_NEAR(lateral2 / trials, lateral, tol * lateral);
  const double heading = sigma_h * sigma_h * n * ds;
  EXPECT_NEAR(heading2 / trials, heading, tol * heading);
}

// With heading drift the bumper's contact normal reaches the robot in its own (odometry) frame: the
// wall's normal turned back by the heading it has lost.
TEST(SimulatedRobot, UnderHeadingDriftTheContactNormalIsInTheOdometryFrame) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const world::FloorPlan floor({{Vec2(10, 0), Vec2(10, 20)}}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, 0.2);
  PlatformSpec p = ground(0.0);
  p.heading_noise_rad = 0.02;  // phi ~ N(0, 0.2^2) over the 100 m command: it still meets the wall
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimulatedRobot r(ch, radio::MeasurementSpec{}, p, floor, Vec3(5, 10, 0), seed, 2);
    VecN d(2);
    d << 100.0, 0.0;
    const MoveResult m = r.move_by(d);
    ASSERT_TRUE(m.blocked);
    const double phi = r.truth().heading_error_rad;
    EXPECT_NE(phi, 0.0);
    EXPECT_NEAR(m.contact_normal.x(), -std::cos(phi), 1e-9) << "seed " << seed;
    EXPECT_NEAR(m.contact_normal.y(), std::sin(phi), 1e-9) << "seed " << seed;
  }
}

TEST(SimulatedRobot, StopsAtTheBoundsAndOdometryFeelsTheContact) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  SimulatedRobot r(ch, radio::MeasurementSpec{}, ground(0.0), open_floor(), Vec3(18, 5, 0), 1, 2);
  VecN d(2);
  d << 10.0, 0.0;
  const MoveResult m = r.move_by(d);
  EXPECT_TRUE(m.blocked);
  EXPECT_NEAR(r.truth().position.x(), 20.0, 2 * world::FloorPlan::skin_m);
  EXPECT_NEAR(r.odometry().x(), 2.0, 2 * world::FloorPlan::skin_m);
  EXPECT_NEAR(m.displacement_m.x(), r.odometry().x(), 1e-12);
  EXPECT_NEAR(m.contact_normal.x(), -1.0, 1e-12);
  EXPECT_NEAR(r.truth().path_length_m, 2.0, 2 * world::FloorPlan::skin_m);
  EXPECT_NEAR(r.now_s(), 2.0 / 0.5, 1e-5);  // it stopped at contact: no time spent pushing
  EXPECT_EQ(r.truth().contacts, 1);
}

// A blocking wall stops the robot (with motor noise) at contact, however long the command, and the
// robot's odometry is the commanded fraction: its error is that fraction of the motor error.
TEST(SimulatedRobot, AWallStopsTheRobotAtContact) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const world::FloorPlan floor({{Vec2(10, 0), Vec2(10, 20)}}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, 0.2);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    SimulatedRobot r(ch, radio::MeasurementSpec{}, ground(0.05), floor, Vec3(5, 10, 0), seed, 2);
    VecN d(2);
    d << 100.0, 0.0;
    const MoveResult m = r.move_by(d);
    ASSERT_TRUE(m.blocked);
    EXPECT_LE(r.truth().position.x(), 10.0 - 0.2);
    EXPECT_GE(r.truth().position.x(), 10.0 - 0.2 - 1e-5);
    EXPECT_NEAR(m.contact_normal.x(), -1.0, 1e-12);
    EXPECT_NEAR(m.displacement_m.y(), 0.0, 1e-12);  // the robot believes it drove straight
    EXPECT_TRUE(floor.free(r.truth().position));
  }
  EXPECT_THROW(SimulatedRobot(ch, radio::MeasurementSpec{}, ground(0.0), floor, Vec3(9.9, 10, 0), 1, 2), Error);
}

// Standing still: packets at the packet rate, same fading (none here), new noise; the mean is
// the field and the spread is the receiver noise (5 s.e.).
TEST(SimulatedRobot, StandingStillGivesRepeatedSamplesAtThePacketRate) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const radio::MeasurementSpec m{2.0, 0.0, -120.0, 30.0, 0.0};
  SimulatedRobot r(ch, m, ground(0.0), open_floor(), Vec3(5, 10, 0), 1, 2);
  r.hold(100.0);
  std::vector<RssiReading> out;
  r.poll(r.now_s(), out);
  EXPECT_NEAR(static_cast<double>(out.size()), 3000.0, 1.0);
  double s = 0, s2 = 0;
  for (const auto& x : out) {
    s += x.rssi_dbm;
    s2 += x.rssi_dbm * x.rssi_dbm;
  }
  const double n = static_cast<double>(out.size()), mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, ch.received_dbm(0, Vec3(5, 10, 0)), 5 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(var, 4.0, 5 * 4.0 * std::sqrt(2.0 / n));
  for (std::size_t i = 1; i < out.size(); ++i) ASSERT_GT(out[i].time_s, out[i - 1].time_s);
}

// Moving while measuring: every packet is taken where the robot was at that instant.
TEST(SimulatedRobot, PacketsAlongTheWayAreTakenOnThePath) {
  auto spec = one_node();
  spec.fading.model = radio::FadingSpec::Model::kMultipath;
  const auto ch = radio::Channel::realize(spec, 3);
  const radio::MeasurementSpec exact{0.0, 0.0, -200.0, 30.0, 0.0};
  SimulatedRobot r(ch, exact, ground(0.0), open_floor(), Vec3(2, 2, 0), 1, 2);
  VecN d(2);
  d << 3.0, 0.0;
  r.move_by(d);
  std::vector<RssiReading> out;
  r.poll(r.now_s(), out);
  ASSERT_NEAR(static_cast<double>(out.size()), 3.0 / 0.5 * 30.0, 1.0);
  for (const auto& x : out) {
    const Vec3 p = r.true_position_at(x.time_s);
    EXPECT_NEAR(p.y(), 2.0, 1e-12);
    EXPECT_NEAR(x.rssi_dbm, ch.received_dbm(0, p), 1e-9);
    EXPECT_NEAR(r.odometry_at(x.time_s).x(), p.x() - 2.0, 1e-9);
  }
}

// Hover jitter > lambda turns the frozen fading into noise: the readings at one commanded point
// spread like the fading itself (sd of Rayleigh fading in dB ~ 5.6 dB), not like the receiver.
TEST(SimulatedRobot, HoverJitterTurnsFadingIntoNoise) {
  auto spec = one_node();
  spec.fading.model = radio::FadingSpec::Model::kMultipath;
  const auto ch = radio::Channel::realize(spec, 3);
  const radio::MeasurementSpec exact{0.0, 0.0, -200.0, 30.0, 0.0};
  auto spread = [&](double jitter) {
    PlatformSpec p = ground(0.0);
    p.flying = jitter > 0;
    p.hover_jitter_m = jitter;
    SimulatedRobot r(ch, exact, p, open_floor(), Vec3(4, 4, 0), 1, 2);
    r.hold(60.0);
    std::vector<RssiReading> out;
    r.poll(r.now_s(), out);
    double s = 0, s2 = 0;
    for (const auto& x : out) s += x.rssi_dbm, s2 += x.rssi_dbm * x.rssi_dbm;
    const double n = static_cast<double>(out.size());
    return std::sqrt(s2 / n - (s / n) * (s / n));
  };
  EXPECT_LT(spread(0.0), 1e-4);  // the same reading every packet (up to rounding in the moments)
  EXPECT_GT(spread(0.3), 3.0);
}

// TrueState::contacts counts contact onsets: a robot sliding along a wall under motor noise, with
// a bumper-guided press-and-slide as continuous taxis drives (each 5 cm step aimed 0.5 rad into the
// wall, the rest of a blocked step slid along it), makes one contact however long it slides, though
// the noise of each slide (0.02 m/sqrt(m) over 4.4 cm: sd 4.2 mm) lifts it off the wall by millimetres
// half the time. Leaving the wall by a metre and coming back in small steps is a second contact.
TEST(SimulatedRobot, SlidingAlongAWallUnderMotorNoiseIsOneContact) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  const world::FloorPlan floor({{Vec2(10, 0), Vec2(10, 20)}}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, 0.2);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SimulatedRobot r(ch, radio::MeasurementSpec{}, ground(0.02), floor, Vec3(9.0, 2, 0), seed, 2);
    auto step = [&](const Vec2& d) {
      const MoveResult m = r.move_by(d);
      if (!m.blocked) return;
      VecN rest = d - m.displacement_m;
      rest -= rest.dot(m.contact_normal) * m.contact_normal;
      if (rest.norm() > 1e-6) r.move_by(rest);
    };
    while (r.truth().contacts == 0) step(Vec2(0.05, 0.0));  // approach in small steps
    EXPECT_GT(r.truth().position.x(), 9.5);
    const Vec2 press = 0.05 * Vec2(std::sin(0.5), std::cos(0.5));
    for (int i = 0; i < 200; ++i) step(press);  // 10 m of pressing and sliding
    EXPECT_GT(r.truth().position.y(), 2.0 + 4.0) << "seed " << seed << ": it did not slide along the wall";
    EXPECT_EQ(r.truth().contacts, 1) << "seed " << seed;
    r.move_by(Vec2(-1.0, 0.0));
    for (int i = 0; i < 40; ++i) step(Vec2(0.05, 0.0));
    EXPECT_EQ(r.truth().contacts, 2) << "seed " << seed;
    EXPECT_GT(r.truth().blocked_moves, 100);
  }
}

// odometry_at / true_position_at search the knots backward from the newest, then by bisection
// (issue 16): they must give the very bits of the forward scan they replaced, at any time
// (before the start, on a knot, between knots, repeated knot times, after the end).
TEST(SimulatedRobot, PathLookupsGiveTheBitsOfAForwardScan) {
  const auto ch = radio::Channel::realize(one_node(), 1);
  SimulatedRobot r(ch, radio::MeasurementSpec{}, ground(0.02), open_floor(), Vec3(10, 10, 0), 7, 8);
  struct Knot {
    double t;
    Vec3 truth, odometry;
  };
  std::vector<Knot> knots{{0.0, r.truth().position, Vec3::Zero()}};
  r.set_move_observer([&](double t, const Vec3& truth, const Vec3& odometry) {
    knots.push_back({t, truth, odometry});
  });
  Rng rng(3);
  for (int i = 0; i < 400; ++i) {
    if (i % 37 == 0) {  // a hold, sometimes of zero length: repeated knot times
      r.hold(i % 74 == 0 ? 0.0 : 0.3);
      knots.push_back({r.now_s(), r.truth().position, to_vec3(r.odometry())});
      continue;
    }
    VecN d(2);
    const Vec3 to_centre = Vec3(10, 10, 0) - r.truth().position;
    d << 0.05 * rng.normal() + 0.01 * to_centre.x(), 0.05 * rng.normal() + 0.01 * to_centre.y();
    r.move_by(d);
  }
  auto scan = [&](double t, bool truth) {  // the forward scan of the code before issue 16
    auto get = [&](const Knot& k) { return truth ? k.truth : k.odometry; };
    if (t <= knots.front().t) return get(knots.front());
    for (std::size_t i = 1; i < knots.size(); ++i) {
      if (t <= knots[i].t) {
        const double span = knots[i].t - knots[i - 1].t;
        const double w = span > 0 ? (t - knots[i - 1].t) / span : 1.0;
        return Vec3(get(knots[i - 1]) + w * (get(knots[i]) - get(knots[i - 1])));
      }
    }
    return get(knots.back());
  };
  std::vector<double> times{-1.0, 0.0, r.now_s(), r.now_s() + 5.0};
  for (const auto& k : knots) times.push_back(k.t);
  for (int i = 0; i < 2000; ++i) times.push_back(r.now_s() * rng.uniform());
  for (int i = 0; i < 200; ++i) times.push_back(r.now_s() - 0.5 * rng.uniform());  // the recent past
  for (const double t : times) {
    const Vec3 truth = r.true_position_at(t), expected_truth = scan(t, true);
    const Vec3 odometry = to_vec3(r.odometry_at(t)), expected_odometry = scan(t, false);
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(truth[a], expected_truth[a]) << "t = " << t;
      EXPECT_EQ(odometry[a], expected_odometry[a]) << "t = " << t;
    }
  }
}

}  // namespace
}  // namespace rftaxis::robot
