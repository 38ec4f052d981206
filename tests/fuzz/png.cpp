// Fuzzes PNG decoding (`decode_png_u8`, `decode_png_u16`, behind `read_png_*`/`read_frame`:
// `kpo kdata/plan` frames). The first byte picks how the rest is read: as a whole PNG file, or
// as the fields of a header (size, bit depth, colour type, interlacing) and raw scanlines that
// the harness wraps into a well-formed file (CRCs and zlib framing right, stored deflate
// blocks), so that libpng's transforms and kpo's size checks are reached, not just its CRC
// check. The shape limits must hold before anything is allocated.
#include "kpo/io/png.hpp"

#include <array>
#include <span>
#include <vector>

#include "fuzz_support.hpp"

namespace {

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void put32(std::vector<std::uint8_t>& d, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) d.push_back(static_cast<std::uint8_t>(v >> s));
}

void chunk(std::vector<std::uint8_t>& out, const char* type,
           const std::vector<std::uint8_t>& body) {
  put32(out, static_cast<std::uint32_t>(body.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), body.begin(), body.end());
  put32(out, crc32(out.data() + start, out.size() - start));
}

// A zlib stream of stored (uncompressed) deflate blocks holding `raw`.
std::vector<std::uint8_t> zlib_stored(std::span<const std::uint8_t> raw) {
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(raw.size() - pos, 65535);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n & 0xff));
    z.push_back(static_cast<std::uint8_t>(n >> 8));
    z.push_back(static_cast<std::uint8_t>(~n & 0xff));
    z.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xff));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
             raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t x : raw) {
    a = (a + x) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, b << 16 | a);
  return z;
}

std::vector<std::uint8_t> wrap(kpo::fuzz::byte_reader& in) {
  static constexpr std::array<std::uint8_t, 5> colors = {0, 2, 3, 4, 6};
  static constexpr std::array<std::uint8_t, 5> depths = {1, 2, 4, 8, 16};
  const std::uint8_t sel = in.byte();
  std::uint32_t w = 1u + in.byte() % 64, h = 1u + in.byte() % 64;
  if ((sel & 0x80) != 0) {  // a huge or odd header over little data
    w = static_cast<std::uint32_t>(in.byte()) << 24 | static_cast<std::uint32_t>(in.byte()) << 16 |
        static_cast<std::uint32_t>(in.byte()) << 8 | in.byte();
    h = static_cast<std::uint32_t>(in.byte()) << 16 | static_cast<std::uint32_t>(in.byte()) << 8 |
        in.byte();
  }
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, w);
  put32(ihdr, h);
  ihdr.push_back(depths[sel % depths.size()]);
  ihdr.push_back(colors[(sel >> 3) % colors.size()]);
  ihdr.insert(ihdr.end(), {0, 0, static_cast<std::uint8_t>((sel >> 6) & 1)});
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  chunk(out, "IHDR", ihdr);
  if (ihdr[9] == 3) {  // a palette of 1..256 entries
    const int entries = 1 + in.byte();
    std::vector<std::uint8_t> plte;
    for (int i = 0; i < 3 * entries; ++i) plte.push_back(in.byte());
    chunk(out, "PLTE", plte);
  }
  chunk(out, "IDAT", zlib_stored(std::span<const std::uint8_t>(in.rest(), in.left())));
  chunk(out, "IEND", {});
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kpo::fuzz::byte_reader in(data, size);
  const bool whole_file = (in.byte() & 1) != 0;
  const std::vector<std::uint8_t> file =
      whole_file ? std::vector<std::uint8_t>(in.rest(), in.rest() + in.left()) : wrap(in);
  const std::span<const std::uint8_t> bytes(file);
  const auto check = [](const auto& img) {
    KPO_FUZZ_CHECK(static_cast<std::int64_t>(img.width()) * img.height() <= kpo::max_image_pixels,
                   "pixel limit");
  };
  for (const kpo::png_channels c :
       {kpo::png_channels::keep, kpo::png_channels::gray, kpo::png_channels::rgb}) {
    kpo::fuzz::expect_kpo_errors([&] { check(kpo::decode_png_u8(bytes, c, "fuzz.png")); });
    kpo::fuzz::expect_kpo_errors([&] { check(kpo::decode_png_u16(bytes, c, "fuzz.png")); });
  }
  // A decoded image encodes and decodes to itself.
  const auto img = kpo::fuzz::accepted(
      [&] { return kpo::decode_png_u16(bytes, kpo::png_channels::keep, "fuzz.png"); });
  if (img)
    KPO_FUZZ_CHECK(kpo::decode_png_u16(kpo::encode_png(img->view(), 1)) == *img, "PNG round trip");
  return 0;
}
