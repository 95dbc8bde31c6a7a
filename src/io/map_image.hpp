#pragma once
// Internal to io: the decoders behind parse_map_image (one per image format) and what they share.
#include <cstdint>
#include <span>
#include <string>

#include "rftaxis/io/map_file.hpp"

namespace rftaxis::io::detail {

/// An empty grid of width x height cells with the options' geometry; throws ConfigError(name, 0,
/// "image", ...) when a side is 0 or the grid exceeds options.max_cells.
world::OccupancyGrid make_map_grid(long long width, long long height, const MapImageOptions& options,
                                   const std::string& name);

/// Throws ConfigError(name, 0, "image", reason).
[[noreturn]] void image_error(const std::string& name, const std::string& reason);

world::OccupancyGrid decode_pgm(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                const std::string& name);
world::OccupancyGrid decode_png(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                const std::string& name);

/// True when the bytes start with the 8-byte PNG signature.
bool is_png(std::span<const std::uint8_t> bytes);

}  // namespace rftaxis::io::detail
