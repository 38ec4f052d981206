/// @file
/// Stage 2 of the vision pipeline (docs/vision.md, thesis §5.2.2): Hilditch thinning of a binary
/// mask to a one-pixel wide, 8-connected skeleton — a fast border-list version and a plain
/// reference.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

namespace detail {

// Hilditch's neighbourhood, numbered as in Hilditch (1969) and Tamura's formulation of it:
//   x4 x3 x2
//   x5 x0 x1        (y grows downwards: x3 is the row above)
//   x6 x7 x8
// Bit i-1 of a neighbourhood code holds x_i.

/// 8-connectivity number of x0 (Yokoi/Tamura): Σ_{k=1,3,5,7} (x̄_k − x̄_k x̄_{k+1} x̄_{k+2}) on
/// the complements x̄ = 1 − x, indices mod 8. It counts the 8-connected foreground components
/// of the neighbourhood that touch x0: 1 means x0 is a simple (deletable) point.
[[nodiscard]] constexpr int hilditch_nc8(unsigned fg) noexcept {
  int n = 0;
  for (int k = 1; k <= 7; k += 2) {
    const int a = ((fg >> ((k - 1) & 7)) & 1u) ? 0 : 1;
    const int b = ((fg >> (k & 7)) & 1u) ? 0 : 1;
    const int c = ((fg >> ((k + 1) & 7)) & 1u) ? 0 : 1;
    n += a - a * b * c;
  }
  return n;
}

/// Hilditch's deletion test for a foreground x0 whose neighbours are `fg` (x_i ≠ 0, bit i−1)
/// and of which `marked` (bit i−1: x_i = −1, deleted earlier in the same pass) are marked.
/// The six conditions of Hilditch's sequential algorithm:
///  1. x0 = 1 (checked by the caller);
///  2. x0 is a border point: some 4-neighbour x1, x3, x5, x7 is 0 (marked pixels count as 1);
///  3. x0 is not an end point: Σ|x_i| ≥ 2;
///  4. x0 is not isolated: at least one x_i = 1 (unmarked);
///  5. deleting x0 keeps connectivity: Nc8 = 1 (marked pixels count as 1);
///  6. lines two pixels wide are not erased: for every marked x_i, Nc8 with x_i := 0 is 1.
[[nodiscard]] constexpr bool hilditch_deletable(unsigned fg, unsigned marked) noexcept {
  fg &= 0xFFu;
  marked &= fg;
  if ((~fg & 0x55u) == 0) return false;     // 2
  if (std::popcount(fg) < 2) return false;  // 3
  if ((fg & ~marked) == 0) return false;    // 4
  if (hilditch_nc8(fg) != 1) return false;  // 5
  for (unsigned i = 0; i < 8; ++i)          // 6
    if (((marked >> i) & 1u) && hilditch_nc8(fg & ~(1u << i)) != 1) return false;
  return true;
}

/// The deletion test tabulated for the raster-order pass: index = fg (8 bits) | m << 8, where the
/// 4 bits of m mark x2, x3, x4, x5 — the only neighbours a left-to-right, top-to-bottom pass can
/// have marked before it reaches x0.
[[nodiscard]] constexpr std::array<std::uint8_t, 4096> make_hilditch_lut() noexcept {
  std::array<std::uint8_t, 4096> lut{};
  for (unsigned code = 0; code < 4096; ++code) {
    const unsigned fg = code & 0xFFu;
    const unsigned marked = ((code >> 8) & 0xFu) << 1;  // x2..x5 are bits 1..4
    lut[code] = hilditch_deletable(fg, marked) ? 1 : 0;
  }
  return lut;
}

inline constexpr std::array<std::uint8_t, 4096> hilditch_lut = make_hilditch_lut();

/// The 8 bytes at p as one word (unaligned load).
template <class = void>
[[nodiscard]] inline std::uint64_t load_word(const std::uint8_t* p) noexcept {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// dst[x] = (src[x] ≠ 0 ? value : 0) for x < n, eight bytes at a time (value is 1 or 255).
template <class = void>
inline void copy_nonzero(const std::uint8_t* src, std::uint8_t* dst, int n,
                         std::uint8_t value) noexcept {
  constexpr std::uint64_t low7 = 0x7F7F7F7F7F7F7F7FULL;
  int x = 0;
  for (; x + 8 <= n; x += 8) {
    const std::uint64_t v = load_word(src + x);
    // High bit of each byte: set iff the byte is nonzero; then 0x01 per nonzero byte.
    const std::uint64_t ones = ((((v & low7) + low7) | v) & ~low7) >> 7;
    const std::uint64_t out = ones * value;  // no carries: each byte is 0 or 1 before
    std::memcpy(dst + x, &out, sizeof out);
  }
  for (; x < n; ++x) dst[x] = src[x] != 0 ? value : 0;
}

template <class = void>
inline void check_same_shape(const view_u8& mask, const image_view<std::uint8_t>& out,
                             const char* what) {
  if (mask.channels() != 1)
    detail::raise<invalid_image>(std::string(what) + ": mask has " +
                                 std::to_string(mask.channels()) + " channels (expected 1)");
  if (out.width() != mask.width() || out.height() != mask.height() || out.channels() != 1)
    detail::raise<invalid_image>(
        std::string(what) + ": output is " + std::to_string(out.width()) + "x" +
        std::to_string(out.height()) + "x" + std::to_string(out.channels()) + ", mask is " +
        std::to_string(mask.width()) + "x" + std::to_string(mask.height()) + "x1");
}

}  // namespace detail

/// Scratch buffers of `hilditch_thin`; keep one per thread and reuse it across frames so that
/// thinning allocates nothing after the first frame of a given size.
struct hilditch_workspace {
  std::vector<std::uint8_t> buf;  ///< padded image: 0 background, 1 foreground, 2 marked, 5 queued
  std::vector<std::int32_t> border;                  ///< this pass's candidates, in raster order
  std::vector<std::int32_t> next;                    ///< next pass's candidates
  std::vector<std::int32_t> deleted;                 ///< pixels marked in this pass
  std::array<std::vector<std::int32_t>, 5> streams;  ///< sorted sources of the next border
  int passes = 0;  ///< passes the last call made (the last deletes nothing)
};

/// Thins `mask` (nonzero = foreground) with Hilditch's sequential algorithm (C. J. Hilditch,
/// "Linear skeletons from square cupboards", Machine Intelligence 4, 1969, in the six-condition
/// form of H. Tamura's textbook; conditions in `detail::hilditch_deletable`) and writes the
/// skeleton into `skeleton` as 255 (skeleton) / 0. Each pass visits the border pixels in raster
/// order and marks the deletable ones (a marked pixel still counts as foreground for the rest of
/// the pass); marked pixels are removed at the end of the pass; passes repeat until one deletes
/// nothing. The result is 8-connected, one pixel wide, keeps every 8-component and every hole
/// (4-connected background component) and keeps end points.
///
/// Speed: instead of rescanning the image, each pass visits only the current border pixels (the
/// foreground pixels with a background 4-neighbour: no other pixel passes condition 2), kept
/// in raster order in a list that the deletions update by merging (no sorting); the test is a
/// 4096-entry table; the copies in and out go eight bytes at a time. Output
/// is identical to `hilditch_thin_reference`. `skeleton` may alias `mask`.
/// Complexity: O(W·H + Σ_passes |border|).
/// @throws invalid_image if `mask` is not single-channel or `skeleton` has another shape.
template <class = void>
inline void hilditch_thin(const view_u8& mask, const image_view<std::uint8_t>& skeleton,
                          hilditch_workspace& ws) {
  detail::check_same_shape(mask, skeleton, "hilditch_thin");
  const int w = mask.width();
  const int h = mask.height();
  ws.passes = 0;
  if (w == 0 || h == 0) return;
  const std::ptrdiff_t W = w + 2;  // padded stride
  const std::size_t total = static_cast<std::size_t>(W) * static_cast<std::size_t>(h + 2);
  ws.buf.assign(total, 0);
  for (int y = 0; y < h; ++y)
    detail::copy_nonzero(mask.row(y), ws.buf.data() + (y + 1) * W + 1, w, 1);
  std::uint8_t* const b = ws.buf.data();
  // Initial candidates: every border pixel, in raster order (whole zero words skipped).
  ws.border.clear();
  for (int y = 1; y <= h; ++y) {
    const std::uint8_t* p = b + y * W;
    int x = 1;
    while (x <= w) {
      if (x + 8 <= w + 1 && detail::load_word(p + x) == 0) {
        x += 8;
        continue;
      }
      if (p[x] != 0 && (p[x - 1] == 0 || p[x + 1] == 0 || p[x - W] == 0 || p[x + W] == 0))
        ws.border.push_back(static_cast<std::int32_t>(y * W + x));
      ++x;
    }
  }
  const auto& lut = detail::hilditch_lut;
  // Raw pointers below: stores through std::uint8_t* may alias anything, so the compiler would
  // otherwise reload every vector's data pointer after each pixel write.
  constexpr std::uint8_t queued = 4;  // flag in `b` while the next border list is built
  while (!ws.border.empty()) {
    ++ws.passes;
    ws.deleted.resize(ws.border.size());
    std::int32_t* const del = ws.deleted.data();
    std::size_t n_del = 0;
    for (const std::int32_t idx : ws.border) {
      const std::uint8_t* p = b + idx;
      const std::uint8_t* up = p - W;
      const std::uint8_t* dn = p + W;
      const unsigned fg = (p[1] != 0 ? 1u : 0u) | (up[1] != 0 ? 2u : 0u) | (up[0] != 0 ? 4u : 0u) |
                          (up[-1] != 0 ? 8u : 0u) | (p[-1] != 0 ? 16u : 0u) |
                          (dn[-1] != 0 ? 32u : 0u) | (dn[0] != 0 ? 64u : 0u) |
                          (dn[1] != 0 ? 128u : 0u);
      const unsigned mk = (up[1] == 2 ? 1u : 0u) | (up[0] == 2 ? 2u : 0u) |
                          (up[-1] == 2 ? 4u : 0u) | (p[-1] == 2 ? 8u : 0u);
      if (lut[fg | (mk << 8)] != 0) {
        b[idx] = 2;
        del[n_del++] = idx;
      }
    }
    ws.deleted.resize(n_del);
    if (n_del == 0) break;
    // Next pass's border: this pass's border pixels that survived (their background
    // 4-neighbours stay background) plus the foreground 4-neighbours of the deleted pixels.
    // Each source is in raster order (the deleted pixels are), so merging keeps the order
    // without sorting; a flag in `b` keeps each pixel once.
    {
      auto& keep = ws.streams[0];
      keep.resize(ws.border.size());
      std::int32_t* const out = keep.data();
      std::size_t n = 0;
      for (const std::int32_t idx : ws.border)
        if (b[idx] == 1) {
          b[idx] = 1 | queued;
          out[n++] = idx;
        }
      keep.resize(n);
    }
    for (const std::int32_t idx : ws.deleted) b[idx] = 0;
    const std::ptrdiff_t offsets[4] = {-W, -1, 1, W};
    for (int k = 0; k < 4; ++k) {
      auto& stream = ws.streams[static_cast<std::size_t>(k) + 1];
      stream.resize(n_del);
      std::int32_t* const out = stream.data();
      std::size_t n = 0;
      const std::ptrdiff_t off = offsets[k];
      for (const std::int32_t idx : ws.deleted) {
        const std::ptrdiff_t q = idx + off;
        if (b[q] == 1) {
          b[q] = 1 | queued;
          out[n++] = static_cast<std::int32_t>(q);
        }
      }
      stream.resize(n);
    }
    auto merge_into = [](const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& c,
                         std::vector<std::int32_t>& out) {
      out.resize(a.size() + c.size());
      std::merge(a.begin(), a.end(), c.begin(), c.end(), out.begin());
    };
    merge_into(ws.streams[0], ws.streams[1], ws.next);    // survivors + above
    merge_into(ws.streams[2], ws.streams[3], ws.border);  // left + right
    merge_into(ws.next, ws.border, ws.streams[0]);
    merge_into(ws.streams[0], ws.streams[4], ws.next);  // + below
    for (const std::int32_t idx : ws.next) b[idx] = 1;
    ws.border.swap(ws.next);
  }
  for (int y = 0; y < h; ++y) detail::copy_nonzero(b + (y + 1) * W + 1, skeleton.row(y), w, 255);
}

/// Convenience overload: thins `mask` into a new image (255 skeleton / 0).
/// @throws invalid_image if `mask` is not single-channel.
template <class = void>
[[nodiscard]] inline image_u8 hilditch_thin(const view_u8& mask) {
  image_u8 out(mask.width(), mask.height());
  hilditch_workspace ws;
  hilditch_thin(mask, out.view(), ws);
  return out;
}

/// The same algorithm written plainly, as the test oracle of `hilditch_thin`: every pass scans
/// the whole image, pixels hold 1 / 0 / −1 (−1 = deleted in this pass), and the six conditions
/// are evaluated literally, condition 6 over all eight neighbours. O(W·H) per pass.
/// @throws invalid_image if `mask` is not single-channel.
template <class = void>
[[nodiscard]] inline image_u8 hilditch_thin_reference(const view_u8& mask) {
  if (mask.channels() != 1)
    detail::raise<invalid_image>("hilditch_thin_reference: mask has " +
                                 std::to_string(mask.channels()) + " channels (expected 1)");
  const int w = mask.width();
  const int h = mask.height();
  // v(x, y) with a background frame of one pixel around the image.
  std::vector<int> v(static_cast<std::size_t>(w + 2) * static_cast<std::size_t>(h + 2), 0);
  auto at = [&](int x, int y) -> int& {
    return v[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(w + 2) +
             static_cast<std::size_t>(x + 1)];
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) at(x, y) = mask(x, y) != 0 ? 1 : 0;
  // x1..x8 offsets (E, NE, N, NW, W, SW, S, SE), y down.
  constexpr int dx[9] = {0, 1, 1, 0, -1, -1, -1, 0, 1};
  constexpr int dy[9] = {0, 0, -1, -1, -1, 0, 1, 1, 1};
  // Nc8 on values d[1..8] (nonzero = foreground), d[9] = d[1].
  auto nc8 = [](const int(&d)[10]) {
    int s = 0;
    for (int k = 1; k <= 7; k += 2) {
      const int a = 1 - (d[k] != 0 ? 1 : 0);
      const int bb = 1 - (d[k + 1] != 0 ? 1 : 0);
      const int c = 1 - (d[k + 2] != 0 ? 1 : 0);
      s += a - a * bb * c;
    }
    return s;
  };
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (at(x, y) != 1) continue;  // condition 1
        int xv[10];
        for (int i = 1; i <= 8; ++i) xv[i] = at(x + dx[i], y + dy[i]);
        xv[9] = xv[1];
        // condition 2: some 4-neighbour is 0
        int border = 0;
        for (int i = 1; i <= 7; i += 2) border += 1 - (xv[i] < 0 ? -xv[i] : xv[i]);
        if (border < 1) continue;
        // condition 3: Σ|x_i| ≥ 2
        int absum = 0;
        int ones = 0;
        for (int i = 1; i <= 8; ++i) {
          absum += xv[i] < 0 ? -xv[i] : xv[i];
          ones += xv[i] == 1 ? 1 : 0;
        }
        if (absum < 2) continue;
        if (ones < 1) continue;      // condition 4
        if (nc8(xv) != 1) continue;  // condition 5
        bool ok = true;              // condition 6
        for (int i = 1; i <= 8 && ok; ++i) {
          if (xv[i] != -1) continue;
          int t[10];
          for (int j = 0; j < 10; ++j) t[j] = xv[j];
          t[i] = 0;
          t[9] = t[1];
          ok = nc8(t) == 1;
        }
        if (!ok) continue;
        at(x, y) = -1;
        changed = true;
      }
    }
    for (int& e : v)
      if (e == -1) e = 0;
  }
  image_u8 out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out(x, y) = at(x, y) != 0 ? 255 : 0;
  return out;
}

}  // namespace kpo
