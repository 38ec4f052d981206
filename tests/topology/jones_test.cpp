// Kauffman bracket (state sum and production programme) and the Jones polynomial
// (docs/invariants.md#jones).
#include "kpo/topology/jones.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "kpo/topology/bracket.hpp"
#include "kpo/topology/closure.hpp"
#include "kpo/topology/knot_table.hpp"

using kpo::closed_diagram;
using kpo::laurent;
using kpo::pdata;

namespace {
// Any signed Gauss code with m crossings (mostly virtual once m ≥ 3).
pdata random_gauss_code(int m, std::mt19937& rng) {
  std::vector<int> order(static_cast<std::size_t>(2 * m));
  std::iota(order.begin(), order.end(), 1);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> sigma(order.size()), attr(order.size());
  for (std::size_t c = 0; c < static_cast<std::size_t>(m); ++c) {
    const auto a = static_cast<std::size_t>(order[2 * c] - 1);
    const auto b = static_cast<std::size_t>(order[2 * c + 1] - 1);
    sigma[a] = static_cast<int>(b) + 1;
    sigma[b] = static_cast<int>(a) + 1;
    const int sign = (rng() & 1u) ? 1 : -1;
    const bool a_up = (rng() & 2u) != 0;
    attr[a] = kpo::attr_code(a_up ? kpo::level::upper : kpo::level::lower, sign);
    attr[b] = kpo::attr_code(a_up ? kpo::level::lower : kpo::level::upper, sign);
  }
  return pdata::from_columns(sigma, attr);
}
}  // namespace

TEST_CASE("bracket: the trefoil and the figure eight", "[topology][jones][example]") {
  const closed_diagram right = kpo::find_knot("3_1")->diagram();
  // f(A) = A^-4 + A^-12 - A^-16 and V(t) = t + t^3 - t^4 (docs/topology.md#crossing-sign).
  CHECK(kpo::normalised_bracket_state_sum(right) == laurent::parse("A^-4 + A^-12 - A^-16", "A"));
  CHECK(kpo::normalised_bracket(right) == kpo::normalised_bracket_state_sum(right));
  CHECK(kpo::jones(right) == laurent::parse("t + t^3 - t^4"));
  CHECK(kpo::jones_state_sum(right) == kpo::jones(right));
  CHECK(kpo::jones(right.mirror()) == laurent::parse("t^-1 + t^-3 - t^-4"));
  CHECK(kpo::jones(kpo::find_knot("4_1")->diagram()) ==
        laurent::parse("t^-2 - t^-1 + 1 - t + t^2"));
  CHECK(kpo::kauffman_bracket(right) == kpo::kauffman_bracket_state_sum(right));
}

TEST_CASE("bracket: the unknot and the empty rope give 1", "[topology][jones][example]") {
  const laurent one = laurent::constant(1);
  CHECK(kpo::normalised_bracket(closed_diagram{}) == one);
  CHECK(kpo::normalised_bracket_state_sum(closed_diagram{}) == one);
  CHECK(kpo::jones(closed_diagram{}) == one);
  for (const char* attr : {"1 2", "2 1", "3 4", "4 3"}) {  // curls: writhe ±1, still the unknot
    const auto d = kpo::virtual_closure(pdata::parse(std::string("1 2\n2 1\n") + attr));
    CHECK(kpo::normalised_bracket(d) == one);
    CHECK(kpo::jones(d) == one);
    CHECK(kpo::kauffman_bracket(d) != one);  // the raw bracket sees the curl
  }
  // The overhand knot pushed down (under closure) is an unknot drawn with 3 crossings.
  const pdata overhand = pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  CHECK(kpo::jones(kpo::under_closure(overhand)) == one);
}

TEST_CASE("bracket: production programme equals the state sum on random Gauss codes",
          "[topology][jones][property]") {
  std::mt19937 rng(7);
  for (int it = 0; it < 150; ++it) {
    const int m = it % 13;
    const pdata p = random_gauss_code(m, rng);
    const closed_diagram d = kpo::virtual_closure(p);
    CAPTURE(p);
    CHECK(kpo::kauffman_bracket(d) == kpo::kauffman_bracket_state_sum(d));
  }
}

TEST_CASE("bracket: production programme equals the state sum on table knots",
          "[topology][jones][property]") {
  std::mt19937 rng(11);
  for (const auto& e : kpo::knot_table()) {
    if (rng() % 4 != 0) continue;  // a quarter of the table keeps the test short
    const closed_diagram d = e.diagram();
    CAPTURE(e.name());
    CHECK(kpo::normalised_bracket(d) == kpo::normalised_bracket_state_sum(d));
    CHECK(kpo::jones(d) == e.jones());
  }
}

TEST_CASE("bracket: the width of the production programme", "[topology][jones][example]") {
  CHECK(kpo::bracket_width(closed_diagram{}) == 0);
  const closed_diagram t = kpo::find_knot("3_1")->diagram();
  CHECK(kpo::bracket_width(t) == 4);
  // A long chain of curls stays narrow.
  pdata chain;
  std::vector<int> sigma, attr;
  for (int k = 0; k < 30; ++k) {
    sigma.push_back(2 * k + 2);
    sigma.push_back(2 * k + 1);
    attr.push_back(3);
    attr.push_back(4);
  }
  const closed_diagram curls = kpo::virtual_closure(pdata::from_columns(sigma, attr));
  CHECK(kpo::bracket_width(curls) <= 4);
  CHECK(kpo::normalised_bracket(curls) == laurent::constant(1));
}

TEST_CASE("bracket: errors", "[topology][jones][error]") {
  std::mt19937 rng(3);
  pdata virt;
  do virt = random_gauss_code(5, rng);
  while (kpo::virtual_closure(virt).is_classical());
  CHECK_THROWS_AS(kpo::jones(kpo::virtual_closure(virt)), kpo::invalid_input);
  CHECK_THROWS_AS(kpo::jones_state_sum(kpo::virtual_closure(virt)), kpo::invalid_input);
  CHECK_THROWS_AS(kpo::kauffman_bracket_state_sum(kpo::virtual_closure(random_gauss_code(41, rng))),
                  kpo::invalid_input);
}

TEST_CASE("bracket: the 128-bit path of the programme agrees with the int64 path",
          "[topology][jones][property]") {
  // The int64 run refuses once its proven coefficient bound passes the limit; with a tiny
  // limit it refuses at once, and the 128-bit run must give the same polynomial.
  std::mt19937 rng(5);
  for (int it = 0; it < 20; ++it) {
    const closed_diagram d = kpo::virtual_closure(random_gauss_code(3 + it % 9, rng));
    const auto plan = kpo::detail::make_bracket_plan(kpo::detail::crossing_table(d));
    int lo64 = 0, lo128 = 0;
    std::vector<std::int64_t> c64;
    std::vector<kpo::detail::int128> c128;
    CHECK_FALSE(kpo::detail::run_bracket_plan<std::int64_t>(plan, 4.0, lo64, c64));
    REQUIRE(kpo::detail::run_bracket_plan<std::int64_t>(plan, 0x1p62, lo64, c64));
    REQUIRE(kpo::detail::run_bracket_plan<kpo::detail::int128>(plan, 0x1p125, lo128, c128));
    CHECK(kpo::detail::divide_by_loop(lo128, c128) == kpo::detail::divide_by_loop(lo64, c64));
    CHECK(kpo::detail::divide_by_loop(lo64, c64) == kpo::kauffman_bracket_state_sum(d));
  }
}
