// io::read_map_yaml / read_map_file: the map_server YAML, its image beside it, and every bad input
// as a ConfigError that names the file, the line and the key.
#include "rftaxis/io/map_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "map_test_images.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::io {
namespace {

using testing::Bytes;
using testing::rows_of;
using testing::ScratchDir;
using Rows = std::vector<std::string>;

const Bytes kImage = testing::pgm_p5(3, 2, 255, {0, 254, 205, 254, 0, 254});  // "#.?" over ".#."

TEST(MapFile, ReadsTheStandardYamlAndTheImageBesideIt) {
  ScratchDir dir("map_yaml");
  dir.write("maps/floor.pgm", kImage);
  const auto yaml = dir.write("maps/floor.yaml",
                              "image: floor.pgm\n"
                              "resolution: 0.050000\n"
                              "origin: [-10.000000, -2.5, 0.000000]\n"
                              "negate: 0\n"
                              "occupied_thresh: 0.65\n"
                              "free_thresh: 0.196\n"
                              "mode: trinary\n");
  const MapYaml meta = read_map_yaml(yaml);
  EXPECT_EQ(meta.image_file, dir.path() / "maps" / "floor.pgm");
  EXPECT_EQ(meta.image_line, 1);
  EXPECT_EQ(meta.options.resolution_m, 0.05);
  EXPECT_EQ(meta.options.origin_m, Vec2(-10.0, -2.5));
  EXPECT_FALSE(meta.options.negate);
  EXPECT_EQ(meta.options.mode, MapMode::kTrinary);

  const auto grid = read_map_file(yaml);
  EXPECT_EQ(grid.geometry.width, 3);
  EXPECT_EQ(grid.geometry.height, 2);
  EXPECT_EQ(grid.geometry.resolution_m, 0.05);
  EXPECT_EQ(grid.geometry.origin_m, Vec2(-10.0, -2.5));
  EXPECT_EQ(rows_of(grid), (Rows{"#.?", ".#."}));
}

TEST(MapFile, DefaultsAbsolutePathsNegateAndModes) {
  ScratchDir dir("map_defaults");
  const auto image = dir.write("img/a.pgm", kImage);
  const auto yaml = dir.write("other/a.yaml", "image: " + image.string() + "\nresolution: 1\norigin: [0, 0, 0]\n");
  const MapYaml meta = read_map_yaml(yaml);
  EXPECT_EQ(meta.image_file, image);
  EXPECT_EQ(meta.options.occupied_thresh, 0.65);
  EXPECT_EQ(meta.options.free_thresh, 0.196);
  EXPECT_EQ(rows_of(read_map_file(yaml)), (Rows{"#.?", ".#."}));

  for (const std::string negate : {"1", "true"}) {
    const auto y = dir.write("n.yaml", "image: img/a.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: " + negate + "\n");
    EXPECT_TRUE(read_map_yaml(y).options.negate) << negate;
    EXPECT_EQ(rows_of(read_map_file(y)), (Rows{".##", "#.#"})) << negate;  // 205: occ = 0.80 -> occupied
  }
  const auto scale = dir.write("s.yaml", "image: img/a.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n");
  EXPECT_EQ(read_map_yaml(scale).options.mode, MapMode::kScale);
  const auto raw = dir.write("r.yaml", "image: img/a.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n");
  EXPECT_EQ(read_map_yaml(raw).options.mode, MapMode::kRaw);
  EXPECT_EQ(rows_of(read_map_file(raw)), (Rows{".??", "?.?"}));  // 0 free, 254 and 205 > 100: unknown
}

// --- bad input: FILE:LINE: KEY: REASON ---

struct Expected {
  int line;
  std::string key;
  std::string reason_part;
};

void expect_yaml_error(const std::string& yaml_text, const Expected& want) {
  ScratchDir dir("map_bad");
  dir.write("m.pgm", kImage);
  const auto yaml = dir.write("m.yaml", yaml_text);
  try {
    read_map_file(yaml);
    ADD_FAILURE() << "no error for:\n" << yaml_text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), yaml.string()) << e.what();
    EXPECT_EQ(e.line(), want.line) << e.what();
    EXPECT_EQ(e.key(), want.key) << e.what();
    EXPECT_NE(e.reason().find(want.reason_part), std::string::npos) << e.what();
    const std::string prefix = yaml.string() + (want.line > 0 ? ":" + std::to_string(want.line) : "") + ": " + want.key + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

const std::string kOk = "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";

TEST(MapFile, YamlErrorsNameFileLineAndKey) {
  expect_yaml_error(kOk + "free_thresh: 0.1\nfoo: 1\n", {5, "foo", "unknown key"});
  expect_yaml_error("resolution: 0.1\norigin: [0, 0, 0]\n", {1, "image", "required key is missing"});
  expect_yaml_error("image: m.pgm\norigin: [0, 0, 0]\n", {1, "resolution", "required key is missing"});
  expect_yaml_error("image: m.pgm\nresolution: 0.1\n", {1, "origin", "required key is missing"});
  expect_yaml_error("image: ''\nresolution: 0.1\norigin: [0, 0, 0]\n", {1, "image", "expected the image's file name"});
  expect_yaml_error("image: [a]\nresolution: 0.1\norigin: [0, 0, 0]\n", {1, "image", "expected the image's file name"});
  expect_yaml_error("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n", {2, "resolution", "must be > 0, got 0"});
  expect_yaml_error("image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n", {2, "resolution", "must be > 0"});
  expect_yaml_error("image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", {2, "resolution", "must be finite"});
  expect_yaml_error("image: m.pgm\nresolution: .inf\norigin: [0, 0, 0]\n", {2, "resolution", "must be finite"});
  expect_yaml_error("image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n", {2, "resolution", "expected a number"});
  expect_yaml_error("image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n", {3, "origin", "expected [x, y, yaw]"});
  expect_yaml_error("image: m.pgm\nresolution: 0.1\norigin: 3\n", {3, "origin", "expected [x, y, yaw]"});
  expect_yaml_error("image: m.pgm\nresolution: 0.1\norigin: [0, a, 0]\n", {3, "origin", "expected a number"});
  expect_yaml_error("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0.1]\n", {3, "origin", "rotated maps are not supported"});
  expect_yaml_error(kOk + "occupied_thresh: 1.5\n", {4, "occupied_thresh", "must be in [0, 1], got 1.5"});
  expect_yaml_error(kOk + "free_thresh: -0.1\n", {4, "free_thresh", "must be in [0, 1], got -0.1"});
  expect_yaml_error(kOk + "occupied_thresh: 0.5\nfree_thresh: 0.5\n", {5, "free_thresh", "must be < occupied_thresh"});
  expect_yaml_error(kOk + "occupied_thresh: 0.1\n", {4, "occupied_thresh", "must be < occupied_thresh"});
  expect_yaml_error(kOk + "mode: ternary\n", {4, "mode", "unknown mode 'ternary'"});
  expect_yaml_error(kOk + "negate: 2\n", {4, "negate", "expected 0, 1, false or true"});
  expect_yaml_error(kOk + "negate: [1]\n", {4, "negate", "expected 0, 1, false or true"});
  expect_yaml_error("image: m.pgm\nresolution: [0.1\n", {3, "<yaml>", ""});
  expect_yaml_error("- image\n- m.pgm\n", {1, "<top>", "expected a mapping"});
  expect_yaml_error("", {1, "<top>", "expected a mapping"});
}

TEST(MapFile, MissingFilesAreConfigErrors) {
  ScratchDir dir("map_missing");
  try {
    read_map_file(dir.path() / "nothing.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), (dir.path() / "nothing.yaml").string());
    EXPECT_EQ(e.key(), "<file>");
  }
  expect_yaml_error("resolution: 0.1\nimage: gone.pgm\norigin: [0, 0, 0]\n", {2, "image", "cannot open image file"});
  expect_yaml_error("resolution: 0.1\nimage: .\norigin: [0, 0, 0]\n", {2, "image", "cannot open image file"});
}

TEST(MapFile, BadImageContentNamesTheImage) {
  ScratchDir dir("map_bad_image");
  const auto image = dir.write("m.pgm", testing::bytes_of("P5 2 2 255\n\x01"));
  const auto yaml = dir.write("m.yaml", kOk);
  try {
    read_map_file(yaml);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), image.string());
    EXPECT_EQ(e.key(), "image");
    EXPECT_EQ(std::string(e.what()), image.string() + ": image: truncated: pixel data has 1 of 4 bytes");
  }
}

// The shipped map (examples/maps, scripts/make_flat_map.py; README.md there).
TEST(MapFile, ShippedKolakowskiFlatLoads) {
  using world::Occupancy;
  const auto grid = read_map_file(std::filesystem::path(RFTAXIS_SOURCE_DIR) / "examples/maps/kolakowski_flat.yaml");
  const auto& g = grid.geometry;
  EXPECT_EQ(g.width, 202);
  EXPECT_EQ(g.height, 162);
  EXPECT_EQ(g.resolution_m, 0.05);
  EXPECT_EQ(g.origin_m, Vec2(-0.5, -0.5));
  const auto count = [&](Occupancy o) { return std::count(grid.cells.begin(), grid.cells.end(), o); };
  EXPECT_EQ(count(Occupancy::kFree), 20332);  // the generator's own counts
  EXPECT_EQ(count(Occupancy::kOccupied), 3259);
  EXPECT_EQ(count(Occupancy::kUnknown), 9133);
  const auto at = [&](double x, double y) { return grid.at(g.cell_of(Vec2(x, y))); };
  EXPECT_EQ(at(1.0, 1.0), Occupancy::kFree);        // hall
  EXPECT_EQ(at(8.0, 6.0), Occupancy::kFree);        // east room
  EXPECT_EQ(at(6.32, 4.5), Occupancy::kOccupied);   // wall stub x 6.27-6.37, y 4.19-4.82
  EXPECT_EQ(at(1.98, 0.3), Occupancy::kOccupied);   // wall stub x 1.93-2.04, y 0-0.64
  EXPECT_EQ(at(1.83, 1.96), Occupancy::kOccupied);  // the wall block's walled-in core
  EXPECT_EQ(at(-0.1, 3.0), Occupancy::kOccupied);   // outer wall, 0.2 m thick
  EXPECT_EQ(at(-0.3, 3.0), Occupancy::kUnknown);    // beyond it
  EXPECT_EQ(at(7.5, 2.0), Occupancy::kUnknown);     // outside the flat, inside its bounding box
  // Anchors (../shared/data/rssi-maps/kolakowski-ble-robot/anchors.csv, x, y): wall-mounted, yet in free cells.
  const Vec2 anchors[] = {{5.48, 2.41}, {0.79, 6.75}, {3.03, 0.14}, {3.79, 7.06}, {5.99, 0.43}, {8.66, 6.59}};
  for (const auto& a : anchors) EXPECT_EQ(at(a.x(), a.y()), Occupancy::kFree) << a.transpose();
  // The floor is one room-connected piece: every free cell reachable from the hall (doors stayed open).
  std::vector<char> seen(g.size(), 0);
  std::deque<world::CellIndex> queue{g.cell_of(Vec2(1.0, 1.0))};
  seen[g.linear(queue.front())] = 1;
  long reached = 0;
  while (!queue.empty()) {
    const auto c = queue.front();
    queue.pop_front();
    ++reached;
    for (const world::CellIndex n : {world::CellIndex{c.x + 1, c.y}, world::CellIndex{c.x - 1, c.y},
                                     world::CellIndex{c.x, c.y + 1}, world::CellIndex{c.x, c.y - 1}}) {
      if (grid.blocks(n) || seen[g.linear(n)]) continue;
      seen[g.linear(n)] = 1;
      queue.push_back(n);
    }
  }
  EXPECT_EQ(reached, count(Occupancy::kFree));
}

}  // namespace
}  // namespace rftaxis::io
