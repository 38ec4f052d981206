// Alexander polynomial (Conway-normalised) and determinant of classical diagrams
// (docs/invariants.md#alexander).
#include "kpo/topology/alexander.hpp"

#include <catch2/catch.hpp>

#include "kpo/topology/closure.hpp"
#include "kpo/topology/jones.hpp"
#include "kpo/topology/knot_table.hpp"

using kpo::laurent;

TEST_CASE("alexander: small knots", "[topology][alexander][example]") {
  const auto t = kpo::find_knot("3_1")->diagram();
  CHECK(kpo::alexander(t) == laurent::parse("t^-1 - 1 + t"));
  CHECK(kpo::alexander(t.mirror()) == kpo::alexander(t));
  CHECK(kpo::knot_determinant(t) == 3);
  CHECK(kpo::alexander(kpo::find_knot("4_1")->diagram()) == laurent::parse("-t^-1 + 3 - t"));
  CHECK(kpo::alexander(kpo::find_knot("5_2")->diagram()) == laurent::parse("2t^-1 - 3 + 2t"));
  CHECK(kpo::knot_determinant(kpo::find_knot("5_2")->diagram()) == 7);
  CHECK(kpo::alexander(kpo::closed_diagram{}) == laurent::constant(1));
  const auto curl = kpo::virtual_closure(kpo::pdata::parse("1 2\n2 1\n3 4\n"));
  CHECK(kpo::alexander(curl) == laurent::constant(1));
  const auto overhand = kpo::pdata::parse("1 2 3 4\n3 4 1 2\n4 3 3 4\n");
  CHECK(kpo::alexander(kpo::under_closure(overhand)) == laurent::constant(1));
  CHECK(kpo::alexander(kpo::over_closure(overhand)) == laurent::parse("t^-1 - 1 + t"));
}

TEST_CASE("alexander: normalised, and |V(-1)| is the determinant",
          "[topology][alexander][property]") {
  for (const auto& e : kpo::knot_table()) {
    if (e.crossing_number() > 9) continue;
    const auto d = e.diagram();
    const laurent a = kpo::alexander(d);
    CAPTURE(e.name());
    CHECK(a.is_symmetric());
    CHECK(a.value_at(1) == 1);
    CHECK(a == e.alexander());
    const std::int64_t v = e.jones().value_at(-1);
    CHECK(kpo::knot_determinant(d) == (v < 0 ? -v : v));
  }
}

TEST_CASE("alexander: Conway normalisation of KnotInfo's representatives",
          "[topology][alexander][example]") {
  CHECK(kpo::conway_normalised(laurent::parse("1-3*t+t^2")) == laurent::parse("-t^-1 + 3 - t"));
  CHECK(kpo::conway_normalised(laurent::parse("-t^3+t^4-t^5")) == laurent::parse("t^-1 - 1 + t"));
  CHECK_THROWS_AS(kpo::conway_normalised(laurent::parse("1+t")), kpo::invalid_input);
  CHECK_THROWS_AS(kpo::conway_normalised(laurent::parse("1+t^2")), kpo::invalid_input);
  CHECK_THROWS_AS(kpo::conway_normalised(laurent{}), kpo::invalid_input);
}

TEST_CASE("alexander: virtual diagrams are rejected", "[topology][alexander][error]") {
  const auto virt =
      kpo::virtual_closure(kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n2 3 4 1 4 3\n"));
  CHECK_THROWS_WITH(kpo::alexander(virt), Catch::Contains("virtual"));
}

TEST_CASE("alexander: modular primes are primes", "[topology][alexander][example]") {
  for (std::size_t k = 0; k < 8; ++k) {
    const std::uint32_t p = kpo::detail::modular_prime(k);
    CHECK(p < (1u << 31));
    for (std::uint32_t q = 2; q * q <= p; ++q) REQUIRE(p % q != 0);
    if (k > 0) CHECK(p < kpo::detail::modular_prime(k - 1));
  }
}
