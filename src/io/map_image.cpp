// Map images -> occupancy: the rule shared by the PGM and PNG decoders (see map_file.hpp).
#include <cmath>
#include <limits>
#include <sstream>

#include "map_image.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::io {
namespace {
std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

void MapImageOptions::validate(const std::string& file) const {
  if (!std::isfinite(origin_m.x()) || !std::isfinite(origin_m.y()))
    throw ConfigError(file, 0, "origin", "must be finite");
  if (!std::isfinite(resolution_m) || resolution_m <= 0)
    throw ConfigError(file, 0, "resolution", "must be finite and > 0, got " + number_text(resolution_m));
  if (!(occupied_thresh >= 0 && occupied_thresh <= 1))
    throw ConfigError(file, 0, "occupied_thresh", "must be in [0, 1], got " + number_text(occupied_thresh));
  if (!(free_thresh >= 0 && free_thresh <= 1))
    throw ConfigError(file, 0, "free_thresh", "must be in [0, 1], got " + number_text(free_thresh));
  if (free_thresh >= occupied_thresh)
    throw ConfigError(file, 0, "free_thresh",
                      "must be < occupied_thresh (" + number_text(occupied_thresh) + "), got " +
                          number_text(free_thresh));
  if (max_cells == 0) throw ConfigError(file, 0, "max_cells", "must be > 0");
}

world::Occupancy classify_shade(double shade, bool opaque, const MapImageOptions& options) {
  using world::Occupancy;
  double occ = 0;
  switch (options.mode) {
    case MapMode::kTrinary:
      occ = options.negate ? shade : 1.0 - shade;
      break;
    case MapMode::kScale:
      if (!opaque) return Occupancy::kUnknown;
      occ = options.negate ? shade : 1.0 - shade;
      break;
    case MapMode::kRaw: {
      // The pixel value is the occupancy percent (0..100); Nav2 ignores negate here.
      const double percent = std::round(shade * 255.0);
      if (percent > 100.0) return Occupancy::kUnknown;
      occ = percent / 100.0;
      break;
    }
  }
  if (occ > options.occupied_thresh) return Occupancy::kOccupied;
  if (occ < options.free_thresh) return Occupancy::kFree;
  return Occupancy::kUnknown;
}

world::OccupancyGrid parse_map_image(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                     const std::string& name) {
  options.validate(name);
  if (detail::is_png(bytes)) return detail::decode_png(bytes, options, name);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5'))
    return detail::decode_pgm(bytes, options, name);
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
    detail::image_error(name, std::string("netpbm format P") + static_cast<char>(bytes[1]) +
                                  " is not supported (use a PGM, P2 or P5, or a PNG)");
  detail::image_error(name, bytes.empty() ? "empty image file" : "not a PGM or PNG image (unknown magic bytes)");
}

namespace detail {

void image_error(const std::string& name, const std::string& reason) {
  throw ConfigError(name, 0, "image", reason);
}

bool is_png(std::span<const std::uint8_t> bytes) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8) return false;
  for (std::size_t i = 0; i < 8; ++i)
    if (bytes[i] != kSignature[i]) return false;
  return true;
}

world::OccupancyGrid make_map_grid(long long width, long long height, const MapImageOptions& options,
                                   const std::string& name) {
  if (width <= 0 || height <= 0)
    image_error(name, "image is " + std::to_string(width) + " x " + std::to_string(height) + " pixels: empty");
  // Divide instead of multiplying: width * height may overflow.
  if (static_cast<unsigned long long>(width) > options.max_cells / static_cast<unsigned long long>(height) ||
      width > std::numeric_limits<int>::max() || height > std::numeric_limits<int>::max())
    image_error(name, "image is " + std::to_string(width) + " x " + std::to_string(height) +
                          " pixels: more than the limit of " + std::to_string(options.max_cells) + " cells");
  world::OccupancyGrid grid;
  grid.geometry.origin_m = options.origin_m;
  grid.geometry.resolution_m = options.resolution_m;
  grid.geometry.width = static_cast<int>(width);
  grid.geometry.height = static_cast<int>(height);
  grid.cells.assign(grid.geometry.size(), world::Occupancy::kUnknown);
  return grid;
}

}  // namespace detail
}  // namespace rftaxis::io
