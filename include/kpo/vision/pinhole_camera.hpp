/// @file
/// A pinhole RGB-D camera (docs/vision.md#rgbd): intrinsics with Brown–Conrady distortion as
/// OpenCV and ROS `CameraInfo` (`plumb_bob`) write them, the depth image's unit, and the
/// camera's pose in the table frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// Intrinsics of a pinhole camera in the OpenCV convention: the camera frame has x to the
/// right, y down, z along the optical axis; a point (X, Y, Z) has normalised coordinates
/// (x, y) = (X/Z, Y/Z), distorted by Brown–Conrady
///   r² = x² + y², k = 1 + k1 r² + k2 r⁴ + k3 r⁶,
///   x' = x k + 2 p1 x y + p2 (r² + 2x²),  y' = y k + p1 (r² + 2y²) + 2 p2 x y,
/// and lands at pixel (u, v) = (fx x' + cx, fy y' + cy); integer (u, v) is a pixel's centre.
/// ROS `CameraInfo`: fx = K[0], cx = K[2], fy = K[4], cy = K[5], D = [k1, k2, p1, p2, k3].
struct pinhole_intrinsics {
  int width = 640;   ///< image width in pixels
  int height = 480;  ///< image height in pixels
  double fx = 600, fy = 600;       ///< focal lengths in pixels
  double cx = 319.5, cy = 239.5;   ///< principal point in pixels
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< distortion (OpenCV order)
  friend bool operator==(const pinhole_intrinsics&, const pinhole_intrinsics&) = default;
};

/// How the depth image stores depth: the distance along the optical axis (Z of the camera
/// frame, not the length of the ray), 0 (or NaN for float) = no data.
enum class depth_format : unsigned char {
  uint16,   ///< 16-bit unsigned; metres = value · `depth_scale` (0.001: millimetres)
  float32,  ///< 32-bit float, metres
};

/// The longest depth a camera may report, in metres (100 m); farther values are no data.
inline constexpr double pinhole_max_depth = 100.0;

/// A pinhole RGB-D camera: intrinsics, the depth image's unit, and the camera's pose in the
/// table frame (extrinsics: p_table = R p_camera + t; table frame x, y on the table, z up).
/// Colour and depth are registered: pixel (u, v) of the colour image and of the depth image
/// see the same ray (what RealSense "aligned depth", Azure Kinect's transformed depth and ZED's
/// depth deliver). A regular value type; every constructor validates.
class pinhole_camera {
 public:
  /// A 640×480 camera, f = 600 px, 1 m above the table origin looking straight down (camera x
  /// along table x, camera y along table −y), 16-bit millimetre depth.
  pinhole_camera() : pinhole_camera(pinhole_intrinsics{}, looking_down(1.0)) {}

  /// @throws invalid_image naming the bad field (see `validate`).
  pinhole_camera(const pinhole_intrinsics& k, const Eigen::Isometry3d& camera_in_table,
                 depth_format format = depth_format::uint16, double depth_scale = 0.001)
      : k_(k), pose_(camera_in_table), format_(format),
        depth_scale_(format == depth_format::float32 ? 1.0 : depth_scale) {
    validate();
  }

  /// A pose looking straight down from `height` metres above the table origin, image x along
  /// table x and image y along table −y (the orientation of the top-down `camera`).
  [[nodiscard]] static Eigen::Isometry3d looking_down(double height) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    p.translation() = Eigen::Vector3d(0, 0, height);
    return p;
  }

  /// A camera at `position` (table frame) looking at table point `target`, its image x axis as
  /// close as possible to table +x (`up` hint: the image's −y points towards `up` projected).
  /// @throws invalid_image if the camera is at the target or looks along `up`.
  [[nodiscard]] static Eigen::Isometry3d look_at(const Eigen::Vector3d& position,
                                                 const Eigen::Vector3d& target,
                                                 const Eigen::Vector3d& up = {0, 1, 0}) {
    const Eigen::Vector3d z = target - position;
    if (!(z.norm() > 1e-9)) detail::raise<invalid_image>("look_at: the camera is at its target");
    const Eigen::Vector3d zn = z.normalized();
    Eigen::Vector3d x = zn.cross(up);
    if (!(x.norm() > 1e-9)) detail::raise<invalid_image>("look_at: the view is along 'up'");
    x.normalize();
    const Eigen::Vector3d y = zn.cross(x);  // image y is down: −y points towards `up`
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear().col(0) = x;
    p.linear().col(1) = y;
    p.linear().col(2) = zn;
    p.translation() = position;
    return p;
  }

  [[nodiscard]] const pinhole_intrinsics& intrinsics() const noexcept { return k_; }
  [[nodiscard]] int width() const noexcept { return k_.width; }
  [[nodiscard]] int height() const noexcept { return k_.height; }
  /// The camera's pose in the table frame (p_table = pose · p_camera).
  [[nodiscard]] const Eigen::Isometry3d& pose() const noexcept { return pose_; }
  [[nodiscard]] depth_format format() const noexcept { return format_; }
  /// Metres per unit of a 16-bit depth image (1 for float32).
  [[nodiscard]] double depth_scale() const noexcept { return depth_scale_; }
  template <class = void>
  [[nodiscard]] bool distorted() const noexcept {
    return k_.k1 != 0 || k_.k2 != 0 || k_.p1 != 0 || k_.p2 != 0 || k_.k3 != 0;
  }

  /// Distorted normalised coordinates of undistorted (x, y).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d distort(const Eigen::Vector2d& n) const noexcept {
    const double x = n.x(), y = n.y(), r2 = x * x + y * y;
    const double k = 1 + r2 * (k_.k1 + r2 * (k_.k2 + r2 * k_.k3));
    return {x * k + 2 * k_.p1 * x * y + k_.p2 * (r2 + 2 * x * x),
            y * k + k_.p1 * (r2 + 2 * y * y) + 2 * k_.p2 * x * y};
  }

  /// Pixel of a point in the camera frame (Z > 0).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p_camera) const noexcept {
    const Eigen::Vector2d d = distort({p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z()});
    return {k_.fx * d.x() + k_.cx, k_.fy * d.y() + k_.cy};
  }

  /// Undistorted normalised coordinates (x, y) of pixel (u, v): the ray (x, y, 1) in the
  /// camera frame. Newton's method on the distortion; exact to 1e-12 inside the image.
  /// @throws invalid_image if the iteration does not converge (a distortion that folds over).
  template <class = void>
  [[nodiscard]] Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const {
    const Eigen::Vector2d d((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
    if (!distorted()) return d;
    Eigen::Vector2d n = d;
    for (int it = 0; it < 50; ++it) {
      const double x = n.x(), y = n.y(), r2 = x * x + y * y;
      const double k = 1 + r2 * (k_.k1 + r2 * (k_.k2 + r2 * k_.k3));
      const double dk = k_.k1 + r2 * (2 * k_.k2 + 3 * r2 * k_.k3);  // dk/d(r²)
      const Eigen::Vector2d f = distort(n) - d;
      if (f.norm() < 1e-14) return n;
      Eigen::Matrix2d j;
      j(0, 0) = k + 2 * x * x * dk + 2 * k_.p1 * y + 6 * k_.p2 * x;
      j(0, 1) = 2 * x * y * dk + 2 * k_.p1 * x + 2 * k_.p2 * y;
      j(1, 0) = 2 * x * y * dk + 2 * k_.p1 * x + 2 * k_.p2 * y;
      j(1, 1) = k + 2 * y * y * dk + 6 * k_.p1 * y + 2 * k_.p2 * x;
      const double det = j.determinant();
      if (!(std::abs(det) > 1e-12)) break;
      n -= j.inverse() * f;
      if (!n.allFinite()) break;
    }
    if ((distort(n) - d).norm() < 1e-10) return n;
    detail::raise<invalid_image>("pinhole camera: the distortion cannot be inverted at pixel (" +
                                 number(pixel.x()) + ", " + number(pixel.y()) + ")");
  }

  /// The point in the camera frame seen at pixel (u, v) with depth `z` (metres along the axis).
  template <class = void>
  [[nodiscard]] Eigen::Vector3d back_project(const Eigen::Vector2d& pixel, double z) const {
    const Eigen::Vector2d n = undistort(pixel);
    return {n.x() * z, n.y() * z, z};
  }

  /// Depth in metres of a 16-bit sample (0 → 0: no data).
  template <class = void>
  [[nodiscard]] double depth_of(std::uint16_t v) const noexcept {
    return static_cast<double>(v) * depth_scale_;
  }

  friend bool operator==(const pinhole_camera& a, const pinhole_camera& b) {
    return a.k_ == b.k_ && a.pose_.matrix() == b.pose_.matrix() && a.format_ == b.format_ &&
           a.depth_scale_ == b.depth_scale_;
  }

  static std::string number(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
  }

 private:
  [[noreturn]] static void bad(const std::string& what) {
    detail::raise<invalid_image>("pinhole camera: " + what);
  }

  template <class = void>
  void validate() const {
    const auto& k = k_;
    if (k.width < 2 || k.height < 2 || k.width > max_image_side || k.height > max_image_side ||
        std::int64_t{k.width} * k.height > max_image_pixels)
      bad("image size " + std::to_string(k.width) + "x" + std::to_string(k.height) +
          " is not in 2.." + std::to_string(max_image_side) + " a side (at most " +
          std::to_string(max_image_pixels) + " pixels)");
    const auto focal = [&](double f, const char* name) {
      if (!(std::isfinite(f) && f >= 1 && f <= 1e6))
        bad(std::string(name) + " " + number(f) + " is not a focal length in 1 .. 1e6 pixels");
    };
    focal(k.fx, "fx");
    focal(k.fy, "fy");
    const auto centre = [&](double c, int n, const char* name) {
      if (!(std::isfinite(c) && c >= -n && c <= 2.0 * n))
        bad(std::string(name) + " " + number(c) + " is not a principal point near the image (" +
            std::to_string(-n) + " .. " + std::to_string(2 * n) + ")");
    };
    centre(k.cx, k.width, "cx");
    centre(k.cy, k.height, "cy");
    const std::array<std::pair<const char*, double>, 5> dist{
        {{"k1", k.k1}, {"k2", k.k2}, {"p1", k.p1}, {"p2", k.p2}, {"k3", k.k3}}};
    for (const auto& [name, v] : dist)
      if (!(std::isfinite(v) && std::abs(v) <= 1e3))
        bad(std::string("distortion ") + name + " " + number(v) + " is not in -1000 .. 1000");
    if (!(std::isfinite(depth_scale_) && depth_scale_ >= 1e-9 && depth_scale_ <= 1.0))
      bad("depth_scale " + number(depth_scale_) + " is not in 1e-9 .. 1 m per unit");
    const Eigen::Matrix3d r = pose_.linear();
    const Eigen::Vector3d t = pose_.translation();
    if (!r.allFinite() || !t.allFinite()) bad("the pose has a non-finite entry");
    const double orth = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orth < 1e-6) || !(r.determinant() > 0))
      bad("the pose's rotation is not a rotation (|RᵀR − I| = " + number(orth) +
          ", det R = " + number(r.determinant()) + ")");
    if (!(t.cwiseAbs().maxCoeff() <= 1e3)) bad("the camera is more than 1000 m from the table");
    if (!(t.z() > 0)) bad("the camera is not above the table (z = " + number(t.z()) + " m)");
    if (!(r(2, 2) < 0))
      bad("the camera does not look down at the table (its optical axis has table z = " +
          number(r(2, 2)) + ")");
    // The distortion must be invertible over the whole image: undistort the border pixels
    // and check that distortion maps each back, and that the map does not fold (neighbouring
    // border pixels keep their order).
    if (!distorted()) return;
    const int w = k.width, h = k.height;
    std::vector<Eigen::Vector2d> border;
    const int step = 4;
    for (int u = 0; u < w; u += step) border.emplace_back(u, 0), border.emplace_back(u, h - 1);
    for (int v = 0; v < h; v += step) border.emplace_back(0, v), border.emplace_back(w - 1, v);
    border.emplace_back(w - 1, h - 1);
    border.emplace_back(0.5 * (w - 1), 0.5 * (h - 1));
    for (const auto& px : border) {
      const Eigen::Vector2d n = undistort(px);  // throws if it does not converge
      // The radial factor's derivative along r must stay positive out to this radius.
      const double r2 = n.squaredNorm();
      for (int s = 1; s <= 8; ++s) {
        const double q = r2 * s / 8.0;
        const double g = 1 + 3 * k.k1 * q + 5 * k.k2 * q * q + 7 * k.k3 * q * q * q;
        if (!(g > 0))
          bad("the distortion (k1 " + number(k.k1) + ", k2 " + number(k.k2) + ", k3 " +
              number(k.k3) + ") folds over inside the image, towards pixel (" +
              number(px.x()) + ", " + number(px.y()) + ")");
      }
    }
  }

  pinhole_intrinsics k_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  depth_format format_ = depth_format::uint16;
  double depth_scale_ = 0.001;
};

/// The undistorted rays of every pixel centre and every pixel corner of a camera, in the
/// camera frame as normalised (x, y) (the ray is (x, y, 1)). Built once per set of intrinsics
/// (the pose does not enter); the front end (`rgbd_to_frame`) and the simulated camera use it.
struct pinhole_ray_map {
  pinhole_intrinsics intrinsics;  ///< the camera's intrinsics (the map depends on nothing else)
  int width = 0, height = 0;
  std::vector<float> centre;  ///< 2·width·height: (x, y) of pixel (u, v) at 2(v·width + u)
  std::vector<float> corner;  ///< 2·(width+1)·(height+1): corner (u − ½, v − ½)

  pinhole_ray_map() = default;
  /// @throws invalid_image if the distortion cannot be inverted somewhere.
  explicit pinhole_ray_map(const pinhole_camera& cam)
      : intrinsics(cam.intrinsics()), width(cam.width()), height(cam.height()) {
    centre.resize(2 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    corner.resize(2 * static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1));
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(u, v));
        const std::size_t i =
            2 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(u));
        centre[i] = static_cast<float>(n.x());
        centre[i + 1] = static_cast<float>(n.y());
      }
    for (int v = 0; v <= height; ++v)
      for (int u = 0; u <= width; ++u) {
        const Eigen::Vector2d n = cam.undistort(Eigen::Vector2d(u - 0.5, v - 0.5));
        const std::size_t i =
            2 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width + 1) +
                 static_cast<std::size_t>(u));
        corner[i] = static_cast<float>(n.x());
        corner[i + 1] = static_cast<float>(n.y());
      }
  }
  template <class = void>
  [[nodiscard]] Eigen::Vector2d at(int u, int v) const noexcept {
    const std::size_t i = 2 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(u));
    return {centre[i], centre[i + 1]};
  }
  template <class = void>
  [[nodiscard]] Eigen::Vector2d corner_at(int u, int v) const noexcept {
    const std::size_t i =
        2 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width + 1) +
             static_cast<std::size_t>(u));
    return {corner[i], corner[i + 1]};
  }
};

}  // namespace kpo
