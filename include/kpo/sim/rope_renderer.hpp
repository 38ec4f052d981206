/// @file
/// A top-down renderer of a 3-D rope centreline under the camera model
/// (docs/vision-data.md#camera-file): an RGB image (Lambert-shaded tube on a textured table) and a
/// 16-bit height image, with sensor noise and missing-depth holes, plus the exact rope and hole
/// masks.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/sim/detail/value_noise.hpp"
#include "kpo/sim/rope_centreline.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// Parameters of `rope_renderer`.
struct render_config {
  int width = 640;                                 ///< image width in pixels
  int height = 480;                                ///< image height in pixels
  std::array<double, 3> rope_rgb{205, 70, 45};     ///< rope albedo, 0..255 per channel
  std::array<double, 3> table_rgb{120, 130, 140};  ///< table albedo, 0..255 per channel
  double table_texture = 0.10;           ///< relative brightness variation of the table, 0..1
  double table_texture_scale_px = 24.0;  ///< feature size of the table texture (pixels)
  std::uint64_t texture_seed = 1;        ///< seed of the table texture (fixed per renderer)
  /// Direction towards the light in the table frame (z up); normalised by the renderer.
  Eigen::Vector3d light{0.35, -0.25, 1.0};
  double ambient = 0.4;             ///< ambient share of the lighting, 0..1 (the rest is Lambert)
  double rgb_noise = 2.0;           ///< σ of Gaussian noise on each RGB sample (8-bit levels)
  double height_noise = 0.0;        ///< σ of Gaussian noise on the height (metres)
  int holes = 0;                    ///< number of missing-depth blobs (height set to 0)
  double hole_radius_min_px = 2.0;  ///< smallest semi-axis of a blob (pixels)
  double hole_radius_max_px = 8.0;  ///< largest semi-axis of a blob (pixels)
  double holes_on_rope = 0.5;       ///< probability that a blob is centred on the rope
};

/// A rendered frame with its exact masks.
struct rendered_frame {
  kpo::frame image;    ///< RGB + height (height value = height / camera height_scale)
  image_u8 rope_mask;  ///< 255 where the rope's tube projects (pixel centre within the tube)
  image_u8 hole_mask;  ///< 255 where a missing-depth blob set the height to 0
};

/// Scratch buffers of `rope_renderer::render` (a z-buffer and a shading buffer). Reusing one
/// across frames avoids reallocating them, which matters where page faults are expensive.
struct render_workspace {
  std::vector<float> top;    ///< height of the rope's top per pixel (−1: table)
  std::vector<float> shade;  ///< Lambert factor per rope pixel
};

/// Checks a render configuration.
/// @throws invalid_input naming the field ("render_config.width: …").
template <class = void>
inline void validate(const render_config& c) {
  const auto bad = [](const char* f, const std::string& why) {
    detail::raise<invalid_input>(std::string("render_config.") + f + ": " + why);
  };
  if (c.width < 1 || c.height < 1 || c.width > 16384 || c.height > 16384)
    bad("width", "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                     " is not in 1..16384");
  for (double v : c.rope_rgb)
    if (!(v >= 0 && v <= 255)) bad("rope_rgb", "channels must be in 0..255");
  for (double v : c.table_rgb)
    if (!(v >= 0 && v <= 255)) bad("table_rgb", "channels must be in 0..255");
  if (!(c.table_texture >= 0 && c.table_texture <= 1)) bad("table_texture", "must be in 0..1");
  if (!(c.table_texture_scale_px >= 1 && c.table_texture_scale_px < 1e5))
    bad("table_texture_scale_px", "must be at least 1");
  if (!c.light.allFinite() || !(c.light.norm() > 0)) bad("light", "must be a non-zero vector");
  if (!(c.ambient >= 0 && c.ambient <= 1)) bad("ambient", "must be in 0..1");
  if (!(c.rgb_noise >= 0 && c.rgb_noise < 256)) bad("rgb_noise", "must be in [0, 256)");
  if (!(c.height_noise >= 0 && c.height_noise < 1)) bad("height_noise", "must be in [0, 1) m");
  if (c.holes < 0 || c.holes > 100000) bad("holes", "must be in 0..100000");
  if (!(c.hole_radius_min_px > 0 && c.hole_radius_max_px >= c.hole_radius_min_px &&
        c.hole_radius_max_px < 1e4))
    bad("hole_radius_min_px", "need 0 < hole_radius_min_px <= hole_radius_max_px");
  if (!(c.holes_on_rope >= 0 && c.holes_on_rope <= 1)) bad("holes_on_rope", "must be in 0..1");
}

/// Renders rope centrelines top-down (orthographic, or through the camera's homography).
///
/// Geometry: the rope is the tube of radius r around the centreline polyline (each chord a
/// capsule, i.e. the union of balls along it). A pixel belongs to the rope iff its centre's
/// table position is within r of the projected polyline; its height is the tube's top there,
/// z(t) + √(r² − d²) at the nearest chord point, the highest of all chords (the upper strand
/// wins at a crossing). Shading: albedo · (ambient + (1 − ambient)·max(0, n·l)) with the tube's
/// normal n; the table is flat with a two-octave value-noise texture. The height image holds
/// `camera::height_value(height + noise)` (table: 0 + noise, clamped at 0); holes are random
/// ellipses set to 0. Noise streams are xoshiro256** from the seed, so a seed reproduces an
/// image exactly.
///
/// The table texture is computed once in the constructor. `render` is const and thread-safe.
class rope_renderer {
 public:
  /// @throws invalid_input for a bad configuration (see `validate(render_config)`).
  template <class = void>
  rope_renderer(const camera& cam, const render_config& cfg) : cam_(cam), cfg_(cfg) {
    validate(cfg_);
    light_ = cfg_.light.normalized();
    table_shade_ = cfg_.ambient + (1 - cfg_.ambient) * std::max(0.0, light_.z());
    make_texture();
  }

  [[nodiscard]] const camera& camera_model() const noexcept { return cam_; }
  [[nodiscard]] const render_config& config() const noexcept { return cfg_; }

  /// Renders `rope` with noise and holes drawn from `noise_seed`.
  /// @throws invalid_input if the centreline is empty, not finite, or its radius is not
  /// positive. Complexity: O(pixels + Σ chord footprints).
  template <class = void>
  [[nodiscard]] rendered_frame render(const rope_centreline& rope, std::uint64_t noise_seed) const {
    rendered_frame out;
    render_workspace ws;
    render(rope, noise_seed, out, ws);
    return out;
  }

  /// Like `render(rope, noise_seed)`, but into `out`, reusing its images when they already have
  /// the configured size, and with scratch buffers from `ws`. The result is the same.
  /// @throws invalid_input as the other overload.
  template <class = void>
  void render(const rope_centreline& rope, std::uint64_t noise_seed, rendered_frame& out,
              render_workspace& ws) const {
    if (rope.points.empty()) detail::raise<invalid_input>("render: the centreline is empty");
    if (!(std::isfinite(rope.radius) && rope.radius > 0))
      detail::raise<invalid_input>("render: rope radius must be positive");
    for (std::size_t i = 0; i < rope.points.size(); ++i)
      if (!rope.points[i].allFinite())
        detail::raise<invalid_input>("render: centreline point " + std::to_string(i) +
                                     " is not finite");
    const std::size_t n = pixels();
    ws.top.assign(n, -1.0f);
    ws.shade.resize(n);
    if (cam_.homography())
      raster(rope, ws.top, ws.shade,
             [this](int x, int y) { return cam_.to_table(Eigen::Vector2d(x, y)); });
    else
      raster(rope, ws.top, ws.shade,
             [o = cam_.origin(), s = cam_.meters_per_pixel()](int x, int y) {
               return Eigen::Vector2d(o.x() + s * x, o.y() - s * y);
             });
    compose(ws.top, ws.shade, noise_seed, out);
    add_holes(rope, noise_seed, out);
  }

  /// The table alone (same texture, noise from `noise_seed`): a background frame for
  /// background subtraction.
  template <class = void>
  [[nodiscard]] kpo::frame render_background(std::uint64_t noise_seed) const {
    const std::size_t n = pixels();
    std::vector<float> top(n, -1.0f), shade(n, 0.0f);
    rendered_frame out;
    compose(top, shade, noise_seed, out);
    return std::move(out.image);
  }

 private:
  template <class = void>
  [[nodiscard]] std::size_t pixels() const {
    return static_cast<std::size_t>(cfg_.width) * static_cast<std::size_t>(cfg_.height);
  }

  // The table texture: two octaves of value noise (`detail::value_noise`, shared with the
  // RGB-D renderer) per pixel.
  template <class = void>
  void make_texture() {
    tex_.assign(pixels(), 1.0f);
    if (cfg_.table_texture == 0) return;
    const detail::value_noise noise(cfg_.texture_seed);
    const double s = cfg_.table_texture_scale_px;
    for (int y = 0; y < cfg_.height; ++y)
      for (int x = 0; x < cfg_.width; ++x)
        tex_[static_cast<std::size_t>(y) * static_cast<std::size_t>(cfg_.width) +
             static_cast<std::size_t>(x)] =
            static_cast<float>(noise.brightness(x, y, s, cfg_.table_texture));
  }

  template <class ToTable>
  void raster(const rope_centreline& rope, std::vector<float>& top, std::vector<float>& shade,
              ToTable&& to_table) const {
    const double r = rope.radius, r2 = r * r;
    const double amb = cfg_.ambient, dif = 1 - cfg_.ambient;
    const int w = cfg_.width, h = cfg_.height;
    const auto& pts = rope.points;
    const std::size_t chords = pts.size() == 1 ? 1 : pts.size() - 1;
    for (std::size_t i = 0; i < chords; ++i) {
      const Eigen::Vector3d& a3 = pts[i];
      const Eigen::Vector3d& b3 = pts.size() == 1 ? pts[i] : pts[i + 1];
      const Eigen::Vector2d a = a3.head<2>(), d = b3.head<2>() - a;
      const double dd = d.squaredNorm();
      const Eigen::Vector2d pa = cam_.to_pixel(a), pb = cam_.to_pixel(b3.head<2>());
      const double rp =
          r / std::min(cam_.scale_at(pa), cam_.scale_at(pb)) + 1.5;  // generous by a pixel
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min(pa.x(), pb.x()) - rp)));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max(pa.x(), pb.x()) + rp)));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min(pa.y(), pb.y()) - rp)));
      const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max(pa.y(), pb.y()) + rp)));
      for (int y = y0; y <= y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (int x = x0; x <= x1; ++x) {
          const Eigen::Vector2d q = to_table(x, y);
          const Eigen::Vector2d u = q - a;
          const double t = dd > 0 ? std::clamp(u.dot(d) / dd, 0.0, 1.0) : 0.0;
          const Eigen::Vector2d e = u - t * d;
          const double e2 = e.squaredNorm();
          if (e2 > r2) continue;
          const double up = std::sqrt(r2 - e2);
          const double z = a3.z() + t * (b3.z() - a3.z()) + up;
          const std::size_t p = row + static_cast<std::size_t>(x);
          if (z <= top[p]) continue;
          top[p] = static_cast<float>(z);
          // Shade with the normal of the chord's cylinder (the offset perpendicular to the
          // chord), so that the round joints between sloped chords do not show as bands.
          const double along = dd > 0 ? u.dot(d) / dd : 0.0;
          const Eigen::Vector2d ep = u - along * d;
          const double upp = std::sqrt(std::max(0.0, r2 - ep.squaredNorm()));
          const double ndl = (ep.x() * light_.x() + ep.y() * light_.y() + upp * light_.z()) / r;
          shade[p] = static_cast<float>(amb + dif * std::max(0.0, ndl));
        }
      }
    }
  }

  template <class = void>
  void compose(const std::vector<float>& top, const std::vector<float>& shade,
               std::uint64_t noise_seed, rendered_frame& out) const {
    const int w = cfg_.width, h = cfg_.height;
    const auto shaped = [w, h](const auto& img, int c) {
      return img.width() == w && img.height() == h && img.channels() == c;
    };
    if (!shaped(out.image.rgb, 3)) out.image.rgb = image_u8(w, h, 3);
    if (!shaped(out.image.height, 1)) out.image.height = image_u16(w, h, 1);
    if (!shaped(out.rope_mask, 1)) out.rope_mask = image_u8(w, h, 1);
    if (!shaped(out.hole_mask, 1)) out.hole_mask = image_u8(w, h, 1);
    std::fill(out.hole_mask.data(), out.hole_mask.data() + pixels(), std::uint8_t{0});
    fast_random_stream noise(splitmix64(noise_seed) ^ 0x5851f42d4c957f2dull);
    const double sr = cfg_.rgb_noise, sh = cfg_.height_noise;
    const bool noisy = sr > 0 || sh > 0;
    const float* table_n = normal_table();
    const double inv_hs = 1.0 / cam_.height_scale();
    const std::array<double, 3> table{cfg_.table_rgb[0] * table_shade_,
                                      cfg_.table_rgb[1] * table_shade_,
                                      cfg_.table_rgb[2] * table_shade_};
    std::uint8_t* rgb = out.image.rgb.data();
    std::uint16_t* hv = out.image.height.data();
    std::uint8_t* mask = out.rope_mask.data();
    const std::size_t n = pixels();
    const float rope_c[3] = {static_cast<float>(cfg_.rope_rgb[0]),
                             static_cast<float>(cfg_.rope_rgb[1]),
                             static_cast<float>(cfg_.rope_rgb[2])};
    const float table_c[3] = {static_cast<float>(table[0]), static_cast<float>(table[1]),
                              static_cast<float>(table[2])};
    const float fsr = static_cast<float>(sr), fsh = static_cast<float>(sh * inv_hs);
    const float finv = static_cast<float>(inv_hs);
    const float* tex = tex_.data();
    for (std::size_t p = 0; p < n; ++p) {
      const float t = top[p];
      const bool rope = t >= 0;
      const float f = rope ? shade[p] : tex[p];
      const float* base = rope ? rope_c : table_c;
      mask[p] = rope ? 255 : 0;
      // Four normal samples per pixel from one 64-bit word (R, G, B, height).
      float g[4] = {0, 0, 0, 0};
      if (noisy) noise.normal4(table_n, g);
      // Rounding and clamping without branches (noise makes them unpredictable): the float is
      // bounded first (maxss/minss), then converted and clamped as an integer (cmov).
      for (int k = 0; k < 3; ++k) {
        const float v = base[k] * f + fsr * g[k] + 0.5f;
        const int iv = static_cast<int>(std::min(std::max(v, -1.0f), 256.0f));
        rgb[3 * p + static_cast<std::size_t>(k)] =
            static_cast<std::uint8_t>(std::clamp(iv, 0, 255));
      }
      const float hz = (rope ? t * finv : 0.0f) + fsh * g[3] + 0.5f;
      const int ih = static_cast<int>(std::min(std::max(hz, -1.0f), 65536.0f));
      hv[p] = static_cast<std::uint16_t>(std::clamp(ih, 0, 65535));
    }
  }

  template <class = void>
  void add_holes(const rope_centreline& rope, std::uint64_t noise_seed, rendered_frame& out) const {
    if (cfg_.holes == 0) return;
    random_engine rng(splitmix64(noise_seed ^ 0x2545f4914f6cdd1dull));
    const int w = cfg_.width, h = cfg_.height;
    for (int b = 0; b < cfg_.holes; ++b) {
      Eigen::Vector2d c;
      if (rng.chance(cfg_.holes_on_rope)) {
        const int i = rng.integer(0, static_cast<int>(rope.points.size()) - 1);
        c = cam_.to_pixel(rope.points[static_cast<std::size_t>(i)].head<2>());
      } else {
        // Two draws in a fixed order (function arguments have none): v, then u.
        const double v = rng.uniform(0, h);
        c = Eigen::Vector2d(rng.uniform(0, w), v);
      }
      const double ra = rng.uniform(cfg_.hole_radius_min_px, cfg_.hole_radius_max_px);
      const double rb = rng.uniform(cfg_.hole_radius_min_px, cfg_.hole_radius_max_px);
      const double th = rng.uniform(0, 3.141592653589793);
      const double ct = std::cos(th), st = std::sin(th);
      const double rmax = std::max(ra, rb);
      const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - rmax)));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(c.x() + rmax)));
      const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - rmax)));
      const int y1 = std::min(h - 1, static_cast<int>(std::ceil(c.y() + rmax)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double dx = x - c.x(), dy = y - c.y();
          const double u = (dx * ct + dy * st) / ra, v = (-dx * st + dy * ct) / rb;
          if (u * u + v * v > 1) continue;
          out.image.height(x, y) = 0;
          out.hole_mask(x, y) = 255;
        }
    }
  }

  camera cam_;
  render_config cfg_;
  Eigen::Vector3d light_;
  double table_shade_ = 1;
  std::vector<float> tex_;
};

}  // namespace kpo
