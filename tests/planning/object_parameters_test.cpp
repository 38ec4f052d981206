// Object-level parameters of Cross moves (docs/planning.md#object-level-parameters): hand-made
// K-data with known answers, the start-terminal case as the reversal of the end-terminal case, and
// bad input.
#include "kpo/planning/object_parameters.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kpo/geometry/kdata_ops.hpp"
#include "kpo/testing/plan_check.hpp"

namespace {

using Eigen::Vector2d;
using kpo::kdata;
using kpo::point_kind;

// K-data from segment chains (corner points; densified so that chains look like vision output)
// and the kinds/partners of the passages.
kdata make_kdata(const std::vector<std::vector<Vector2d>>& corners,
                 const std::vector<std::pair<point_kind, int>>& passages) {
  kdata k;
  k.points.push_back({point_kind::start, corners.front().front(), Vector2d::Zero(), 0});
  for (const auto& [kind, partner] : passages)
    k.points.push_back({kind, Vector2d::Zero(), Vector2d::Zero(), partner});
  k.points.push_back({point_kind::end, corners.back().back(), Vector2d::Zero(), 0});
  for (std::size_t s = 0; s < corners.size(); ++s) {
    kpo::ksegment seg;
    for (std::size_t i = 0; i + 1 < corners[s].size(); ++i) {
      const Vector2d a = corners[s][i];
      const Vector2d b = corners[s][i + 1];
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.005));
      for (int j = 0; j < steps; ++j) {
        seg.chain.push_back(a + (b - a) * (j / static_cast<double>(steps)));
        seg.direction.push_back((b - a).normalized());
      }
    }
    seg.chain.push_back(corners[s].back());
    seg.direction.push_back(seg.direction.back());
    if (s + 1 < corners.size()) k.points[s + 1].table = corners[s].back();
    k.segments.push_back(std::move(seg));
  }
  return k;
}

// The rope of Fig. 4.2's kind: straight along +x, then the end part loops back and crosses
// *under* the rope's first part at x = 0.25, heading −y, 0.1 m past the crossing.
struct fig42 {
  kdata before = make_kdata({{{0, 0}, {1.45, 0}}}, {});
  kdata after = make_kdata({{{0, 0}, {0.25, 0}},
                            {{0.25, 0}, {0.6, 0}, {0.6, 0.2}, {0.25, 0.2}, {0.25, 0}},
                            {{0.25, 0}, {0.25, -0.1}}},
                           {{point_kind::upper, 2}, {point_kind::lower, 1}});
};

}  // namespace

TEST_CASE("End-terminal Cross move under segment 1: known parameters", "[planning][example]") {
  const fig42 f;
  const kpo::cross_parameters c =
      kpo::cross_object_parameters(f.before, f.after, kpo::rope_terminal::end, 1);
  CHECK(c.terminal == kpo::rope_terminal::end);
  CHECK(c.segment == 1);
  CHECK(c.direction == kpo::level::lower);
  CHECK(c.position == Approx(0.25 / 1.45).margin(1e-9));
  CHECK(c.argument == Approx(-90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 1.45).margin(1e-9));
  CHECK(kpo::to_string(c) ==
        "terminal=end segment=1 position=0.172 direction=under argument=-90.0 length=0.069");
}

TEST_CASE("Start-terminal Cross move: the reversed rope gives the mirrored parameters",
          "[planning][property]") {
  const fig42 f;
  const kdata before = kpo::reversed(f.before);
  const kdata after = kpo::reversed(f.after);
  CHECK(kpo::reversed(after) == f.after);
  const kpo::cross_parameters c =
      kpo::cross_object_parameters(before, after, kpo::rope_terminal::start, 1);
  CHECK(c.terminal == kpo::rope_terminal::start);
  CHECK(c.direction == kpo::level::lower);
  CHECK(c.position == Approx(1.2 / 1.45).margin(1e-9));
  // Crossed strand now runs −x, the terminal still heads −y towards its tip.
  CHECK(c.argument == Approx(90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 1.45).margin(1e-9));
}

TEST_CASE("Argument is over -180 and at most 180 and follows the terminal's heading", "[planning][property]") {
  // The end terminal crosses segment 1 (along +x) at x = 0.5 heading at angle `a`.
  for (int a : {-179, -135, -90, -30, 30, 90, 135, 180}) {
    const double r = a * M_PI / 180.0;
    const Vector2d h(std::cos(r), std::sin(r));
    const Vector2d x(0.5, 0);
    // Approach from the far side of the crossing through a detour that stays clear of y = 0.
    const Vector2d side = h.y() > 0 ? Vector2d(0, -0.3) : Vector2d(0, 0.3);
    const kdata after = make_kdata(
        {{{0, 0}, x}, {x, {1.0, 0}, Vector2d(1.0, 0) + side, x - 0.2 * h, x}, {x, x + 0.1 * h}},
        {{point_kind::lower, 2}, {point_kind::upper, 1}});
    const kdata before = make_kdata({{{0, 0}, {1.8, 0}}}, {});
    CAPTURE(a);
    const auto c = kpo::cross_object_parameters(before, after, kpo::rope_terminal::end, 1);
    CHECK(c.argument == Approx(static_cast<double>(a)).margin(1e-6));
    CHECK(c.argument > -180.0);
    CHECK(c.argument <= 180.0);
    CHECK(c.direction == kpo::level::upper);
  }
}

// A second crossing: after the Fig. 4.2-like loop (end under the base at x = 0.2), the tail runs
// below the base and comes up *over* it at x = 0.6, 0.1 m past it: Ce s=2 over, +90°.
struct two_crossings {
  kdata before = make_kdata({{{0, 0}, {0.2, 0}},
                             {{0.2, 0}, {1, 0}, {1, 0.3}, {0.2, 0.3}, {0.2, 0}},
                             {{0.2, 0}, {0.2, -0.1}, {0.5, -0.1}}},
                            {{point_kind::upper, 2}, {point_kind::lower, 1}});
  kdata after = make_kdata({{{0, 0}, {0.2, 0}},
                            {{0.2, 0}, {0.6, 0}},
                            {{0.6, 0}, {1, 0}, {1, 0.3}, {0.2, 0.3}, {0.2, 0}},
                            {{0.2, 0}, {0.2, -0.1}, {0.6, -0.1}, {0.6, 0}},
                            {{0.6, 0}, {0.6, 0.1}}},
                           {{point_kind::upper, 3},
                            {point_kind::lower, 4},
                            {point_kind::lower, 1},
                            {point_kind::upper, 2}});
};

TEST_CASE("End-terminal Cross move over segment 2 of a one-crossing rope", "[planning][example]") {
  const two_crossings f;
  const auto c = kpo::cross_object_parameters(f.before, f.after, kpo::rope_terminal::end, 2);
  CHECK(c.direction == kpo::level::upper);
  CHECK(c.position == Approx(0.4 / 2.2).margin(1e-9));
  CHECK(c.argument == Approx(90.0).margin(1e-6));
  CHECK(c.length == Approx(0.1 / 3.1).margin(1e-9));
}

TEST_CASE("Cross move parameters reject K-data that do not fit the move", "[planning][error]") {
  const fig42 f;
  using kpo::rope_terminal;
  CHECK_THROWS_WITH(kpo::cross_object_parameters(f.after, f.before, rope_terminal::end, 1),
                    Catch::Contains("the state after has 0 passages, the state before 2"));
  CHECK_THROWS_WITH(kpo::cross_object_parameters(f.before, f.after, rope_terminal::end, 2),
                    Catch::Contains("segment 2 is not in 1..1"));
  const two_crossings g;
  CHECK_THROWS_WITH(kpo::cross_object_parameters(g.before, g.after, rope_terminal::end, 1),
                    Catch::Contains("passage 4 is paired with 2, but a Ce move across segment 1 "
                                    "pairs it with 1"));
  CHECK_THROWS_WITH(
      kpo::cross_object_parameters(g.before, g.after, rope_terminal::start, 1),
      Catch::Contains(
          "passage 1 is paired with 3, but a Cs move across segment 1 pairs it with 2"));
  // Malformed K-data (a passage paired with itself) is caught by the K-data validation.
  kdata bad = f.after;
  bad.points[2].partner = 2;
  CHECK_THROWS_AS(kpo::cross_object_parameters(f.before, bad, rope_terminal::end, 1),
                  kpo::invalid_input);
  CHECK_THROWS_AS(kpo::cross_object_parameters(kdata{}, f.after, rope_terminal::end, 1),
                  kpo::invalid_input);
}

namespace {

// A rope whose crossed part moves with the terminal (issue 14's Cs across the terminal's own
// segment, here as a Ce): before, a straight rope of 1.707 m along +x; after, its first metre
// lies where it lay, the rest turns up +y, loops and comes back heading −x to cross the upward
// run at its material point 1.2 m from the start, 0.05 m from the tip. At the crossing's table
// point (1.0, 0.2) the state before has the material point 1.0 m from the start: projecting onto
// the state before finds that place, not the crossed point.
struct moved_crossed_part {
  static constexpr double total = 1.0 + 0.3 + 0.05 * M_PI + 0.1 + 0.15;
  kdata before = make_kdata({{{0, 0}, {total, 0}}}, {});
  kdata after = [] {
    std::vector<Vector2d> loop;  // (1, 0.2) → up → half circle to (1.1, 0.3) → down → left
    loop.push_back({1.0, 0.2});
    loop.push_back({1.0, 0.3});
    for (int i = 1; i <= 32; ++i) {
      const double phi = M_PI * i / 32.0;
      loop.push_back({1.05 - 0.05 * std::cos(phi), 0.3 + 0.05 * std::sin(phi)});
    }
    loop.push_back({1.1, 0.2});
    loop.push_back({1.0, 0.2});
    return make_kdata({{{0, 0}, {1.0, 0}, {1.0, 0.2}}, loop, {{1.0, 0.2}, {0.95, 0.2}}},
                      {{point_kind::lower, 2}, {point_kind::upper, 1}});
  }();
};

}  // namespace

TEST_CASE("Position is the crossed material point when the crossed part moves too",
          "[planning][example]") {
  const moved_crossed_part f;
  const auto c = kpo::cross_object_parameters(f.before, f.after, kpo::rope_terminal::end, 1);
  CHECK(c.direction == kpo::level::upper);
  CHECK(c.position == Approx(1.2 / f.total).margin(1e-3));
  CHECK(c.argument == Approx(90.0).margin(1e-6));
  CHECK(c.length == Approx(0.05 / f.total).margin(1e-3));
  // The same move of the start terminal (the rope traced from its other end).
  const auto r = kpo::cross_object_parameters(kpo::reversed(f.before), kpo::reversed(f.after),
                                              kpo::rope_terminal::start, 1);
  CHECK(r.position == Approx(1.0 - 1.2 / f.total).margin(1e-3));
  CHECK(r.argument == Approx(-90.0).margin(1e-6));
  CHECK(r.length == Approx(c.length).margin(1e-9));
}

namespace {

// A deterministic generator of points jittered like a vision chain (±`jitter` m).
struct jitter_rng {
  std::uint32_t s;
  double next() {  // uniform in [-1, 1)
    s = s * 1664525u + 1013904223u;
    return (s >> 8) / static_cast<double>(1u << 23) - 1.0;
  }
};

// Points of a curve through `x` with unit tangent `t` there, bending with curvature `k_in`
// before `x` and `k_out` after it (signed, 1/m: positive turns left), from arc −`back` to
// +`ahead` of `x`, every `step` m: a strand whose bend changes at the crossing.
std::vector<Vector2d> bent_strand(Vector2d x, Vector2d t, double k_in, double k_out, double back,
                                  double ahead, double step) {
  std::vector<Vector2d> fwd{x}, bwd;
  for (int dir : {1, -1}) {
    Vector2d p = x, d = dir * t;
    const double k = dir > 0 ? k_out : k_in;
    const double len = dir > 0 ? ahead : back;
    for (double s = step; s <= len + 1e-12; s += step) {
      // Exact circular step of signed curvature k (a straight one when k = 0).
      const double a = dir * k * step;
      const auto rot = [](double r, const Vector2d& v) {
        return Vector2d(std::cos(r) * v.x() - std::sin(r) * v.y(),
                        std::sin(r) * v.x() + std::cos(r) * v.y());
      };
      p += step * rot(a / 2, d);
      d = rot(a, d);
      (dir > 0 ? fwd : bwd).push_back(p);
    }
  }
  std::vector<Vector2d> out(bwd.rbegin(), bwd.rend());
  out.insert(out.end(), fwd.begin(), fwd.end());
  return out;
}

}  // namespace

TEST_CASE("Arguments on curved strands: the chain fit follows the bend to within 5 degrees",
          "[planning][property]") {
  // A rope of about 1.7 m: the crossed strand runs through the crossing at the origin, the end
  // terminal comes back through it 0.1 m from its tip; each strand bends through the crossing on
  // an arc of radius down to 1.5 rope widths (8 mm rope: a loop 3 widths across) or runs
  // straight, the two at 10–170° to each other. Chains at 1 mm steps jittered by ±0.3 mm, as a
  // vision chain. The direction chain is left out (`direction_chain = false`): the fit alone must
  // find the tangents.
  const double w = 0.008;
  kpo::object_parameter_options chain_fit;
  chain_fit.direction_chain = false;
  jitter_rng rng{20261225u};
  for (int trial = 0; trial < 40; ++trial) {
    const double theta = 10 + 160 * (rng.next() + 1) / 2;  // angle between the strands, degrees
    const auto bend = [&] {  // curvature: straight, or a radius of 1.5..10 widths, either way
      const double u = rng.next();
      if (std::abs(u) < 0.2) return 0.0;
      return (u > 0 ? 1 : -1) / (w * (1.5 + 8.5 * std::abs(rng.next())));
    };
    const Vector2d t1(1, 0);
    const double th = theta * M_PI / 180;
    const Vector2d t2(std::cos(th), std::sin(th));
    const double k1 = bend(), k2 = bend();
    const double reach = 0.03;
    std::vector<Vector2d> crossed = bent_strand({0, 0}, t1, k1, k1, reach, reach, 0.001);
    std::vector<Vector2d> term = bent_strand({0, 0}, t2, k2, k2, reach, 0.1, 0.001);
    for (auto* chain : {&crossed, &term})
      for (Vector2d& p : *chain)
        if (p.norm() > 1e-12) p += 0.0003 * Vector2d(rng.next(), rng.next());
    // Start → crossed strand → a detour far away → terminal strand → tip.
    const std::size_t mid = crossed.size() / 2, tmid = term.size() - 101;
    std::vector<Vector2d> c0(crossed.begin(), crossed.begin() + static_cast<long>(mid) + 1);
    std::vector<Vector2d> c1(crossed.begin() + static_cast<long>(mid), crossed.end());
    std::vector<Vector2d> t0(term.begin(), term.begin() + static_cast<long>(tmid) + 1);
    std::vector<Vector2d> tail(term.begin() + static_cast<long>(tmid), term.end());
    std::vector<Vector2d> loop = c1;
    loop.push_back(c1.back() + Vector2d(0.2, 0));
    loop.push_back(Vector2d(0.3, -0.5));
    loop.insert(loop.end(), t0.begin(), t0.end());
    std::vector<Vector2d> first{c0.front() - Vector2d(0.2, 0)};
    first.insert(first.end(), c0.begin(), c0.end());
    kdata after = make_kdata({first, loop, tail}, {{point_kind::lower, 2}, {point_kind::upper, 1}});
    const kdata before = make_kdata({{first.front(), Vector2d(1.0, 0)}}, {});
    CAPTURE(trial, theta, k1 * w, k2 * w);
    // The true argument: from the crossed strand's tangent t1 to the terminal's t2.
    const auto c =
        kpo::cross_object_parameters(before, after, kpo::rope_terminal::end, 1, chain_fit);
    CHECK(kpo::argument_error(c.argument, theta) <= 5.0);
    // With the direction chain (the default), the passages' directions are taken as they are,
    // however kinked the chain is there: a vision chain's last pixels bend towards the other
    // strand, its direction chain holds the through-direction measured beyond the overlap.
    for (std::size_t s : {0u, 1u}) {
      after.segments[s].direction.back() = s == 0 ? t1 : t2;
      after.segments[s + 1].direction.front() = s == 0 ? t1 : t2;
      auto& chain = after.segments[s].chain;
      for (std::size_t i = chain.size() - 4; i + 1 < chain.size(); ++i)
        chain[i] += 0.002 * Vector2d(t1.x() + t2.x(), t1.y() + t2.y());
    }
    const auto d = kpo::cross_object_parameters(before, after, kpo::rope_terminal::end, 1);
    CHECK(kpo::argument_error(d.argument, theta) <= 1e-6);
  }
}
