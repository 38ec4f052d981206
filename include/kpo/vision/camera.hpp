/// @file
/// The top-down camera model (docs/vision-data.md#camera-file): pixel ↔ table mapping (orthographic
/// by default, an optional pixel→table homography) and the height image's unit.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>

#include "kpo/core/error.hpp"

namespace kpo {

/// The physical range a camera's scales must lie in (docs/limits.md): `meters_per_pixel` from
/// 1 µm to 1 m per pixel (a microscope to a camera looking at a field from far away), and
/// `height_scale` from 1 nm to 1 m per unit of the height image. Values outside (5e-324, 1e308)
/// come from broken files and would only fail later with misleading K-data messages.
inline constexpr double camera_min_meters_per_pixel = 1e-6;
inline constexpr double camera_max_meters_per_pixel = 1.0;
inline constexpr double camera_min_height_scale = 1e-9;
inline constexpr double camera_max_height_scale = 1.0;
/// The largest |coordinate| of the camera's origin on the table, in metres (1000 km).
inline constexpr double camera_max_origin = 1e6;

/// The camera model (docs/vision-data.md#camera-file). Table frame: x, y on the table, z up towards
/// the camera, in metres. Pixel (u, v): u to the right, v down; integer (u, v) is the centre of
/// pixel (u, v).
///
/// - Orthographic form (default): `x = origin_x + s·u`, `y = origin_y − s·v` with
///   s = `meters_per_pixel()`.
/// - With a homography H set (3×3, pixel→table in homogeneous coordinates:
///   (x, y, 1) ~ H·(u, v, 1)), `to_table`/`to_pixel` use H and its inverse; `meters_per_pixel()`
///   stays the nominal scale, and `scale_at()` gives the local one.
/// - Height image: a sample value `v` means a height of `v · height_scale()` metres above the
///   table; 0 means the table itself or no data (docs/vision-data.md#camera-file).
///
/// A regular value type; every constructor validates, so a `camera` is always usable.
class camera {
 public:
  /// 1 mm per pixel, origin (0, 0), 0.1 mm per height unit, no homography.
  camera() = default;

  /// The orthographic camera `x = origin_x + s·u`, `y = origin_y − s·v`, heights in units of
  /// `height_scale` metres.
  /// @throws invalid_image if s or height_scale is not a positive finite number in its range
  /// (`camera_min_meters_per_pixel` …), or the origin is not finite or beyond
  /// `camera_max_origin`.
  template <class = void>
  camera(double meters_per_pixel, const Eigen::Vector2d& origin, double height_scale)
      : s_(meters_per_pixel), origin_(origin), height_scale_(height_scale) {
    validate();
  }

  /// Like the orthographic constructor, then `set_homography(pixel_to_table)`.
  /// @throws invalid_image as both do.
  template <class = void>
  camera(double meters_per_pixel, const Eigen::Vector2d& origin, double height_scale,
         const Eigen::Matrix3d& pixel_to_table)
      : camera(meters_per_pixel, origin, height_scale) {
    set_homography(pixel_to_table);
  }

  /// A camera defined by a pixel→table homography. The nominal `meters_per_pixel()` and
  /// `origin()` are taken from H at pixel (0, 0), so lengths measured in pixels still convert.
  /// @throws invalid_image if H is not finite or not invertible, or height_scale is bad.
  template <class = void>
  [[nodiscard]] static camera from_homography(const Eigen::Matrix3d& pixel_to_table,
                                              double height_scale) {
    camera c;
    c.height_scale_ = height_scale;
    c.set_homography(pixel_to_table);
    c.origin_ = c.to_table(Eigen::Vector2d::Zero());
    c.s_ = c.scale_at(Eigen::Vector2d::Zero());
    c.validate();
    return c;
  }

  /// Uses `pixel_to_table` for every pixel ↔ table mapping from now on.
  /// @throws invalid_image if H has a non-finite entry or is (numerically) singular.
  template <class = void>
  void set_homography(const Eigen::Matrix3d& pixel_to_table) {
    if (!pixel_to_table.allFinite())
      detail::raise<invalid_image>("camera: the homography has a non-finite entry");
    const double det = pixel_to_table.determinant();
    const double norm = pixel_to_table.cwiseAbs().maxCoeff();
    if (!(std::abs(det) > 1e-12 * norm * norm * norm))
      detail::raise<invalid_image>("camera: the homography is singular (determinant " +
                                   number(det) + ")");
    h_ = pixel_to_table;
    h_inv_ = pixel_to_table.inverse();
  }
  /// Back to the orthographic form.
  template <class = void>
  void clear_homography() noexcept {
    h_.reset();
    h_inv_ = Eigen::Matrix3d::Identity();
  }

  /// The nominal scale s in metres per pixel (exact for the orthographic form).
  [[nodiscard]] double meters_per_pixel() const noexcept { return s_; }
  /// The table position of pixel (0, 0) in the orthographic form.
  [[nodiscard]] const Eigen::Vector2d& origin() const noexcept { return origin_; }
  /// Metres per unit of the height image.
  [[nodiscard]] double height_scale() const noexcept { return height_scale_; }
  /// The pixel→table homography, if one is set.
  [[nodiscard]] const std::optional<Eigen::Matrix3d>& homography() const noexcept { return h_; }

  /// Table position (metres) of pixel position (u, v) (sub-pixel allowed).
  /// @throws invalid_image if a homography maps the pixel to infinity.
  template <class = void>
  [[nodiscard]] Eigen::Vector2d to_table(const Eigen::Vector2d& pixel) const {
    if (!h_) return {origin_.x() + s_ * pixel.x(), origin_.y() - s_ * pixel.y()};
    return dehomogenise(*h_ * lift(pixel), "pixel", pixel);
  }

  /// Pixel position (u, v) of table position (x, y); the inverse of `to_table`.
  /// @throws invalid_image if a homography maps the table point to infinity.
  template <class = void>
  [[nodiscard]] Eigen::Vector2d to_pixel(const Eigen::Vector2d& table) const {
    if (!h_) return {(table.x() - origin_.x()) / s_, (origin_.y() - table.y()) / s_};
    return dehomogenise(h_inv_ * lift(table), "table point", table);
  }

  /// Local scale at a pixel in metres per pixel: √|det J| of the pixel→table Jacobian J
  /// (= `meters_per_pixel()` for the orthographic form).
  template <class = void>
  [[nodiscard]] double scale_at(const Eigen::Vector2d& pixel) const {
    if (!h_) return s_;
    const Eigen::Vector3d q = *h_ * lift(pixel);
    const Eigen::Matrix3d& h = *h_;
    // d(x/w)/du = (h00 w − x h20)/w², etc.
    Eigen::Matrix2d j;
    const double w2 = q.z() * q.z();
    j << (h(0, 0) * q.z() - q.x() * h(2, 0)) / w2, (h(0, 1) * q.z() - q.x() * h(2, 1)) / w2,
        (h(1, 0) * q.z() - q.y() * h(2, 0)) / w2, (h(1, 1) * q.z() - q.y() * h(2, 1)) / w2;
    return std::sqrt(std::abs(j.determinant()));
  }

  /// Height in metres of a height-image sample value (0 → 0: table or no data).
  template <class = void>
  [[nodiscard]] double height_of(std::uint16_t value) const noexcept {
    return static_cast<double>(value) * height_scale_;
  }

  /// The height-image value of a height in metres: rounded to the nearest unit and clamped to
  /// 0..65535 (NaN and negative heights give 0).
  template <class = void>
  [[nodiscard]] std::uint16_t height_value(double metres) const noexcept {
    const double v = metres / height_scale_;
    if (!(v > 0.0)) return 0;
    if (v >= 65535.0) return 65535;
    return static_cast<std::uint16_t>(v + 0.5);
  }

  friend bool operator==(const camera& a, const camera& b) {
    return a.s_ == b.s_ && a.origin_ == b.origin_ && a.height_scale_ == b.height_scale_ &&
           a.h_ == b.h_;
  }

 private:
  static std::string number(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  }

  template <class = void>
  void validate() const {
    if (!(std::isfinite(s_) && s_ > 0.0))
      detail::raise<invalid_image>(
          "camera: meters_per_pixel must be a positive finite number, "
          "got " +
          number(s_));
    if (!(s_ >= camera_min_meters_per_pixel && s_ <= camera_max_meters_per_pixel))
      detail::raise<invalid_image>("camera: meters_per_pixel " + number(s_) +
                                   " is outside the physical range " +
                                   number(camera_min_meters_per_pixel) + " .. " +
                                   number(camera_max_meters_per_pixel) + " m per pixel");
    if (!origin_.allFinite())
      detail::raise<invalid_image>("camera: origin must be finite, got (" + number(origin_.x()) +
                                   ", " + number(origin_.y()) + ")");
    if (!(origin_.cwiseAbs().maxCoeff() <= camera_max_origin))
      detail::raise<invalid_image>("camera: origin (" + number(origin_.x()) + ", " +
                                   number(origin_.y()) + ") is farther than " +
                                   number(camera_max_origin) + " m from the table's origin");
    if (!(std::isfinite(height_scale_) && height_scale_ > 0.0))
      detail::raise<invalid_image>("camera: height_scale must be a positive finite number, got " +
                                   number(height_scale_));
    if (!(height_scale_ >= camera_min_height_scale && height_scale_ <= camera_max_height_scale))
      detail::raise<invalid_image>("camera: height_scale " + number(height_scale_) +
                                   " is outside the physical range " +
                                   number(camera_min_height_scale) + " .. " +
                                   number(camera_max_height_scale) + " m per unit");
  }

  static Eigen::Vector2d dehomogenise(const Eigen::Vector3d& q, const char* what,
                                      const Eigen::Vector2d& in) {
    if (!(std::abs(q.z()) > 1e-300) || !q.allFinite())
      detail::raise<invalid_image>(std::string("camera: the homography maps the ") + what + " (" +
                                   number(in.x()) + ", " + number(in.y()) + ") to infinity");
    return {q.x() / q.z(), q.y() / q.z()};
  }
  static Eigen::Vector3d lift(const Eigen::Vector2d& p) noexcept { return {p.x(), p.y(), 1.0}; }

  double s_ = 0.001;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double height_scale_ = 0.0001;
  std::optional<Eigen::Matrix3d> h_;
  Eigen::Matrix3d h_inv_ = Eigen::Matrix3d::Identity();
};

}  // namespace kpo
