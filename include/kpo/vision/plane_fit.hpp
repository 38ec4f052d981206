/// @file
/// The table plane of a depth frame (docs/vision.md#rgbd): RANSAC for the dominant plane,
/// then total least squares on its inliers with a depth-dependent noise model, so a tilted or
/// drifted camera mount is corrected frame by frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"

namespace kpo {

/// Parameters of `fit_table_plane`. Defaults suit RGB-D cameras 0.3–2 m above a table.
struct plane_fit_options {
  int iterations = 200;       ///< RANSAC hypotheses
  int max_points = 20000;     ///< RANSAC scores hypotheses on at most this many points
  /// RANSAC's inlier band (m); 0 = automatic: 0.5 % of the median depth, at least 2 mm.
  double ransac_threshold = 0;
  /// Final inliers: |residual| < `inlier_sigmas` · σ(z), σ(z) = a·z² fitted to the residuals
  /// (the noise of triangulating sensors grows with the square of the distance).
  double inlier_sigmas = 3;
  double min_threshold = 0.0003;      ///< the final band is never narrower than this (m)
  double min_inlier_fraction = 0.3;   ///< fewer inliers than this share of the points: no table
  double max_tilt = 20 * std::numbers::pi / 180;  ///< largest angle to the nominal table (rad)
  double max_offset = 0.10;   ///< largest shift from the nominal table (m), at the points' centre
  int min_points = 100;       ///< fewer points with depth than this: no table
  std::uint64_t seed = 1;     ///< RANSAC's random stream (a seed reproduces a fit exactly)
};

/// A fitted table plane, in the nominal table frame (the camera file's): n·p = offset.
struct table_plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, z > 0 (pointing up)
  double offset = 0;             ///< n·p = offset on the plane (m)
  double tilt = 0;               ///< angle between `normal` and the nominal z (rad)
  double shift = 0;              ///< height of the plane above the nominal table at `centre` (m)
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< mean (x, y) of the inliers (m)
  double rms = 0;                ///< RMS distance of the inliers to the plane (m)
  double noise_a = 0;            ///< σ(z) = noise_a · z² (m, z in m): the noise model fitted
  std::size_t points = 0;        ///< points the fit saw
  std::size_t inliers = 0;       ///< of them, inliers of the final plane
  /// Nominal table frame → fitted table frame: the fitted plane becomes z = 0 with the least
  /// rotation (about n × z), so x and y stay as close to the camera file's as they can.
  Eigen::Isometry3d nominal_to_fitted = Eigen::Isometry3d::Identity();

  /// Signed distance of a nominal-frame point above the plane (m).
  template <class = void>
  [[nodiscard]] double height_of(const Eigen::Vector3d& p) const noexcept {
    return normal.dot(p) - offset;
  }
  /// The inlier band at depth z (m).
  template <class = void>
  [[nodiscard]] double band(double z, const plane_fit_options& o) const noexcept {
    return std::max(o.min_threshold, o.inlier_sigmas * noise_a * z * z);
  }
};

namespace detail {

template <class = void>
inline std::string plane_number(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

// Total least squares plane through points[i] for i in `idx`: normal (z > 0) and offset.
template <class = void>
inline bool tls_plane(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::size_t>& idx,
                      Eigen::Vector3d& n, double& offset) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) c += pts[i];
  c /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : idx) {
    const Eigen::Vector3d d = pts[i] - c;
    cov.noalias() += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  n = es.eigenvectors().col(0).normalized();
  if (n.z() < 0) n = -n;
  offset = n.dot(c);
  return n.allFinite();
}

template <class = void>
inline double median_of(std::vector<double>& v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace detail

/// Fits the table plane to `points` (nominal table frame, metres) whose depths along the
/// optical axis are `depths` (same size; they set the noise model σ(z) = a·z²).
///
/// 1. RANSAC: planes through three random points of a subsample of at most `max_points`, each
///    scored by the points within `ransac_threshold`; the best kept. At most `iterations`
///    hypotheses, fewer once the best plane's inlier share w makes a miss unlikely
///    ((1 − w³)^k < 10⁻⁶, at least 16).
/// 2. Least squares: three rounds of a total-least-squares plane through the current inliers,
///    the noise model a = 1.4826 · median(|residual| / z²) of those inliers, and new inliers
///    |residual| < max(`min_threshold`, `inlier_sigmas` · a · z²), over all points.
///
/// Points of the rope lie above the table by more than the band and drop out; pass only the
/// points outside a known rope mask when there is one.
/// @throws invalid_image ("no table: …") when there are fewer than `min_points` points, the
/// best plane holds less than `min_inlier_fraction` of them, or it is tilted more than
/// `max_tilt` or shifted more than `max_offset` from the nominal table (z = 0).
/// Complexity: O(hypotheses · max_points + points).
template <class = void>
[[nodiscard]] inline table_plane fit_table_plane(const std::vector<Eigen::Vector3d>& points,
                                                 const std::vector<double>& depths,
                                                 const plane_fit_options& o = {}) {
  using detail::plane_number;
  KPO_ASSERT(points.size() == depths.size(), "one depth per point");
  if (o.iterations < 1 || o.max_points < 3 || !(o.inlier_sigmas > 0) ||
      !(o.min_inlier_fraction > 0 && o.min_inlier_fraction <= 1) || !(o.max_tilt > 0) ||
      !(o.max_offset > 0) || !(o.ransac_threshold >= 0) || !(o.min_threshold > 0))
    detail::raise<invalid_input>("plane_fit_options: a field is out of range");
  const std::size_t n = points.size();
  if (n < static_cast<std::size_t>(std::max(3, o.min_points)))
    detail::raise<invalid_image>("no table: only " + std::to_string(n) +
                                 " pixels have depth (at least " +
                                 std::to_string(std::max(3, o.min_points)) + " are needed)");
  // The RANSAC subsample: every k-th point.
  const std::size_t step = std::max<std::size_t>(1, n / static_cast<std::size_t>(o.max_points));
  // Copied contiguously (x, y, z rows), so that scoring a hypothesis is one vectorisable pass.
  std::vector<double> sx, sy, sz, zs;
  for (std::size_t i = 0; i < n; i += step) {
    sx.push_back(points[i].x());
    sy.push_back(points[i].y());
    sz.push_back(points[i].z());
    zs.push_back(depths[i]);
  }
  const std::size_t m = sx.size();
  const double z_med = detail::median_of(zs);
  const double t = o.ransac_threshold > 0 ? o.ransac_threshold : std::max(0.002, 0.005 * z_med);

  random_engine rng(splitmix64(o.seed));
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0;
  std::size_t best_count = 0;
  // Adaptive stop: after k hypotheses, the chance that none was drawn from three inliers of the
  // best plane so far (inlier share w) is (1 − w³)^k; stop once it is below 10⁻⁶ (w = 0.5:
  // 104 hypotheses; w = 0.8: 20), never before 16, never after `iterations`.
  int needed = o.iterations;
  const auto at = [&](std::size_t j) { return Eigen::Vector3d(sx[j], sy[j], sz[j]); };
  for (int it = 0; it < std::min(o.iterations, needed); ++it) {
    const Eigen::Vector3d a = at(rng.index(m));
    const Eigen::Vector3d b = at(rng.index(m));
    const Eigen::Vector3d c = at(rng.index(m));
    Eigen::Vector3d nn = (b - a).cross(c - a);
    const double len = nn.norm();
    if (!(len > 1e-12)) continue;
    nn /= len;
    if (nn.z() < 0) nn = -nn;
    if (std::acos(std::clamp(nn.z(), -1.0, 1.0)) > o.max_tilt) continue;  // not a table
    const double d = nn.dot(a);
    std::size_t count = 0;
    const double nx = nn.x(), ny = nn.y(), nz = nn.z();
    for (std::size_t j = 0; j < m; ++j)
      count += static_cast<std::size_t>(std::abs(nx * sx[j] + ny * sy[j] + nz * sz[j] - d) < t);
    if (count > best_count) {
      best_count = count, best_n = nn, best_d = d;
      const double w = static_cast<double>(count) / static_cast<double>(m);
      const double miss = 1 - w * w * w;
      if (miss < 1e-12)
        needed = 16;
      else
        needed = std::max(16, static_cast<int>(std::ceil(std::log(1e-6) / std::log(miss))));
    }
  }
  const double frac = static_cast<double>(best_count) / static_cast<double>(m);
  if (best_count == 0 || frac < o.min_inlier_fraction)
    detail::raise<invalid_image>(
        "no table: the largest plane within " + plane_number(o.max_tilt * 180 / std::numbers::pi) +
        "° of the camera file's table holds " + plane_number(100 * frac, 3) +
        " % of the depth points (at least " + plane_number(100 * o.min_inlier_fraction, 3) +
        " % are needed)");

  table_plane p;
  p.points = n;
  std::vector<std::size_t> in;
  in.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(best_n.dot(points[i]) - best_d) < t) in.push_back(i);
  Eigen::Vector3d nn = best_n;
  double d = best_d;
  std::vector<double> ratio;
  for (int round = 0; round < 3; ++round) {
    if (!detail::tls_plane(points, in, nn, d)) break;
    ratio.clear();
    for (std::size_t i : in)
      ratio.push_back(std::abs(nn.dot(points[i]) - d) / (depths[i] * depths[i]));
    p.noise_a = 1.4826 * detail::median_of(ratio);
    p.normal = nn;
    p.offset = d;
    in.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(p.height_of(points[i])) < p.band(depths[i], o)) in.push_back(i);
    if (in.size() < 3) break;
  }
  p.inliers = in.size();
  if (static_cast<double>(in.size()) < o.min_inlier_fraction * static_cast<double>(n))
    detail::raise<invalid_image>("no table: the fitted plane holds " +
                                 plane_number(100.0 * static_cast<double>(in.size()) /
                                                  static_cast<double>(n), 3) +
                                 " % of the depth points (at least " +
                                 plane_number(100 * o.min_inlier_fraction, 3) + " % are needed)");
  double ss = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i : in) {
    const double r = p.height_of(points[i]);
    ss += r * r;
    c += points[i].head<2>();
  }
  p.rms = std::sqrt(ss / static_cast<double>(in.size()));
  p.centre = c / static_cast<double>(in.size());
  p.tilt = std::acos(std::clamp(p.normal.z(), -1.0, 1.0));
  // Height of the plane above z = 0 at the centre: n·(cx, cy, h) = offset.
  p.shift = (p.offset - p.normal.x() * p.centre.x() - p.normal.y() * p.centre.y()) / p.normal.z();
  if (p.tilt > o.max_tilt)
    detail::raise<invalid_image>("no table: the dominant plane is tilted " +
                                 plane_number(p.tilt * 180 / std::numbers::pi) +
                                 "° from the camera file's table (at most " +
                                 plane_number(o.max_tilt * 180 / std::numbers::pi) + "°)");
  if (std::abs(p.shift) > o.max_offset)
    detail::raise<invalid_image>("no table: the dominant plane lies " + plane_number(p.shift) +
                                 " m from the camera file's table (at most " +
                                 plane_number(o.max_offset) + " m)");
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(p.normal, Eigen::Vector3d::UnitZ());
  p.nominal_to_fitted = Eigen::Isometry3d::Identity();
  p.nominal_to_fitted.linear() = q.toRotationMatrix();
  p.nominal_to_fitted.translation() = Eigen::Vector3d(0, 0, -p.offset);
  return p;
}

}  // namespace kpo
