/// @file
/// K-data: the geometric state of the rope (docs/vision-data.md#k-data, thesis §4.1.1) on Eigen
/// types.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace kpo {

/// Kind of a K-data point: a terminal, or one of the two passages of a crossing.
enum class point_kind : unsigned char { start, end, upper, lower };

/// A K-data point: its kind, table position (metres, docs/conventions.md#frames-and-units) and
/// pixel position (u, v). `partner` is the index of the other passage of the same crossing (0 for
/// terminals).
struct kpoint {
  point_kind kind = point_kind::start;
  Eigen::Vector2d table = Eigen::Vector2d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  int partner = 0;
  friend bool operator==(const kpoint&, const kpoint&) = default;
};

/// A K-data segment s (1 ≤ s ≤ n+1): the chain of table positions along the rope from point s−1
/// to point s (first and last chain points are those points), and a unit direction vector at
/// every chain point (the thesis' direction chain), pointing along the tracing direction.
struct ksegment {
  std::vector<Eigen::Vector2d> chain;
  std::vector<Eigen::Vector2d> direction;
  friend bool operator==(const ksegment&, const ksegment&) = default;
};

/// The K-data of a rope with n passages: points 0..n+1 (0 = start terminal, 1..n = passages,
/// n+1 = end terminal) and segments 1..n+1 (`segments[s-1]`).
struct kdata {
  std::vector<kpoint> points;
  std::vector<ksegment> segments;
  friend bool operator==(const kdata&, const kdata&) = default;
};

}  // namespace kpo
