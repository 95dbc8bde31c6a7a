#pragma once
// Floor-plan maps in the ROS map_server format: a YAML file
//   image: flat.pgm            # PGM (P5 8/16-bit, P2) or PNG; relative to the YAML's folder
//   resolution: 0.05           # m per pixel, > 0
//   origin: [-0.5, -0.5, 0.0]  # world position of the lower-left pixel's corner [m], yaw [rad] (must be 0)
//   negate: 0                  # 0/1 or false/true
//   occupied_thresh: 0.65      # in [0, 1], > free_thresh
//   free_thresh: 0.196         # in [0, 1]
//   mode: trinary              # trinary (default) | scale | raw
// read into a world::OccupancyGrid (image row 0 is the top: it becomes the grid's last row).
//
// Pixel -> cell follows Nav2's map_io (nav2_map_server/src/map_io.cpp, which keeps ROS 1
// map_server's image_loader behaviour): the shade s in [0, 1] is the mean of the colour channels
// (grey counts as R = G = B) divided by the image's maximum value; in trinary mode an alpha channel
// is averaged in with the colour channels (map_server's historic quirk), in scale and raw mode it
// is not. Then, with occ = negate ? s : 1 - s,
//   trinary: occ > occupied_thresh -> occupied, occ < free_thresh -> free, otherwise unknown;
//   scale:   a pixel that is not fully opaque -> unknown, else as trinary (map_server would give the
//            in-between band graded costs; we have no grades, so it stays unknown = blocks the robot);
//   raw:     v = round(255 s) is the occupancy percent; v > 100 -> unknown, else p = v / 100 against the
//            thresholds as above. negate is ignored in raw mode (as in Nav2).
// PNG images are decoded by libpng (palette -> RGB, tRNS -> alpha, 1/2/4-bit grey -> 8 bits,
// 16 bits -> 8 bits); PGM by a reader of our own (P5 with maxval 1..65535, P2 ASCII, comments).
// Rotated maps (origin yaw != 0) are rejected.
//
// Every bad input throws rftaxis::ConfigError: problems of the YAML name the YAML file, the line
// and the key; problems of the image's content name the image file and the key `image`.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/world/grid.hpp"

namespace rftaxis::io {

/// How pixel values become occupancy (map_server's `mode` key).
enum class MapMode { kTrinary, kScale, kRaw };

/// Largest map read by default [cells]: 1e8 cells = a 500 m x 500 m floor at 5 cm.
inline constexpr std::size_t kMaxMapCells = 100'000'000;

/// What the map YAML says about its image (map_server's keys, same defaults as map_saver writes).
struct MapImageOptions {
  Vec2 origin_m = Vec2::Zero();    ///< `origin` x, y: world position of the lower-left cell's corner [m]
  double resolution_m = 0.05;      ///< `resolution`: cell edge [m], finite and > 0
  bool negate = false;             ///< `negate`: white is occupied, black free
  double occupied_thresh = 0.65;   ///< `occupied_thresh`: occ above this -> occupied; in [0, 1]
  double free_thresh = 0.196;      ///< `free_thresh`: occ below this -> free; in [0, 1], < occupied_thresh
  MapMode mode = MapMode::kTrinary;  ///< `mode`
  std::size_t max_cells = kMaxMapCells;  ///< larger images are rejected before any pixel is decoded

  /// Throws ConfigError(file, 0, KEY, REASON) for the first invalid field (KEY = the YAML key).
  void validate(const std::string& file) const;
};

/// A map YAML, parsed and checked, before its image is read.
struct MapYaml {
  std::filesystem::path yaml_file;
  std::filesystem::path image_file;  ///< `image`, resolved against the YAML's folder
  int image_line = 0;                ///< line of the `image` key in the YAML (1-based)
  MapImageOptions options;
};

/// Parses and checks a map YAML (does not open the image).
MapYaml read_map_yaml(const std::filesystem::path& yaml_file);

/// Reads a map YAML and its image.
world::OccupancyGrid read_map_file(const std::filesystem::path& yaml_file);

/// Decodes a PGM or PNG image held in memory (format detected by its magic bytes). `name` names
/// the image in errors: ConfigError(name, 0, "image", REASON). Also the fuzz target's entry point.
world::OccupancyGrid parse_map_image(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                     const std::string& name);

/// The occupancy of one pixel: `shade` in [0, 1] (see above: mean of the channels / max value),
/// `opaque` whether its alpha is at the maximum (true for images without alpha).
world::Occupancy classify_shade(double shade, bool opaque, const MapImageOptions& options);

}  // namespace rftaxis::io
