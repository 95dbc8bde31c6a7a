// PNG map images through libpng (libpng.org/pub/png/libpng-manual.txt), read from memory.
//
// libpng reports errors by longjmp to the last setjmp (png_jmpbuf). A longjmp that skips a C++
// frame with live destructors is undefined, so the two functions that call setjmp (read_header,
// read_pixels) hold no C++ objects: every vector is owned by decode_png, the caller, and libpng's
// structs are freed by a guard in decode_png, whichever way the read ends. The work between setjmp
// and its return runs in callees whose frames the longjmp discards (no clobbered locals).
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "map_image.hpp"

namespace rftaxis::io::detail {
namespace {

/// The memory stream libpng reads from, and the text of its last error.
struct PngStream {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  char message[200] = {};
};

void read_bytes(png_structp png, png_bytep out, std::size_t n) {
  auto* s = static_cast<PngStream*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "truncated PNG data");
  std::memcpy(out, s->data + s->pos, n);
  s->pos += n;
}

void on_error(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngStream*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", message != nullptr ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // ancillary-chunk trouble: not our business

/// The decoded layout after libpng's transforms: 8 bits per channel.
struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int channels = 0;          ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  std::size_t row_bytes = 0;
  int passes = 1;            ///< > 1 for Adam7-interlaced images
};

void read_header_steps(png_structp png, png_infop info, PngLayout* out) {
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS) != 0) png_set_tRNS_to_alpha(png);
  if (bit_depth == 16) png_set_scale_16(png);
  out->passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->channels = png_get_channels(png, info);
  out->row_bytes = png_get_rowbytes(png, info);
  if (png_get_bit_depth(png, info) != 8) png_error(png, "unexpected bit depth after transforms");
}

bool read_header(png_structp png, png_infop info, PngLayout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  read_header_steps(png, info, out);
  return true;
}

/// What read_pixels needs besides libpng: the row buffer and the per-row conversion.
struct PixelSink {
  png_bytep buffer = nullptr;  ///< one row, or all rows for interlaced images
  const PngLayout* layout = nullptr;
  void (*convert_row)(void* context, png_uint_32 row, png_const_bytep pixels) = nullptr;  // must not throw
  void* context = nullptr;
};

void read_pixel_steps(png_structp png, const PixelSink* sink) {
  const PngLayout& l = *sink->layout;
  if (l.passes == 1) {
    for (png_uint_32 y = 0; y < l.height; ++y) {
      png_read_row(png, sink->buffer, nullptr);
      sink->convert_row(sink->context, y, sink->buffer);
    }
  } else {
    for (int pass = 0; pass < l.passes; ++pass)
      for (png_uint_32 y = 0; y < l.height; ++y) png_read_row(png, sink->buffer + y * l.row_bytes, nullptr);
    for (png_uint_32 y = 0; y < l.height; ++y) sink->convert_row(sink->context, y, sink->buffer + y * l.row_bytes);
  }
  png_read_end(png, nullptr);  // checks the rest of the stream (through IEND)
}

bool read_pixels(png_structp png, const PixelSink* sink) {
  if (setjmp(png_jmpbuf(png))) return false;
  read_pixel_steps(png, sink);
  return true;
}

struct PngGuard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngGuard() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
};

/// Per-row conversion: map_server's shade, alpha averaged in only in trinary mode (map_file.hpp).
struct RowConverter {
  world::OccupancyGrid* grid = nullptr;
  const MapImageOptions* options = nullptr;
  int channels = 0;
  world::Occupancy lut_opaque[256 * 4] = {};  ///< by the sum of the averaged channels' values
  world::Occupancy lut_transparent[256 * 4] = {};

  void prepare() {
    const bool alpha = channels == 2 || channels == 4;
    const bool alpha_averaged = alpha && options->mode == MapMode::kTrinary;
    const int n = 3 + (alpha_averaged ? 1 : 0);  // grey counts as R = G = B (sum = 3 grey)
    const double max_sum = 255.0 * n;
    for (int sum = 0; sum < 256 * 4; ++sum) {
      const double shade = sum > max_sum ? 1.0 : sum / max_sum;
      lut_opaque[sum] = classify_shade(shade, true, *options);
      lut_transparent[sum] = classify_shade(shade, false, *options);
    }
  }

  static void convert(void* context, png_uint_32 row, png_const_bytep p) {
    auto& self = *static_cast<RowConverter*>(context);
    const bool averaged = self.options->mode == MapMode::kTrinary;
    const auto w = static_cast<std::size_t>(self.grid->geometry.width);
    const auto h = static_cast<std::size_t>(self.grid->geometry.height);
    world::Occupancy* out = self.grid->cells.data() + (h - 1 - row) * w;  // image row 0 = top = last grid row
    for (std::size_t x = 0; x < w; ++x, p += self.channels) {
      int sum = 0;
      int alpha = 255;
      switch (self.channels) {
        case 1: sum = 3 * p[0]; break;
        case 2: sum = 3 * p[0]; alpha = p[1]; break;
        case 3: sum = p[0] + p[1] + p[2]; break;
        default: sum = p[0] + p[1] + p[2]; alpha = p[3]; break;
      }
      if (averaged && (self.channels == 2 || self.channels == 4)) sum += alpha;
      out[x] = alpha == 255 ? self.lut_opaque[sum] : self.lut_transparent[sum];
    }
  }
};

}  // namespace

world::OccupancyGrid decode_png(std::span<const std::uint8_t> bytes, const MapImageOptions& options,
                                const std::string& name) {
  PngStream stream;
  stream.data = bytes.data();
  stream.size = bytes.size();
  PngGuard guard;
  guard.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &stream, on_error, on_warning);
  if (guard.png == nullptr) image_error(name, "libpng could not start");
  guard.info = png_create_info_struct(guard.png);
  if (guard.info == nullptr) image_error(name, "libpng could not start");
  png_set_read_fn(guard.png, &stream, read_bytes);

  PngLayout layout;
  if (!read_header(guard.png, guard.info, &layout)) image_error(name, std::string("bad PNG: ") + stream.message);
  world::OccupancyGrid grid = make_map_grid(layout.width, layout.height, options, name);
  if (layout.channels < 1 || layout.channels > 4 ||
      layout.row_bytes != static_cast<std::size_t>(layout.width) * static_cast<std::size_t>(layout.channels))
    image_error(name, "bad PNG: unexpected pixel layout");

  RowConverter converter;
  converter.grid = &grid;
  converter.options = &options;
  converter.channels = layout.channels;
  converter.prepare();
  std::vector<png_byte> buffer(layout.row_bytes * (layout.passes == 1 ? 1 : layout.height));
  PixelSink sink;
  sink.buffer = buffer.data();
  sink.layout = &layout;
  sink.convert_row = &RowConverter::convert;
  sink.context = &converter;
  if (!read_pixels(guard.png, &sink)) image_error(name, std::string("bad PNG: ") + stream.message);
  return grid;
}

}  // namespace rftaxis::io::detail
