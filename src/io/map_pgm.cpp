// PGM (netpbm "portable graymap", netpbm.sourceforge.net/doc/pgm.html): P5 binary (one byte per
// sample when maxval < 256, else two bytes, most significant first) and P2 ASCII. The header is the
// magic, width, height and maxval separated by whitespace; '#' starts a comment that runs to the end
// of the line. In P5 exactly one whitespace byte follows maxval, then the raster, top row first.
// Only the first image of a multi-image file is read; bytes after it are ignored.
#include <limits>
#include <vector>

#include "map_image.hpp"

namespace rftaxis::io::detail {
namespace {

bool is_space(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
bool is_digit(std::uint8_t c) { return c >= '0' && c <= '9'; }

class PgmCursor {
 public:
  PgmCursor(std::span<const std::uint8_t> bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool at_end() const { return pos_ >= bytes_.size(); }
  std::uint8_t peek() const { return bytes_[pos_]; }

  /// Skips whitespace and comments; returns whether anything was skipped.
  bool skip_blanks() {
    const std::size_t start = pos_;
    while (!at_end()) {
      if (is_space(peek())) {
        ++pos_;
      } else if (peek() == '#') {
        while (!at_end() && peek() != '\n' && peek() != '\r') ++pos_;
      } else {
        break;
      }
    }
    return pos_ != start;
  }

  /// An unsigned decimal token (after blanks), at most INT_MAX; `what` names it in errors.
  long long number(const std::string& what) {
    skip_blanks();
    if (at_end()) image_error(name_, "truncated: the file ends before the " + what);
    if (!is_digit(peek())) image_error(name_, "expected a decimal number for the " + what);
    long long v = 0;
    while (!at_end() && is_digit(peek())) {
      v = v * 10 + (peek() - '0');
      if (v > std::numeric_limits<int>::max()) image_error(name_, "the " + what + " is too large");
      ++pos_;
    }
    if (!at_end() && !is_space(peek()) && peek() != '#')
      image_error(name_, "unexpected byte after the " + what + " (expected whitespace)");
    return v;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

world::OccupancyGrid decode_pgm(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                const std::string& name) {
  PgmCursor in(bytes, name);
  const bool binary = bytes[1] == '5';  // parse_map_image checked "P2" / "P5"
  in.advance(2);
  if (!in.at_end() && !is_space(in.peek()) && in.peek() != '#')
    image_error(name, "unexpected byte after the magic number (expected whitespace)");
  const long long width = in.number("width");
  const long long height = in.number("height");
  const long long maxval = in.number("maxval");
  if (maxval < 1 || maxval > 65535) image_error(name, "maxval must be in 1..65535, got " + std::to_string(maxval));
  world::OccupancyGrid grid = make_map_grid(width, height, options, name);

  // One classification per possible value.
  std::vector<world::Occupancy> lut(static_cast<std::size_t>(maxval) + 1);
  for (std::size_t v = 0; v < lut.size(); ++v)
    lut[v] = classify_shade(static_cast<double>(v) / static_cast<double>(maxval), true, options);

  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  const auto store = [&](std::size_t i, long long value) {
    const std::size_t row = i / w, col = i % w;
    if (value > maxval)
      image_error(name, "pixel (" + std::to_string(col) + ", " + std::to_string(row) + ") is " +
                            std::to_string(value) + ", above maxval " + std::to_string(maxval));
    // Image row 0 is the top: the grid's last row.
    grid.cells[(h - 1 - row) * w + col] = lut[static_cast<std::size_t>(value)];
  };

  if (binary) {
    if (in.at_end()) image_error(name, "truncated: no pixel data after the header");
    in.advance(1);  // the single whitespace byte after maxval (number() checked it is whitespace)
    const std::size_t sample_bytes = maxval < 256 ? 1 : 2;
    const std::size_t need = w * h * sample_bytes;
    if (in.remaining() < need)
      image_error(name, "truncated: pixel data has " + std::to_string(in.remaining()) + " of " +
                            std::to_string(need) + " bytes");
    const std::uint8_t* data = bytes.data() + in.pos();
    for (std::size_t i = 0; i < w * h; ++i) {
      const long long value =
          sample_bytes == 1 ? data[i] : (static_cast<long long>(data[2 * i]) << 8) | data[2 * i + 1];
      store(i, value);
    }
  } else {
    for (std::size_t i = 0; i < w * h; ++i) {
      in.skip_blanks();
      if (in.at_end())
        image_error(name, "truncated: " + std::to_string(i) + " of " + std::to_string(w * h) + " pixel values");
      store(i, in.number("pixel value"));
    }
  }
  return grid;
}

}  // namespace rftaxis::io::detail
