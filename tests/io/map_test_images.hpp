#pragma once
// Test helpers: tiny PGM and PNG images built in memory (PNGs by libpng's writer), a scratch
// folder, and a grid printed as text for readable failures.
#include <png.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rftaxis/world/grid.hpp"

namespace rftaxis::io::testing {

using Bytes = std::vector<std::uint8_t>;

/// A P5 image: one byte per sample for maxval < 256, else two (big-endian); samples top row first.
inline Bytes pgm_p5(int width, int height, int maxval, const std::vector<int>& samples) {
  const std::string header = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n" +
                             std::to_string(maxval) + "\n";
  Bytes out(header.begin(), header.end());
  for (const int v : samples) {
    if (maxval >= 256) out.push_back(static_cast<std::uint8_t>(v >> 8));
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
  }
  return out;
}

inline Bytes bytes_of(const std::string& s) { return Bytes(s.begin(), s.end()); }

struct PngSpec {
  int width = 1, height = 1;
  int color_type = PNG_COLOR_TYPE_GRAY;
  int bit_depth = 8;
  bool interlace = false;
  std::vector<png_color> palette;  ///< PNG_COLOR_TYPE_PALETTE
  std::vector<png_byte> trns;      ///< palette alpha values (tRNS)
  std::vector<int> samples;        ///< channel values per pixel, top row first
};

inline int png_channels(int color_type) {
  switch (color_type) {
    case PNG_COLOR_TYPE_GRAY_ALPHA: return 2;
    case PNG_COLOR_TYPE_RGB: return 3;
    case PNG_COLOR_TYPE_RGB_ALPHA: return 4;
    default: return 1;
  }
}

namespace detail {
inline void append_bytes(png_structp png, png_bytep data, std::size_t n) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
inline void flush_nothing(png_structp) {}

/// Rows packed as PNG stores them (samples of < 8 bits MSB first, 16 bits big-endian).
inline std::vector<Bytes> pack_rows(const PngSpec& s) {
  const int channels = png_channels(s.color_type);
  std::vector<Bytes> rows(static_cast<std::size_t>(s.height));
  std::size_t k = 0;
  for (auto& row : rows) {
    const std::size_t bits = static_cast<std::size_t>(s.width * channels * s.bit_depth);
    row.assign((bits + 7) / 8, 0);
    std::size_t bit = 0;
    for (int i = 0; i < s.width * channels; ++i, ++k) {
      const auto v = static_cast<unsigned>(s.samples.at(k));
      if (s.bit_depth == 16) {
        row[bit / 8] = static_cast<std::uint8_t>(v >> 8);
        row[bit / 8 + 1] = static_cast<std::uint8_t>(v & 0xff);
      } else if (s.bit_depth == 8) {
        row[bit / 8] = static_cast<std::uint8_t>(v);
      } else {
        const auto shift = static_cast<unsigned>(8 - s.bit_depth - static_cast<int>(bit % 8));
        row[bit / 8] = static_cast<std::uint8_t>(row[bit / 8] | (v << shift));
      }
      bit += static_cast<std::size_t>(s.bit_depth);
    }
  }
  return rows;
}

/// The libpng calls; the only frame that setjmp returns to holds no objects made after it.
inline bool write_png(png_structp png, png_infop info, const PngSpec& s, std::vector<png_bytep>& row_pointers) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, static_cast<png_uint_32>(s.width), static_cast<png_uint_32>(s.height), s.bit_depth,
               s.color_type, s.interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!s.palette.empty())
    png_set_PLTE(png, info, s.palette.data(), static_cast<int>(s.palette.size()));
  if (!s.trns.empty()) png_set_tRNS(png, info, s.trns.data(), static_cast<int>(s.trns.size()), nullptr);
  png_write_info(png, info);
  png_write_image(png, row_pointers.data());
  png_write_end(png, nullptr);
  return true;
}
}  // namespace detail

/// Encodes the image with libpng; empty on failure.
inline Bytes encode_png(const PngSpec& s) {
  Bytes out;
  std::vector<Bytes> rows = detail::pack_rows(s);
  std::vector<png_bytep> row_pointers;
  for (auto& r : rows) row_pointers.push_back(r.data());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(png, &out, detail::append_bytes, detail::flush_nothing);
  const bool ok = detail::write_png(png, info, s, row_pointers);
  png_destroy_write_struct(&png, &info);
  if (!ok) out.clear();
  return out;
}

/// A fresh scratch folder, removed when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() /
              ("rftaxis_" + tag + "_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const Bytes& bytes) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                             static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    return write(name, bytes_of(text));
  }

 private:
  std::filesystem::path path_;
};

/// The grid as rows of text, top row first ('#' occupied, '.' free, '?' unknown).
inline std::vector<std::string> rows_of(const world::OccupancyGrid& g) {
  std::vector<std::string> rows;
  for (int y = g.geometry.height - 1; y >= 0; --y) {
    std::string row;
    for (int x = 0; x < g.geometry.width; ++x) {
      const auto o = g.at({x, y});
      row += o == world::Occupancy::kOccupied ? '#' : (o == world::Occupancy::kFree ? '.' : '?');
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace rftaxis::io::testing
