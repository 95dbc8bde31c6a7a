// io::parse_survey_csv / parse_node_positions_csv: the tidy survey format, its counted skips, and
// every bad input as a ConfigError "FILE:LINE: COLUMN: REASON".
#include "rftaxis/io/survey_csv.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::io {
namespace {

TEST(SurveyCsv, ReadsColumnsInAnyOrderWithOptionalOnes) {
  const auto s = parse_survey_csv(
      "\xEF\xBB\xBFnode, rssi_dbm ,x_m,y_m,time_s,z_m\r\n"
      "a,-50.5,1,2,10,1.3\r\n"
      "# a comment\n"
      "\n"
      "b,-61,1,2,10,1.3\n"
      "a,,3,4,11,1.3\n"
      "a,-55,3,4,12,1.3",
      "s.csv");
  EXPECT_TRUE(s.has_z);
  EXPECT_TRUE(s.has_time);
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_EQ(s.nodes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.rows[0].position, Vec3(1, 2, 1.3));
  EXPECT_EQ(s.rows[0].rssi_dbm, -50.5);
  EXPECT_EQ(s.rows[0].line, 2);
  EXPECT_EQ(s.rows[1].node, 1u);
  EXPECT_EQ(s.rows[2].time_s, 12.0);
  EXPECT_EQ(s.rows[2].line, 7);
  EXPECT_EQ(s.skipped_empty_rssi, 1u);
  EXPECT_EQ(s.skipped_lines, 2u);
  EXPECT_EQ(s.readings_per_node(), (std::vector<std::size_t>{2, 1}));
}

TEST(SurveyCsv, WithoutTimeOrHeightRepeatsAreReadings) {
  const auto s = parse_survey_csv("x_m,y_m,node,rssi_dbm\n0,0,n,-40\n0,0,n,-40\n", "s.csv");
  EXPECT_FALSE(s.has_z);
  EXPECT_FALSE(s.has_time);
  EXPECT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[1].position.z(), 0.0);
}

void expect_error(const std::string& text, const std::string& what) {
  try {
    parse_survey_csv(text, "bad.csv");
    FAIL() << "no error for:\n" << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), what);
  }
}

TEST(SurveyCsv, EveryBadInputNamesFileLineColumnAndReason) {
  expect_error("", "bad.csv: <header>: no header line (x_m,y_m[,z_m],node,rssi_dbm[,time_s])");
  expect_error("x_m,y_m,node\n", "bad.csv:1: rssi_dbm: required column is missing");
  expect_error("x_m,y_m,node,rssi\n", "bad.csv:1: rssi: unknown column (expected x_m,y_m,node,rssi_dbm,[z_m],[time_s])");
  expect_error("x_m,y_m,node,rssi_dbm,x_m\n", "bad.csv:1: x_m: column named twice");
  expect_error("x_m,y_m,node,rssi_dbm,\n", "bad.csv:1: <header>: column 5 has no name");
  expect_error("x_m,y_m,node,rssi_dbm\n", "bad.csv:1: rssi_dbm: the survey has no readings");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a\n", "bad.csv:2: <row>: expected 4 cells as the header has, got 3");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,-50,7\n", "bad.csv:2: <row>: expected 4 cells as the header has, got 5");
  expect_error("x_m,y_m,node,rssi_dbm\n1,two,a,-50\n", "bad.csv:2: y_m: not a number: 'two'");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,nan\n", "bad.csv:2: rssi_dbm: must be finite, got 'nan'");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,-inf\n", "bad.csv:2: rssi_dbm: must be finite, got '-inf'");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,1e999\n", "bad.csv:2: rssi_dbm: number out of range: '1e999'");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,-250\n", "bad.csv:2: rssi_dbm: must be in [-200, 50] dBm, got -250");
  expect_error("x_m,y_m,node,rssi_dbm\n,2,a,-50\n", "bad.csv:2: x_m: empty cell");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,,-50\n", "bad.csv:2: node: empty node name");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a b,-50\n",
               "bad.csv:2: node: node name 'a b' must be 1-64 characters of [A-Za-z0-9_.:+-]");
  expect_error("x_m,y_m,node,rssi_dbm\n2e6,2,a,-50\n", "bad.csv:2: x_m: must be within +-1e6 m, got 2e6");
  expect_error("x_m,y_m,node,rssi_dbm,time_s\n1,2,a,-50,3\n1,2,b,-50,3\n5,5,a,-52,3\n",
               "bad.csv:4: time_s: duplicate row: node 'a' at time_s 3 is also on line 2");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,\"a\",-50\n",
               "bad.csv:2: node: node name '\"a\"' must be 1-64 characters of [A-Za-z0-9_.:+-]");
  expect_error("x_m,y_m,node,rssi_dbm\n1,2,a,-5\x01\n", "bad.csv:2: rssi_dbm: not a number: '-5\\x01'");
}

TEST(SurveyCsv, ReadsAFileAndSaysWhenItCannot) {
  const auto dir = std::filesystem::temp_directory_path() / ("rftaxis_survey_csv_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "s.csv") << "x_m,y_m,node,rssi_dbm\n1,2,a,-50\n";
  }
  EXPECT_EQ(read_survey_csv(dir / "s.csv").file, (dir / "s.csv").string());
  EXPECT_THROW(read_survey_csv(dir / "missing.csv"), ConfigError);
  std::filesystem::remove_all(dir);
}

TEST(NodePositionsCsv, ReadsAndRejects) {
  const auto n = parse_node_positions_csv("node,x_m,y_m,z_m\na,1,2,3\nb,4,5,6\n", "n.csv");
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[1].name, "b");
  EXPECT_EQ(n[1].position, Vec3(4, 5, 6));
  EXPECT_EQ(n[1].line, 3);
  EXPECT_EQ(parse_node_positions_csv("node,x_m,y_m\na,1,2\n", "n.csv")[0].position, Vec3(1, 2, 0));
  auto error = [](const std::string& text) {
    try {
      parse_node_positions_csv(text, "n.csv");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("node,x_m,y_m\na,1,2\na,3,4\n"), "n.csv:3: node: node 'a' is also on line 2");
  EXPECT_EQ(error("node,x_m\na,1\n"), "n.csv:1: y_m: required column is missing");
  EXPECT_EQ(error("node,x_m,y_m\n"), "n.csv:1: node: no node positions");
  EXPECT_EQ(error("node,x_m,y_m\na,1,x\n"), "n.csv:2: y_m: not a number: 'x'");
}

}  // namespace
}  // namespace rftaxis::io

namespace rftaxis::io {
namespace {

// The fuzz target's seeds (tests/data/io/survey/corpus): each parses or is refused with a
// ConfigError, and nothing else escapes.
TEST(SurveyCsv, FuzzSeedsParseOrAreRefusedCleanly) {
  const std::filesystem::path dir = std::filesystem::path(RFTAXIS_SOURCE_DIR) / "tests/data/io/survey/corpus";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      parse_survey_csv(text, e.path().string());
    } catch (const ConfigError&) {
    }
    try {
      parse_node_positions_csv(text, e.path().string());
    } catch (const ConfigError&) {
    }
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace rftaxis::io
