// Honest uncertainty (issue 23): over simulated drives in three worlds the belief has not been tuned on
// (docs/locate.md, "Calibration"), the 90 % credible region holds the true node in 85-95 % of the drives.
// The worlds: the office (walls of 3-8 dB that the robot knows only as geometry, shadowing, Rayleigh
// multipath), the Kolakowski flat's synthetic twin (its map, 6.8 dB shadowing over 3.4 m, elevated anchors
// with cos^q patterns), the multipath room; per drive a node drawn anywhere in the bounds at a height of
// 0-2.5 m with q in [0, 4] (experiment::NodeDraw), a 30 m random drive with dead-reckoned positions.
// The bound: for a calibrated region (coverage 0.9) the count k of N = 210 drives has sd 4.3; the band
// [0.85 N, 0.95 N] then fails with probability 1.6 % (two-sided binomial tail, computed below). The grid
// is 0.2 m (the suite's budget; docs/locate.md has the 0.1 m numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "rftaxis/experiment/locate_run.hpp"

namespace rftaxis::experiment {
namespace {

const std::filesystem::path kRoot(RFTAXIS_SOURCE_DIR);

// P(K outside [lo, hi]) for K ~ Binomial(n, p).
double binomial_outside(int n, double p, int lo, int hi) {
  double inside = 0.0;
  for (int k = lo; k <= hi; ++k)
    inside += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                       (n - k) * std::log1p(-p));
  return 1.0 - inside;
}

TEST(LocateCalibration, NinetyPercentRegionHoldsTheNodeInEightyFiveToNinetyFivePercentOfDrives) {
  const char* worlds[] = {"examples/office.yaml", "examples/kolakowski_flat_synthetic.yaml",
                          "tests/data/scenarios/multipath_room.yaml"};
  constexpr int kPerWorld = 70;
  locate::LocateOptions options;
  options.grid_m = 0.2;
  NodeDraw draw;
  draw.random = true;
  int inside = 0, total = 0;
  for (const char* w : worlds) {
    const Scenario s = load_scenario(kRoot / w);
    int here = 0, n = 0;
    for (const auto& r : locate_check(s, 0, kPerWorld, 30.0, draw, options)) {
      if (r.readings == 0) continue;
      here += r.inside_90, ++n;
    }
    RecordProperty(std::string(w), std::to_string(here) + "/" + std::to_string(n));
    std::cout << w << ": " << here << " of " << n << " inside the 90 % region\n";
    inside += here, total += n;
  }
  ASSERT_GE(total, 200);
  const int lo = static_cast<int>(std::ceil(0.85 * total)), hi = static_cast<int>(std::floor(0.95 * total));
  // The band is a test a calibrated belief passes: its false-alarm probability is small.
  ASSERT_LT(binomial_outside(total, 0.9, lo, hi), 0.03);
  EXPECT_GE(inside, lo) << inside << " of " << total;
  EXPECT_LE(inside, hi) << inside << " of " << total;
}

}  // namespace
}  // namespace rftaxis::experiment
