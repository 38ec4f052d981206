/// @file
/// The geometry kernel's curves: an arc-length parametrised polyline in 2-D or 3-D (point and
/// chord direction at an arc length, parts, resampling, projection of a point), the one
/// uniform grid of the library, and the self-crossings of a polyline's projection on the table
/// with the tolerance of `intersect.hpp`. See docs/geometry.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"
#include "kpo/geometry/intersect.hpp"

namespace kpo {

/// A place on a polyline: piece j (from vertex j to vertex j+1) and the parameter t ∈ [0, 1]
/// on it.
struct polyline_location {
  std::size_t piece = 0;
  double t = 0;
};

/// Length of the polyline through `pts`: the sum of its piece lengths, in order.
/// Complexity: O(N).
template <class = void>
[[nodiscard]] inline double polyline_length(std::span<const Eigen::Vector2d> pts) noexcept {
  double l = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) l += (pts[i] - pts[i - 1]).norm();
  return l;
}

/// A polyline through `Dim`-dimensional vertices with the cumulative arc length at every
/// vertex (`arcs()[0] = 0`, `arcs().back() = length()`). Repeated vertices are allowed (a
/// piece of length zero is never located); `without_repeats` drops them. Arc positions are
/// clamped to [0, length()]. Complexity: construction O(N), location O(log N).
template <int Dim>
class arc_polyline {
 public:
  using point = Eigen::Matrix<double, Dim, 1>;

  arc_polyline() = default;
  /// The polyline through `pts` as given.
  explicit arc_polyline(std::vector<point> pts) : p_(std::move(pts)) {
    a_.resize(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i)
      a_[i] = i == 0 ? 0.0 : a_[i - 1] + (p_[i] - p_[i - 1]).norm();
  }
  /// The polyline through `pts` with exact consecutive repeats dropped (every piece then has
  /// a positive length).
  [[nodiscard]] static arc_polyline without_repeats(std::span<const point> pts) {
    std::vector<point> q;
    q.reserve(pts.size());
    for (const point& x : pts)
      if (q.empty() || (x - q.back()).norm() != 0.0) q.push_back(x);
    return arc_polyline(std::move(q));
  }

  [[nodiscard]] double length() const noexcept { return a_.empty() ? 0.0 : a_.back(); }
  [[nodiscard]] std::size_t size() const noexcept { return p_.size(); }
  [[nodiscard]] bool empty() const noexcept { return p_.empty(); }
  [[nodiscard]] const std::vector<point>& points() const noexcept { return p_; }
  [[nodiscard]] const std::vector<double>& arcs() const noexcept { return a_; }

  /// Where arc position s lies: for 0 < s < length() the piece j with arcs[j] ≤ s < arcs[j+1];
  /// for s ≤ 0 the first piece of positive length at t = 0, for s ≥ length() the last at
  /// t = 1. {0, 0} for a polyline of one vertex or of length zero. Precondition: not empty.
  [[nodiscard]] polyline_location locate(double s) const noexcept {
    KPO_ASSERT(!p_.empty(), "locate on an empty polyline");
    if (p_.size() < 2 || !(length() > 0)) return {0, 0};
    if (s <= 0) {
      std::size_t j = 0;
      while (!(a_[j + 1] > a_[j])) ++j;
      return {j, 0.0};
    }
    if (s >= length()) {
      std::size_t j = p_.size() - 2;
      while (!(a_[j + 1] > a_[j])) --j;
      return {j, 1.0};
    }
    const auto j =
        static_cast<std::size_t>(std::upper_bound(a_.begin(), a_.end(), s) - a_.begin()) - 1;
    return {j, (s - a_[j]) / (a_[j + 1] - a_[j])};
  }
  /// The piece index of `locate(s)`.
  [[nodiscard]] std::size_t piece(double s) const noexcept { return locate(s).piece; }
  /// The point at a location.
  [[nodiscard]] point at(const polyline_location& l) const noexcept {
    if (p_.size() < 2) return p_.front();
    return (1 - l.t) * p_[l.piece] + l.t * p_[l.piece + 1];
  }
  /// The point at arc position s (clamped).
  [[nodiscard]] point at(double s) const noexcept { return at(locate(s)); }
  /// The arc position of a location.
  [[nodiscard]] double arc_at(const polyline_location& l) const noexcept {
    if (p_.size() < 2) return 0.0;
    return a_[l.piece] + l.t * (a_[l.piece + 1] - a_[l.piece]);
  }
  /// Unit direction of the chord from arc position s − h to s + h (clamped): parallel to the
  /// tangent of a circular arc at its middle, and it averages out pixel noise. Zero if the
  /// chord has no length.
  [[nodiscard]] point chord_direction(double s, double h) const noexcept {
    const point d = at(s + h) - at(s - h);
    const double n = d.norm();
    return n > 0 ? point(d / n) : point(point::Zero());
  }
  /// The vertices of the part between arc positions s0 < s1: `at(s0)`, every vertex whose arc
  /// lies strictly between them, `at(s1)`.
  [[nodiscard]] std::vector<point> part(double s0, double s1) const {
    std::vector<point> out{at(s0)};
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (a_[i] > s0 && a_[i] < s1) out.push_back(p_[i]);
    out.push_back(at(s1));
    return out;
  }

  /// The nearest point of the polyline to a query point.
  struct projection {
    point nearest = point::Zero();  ///< the nearest point
    double distance = 0;            ///< its distance to the query
    double arc = 0;                 ///< its arc position
    std::size_t piece = 0;          ///< the piece it lies on
  };
  /// Projects `q` onto the polyline: the nearest point, ties to the earliest piece.
  /// Precondition: not empty. Complexity: O(N).
  [[nodiscard]] projection project(const point& q) const noexcept {
    KPO_ASSERT(!p_.empty(), "projection onto an empty polyline");
    projection best;
    best.nearest = p_.front();
    best.distance = (q - p_.front()).norm();
    for (std::size_t i = 0; i + 1 < p_.size(); ++i) {
      const point d = p_[i + 1] - p_[i];
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((q - p_[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
      const point c = p_[i] + t * d;
      const double dist = (q - c).norm();
      if (dist < best.distance) {
        best.nearest = c;
        best.distance = dist;
        best.arc = a_[i] + t * (a_[i + 1] - a_[i]);
        best.piece = i;
      }
    }
    return best;
  }

  /// `n` + 1 points at uniform arc spacing length()/n from the start to the end (both kept).
  [[nodiscard]] std::vector<point> uniform_points(int n) const {
    std::vector<point> out;
    out.reserve(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) out.push_back(at(length() * i / n));
    return out;
  }

 private:
  std::vector<point> p_;
  std::vector<double> a_;
};

/// The polylines of the table plane and of space.
using polyline2 = arc_polyline<2>;
using polyline3 = arc_polyline<3>;

/// `pts` (repeats dropped) resampled at uniform arc spacing of at most `spacing`, both end
/// points kept. Precondition: `pts` not empty, spacing > 0. Complexity: O(N + L/spacing · log N).
template <int Dim>
[[nodiscard]] std::vector<Eigen::Matrix<double, Dim, 1>> resample(
    std::span<const Eigen::Matrix<double, Dim, 1>> pts, double spacing) {
  const auto pl = arc_polyline<Dim>::without_repeats(pts);
  return pl.uniform_points(std::max(1, static_cast<int>(std::ceil(pl.length() / spacing))));
}
/// `resample` of a vector of table points.
template <class = void>
[[nodiscard]] inline std::vector<Eigen::Vector2d> resample(const std::vector<Eigen::Vector2d>& pts,
                                                           double spacing) {
  return resample<2>(std::span<const Eigen::Vector2d>(pts), spacing);
}

/// The uniform grid of the library: square cells of side `cell` over the table box [lo, hi]
/// (points outside fall into the border cells), each holding item indices in the order they
/// were inserted. Items are points (one cell) or boxes (every cell they overlap), e.g. the
/// pieces of a polyline. Queries visit cells row by row (y outer, x inner).
/// Memory O(cells + insertions).
class uniform_grid {
 public:
  template <class = void>
  uniform_grid(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double cell)
      : lo_(lo), cell_(cell) {
    KPO_ASSERT(cell > 0, "grid cells need a positive size");
    nx_ = std::max(1L, static_cast<long>(std::ceil((hi.x() - lo.x()) / cell)) + 1);
    ny_ = std::max(1L, static_cast<long>(std::ceil((hi.y() - lo.y()) / cell)) + 1);
    cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  }
  /// Empties every cell (keeps the layout).
  template <class = void>
  void clear() {
    for (auto& c : cells_) c.clear();
  }
  /// Puts `item` in the cell of point p.
  template <class = void>
  void insert(std::size_t item, const Eigen::Vector2d& p) {
    cells_[index(cx(p.x()), cy(p.y()))].push_back(item);
  }
  /// Puts `item` in every cell the box [lo, hi] overlaps.
  template <class = void>
  void insert(std::size_t item, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
    for (long x = cx(lo.x()); x <= cx(hi.x()); ++x)
      for (long y = cy(lo.y()); y <= cy(hi.y()); ++y) cells_[index(x, y)].push_back(item);
  }
  /// Removes `item`, the last one inserted in the cell of p (points removed newest first).
  template <class = void>
  void remove_last([[maybe_unused]] std::size_t item, const Eigen::Vector2d& p) {
    auto& c = cells_[index(cx(p.x()), cy(p.y()))];
    KPO_ASSERT(!c.empty() && c.back() == item, "grid removal out of order");
    c.pop_back();
  }
  /// Calls f(item) for the items of the 3 × 3 cells around p's cell.
  template <class F>
  void for_each_near(const Eigen::Vector2d& p, F&& f) const {
    const long x0 = cx(p.x()), y0 = cy(p.y());
    for (long y = std::max(0L, y0 - 1); y <= std::min(ny_ - 1, y0 + 1); ++y)
      for (long x = std::max(0L, x0 - 1); x <= std::min(nx_ - 1, x0 + 1); ++x)
        for (std::size_t i : cells_[index(x, y)]) f(i);
  }
  /// Calls f(item) for the items of the cells the box [lo, hi] overlaps (an item in several
  /// of them more than once).
  template <class F>
  void for_each_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
    for (long y = cy(lo.y()); y <= cy(hi.y()); ++y)
      for (long x = cx(lo.x()); x <= cx(hi.x()); ++x)
        for (std::size_t i : cells_[index(x, y)]) f(i);
  }

 private:
  [[nodiscard]] long cx(double v) const noexcept { return coord(v - lo_.x(), nx_); }
  [[nodiscard]] long cy(double v) const noexcept { return coord(v - lo_.y(), ny_); }
  [[nodiscard]] long coord(double v, long n) const noexcept {
    const double c = std::floor(v / cell_);
    if (!(c >= 0)) return 0;  // also NaN
    return c >= static_cast<double>(n - 1) ? n - 1 : static_cast<long>(c);
  }
  template <class = void>
  [[nodiscard]] std::size_t index(long x, long y) const noexcept {
    return static_cast<std::size_t>(y * nx_ + x);
  }
  Eigen::Vector2d lo_;
  double cell_;
  long nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
};

/// A transversal crossing of two non-neighbouring pieces i < j of a polyline's projection on
/// the table.
struct polyline_crossing {
  std::size_t first_piece = 0;                      ///< i: the earlier passage's piece
  double first_t = 0;                               ///< parameter on it, in [0, 1)
  std::size_t second_piece = 0;                     ///< j > i + 1: the later passage's piece
  double second_t = 0;                              ///< parameter on it, in [0, 1)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< table position
  double sin_angle = 0;                             ///< |sin| of the angle between the two pieces
};

/// What `self_crossings` does with two non-neighbouring pieces that overlap collinearly.
enum class collinear_pieces : unsigned char {
  ignore,  ///< not a crossing: skipped
  reject   ///< throw invalid_input naming the two pieces
};

/// Every crossing of non-neighbouring pieces of the projection of `pts` on the table (x, y;
/// any further coordinate ignored), by `segment_intersection` (half-open on both pieces, so a
/// crossing through a vertex is found once; parallel pieces, within `parallel_tolerance`, do
/// not cross), sorted by (first_piece, first_t). Candidate pairs come from a `uniform_grid` of
/// cell `cell` (≤ 0: the longest piece, widened so that there are at most about 4·N cells).
/// Expected complexity O(N + C) for N vertices and C crossings when the curve does not pile up
/// in a few cells. @throws invalid_input for collinear pieces under `collinear_pieces::reject`.
template <class Point>
[[nodiscard]] std::vector<polyline_crossing> self_crossings(
    std::span<const Point> pts, double cell = 0,
    collinear_pieces collinear = collinear_pieces::ignore) {
  std::vector<polyline_crossing> out;
  const std::size_t m = pts.size() < 2 ? 0 : pts.size() - 1;  // pieces
  if (m < 3) return out;
  const auto xy = [&](std::size_t i) -> Eigen::Vector2d { return pts[i].template head<2>(); };
  Eigen::Vector2d lo = xy(0), hi = xy(0);
  double longest = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    lo = lo.cwiseMin(xy(i));
    hi = hi.cwiseMax(xy(i));
    if (i + 1 < pts.size()) longest = std::max(longest, (xy(i + 1) - xy(i)).norm());
  }
  if (!(longest > 0)) return out;
  if (!(cell > 0)) {
    const Eigen::Vector2d ext = hi - lo;
    cell = std::max(longest, std::sqrt(ext.x() * ext.y() / (4.0 * static_cast<double>(m))));
  }
  uniform_grid grid(lo, hi, cell);
  for (std::size_t j = 0; j < m; ++j)
    grid.insert(j, xy(j).cwiseMin(xy(j + 1)), xy(j).cwiseMax(xy(j + 1)));
  std::vector<std::size_t> seen;
  for (std::size_t i = 0; i + 3 < pts.size(); ++i) {
    const Eigen::Vector2d p0 = xy(i), p1 = xy(i + 1);
    seen.clear();
    grid.for_each_in(p0.cwiseMin(p1), p0.cwiseMax(p1), [&](std::size_t j) {
      if (j <= i + 1) return;  // neighbours share a vertex; each pair once
      if (std::find(seen.begin(), seen.end(), j) != seen.end()) return;
      seen.push_back(j);
      const Eigen::Vector2d q0 = xy(j), q1 = xy(j + 1);
      if (const auto h = segment_intersection(p0, p1, q0, q1)) {
        const Eigen::Vector2d r = p1 - p0, s = q1 - q0;
        out.push_back({i, h->t, j, h->s, h->point, std::abs(cross2(r, s)) / (r.norm() * s.norm())});
      } else if (collinear == collinear_pieces::reject && collinear_overlap(p0, p1, q0, q1)) {
        detail::raise<invalid_input>("polyline pieces " + std::to_string(i) + " and " +
                                     std::to_string(j) +
                                     " overlap collinearly: not a transversal crossing");
      }
    });
  }
  std::sort(out.begin(), out.end(), [](const polyline_crossing& a, const polyline_crossing& b) {
    return std::pair{a.first_piece, a.first_t} < std::pair{b.first_piece, b.first_t};
  });
  return out;
}

}  // namespace kpo
