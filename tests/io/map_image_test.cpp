// io::parse_map_image: pixels -> cells for PGM and PNG, each mode, thresholds, negate; bad images.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "map_test_images.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/io/map_file.hpp"

namespace rftaxis::io {
namespace {

using namespace std::string_literals;

using testing::Bytes;
using testing::PngSpec;
using testing::rows_of;
using Rows = std::vector<std::string>;
using world::Occupancy;

world::OccupancyGrid parse(const Bytes& bytes, const MapImageOptions& o = {}) {
  return parse_map_image(bytes, o, "img.bin");
}

/// The ConfigError of parsing `bytes` (fails the test when there is none).
ConfigError parse_error(const Bytes& bytes, const MapImageOptions& o = {}) {
  try {
    parse_map_image(bytes, o, "bad.img");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", 0, "", "");
}

TEST(MapImage, ImageTopRowIsTheGridsLastRow) {
  MapImageOptions o;
  o.resolution_m = 0.1;
  o.origin_m = Vec2(1.0, -2.0);
  const auto g = parse(testing::pgm_p5(3, 2, 255, {0, 254, 205, 254, 0, 254}), o);
  EXPECT_EQ(g.geometry.width, 3);
  EXPECT_EQ(g.geometry.height, 2);
  EXPECT_EQ(g.geometry.resolution_m, 0.1);
  EXPECT_EQ(g.geometry.origin_m, Vec2(1.0, -2.0));
  ASSERT_EQ(g.cells.size(), 6u);
  // map_saver's palette: 0 occupied, 254 free, 205 unknown (occ = 50/255 = 0.196078 > 0.196).
  EXPECT_EQ(g.at({0, 1}), Occupancy::kOccupied);  // image (0, 0), top left
  EXPECT_EQ(g.at({1, 1}), Occupancy::kFree);
  EXPECT_EQ(g.at({2, 1}), Occupancy::kUnknown);
  EXPECT_EQ(g.at({0, 0}), Occupancy::kFree);  // image (0, 1), bottom left
  EXPECT_EQ(g.at({1, 0}), Occupancy::kOccupied);
  // World points: cell (0, 1) spans x [1.0, 1.1), y [-1.9, -1.8).
  EXPECT_EQ(g.at(g.geometry.cell_of(Vec2(1.05, -1.85))), Occupancy::kOccupied);
  EXPECT_EQ(g.at(g.geometry.cell_of(Vec2(1.15, -1.95))), Occupancy::kOccupied);
  EXPECT_EQ(g.geometry.max_m(), Vec2(1.0 + 0.1 * 3, -2.0 + 0.1 * 2));
}

// Shades 0, 1/4, 1/2, 3/4, 1 against thresholds 3/4 and 1/4 (exact in binary): strict comparisons.
TEST(MapImage, ThresholdsAreStrictAndNegateSwapsBlackAndWhite) {
  MapImageOptions o;
  o.occupied_thresh = 0.75;
  o.free_thresh = 0.25;
  const Bytes img = testing::pgm_p5(5, 1, 4, {0, 1, 2, 3, 4});
  EXPECT_EQ(rows_of(parse(img, o)), Rows{"#???."});  // occ 1, .75, .5, .25, 0
  o.negate = true;
  EXPECT_EQ(rows_of(parse(img, o)), Rows{".???#"});  // occ = shade
  o.negate = false;
  o.occupied_thresh = 0.7;
  o.free_thresh = 0.3;
  EXPECT_EQ(rows_of(parse(img, o)), Rows{"##?.."});
}

TEST(MapImage, ClassifyShadeFollowsTheModes) {
  MapImageOptions o;
  EXPECT_EQ(classify_shade(0.0, false, o), Occupancy::kOccupied);  // trinary ignores opacity
  o.mode = MapMode::kScale;
  EXPECT_EQ(classify_shade(0.0, false, o), Occupancy::kUnknown);
  EXPECT_EQ(classify_shade(0.0, true, o), Occupancy::kOccupied);
  EXPECT_EQ(classify_shade(0.5, true, o), Occupancy::kUnknown);  // graded band: unknown for us
  EXPECT_EQ(classify_shade(1.0, true, o), Occupancy::kFree);
}

TEST(MapImage, RawModeReadsPercentsAndIgnoresNegate) {
  MapImageOptions o;
  o.mode = MapMode::kRaw;  // thresholds 0.65, 0.196 against v / 100
  const Bytes img = testing::pgm_p5(8, 1, 255, {0, 19, 20, 64, 66, 100, 101, 255});
  EXPECT_EQ(rows_of(parse(img, o)), Rows{"..??##??"});
  o.negate = true;
  EXPECT_EQ(rows_of(parse(img, o)), Rows{"..??##??"});
}

TEST(MapImage, SixteenBitPgm) {
  // 205 * 257 = 52685 is 205/255 of full scale: unknown, as in 8 bits.
  EXPECT_EQ(rows_of(parse(testing::pgm_p5(3, 1, 65535, {0, 65535, 52685}))), Rows{"#.?"});
  // maxval 1000 takes two bytes per sample too.
  EXPECT_EQ(rows_of(parse(testing::pgm_p5(3, 1, 1000, {1000, 0, 500}))), Rows{".#?"});
}

TEST(MapImage, AsciiPgmWithComments) {
  const Bytes img = testing::bytes_of("P2\n# made by hand\n3 2 # width height\n255\n0 254\n# mid\n205\n254 0 254");
  EXPECT_EQ(rows_of(parse(img)), (Rows{"#.?", ".#."}));
}

TEST(MapImage, CommentsInTheBinaryHeader) {
  const Bytes img = testing::bytes_of("P5 #c1\n2#c2\n 1\n#c3\n255\n\x00\xfe"s);
  EXPECT_EQ(rows_of(parse(img)), Rows{"#."});
}

TEST(MapImage, PngGrey8And16And1Bit) {
  PngSpec s;
  s.width = 3;
  s.samples = {0, 254, 205};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#.?"});
  s.bit_depth = 16;
  s.samples = {0, 65535, 52685};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#.?"});
  s.bit_depth = 1;
  s.width = 9;  // more than a byte per row
  s.samples = {0, 1, 1, 0, 0, 1, 0, 1, 0};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#..##.#.#"});
}

TEST(MapImage, PngColourIsTheMeanOfTheChannels) {
  PngSpec s;
  s.color_type = PNG_COLOR_TYPE_RGB;
  s.width = 4;
  // means 85 (occ .667), 170 (occ .333), 255, 254
  s.samples = {255, 0, 0, 255, 255, 0, 255, 255, 255, 254, 254, 254};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#?.."});
}

TEST(MapImage, PngAlphaIsAveragedInTrinaryAndMakesUnknownInScale) {
  PngSpec s;
  s.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  s.width = 4;
  // white opaque, white transparent ((3*255 + 0) / 4: occ .25), black opaque ((0 + 255) / 4: occ .75),
  // black half transparent ((0 + 128) / 4: occ .87)
  s.samples = {255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 0, 255, 0, 0, 0, 128};
  const Bytes rgba = testing::encode_png(s);
  EXPECT_EQ(rows_of(parse(rgba)), Rows{".?##"});
  MapImageOptions scale;
  scale.mode = MapMode::kScale;
  EXPECT_EQ(rows_of(parse(rgba, scale)), Rows{".?#?"});
  MapImageOptions raw;
  raw.mode = MapMode::kRaw;  // shade of the colour only: 255 -> unknown, 0 -> free
  EXPECT_EQ(rows_of(parse(rgba, raw)), Rows{"??.."});

  PngSpec ga;
  ga.color_type = PNG_COLOR_TYPE_GRAY_ALPHA;
  ga.width = 3;
  ga.samples = {255, 255, 255, 0, 0, 255};  // as RGBA: grey counts three times
  EXPECT_EQ(rows_of(parse(testing::encode_png(ga))), Rows{".?#"});
  EXPECT_EQ(rows_of(parse(testing::encode_png(ga), scale)), Rows{".?#"});
}

TEST(MapImage, PngPaletteUsesTheColoursAndTheirTransparency) {
  PngSpec s;
  s.color_type = PNG_COLOR_TYPE_PALETTE;
  s.width = 4;
  s.palette = {{0, 0, 0}, {255, 255, 255}, {205, 205, 205}, {255, 255, 255}};
  s.samples = {0, 1, 2, 3};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#.?."});
  // Entry 3 transparent: (3*255 + 0) / 4, occ .25, unknown. The image now has alpha, and trinary mode
  // averages it in everywhere: opaque grey 205 becomes (3*205 + 255) / 4, occ .147, free (map_server's quirk).
  s.trns = {255, 255, 255, 0};
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#..?"});
  s.bit_depth = 2;  // packed indices
  EXPECT_EQ(rows_of(parse(testing::encode_png(s))), Rows{"#..?"});
}

TEST(MapImage, InterlacedPngEqualsPlain) {
  PngSpec s;
  s.width = 11;
  s.height = 9;
  for (int i = 0; i < s.width * s.height; ++i) s.samples.push_back((i * 37) % 3 == 0 ? 0 : ((i % 5) == 0 ? 205 : 254));
  const auto plain = parse(testing::encode_png(s));
  s.interlace = true;
  const Bytes interlaced = testing::encode_png(s);
  EXPECT_EQ(rows_of(parse(interlaced)), rows_of(plain));
  EXPECT_EQ(rows_of(plain), rows_of(parse(testing::pgm_p5(s.width, s.height, 255, s.samples))));
}

// --- bad images: ConfigError naming the image and the key `image` ---

void expect_bad(const Bytes& bytes, const std::string& reason_part, const MapImageOptions& o = {}) {
  const ConfigError e = parse_error(bytes, o);
  EXPECT_EQ(e.file(), "bad.img");
  EXPECT_EQ(e.key(), "image");
  EXPECT_NE(std::string(e.what()).find("bad.img: image: "), std::string::npos) << e.what();
  EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
}

TEST(MapImage, BadHeadersAreConfigErrors) {
  expect_bad({}, "empty");
  expect_bad(testing::bytes_of("GIF89a"), "not a PGM or PNG");
  expect_bad(testing::bytes_of("P6\n1 1\n255\n\x01\x02\x03"), "P6 is not supported");
  expect_bad(testing::bytes_of("P5"), "ends before the width");
  expect_bad(testing::bytes_of("P5\n3x2 255\n"), "after the width");
  expect_bad(testing::bytes_of("P52 2 255\n"), "after the magic");
  expect_bad(testing::bytes_of("P5\n-3 2 255\n"), "decimal number for the width");
  expect_bad(testing::bytes_of("P5\n99999999999 2 255\n"), "width is too large");
  expect_bad(testing::pgm_p5(0, 2, 255, {}), "0 x 2 pixels: empty");
  expect_bad(testing::pgm_p5(2, 0, 255, {}), "2 x 0 pixels: empty");
  expect_bad(testing::pgm_p5(2, 2, 0, {0, 0, 0, 0}), "maxval must be in 1..65535, got 0");
  expect_bad(testing::bytes_of("P5 1 1 65536\n\x00\x00"s), "maxval must be in 1..65535, got 65536");
  expect_bad(testing::bytes_of("P5 100000 100000 255\n"), "more than the limit of 100000000 cells");
  MapImageOptions small;
  small.max_cells = 5;
  expect_bad(testing::pgm_p5(3, 2, 255, {0, 0, 0, 0, 0, 0}), "more than the limit of 5 cells", small);
}

TEST(MapImage, BadPixelsAreConfigErrors) {
  expect_bad(testing::pgm_p5(2, 2, 100, {0, 0, 101, 0}), "pixel (0, 1) is 101, above maxval 100");
  expect_bad(testing::pgm_p5(1, 1, 1000, {1001}), "above maxval 1000");
  expect_bad(testing::bytes_of("P2 2 1 255 0 256"), "pixel (1, 0) is 256, above maxval 255");
  expect_bad(testing::bytes_of("P2 2 2 255 0 1 2"), "truncated: 3 of 4 pixel values");
  expect_bad(testing::bytes_of("P2 2 1 255 0 x"), "decimal number for the pixel value");
  expect_bad(testing::bytes_of("P5 2 2 255"), "no pixel data");
  Bytes p5 = testing::pgm_p5(2, 2, 255, {0, 0, 0, 0});
  p5.pop_back();
  expect_bad(p5, "truncated: pixel data has 3 of 4 bytes");
}

TEST(MapImage, EveryTruncationOfABinaryImageIsAConfigError) {
  PngSpec s;
  s.width = 6;
  s.height = 5;
  s.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  for (int i = 0; i < s.width * s.height * 4; ++i) s.samples.push_back((i * 71) % 256);
  for (const Bytes& whole : {testing::encode_png(s), testing::pgm_p5(5, 4, 65535, std::vector<int>(20, 40000))}) {
    ASSERT_NO_THROW(parse(whole));
    for (std::size_t n = 0; n < whole.size(); ++n) {
      const Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_THROW(parse(cut), ConfigError) << n << " of " << whole.size() << " bytes";
    }
  }
}

TEST(MapImage, CorruptPngIsAConfigError) {
  PngSpec s;
  s.width = 4;
  s.samples = {0, 1, 2, 3};
  Bytes png = testing::encode_png(s);
  Bytes bad_crc = png;
  bad_crc[8 + 8 + 13] ^= 0x01;  // the IHDR chunk's CRC
  expect_bad(bad_crc, "bad PNG: ");
  Bytes bad_depth = png;
  bad_depth[8 + 8 + 8] = 3;  // IHDR bit depth 3 (CRC left stale: either is fatal)
  expect_bad(bad_depth, "bad PNG: ");
}

TEST(MapImage, InvalidOptionsAreRejectedByKey) {
  MapImageOptions o;
  o.resolution_m = 0;
  EXPECT_EQ(parse_error(testing::pgm_p5(1, 1, 255, {0}), o).key(), "resolution");
  o = {};
  o.free_thresh = 0.7;
  EXPECT_EQ(parse_error(testing::pgm_p5(1, 1, 255, {0}), o).key(), "free_thresh");
}

// The fuzz seeds (tests/data/io/maps/corpus, written by its make_corpus.py with an encoder of its
// own) read as their manifest says.
TEST(MapImage, SeedCorpusReadsAsItsManifestSays) {
  const std::filesystem::path dir = std::filesystem::path(RFTAXIS_SOURCE_DIR) / "tests/data/io/maps/corpus";
  std::ifstream manifest(dir / "MANIFEST.tsv");
  ASSERT_TRUE(manifest) << dir;
  int cases = 0;
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string file = line.substr(0, tab), expected = line.substr(tab + 1);
    std::ifstream in(dir / file, std::ios::binary);
    ASSERT_TRUE(in) << file;
    const Bytes bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (expected == "error") {
      EXPECT_THROW(parse(bytes), ConfigError) << file;
    } else {
      Rows rows;
      std::stringstream split(expected);
      for (std::string r; std::getline(split, r, '|');) rows.push_back(r);
      EXPECT_EQ(rows_of(parse(bytes)), rows) << file;
    }
    ++cases;
  }
  EXPECT_GE(cases, 15);
}

}  // namespace
}  // namespace rftaxis::io
