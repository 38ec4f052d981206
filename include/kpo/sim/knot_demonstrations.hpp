/// @file
/// The bundled demonstrations: knots tied by Cross moves of the end terminal, drawn by hand on
/// a 1.6 m × 1.2 m table (thesis §5.3, Fig. 5.2): the simple (overhand) knot in three moves, the
/// figure-eight knot in four, the overhand with its end tucked back under the loop (whose
/// over-closure is the three-twist knot 5_2) in four, the cinquefoil 5_1 in five and the
/// stevedore's knot 6_1 in five. Each is checked when built: its last state's over-closure must
/// be the knot its name says, by the Jones and Alexander polynomials and the knot table.
#pragma once

#include <Eigen/Core>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/detail/layout_steps.hpp"

namespace kpo {

/// One bundled demonstration: its name, the knot its last state's over-closure is (KnotInfo
/// name), and the demonstration.
struct bundled_demonstration {
  std::string name;
  std::string knot;
  demonstration demo;
};

/// The options of the bundled demonstrations: a 1600 × 1200 pixel top-down camera at 1 mm per
/// pixel (origin at the table's top-left corner, y up), a rope of radius 4 mm.
template <class = void>
[[nodiscard]] inline demonstration_options bundled_demonstration_options() {
  demonstration_options o;
  o.cam = camera(0.001, Eigen::Vector2d(0.0, 0.0), 0.0001);
  o.width = 1600;
  o.height = 1200;
  o.rope_radius = 0.004;
  return o;
}

namespace detail {

// A hand-drawn step: the waypoints (metres) and whether the end passes over.
struct drawn_step {
  std::vector<Eigen::Vector2d> waypoints;
  level direction;
};

// The starting rope of the bundled demonstrations: a 3.3 m rope along the table's border, its
// start terminal on the left of the upper straight, its end coming back along the bottom.
template <class = void>
inline std::vector<Eigen::Vector2d> bundled_start_path() {
  const double pi = std::numbers::pi;
  const auto arc = [&](double len, double deg) { return std::pair{len, deg * pi / 180 / len}; };
  return demo::turtle(Eigen::Vector2d(0.2, -0.55), 0.0,
                      {{1.1, 0.0},
                       arc(0.314, -90),
                       {0.15, 0.0},
                       arc(0.314, -90),
                       {1.0, 0.0},
                       arc(0.236, -90),
                       {0.35, 0.0}},
                      0.002);
}

template <class = void>
inline std::vector<Eigen::Vector2d> pts(std::initializer_list<double> xy) {
  std::vector<Eigen::Vector2d> out;
  for (auto it = xy.begin(); it != xy.end(); it += 2) out.emplace_back(*it, *(it + 1));
  return out;
}

// The loop: the end crosses over the rope's upper straight, coming down; its tail is parked
// along the bottom of the table.
template <class = void>
inline drawn_step bundled_loop() {
  return {pts({0.75, -0.55, 0.9,  -0.48, 0.95, -0.3,  0.85, -0.12, 0.62, -0.07,
               0.47, -0.18, 0.45, -0.4,  0.45, -0.7,  0.55, -0.85, 0.8,  -0.95,
               1.1,  -0.95, 1.3,  -1.03, 1.15, -1.12, 1.0,  -1.13}),
          level::upper};
}

// The overhand's second and third moves: under the rope into the loop (curled up inside it),
// then over the loop's right side out of it.
template <class = void>
inline drawn_step bundled_into_loop() {
  return {pts({0.45, -0.62, 0.46, -0.78, 0.52, -0.84, 0.58, -0.76, 0.58, -0.55, 0.6, -0.45,
               0.7,  -0.4,  0.82, -0.35, 0.85, -0.25, 0.78, -0.17, 0.66, -0.17, 0.6, -0.24}),
          level::lower};
}
template <class = void>
inline drawn_step bundled_out_of_loop() {
  return {
      pts({0.59, -0.49, 0.65, -0.42, 0.78, -0.38, 0.93, -0.38, 1.05, -0.37, 1.2, -0.4, 1.3, -0.45}),
      level::upper};
}

// Lays the steps in order and checks the result: every step laid, and the last state's
// over-closure is `knot` by its invariants (`over_closure_knot`).
template <class = void>
inline demonstration build_bundled(const std::vector<drawn_step>& steps, const char* name,
                                   const char* knot) {
  demonstration_builder b(bundled_start_path(), bundled_demonstration_options(), 1);
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (!b.lay(rope_terminal::end, steps[i].waypoints, steps[i].direction))
      raise<invalid_input>(std::string("bundled demonstration ") + name + ": step " +
                           std::to_string(i + 1) + " could not be laid");
  const auto k = over_closure_knot(b.current().p);
  if (!k || k->name != knot)
    raise<invalid_input>(
        std::string("bundled demonstration ") + name + ": the last state's over-closure is " +
        (k && k->name ? *k->name : std::string("not a named knot")) + ", not " + knot);
  return b.result();
}

}  // namespace detail

/// The thesis' simple (overhand) knot, tied in three Cross moves of the end terminal (thesis
/// §5.3, Fig. 5.2): a loop (over the rope), into the loop (under the rope), out of the loop
/// (over its side). The last state's over-closure is the trefoil 3_1.
template <class = void>
[[nodiscard]] inline demonstration overhand_demonstration() {
  return detail::build_bundled(
      {detail::bundled_loop(), detail::bundled_into_loop(), detail::bundled_out_of_loop()},
      "overhand", "3_1");
}

/// The figure-eight knot in four Cross moves of the end terminal: the loop, under the standing
/// part around to its far side, over the loop's side into the loop, under the rope out of it.
/// The last state's over-closure is 4_1.
template <class = void>
[[nodiscard]] inline demonstration figure_eight_demonstration() {
  using detail::pts;
  return detail::build_bundled(
      {detail::bundled_loop(),
       {pts({0.45, -0.62, 0.43, -0.72, 0.36, -0.76, 0.32, -0.68, 0.32, -0.55,
             0.3,  -0.45, 0.22, -0.38, 0.12, -0.4,  0.09, -0.55, 0.1,  -0.75}),
        level::lower},
       {pts({0.32,  -0.48, 0.36,  -0.38, 0.46,  -0.33, 0.56,  -0.33, 0.66, -0.3, 0.75,
             -0.25, 0.8,   -0.18, 0.72,  -0.12, 0.62,  -0.15, 0.56,  -0.2, 0.6,  -0.25}),
        level::upper},
       {pts({0.5, -0.33, 0.57, -0.4, 0.6, -0.55, 0.61, -0.7, 0.7, -0.8, 0.85, -0.82}),
        level::lower}},
      "figure-eight", "4_1");
}

/// The overhand knot with its end tucked back under the loop's side: the overhand's three
/// moves, then the end turns back and passes under the loop's side into it. The rope now holds
/// four crossings, and its over-closure is the three-twist knot 5_2.
template <class = void>
[[nodiscard]] inline demonstration tucked_overhand_demonstration() {
  using detail::pts;
  return detail::build_bundled(
      {detail::bundled_loop(),
       detail::bundled_into_loop(),
       detail::bundled_out_of_loop(),
       {pts({0.98, -0.375, 1.03, -0.43, 0.97, -0.5, 0.88, -0.49, 0.8, -0.46}), level::lower}},
      "tucked overhand", "5_2");
}

/// The cinquefoil (the (2,5) torus knot 5_1) in five Cross moves of the end terminal: a loop
/// below the rope's upper straight (the end over it, going up), then the end weaves forward
/// along the straight from the loop's crossing, under, over, under, over it every 0.1 m, so that
/// the straight and the end twist round each other like the two strands of a five-crossing
/// 2-braid. The Jones and Alexander polynomials leave 5_1 and 10_132 (mirrored) open; the
/// over-closure has five crossings, so it cannot be 10_132 (`over_closure_knot`).
[[nodiscard]] inline demonstration cinquefoil_demonstration() {
  using detail::pts;
  return detail::build_bundled(
      {{pts({0.78, -0.55, 0.85, -0.6,  0.89, -0.7,  0.89, -0.85, 0.82, -0.95, 0.55, -0.98,
             0.36, -0.95, 0.29, -0.85, 0.29, -0.65, 0.3,  -0.45, 0.35, -0.35, 0.6,  -0.3,
             0.9,  -0.3,  1.2,  -0.3,  1.4,  -0.35, 1.45, -0.5,  1.4,  -0.65, 1.3,  -0.75}),
        level::upper},
       // under the straight at x = 0.4, the tail in the loop in three passes
       {pts({0.302, -0.48,  0.305, -0.455, 0.35, -0.445, 0.395, -0.455, 0.4, -0.55,  0.4,  -0.62,
             0.45,  -0.645, 0.75,  -0.645, 0.8,  -0.685, 0.75,  -0.725, 0.4, -0.725, 0.36, -0.765,
             0.4,   -0.805, 0.75,  -0.805, 0.8,  -0.845, 0.75,  -0.885, 0.4, -0.885}),
        level::lower},
       // over it at 0.5, the tail above it
       {pts({0.402, -0.62, 0.405, -0.645, 0.45, -0.655, 0.495, -0.645, 0.5,  -0.55,
             0.5,   -0.46, 0.53,  -0.39,  0.65, -0.34,  0.9,   -0.33,  1.15, -0.34,
             1.35,  -0.4,  1.45,  -0.55,  1.4,  -0.7,   1.2,   -0.75}),
        level::upper},
       // under it at 0.6
       {pts({0.502, -0.48, 0.505, -0.455, 0.55, -0.445, 0.595, -0.455, 0.6, -0.55, 0.6, -0.63,
             0.65,  -0.68, 0.8,   -0.69,  0.82, -0.76,  0.7,   -0.8,   0.5, -0.8,  0.4, -0.77}),
        level::lower},
       // over it at 0.7, the tail above it
       {pts({0.602, -0.62, 0.605, -0.645, 0.65, -0.655, 0.695, -0.645, 0.7, -0.55, 0.7,  -0.46,
             0.73,  -0.39, 0.85,  -0.34,  1.05, -0.33,  1.25,  -0.35,  1.4, -0.42, 1.45, -0.55}),
        level::upper}},
      "cinquefoil", "5_1");
}

/// A knot whose over-closure is 6_1, the stevedore knot's (the twist knot with four half
/// twists), in five Cross moves of the end terminal: a loop below the rope's upper straight (the
/// end over it, going up), then the end weaves back along the loop's first stretch — the part of
/// the straight inside the loop — over, under, over, under it every 0.1 m towards the loop's
/// crossing: four half twists of the end round the loop, clasped by the loop's crossing.
[[nodiscard]] inline demonstration stevedore_demonstration() {
  using detail::pts;
  return detail::build_bundled(
      {{pts({0.78, -0.55, 0.85, -0.59, 0.89, -0.67, 0.86, -0.75, 0.78, -0.79, 0.55, -0.8,
             0.36, -0.77, 0.29, -0.7,  0.29, -0.65, 0.3,  -0.45, 0.35, -0.35, 0.6,  -0.3,
             0.9,  -0.3,  1.2,  -0.3,  1.4,  -0.35, 1.45, -0.5,  1.4,  -0.65, 1.3,  -0.75}),
        level::upper},
       // over the straight at x = 0.7 into the loop, the tail inside it in two passes
       {pts({0.302, -0.48, 0.31, -0.38,  0.38, -0.31, 0.55,  -0.29,  0.7,  -0.31,  0.75, -0.4,
             0.70,  -0.55, 0.68, -0.62,  0.6,  -0.64, 0.42,  -0.63,  0.36, -0.67,  0.42, -0.72,
             0.6,   -0.73, 0.75, -0.725, 0.82, -0.7,  0.835, -0.645, 0.8,  -0.605, 0.76, -0.62}),
        level::upper},
       // under it at 0.6, the tail curled up between the loop's crossing and the first tuck
       {pts({0.702, -0.62, 0.69, -0.645, 0.65, -0.655, 0.61, -0.645, 0.6,  -0.55,
             0.6,   -0.47, 0.63, -0.4,   0.57, -0.35,  0.42, -0.35,  0.36, -0.41,
             0.38,  -0.48, 0.46, -0.5,   0.52, -0.47,  0.54, -0.42}),
        level::lower},
       // over it at 0.5 into the loop
       {pts({0.602, -0.48, 0.595, -0.455, 0.55, -0.445, 0.505, -0.455, 0.5, -0.55, 0.5, -0.63, 0.55,
             -0.7, 0.7, -0.72, 0.83, -0.68}),
        level::upper},
       // under it at 0.4, out of the loop
       {pts({0.502, -0.62, 0.495, -0.645, 0.45, -0.655, 0.405, -0.645, 0.4, -0.55, 0.4, -0.46, 0.44,
             -0.39, 0.55, -0.37, 0.65, -0.4}),
        level::lower}},
      "stevedore", "6_1");
}

/// All bundled demonstrations with the knots their last states' over-closures are.
/// @throws invalid_input if a demonstration cannot be built or its last state's over-closure
/// is not its knot (a bug: they are fixed drawings).
template <class = void>
[[nodiscard]] inline std::vector<bundled_demonstration> bundled_demonstrations() {
  return {{"overhand", "3_1", overhand_demonstration()},
          {"figure-eight", "4_1", figure_eight_demonstration()},
          {"tucked-overhand", "5_2", tucked_overhand_demonstration()},
          {"cinquefoil", "5_1", cinquefoil_demonstration()},
          {"stevedore", "6_1", stevedore_demonstration()}};
}

}  // namespace kpo
