/// @file
/// The table texture both simulated cameras draw (`rope_renderer`, `rgbd_renderer`): two
/// octaves of value noise — lattice values from a hash of the seed and the lattice point,
/// smoothstep interpolation between them.
#pragma once

#include <cmath>
#include <cstdint>

#include "kpo/core/random.hpp"

namespace kpo::detail {

/// Two-octave value noise in [0, 1] at (x, y), with features of size `scale` (same unit as x,
/// y) and half of it. `seed` is the texture's seed as configured; the same seed and point give
/// the same value bit for bit, so a renderer's table texture is fixed by its seed.
class value_noise {
 public:
  explicit constexpr value_noise(std::uint64_t seed) noexcept : seed_(splitmix64(seed)) {}

  [[nodiscard]] double operator()(double x, double y, double scale) const noexcept {
    return (octave(x, y, scale, 1) + 0.5 * octave(x, y, 0.5 * scale, 2)) / 1.5;
  }

  /// The brightness factor of a texture of relative strength `strength` (0..1) at (x, y):
  /// 1 + strength · (2 · noise − 1).
  [[nodiscard]] double brightness(double x, double y, double scale,
                                  double strength) const noexcept {
    return 1 + strength * (2 * (*this)(x, y, scale) - 1);
  }

 private:
  [[nodiscard]] double lattice(std::int64_t ix, std::int64_t iy, std::uint64_t oct) const noexcept {
    std::uint64_t h = seed_ ^ (static_cast<std::uint64_t>(ix) * 0x9e3779b97f4a7c15ull);
    h = splitmix64(h ^ (static_cast<std::uint64_t>(iy) * 0xc2b2ae3d27d4eb4full));
    return unit_double(splitmix64(h + oct));
  }

  [[nodiscard]] double octave(double x, double y, double scale, std::uint64_t oct) const noexcept {
    const double fx = x / scale, fy = y / scale;
    const double x0 = std::floor(fx), y0 = std::floor(fy);
    double tx = fx - x0, ty = fy - y0;
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    const auto ix = static_cast<std::int64_t>(x0), iy = static_cast<std::int64_t>(y0);
    const double a = lattice(ix, iy, oct), b = lattice(ix + 1, iy, oct),
                 c = lattice(ix, iy + 1, oct), d = lattice(ix + 1, iy + 1, oct);
    return (1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * c + tx * d);
  }

  std::uint64_t seed_;
};

}  // namespace kpo::detail
