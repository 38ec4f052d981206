// The geometry kernel: arc-length polylines, the uniform grid, self-crossings.
#include "kpo/geometry/polyline.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "kpo/core/random.hpp"

using Catch::Matchers::Contains;
using V = Eigen::Vector2d;

namespace {
// A random walk of `n` steps of random length and heading (not the rope generator's shapes).
std::vector<V> random_walk(kpo::random_engine& rng, int n, double turn) {
  std::vector<V> p{V(0, 0)};
  double h = rng.uniform(0, 6.283185307179586);
  for (int i = 0; i < n; ++i) {
    h += rng.uniform(-turn, turn);
    p.push_back(p.back() + rng.uniform(0.2, 1.0) * V(std::cos(h), std::sin(h)));
  }
  return p;
}
}  // namespace

TEST_CASE("an arc-length polyline locates, interpolates and projects",
          "[geometry][polyline][example]") {
  // An L: (0,0) → (2,0) → (2,0) again → (2,1).
  const kpo::polyline2 pl(std::vector<V>{V(0, 0), V(2, 0), V(2, 0), V(2, 1)});
  CHECK(pl.length() == 3.0);
  CHECK(pl.arcs() == std::vector<double>{0, 2, 2, 3});
  CHECK(pl.at(1.0).isApprox(V(1, 0)));
  CHECK(pl.at(2.5).isApprox(V(2, 0.5)));
  CHECK(pl.at(-1.0) == V(0, 0));  // clamped
  CHECK(pl.at(9.0) == V(2, 1));
  // The repeated vertex is never located; the ends are located on pieces of positive length.
  CHECK(pl.locate(2.0).piece == 2);
  CHECK(pl.locate(0.0).piece == 0);
  CHECK(pl.locate(3.0).piece == 2);
  CHECK(pl.locate(3.0).t == 1.0);
  CHECK(pl.arc_at(pl.locate(2.25)) == Approx(2.25));
  CHECK(pl.chord_direction(1.0, 0.5).isApprox(V(1, 0)));
  CHECK(pl.chord_direction(2.0, 0.5).isApprox(V(1, 1).normalized()));
  const auto part = pl.part(1.0, 2.5);
  REQUIRE(part.size() == 4);
  CHECK(part.front().isApprox(V(1, 0)));
  CHECK(part.back().isApprox(V(2, 0.5)));
  const auto pr = pl.project(V(3, 0.75));
  CHECK(pr.nearest.isApprox(V(2, 0.75)));
  CHECK(pr.distance == Approx(1.0));
  CHECK(pr.arc == Approx(2.75));
  CHECK(pr.piece == 2);
  // Ties go to the earliest piece.
  CHECK(pl.project(V(3, -1)).piece == 0);
  CHECK(kpo::polyline2::without_repeats(pl.points()).size() == 3);
  // One vertex: every arc position is that vertex.
  const kpo::polyline2 dot(std::vector<V>{V(1, 1)});
  CHECK(dot.at(0.5) == V(1, 1));
  CHECK(dot.length() == 0.0);
}

TEST_CASE("a 3-D polyline measures length in space", "[geometry][polyline][example]") {
  using P = Eigen::Vector3d;
  const kpo::polyline3 pl(std::vector<P>{P(0, 0, 0), P(1, 2, 2), P(1, 2, 5)});
  CHECK(pl.length() == Approx(6.0));
  CHECK(pl.at(1.5).isApprox(P(0.5, 1, 1)));
  CHECK(pl.at(4.5).isApprox(P(1, 2, 3.5)));
  CHECK(pl.project(P(0, 4, 4)).nearest.isApprox(P(1, 2, 4)));
}

TEST_CASE("resampling keeps the ends and spaces points uniformly",
          "[geometry][polyline][property]") {
  kpo::random_engine rng(11);
  for (int it = 0; it < 20; ++it) {
    const auto p = random_walk(rng, 30, 1.0);
    const double spacing = rng.uniform(0.05, 0.5);
    const auto q = kpo::resample(p, spacing);
    const kpo::polyline2 before(p);
    CHECK(q.front() == p.front());
    CHECK(q.back().isApprox(p.back()));
    const double step = before.length() / static_cast<double>(q.size() - 1);
    CHECK(step <= spacing);
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      CHECK((q[i + 1] - q[i]).norm() <= step * (1 + 1e-9));  // chords never exceed the arc
      CHECK(before.project(q[i]).distance < 1e-9);           // on the original curve
    }
  }
}

TEST_CASE("the uniform grid finds every item near a point", "[geometry][polyline][property]") {
  kpo::random_engine rng(5);
  const double cell = 0.1;
  kpo::uniform_grid g(V(0, 0), V(1, 1), cell);
  std::vector<V> pts;
  for (std::size_t i = 0; i < 300; ++i) {
    pts.emplace_back(rng.uniform(), rng.uniform());
    g.insert(i, pts.back());
  }
  for (int q = 0; q < 100; ++q) {
    const V c(rng.uniform(-0.2, 1.2), rng.uniform(-0.2, 1.2));
    std::vector<bool> seen(pts.size(), false);
    g.for_each_near(c, [&](std::size_t i) { seen[i] = true; });
    for (std::size_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - c).norm() < cell) CHECK(seen[i]);  // within a cell: always visited
  }
  g.remove_last(299, pts[299]);
  bool found = false;
  g.for_each_near(pts[299], [&](std::size_t i) { found = found || i == 299; });
  CHECK_FALSE(found);
}

TEST_CASE("self-crossings equal the brute-force pairs", "[geometry][polyline][property]") {
  kpo::random_engine rng(3);
  for (int it = 0; it < 30; ++it) {
    const auto p = random_walk(rng, 60, 1.2);
    std::vector<std::pair<std::size_t, std::size_t>> brute;
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
      for (std::size_t j = i + 2; j + 1 < p.size(); ++j)
        if (kpo::segment_intersection(p[i], p[i + 1], p[j], p[j + 1])) brute.emplace_back(i, j);
    for (double cell : {0.0, 0.3, 5.0}) {
      const auto xs = kpo::self_crossings(std::span<const V>(p), cell);
      std::vector<std::pair<std::size_t, std::size_t>> got;
      for (const auto& x : xs) {
        got.emplace_back(x.first_piece, x.second_piece);
        CHECK(x.point.isApprox(p[x.first_piece] +
                               x.first_t * (p[x.first_piece + 1] - p[x.first_piece])));
        CHECK(x.point.isApprox(
            p[x.second_piece] + x.second_t * (p[x.second_piece + 1] - p[x.second_piece]), 1e-9));
        CHECK(x.sin_angle > 0);
      }
      std::sort(brute.begin(), brute.end());
      for (std::size_t k = 1; k < xs.size(); ++k)  // sorted along the rope
        CHECK(std::pair{xs[k - 1].first_piece, xs[k - 1].first_t} <
              std::pair{xs[k].first_piece, xs[k].first_t});
      std::sort(got.begin(), got.end());
      CHECK(got == brute);
    }
  }
}

TEST_CASE("self-crossings: a crossing through a vertex counts once, overlaps are rejected",
          "[geometry][polyline][example]") {
  // A loop whose second pass goes through vertex (1, 0) of the first.
  const std::vector<V> through{V(0, 0), V(1, 0), V(2, 0), V(2, 1), V(1, 1), V(1, -1)};
  const auto xs = kpo::self_crossings(std::span<const V>(through));
  REQUIRE(xs.size() == 1);
  CHECK(xs[0].first_piece == 1);
  CHECK(xs[0].first_t == 0.0);
  CHECK(xs[0].point.isApprox(V(1, 0)));
  const std::vector<V> overlap{V(0, 0), V(2, 0), V(2, 1), V(1, 1), V(1, 0), V(-1, 0)};
  CHECK(kpo::self_crossings(std::span<const V>(overlap)).empty());  // ignored by default
  CHECK_THROWS_WITH(
      kpo::self_crossings(std::span<const V>(overlap), 0.0, kpo::collinear_pieces::reject),
      Contains("pieces 0 and 4 overlap collinearly"));
}
