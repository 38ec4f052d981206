/// @file
/// PNG read/write of 8-bit and 16-bit images and frames through libpng (link `kpo::png`).
///
/// Samples are read and written exactly as stored: no gamma or colour-space conversion, so a
/// 16-bit height image or an 8-bit mask keeps its values. Not included by `kpo/kpo.hpp`: it
/// needs libpng (include `kpo/io.hpp` or this header and link `kpo::png`).
#pragma once

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/topology/detail/printable.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// How many channels a PNG reader returns.
enum class png_channels : unsigned char {
  keep,  ///< as stored: 1 for grey (and grey+alpha), 3 for RGB, RGBA and palette images
  gray,  ///< 1 channel; colour images become luma (77·R + 150·G + 29·B + 128) / 256
  rgb,   ///< 3 channels; grey images are replicated into R, G and B
};

namespace detail {

// libpng reports errors through a callback that must not return; we longjmp back to the
// setjmp in the one small function that made the libpng call. Those functions hold no C++
// objects with destructors between setjmp and the libpng calls (so the longjmp skips nothing),
// and everything that owns memory lives in the caller's frame.
struct png_io {
  std::span<const std::uint8_t> in;  // reading: the whole file
  std::size_t pos = 0;
  std::vector<std::uint8_t>* out = nullptr;  // writing: appended to
  char message[256] = {};
};

inline void png_error_fn(png_structp png, png_const_charp msg) {
  auto* io = static_cast<png_io*>(png_get_error_ptr(png));
  std::snprintf(io->message, sizeof io->message, "%s", msg ? msg : "unknown libpng error");
  png_longjmp(png, 1);
}
inline void png_warning_fn(png_structp, png_const_charp) {}

inline void png_read_fn(png_structp png, png_bytep data, std::size_t n) {
  auto* io = static_cast<png_io*>(png_get_io_ptr(png));
  if (n > io->in.size() - io->pos) png_error(png, "unexpected end of data (truncated file?)");
  std::memcpy(data, io->in.data() + io->pos, n);
  io->pos += n;
}

inline void png_write_fn(png_structp png, png_bytep data, std::size_t n) {
  auto* io = static_cast<png_io*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    io->out->insert(io->out->end(), data, data + n);
  } catch (...) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory while encoding");
}
inline void png_flush_fn(png_structp) {}

inline bool host_is_little_endian() noexcept {
  const std::uint16_t one = 1;
  unsigned char b = 0;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

struct png_header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0;  // 8 or 16 after the transforms below
  int channels = 0;   // 1 or 3 after the transforms below
  std::size_t rowbytes = 0;
  int file_bits_per_pixel = 0;  // as stored in the file, before the transforms
};

// Reads the header and sets up the transforms: palette → RGB, grey < 8 bit → 8 bit, alpha
// dropped, 16-bit samples in host byte order, interlacing undone. No gamma handling.
[[gnu::noinline]] inline bool png_read_header(png_structp png, png_infop info,
                                              png_header* h) noexcept {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  h->file_bits_per_pixel = depth * png_get_channels(png, info);
  h->width = png_get_image_width(png, info);
  h->height = png_get_image_height(png, info);
  // Nothing below allocates per pixel, but libpng's own row buffers do: refuse huge headers
  // here already (png_decode names them with the file).
  if (std::int64_t{h->width} > max_image_side || std::int64_t{h->height} > max_image_side ||
      std::int64_t{h->width} * std::int64_t{h->height} > max_image_pixels)
    return true;
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((color & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  if (depth == 16 && host_is_little_endian()) png_set_swap(png);
  (void)png_set_interlace_handling(png);
  png_read_update_info(png, info);
  h->width = png_get_image_width(png, info);
  h->height = png_get_image_height(png, info);
  h->bit_depth = png_get_bit_depth(png, info);
  h->channels = png_get_channels(png, info);
  h->rowbytes = png_get_rowbytes(png, info);
  return true;
}

[[gnu::noinline]] inline bool png_read_rows(png_structp png, png_infop info,
                                            png_bytep* rows) noexcept {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

[[gnu::noinline]] inline bool png_write_all(png_structp png, png_infop info, png_uint_32 width,
                                            png_uint_32 height, int depth, int color,
                                            int compression, png_bytep* rows) noexcept {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, width, height, depth, color, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression);
  png_write_info(png, info);
  if (depth == 16 && host_is_little_endian()) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

struct png_read_guard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~png_read_guard() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};
struct png_write_guard {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~png_write_guard() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

// The decoded samples: exactly one of the two images is non-empty (by the file's bit depth).
struct png_decoded {
  image_u8 u8;
  image_u16 u16;
};

[[noreturn]] inline void png_fail(const std::string& name, const std::string& what) {
  raise<invalid_image>("PNG '" + printable(name, 4096) + "': " + what);
}

// Deflate cannot expand data by more than 1032:1 (one 258-byte match per two bits at best), so
// a file of `file_bytes` bytes holds at most about 1032·file_bytes bytes of image data.
inline constexpr std::uint64_t deflate_max_ratio = 1032;

inline png_decoded png_decode(std::span<const std::uint8_t> bytes, const std::string& name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
    png_fail(name, "not a PNG file (bad signature)");
  png_io io;
  io.in = bytes;
  png_read_guard g;
  g.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, png_error_fn, png_warning_fn);
  if (!g.png) png_fail(name, "libpng could not allocate a reader");
  g.info = png_create_info_struct(g.png);
  if (!g.info) png_fail(name, "libpng could not allocate a reader");
  png_set_read_fn(g.png, &io, png_read_fn);
  // libpng's own cap on a side (1000000 by default) is above ours; ours is checked below.
  png_set_user_limits(g.png, 0x7fffffffu, 0x7fffffffu);
  png_header h;
  if (!png_read_header(g.png, g.info, &h))
    png_fail(name, std::string("libpng: ") + printable(io.message));
  const std::string claimed = "its header claims " + std::to_string(h.width) + "x" +
                              std::to_string(h.height) + " pixels";
  const auto w64 = std::int64_t{h.width}, h64 = std::int64_t{h.height};
  if (w64 > max_image_side || h64 > max_image_side || w64 * h64 > max_image_pixels)
    png_fail(name, claimed + " (" + std::to_string(w64 * h64) + "), more than the limit of " +
                       std::to_string(max_image_pixels) + " pixels in total and " +
                       std::to_string(max_image_side) + " a side (docs/limits.md)");
  const std::uint64_t raw_bytes = (static_cast<std::uint64_t>(w64) *
                                       static_cast<std::uint64_t>(h.file_bits_per_pixel) +
                                   7) / 8 * static_cast<std::uint64_t>(h64);
  if (raw_bytes / deflate_max_ratio > bytes.size())
    png_fail(name, claimed + ", " + std::to_string(raw_bytes) + " bytes of samples, which " +
                       std::to_string(bytes.size()) +
                       " bytes of file cannot hold (deflate packs at most 1032:1)");
  if (h.channels != 1 && h.channels != 3)
    png_fail(name, "unsupported layout with " + std::to_string(h.channels) + " channels");
  const int w = static_cast<int>(h.width), ht = static_cast<int>(h.height);
  png_decoded out;
  std::vector<png_bytep> rows(h.height);
  if (h.bit_depth == 16) {
    out.u16 = image_u16(w, ht, h.channels);
    for (int y = 0; y < ht; ++y)
      rows[static_cast<std::size_t>(y)] = reinterpret_cast<png_bytep>(out.u16.view().row(y));
  } else {
    out.u8 = image_u8(w, ht, h.channels);
    for (int y = 0; y < ht; ++y) rows[static_cast<std::size_t>(y)] = out.u8.view().row(y);
  }
  KPO_ASSERT(h.rowbytes == static_cast<std::size_t>(w) * static_cast<std::size_t>(h.channels) *
                               static_cast<std::size_t>(h.bit_depth / 8),
             "libpng row size does not match the image");
  if (!png_read_rows(g.png, g.info, rows.data()))
    png_fail(name, claimed + "; libpng: " + printable(io.message));
  return out;
}

template <class T>
image<T> convert_channels(image<T> img, png_channels want) {
  if (want == png_channels::keep) return img;
  const int target = want == png_channels::gray ? 1 : 3;
  if (img.channels() == target) return img;
  image<T> out(img.width(), img.height(), target);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      if (target == 3) {
        const T g = img(x, y, 0);
        out(x, y, 0) = g;
        out(x, y, 1) = g;
        out(x, y, 2) = g;
      } else {
        const std::uint32_t l = 77u * img(x, y, 0) + 150u * img(x, y, 1) + 29u * img(x, y, 2);
        out(x, y, 0) = static_cast<T>((l + 128u) >> 8);
      }
    }
  return out;
}

template <class T>
std::vector<std::uint8_t> png_encode(image_view<const T> img, int compression) {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2);
  if (img.empty())
    raise<invalid_image>("PNG: cannot encode an empty image (" + std::to_string(img.width()) + "x" +
                         std::to_string(img.height()) + ")");
  if (compression < 0 || compression > 9)
    raise<invalid_image>("PNG: compression level " + std::to_string(compression) +
                         " is not in 0..9");
  static constexpr int color_of[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                      PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  std::vector<std::uint8_t> out;
  png_io io;
  io.out = &out;
  png_write_guard g;
  g.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, png_error_fn, png_warning_fn);
  if (!g.png) raise<invalid_image>("PNG: libpng could not allocate a writer");
  g.info = png_create_info_struct(g.png);
  if (!g.info) raise<invalid_image>("PNG: libpng could not allocate a writer");
  png_set_write_fn(g.png, &io, png_write_fn, png_flush_fn);
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height()));
  for (int y = 0; y < img.height(); ++y)
    // libpng copies each row before transforming it, so the const_cast never leads to a write.
    rows[static_cast<std::size_t>(y)] =
        reinterpret_cast<png_bytep>(const_cast<T*>(img.row(y)));  // NOLINT
  if (!png_write_all(g.png, g.info, static_cast<png_uint_32>(img.width()),
                     static_cast<png_uint_32>(img.height()), sizeof(T) == 2 ? 16 : 8,
                     color_of[img.channels()], compression, rows.data()))
    raise<invalid_image>(std::string("PNG: libpng: ") + io.message);
  return out;
}

inline std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) png_fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) png_fail(path, "read error");
  return bytes;
}

inline void write_file_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) png_fail(path, std::string("cannot create (") + std::strerror(errno) + ")");
  const std::size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool bad = n != bytes.size() || std::fclose(f) != 0;
  if (bad) png_fail(path, "write error");
}

}  // namespace detail

/// Decodes an 8-bit PNG from memory. Palette images become RGB; alpha channels are dropped
/// (RGBA → RGB, grey+alpha → grey); 1-, 2- and 4-bit grey become 8-bit values 0..255 as
/// libpng scales them. `name` appears in error messages.
/// @throws invalid_image ("PNG 'name': …" with libpng's message) for a corrupt or truncated
/// file, or a 16-bit file (read it with `decode_png_u16`). Complexity: O(pixels).
[[nodiscard]] inline image_u8 decode_png_u8(std::span<const std::uint8_t> bytes,
                                            png_channels want = png_channels::keep,
                                            const std::string& name = "<memory>") {
  detail::png_decoded d = detail::png_decode(bytes, name);
  if (d.u8.empty())
    detail::png_fail(name, "has 16-bit samples; read it as a 16-bit image (decode_png_u16)");
  return detail::convert_channels(std::move(d.u8), want);
}

/// Decodes a PNG into 16-bit samples from memory, as a height image is read. A 16-bit file
/// keeps its values; an 8-bit file is widened *value for value* (200 stays 200), since a height
/// image stores heights in units of `height_scale`. Alpha is dropped as in `decode_png_u8`.
/// @throws invalid_image for a corrupt or truncated file. Complexity: O(pixels).
[[nodiscard]] inline image_u16 decode_png_u16(std::span<const std::uint8_t> bytes,
                                              png_channels want = png_channels::keep,
                                              const std::string& name = "<memory>") {
  detail::png_decoded d = detail::png_decode(bytes, name);
  if (d.u16.empty()) {
    d.u16 = image_u16(d.u8.width(), d.u8.height(), d.u8.channels());
    const std::size_t n = static_cast<std::size_t>(d.u8.width()) *
                          static_cast<std::size_t>(d.u8.height()) *
                          static_cast<std::size_t>(d.u8.channels());
    std::copy(d.u8.data(), d.u8.data() + n, d.u16.data());
  }
  return detail::convert_channels(std::move(d.u16), want);
}

/// Encodes an 8-bit image as PNG: 1 channel grey, 2 grey+alpha, 3 RGB, 4 RGBA (any stride).
/// `compression` is zlib's level 0..9.
/// @throws invalid_image for an empty image or a bad compression level.
[[nodiscard]] inline std::vector<std::uint8_t> encode_png(view_u8 img, int compression = 6) {
  return detail::png_encode(img, compression);
}

/// Encodes a 16-bit image as PNG (1 channel grey, 2 grey+alpha, 3 RGB, 4 RGBA).
/// @throws invalid_image for an empty image or a bad compression level.
[[nodiscard]] inline std::vector<std::uint8_t> encode_png(view_u16 img, int compression = 6) {
  return detail::png_encode(img, compression);
}

/// Reads an 8-bit PNG file (see `decode_png_u8`).
/// @throws invalid_image naming the file: cannot open, not a PNG, corrupt, 16-bit.
[[nodiscard]] inline image_u8 read_png_u8(const std::string& path,
                                          png_channels want = png_channels::keep) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path);
  return decode_png_u8(bytes, want, path);
}

/// Reads a PNG file into 16-bit samples (see `decode_png_u16`).
/// @throws invalid_image naming the file: cannot open, not a PNG, corrupt.
[[nodiscard]] inline image_u16 read_png_u16(const std::string& path,
                                            png_channels want = png_channels::keep) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path);
  return decode_png_u16(bytes, want, path);
}

/// Writes an 8-bit image (1–4 channels) as a PNG file.
/// @throws invalid_image naming the file if it cannot be written, or for an empty image.
inline void write_png(const std::string& path, view_u8 img, int compression = 6) {
  detail::write_file_bytes(path, encode_png(img, compression));
}

/// Writes a 16-bit image (1–4 channels) as a PNG file, e.g. a height image.
/// @throws invalid_image naming the file if it cannot be written, or for an empty image.
inline void write_png(const std::string& path, view_u16 img, int compression = 6) {
  detail::write_file_bytes(path, encode_png(img, compression));
}

/// Reads a frame: an RGB PNG (grey is replicated, alpha dropped) and a height PNG (16-bit grey;
/// an 8-bit grey file is widened value for value).
/// @throws invalid_image naming the file, a colour height image, or a size mismatch.
[[nodiscard]] inline frame read_frame(const std::string& rgb_path, const std::string& height_path) {
  frame f{read_png_u8(rgb_path, png_channels::rgb), read_png_u16(height_path)};
  if (f.height.channels() != 1)
    detail::png_fail(height_path, "a height image must be grey, not colour");
  validate_frame(f.view());
  return f;
}

/// Writes a frame as an RGB PNG and a 16-bit grey height PNG.
/// @throws invalid_image for an invalid frame or a file that cannot be written.
inline void write_frame(const frame_view& f, const std::string& rgb_path,
                        const std::string& height_path) {
  validate_frame(f);
  write_png(rgb_path, f.rgb);
  write_png(height_path, f.height);
}

}  // namespace kpo
