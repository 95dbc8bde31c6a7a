// The shipped Kolakowski flat survey (examples/surveys) against the values docs/calibrate.md states.
// Tolerances from the intervals: P0 and n within a tenth of their 95 % interval's half-width (the
// sandwich ("normal") interval, which needs no bootstrap and so is exact to reproduce); the
// semivariogram parameters within 2 % (a deterministic fit: a change of method shows). And the
// claims the doc makes of them: far fewer effective readings than readings, OLS intervals several
// times too narrow, and kriging improving the held-out prediction.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/held_out.hpp"
#include "rftaxis/io/survey_csv.hpp"

namespace rftaxis::calibrate {
namespace {

struct Stated {
  const char* node;
  double p0_dbm, exponent, sigma_db, correlation_m, nugget_db;
};
// docs/calibrate.md, "The Kolakowski flat" (d0 = 1 m, d_min = 0.1 m, 0.2 m lag bins to 5.3 m).
constexpr Stated kStated[] = {{"anchor1", -52.059, 1.5145, 0, 0, 4.111},  // no sill: sigma and d_c not stated
                              {"anchor2", -45.182, 2.5356, 6.241, 3.493, 4.279},
                              {"anchor3", -47.084, 1.8409, 3.811, 1.326, 3.626},
                              {"anchor4", -43.439, 2.2268, 6.760, 1.573, 4.265},
                              {"anchor5", -41.859, 3.1243, 5.050, 0.975, 3.259},
                              {"anchor6", -44.787, 2.0355, 7.685, 4.949, 4.462}};
constexpr double kPooledExponent = 2.1501;

const std::filesystem::path kDir = std::filesystem::path(RFTAXIS_SOURCE_DIR) / "examples/surveys";

Survey flat(const std::string& name) {
  return make_survey(io::read_survey_csv(kDir / name), io::read_node_positions_csv(kDir / "kolakowski_flat_anchors.csv"),
                     (kDir / "kolakowski_flat_anchors.csv").string());
}

TEST(Flat, CalibrationReproducesTheStatedValues) {
  const Survey survey = flat("kolakowski_flat_survey.csv");
  CalibrationOptions o;
  o.bootstrap_resamples = 0;
  o.block_resamples = 200;
  o.threads = 2;
  const Calibration c = calibrate(survey, o);
  ASSERT_EQ(c.nodes.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& n = c.nodes[i];
    const Stated& s = kStated[i];
    ASSERT_EQ(n.name, s.node);
    EXPECT_NEAR(n.p0_dbm.value, s.p0_dbm, 0.1 * 0.5 * n.p0_dbm.normal.width()) << s.node;
    EXPECT_NEAR(n.exponent.value, s.exponent, 0.1 * 0.5 * n.exponent.normal.width()) << s.node;
    const auto& m = n.spatial.model;
    EXPECT_NEAR(m.nugget_sd_db(), s.nugget_db, 0.02 * s.nugget_db) << s.node;
    if (s.sigma_db > 0) {
      EXPECT_NEAR(m.sigma_db(), s.sigma_db, 0.02 * s.sigma_db) << s.node;
      EXPECT_NEAR(m.range_m, s.correlation_m, 0.02 * s.correlation_m) << s.node;
      EXPECT_TRUE(n.spatial.variogram.message.empty()) << s.node;
    } else {
      EXPECT_FALSE(n.spatial.variogram.message.empty()) << s.node << ": its semivariogram has no sill within 5 m";
    }
    // A few independent areas, not thousands of readings; OLS intervals far too narrow.
    EXPECT_LT(n.spatial.effective_readings, 20.0) << s.node;
    EXPECT_LT(n.exponent.ols_iid.width(), n.exponent.normal.width() / 5.0) << s.node;
  }
  EXPECT_NEAR(c.pooled.exponent.value, kPooledExponent, 0.1 * 0.5 * c.pooled.exponent.normal.width());
}

TEST(Flat, KrigingImprovesTheHeldOutRmseOfEveryAnchor) {
  const Survey survey = flat("kolakowski_flat_survey.csv"), test = flat("kolakowski_flat_test.csv");
  CalibrationOptions o;
  o.bootstrap_resamples = 0;
  o.block_resamples = 50;
  o.threads = 2;
  const Calibration c = calibrate(survey, o);
  const auto rows = held_out_prediction(c, survey, test);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    EXPECT_EQ(r.node, c.nodes[i].name);
    EXPECT_EQ(r.readings, 719u);
    EXPECT_LT(r.kriged_rmse_db, r.law_rmse_db) << r.node;
    // The floor of either predictor is the nugget: no prediction does better than a reading's own scatter.
    EXPECT_GT(r.kriged_rmse_db, c.nodes[i].spatial.model.nugget_sd_db()) << r.node;
  }
}

}  // namespace
}  // namespace rftaxis::calibrate
