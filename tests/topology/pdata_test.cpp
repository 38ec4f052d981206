// P-data: validation, text form, reversal, equality and hashing (docs/topology.md#p-data).
#include "kpo/topology/pdata.hpp"

#include <catch2/catch.hpp>
#include <unordered_set>

#include "random_moves.hpp"

using kpo::pdata;

TEST_CASE("Fig. 3.3 round-trips exactly and its accessors match the thesis", "[topology][pdata]") {
  const std::string fig = "1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n";
  const pdata p = pdata::parse(fig);
  CHECK(p.to_string() == fig);
  CHECK(p.size() == 6);
  CHECK(p.crossings() == 3);
  CHECK(p.segments() == 7);
  CHECK(p.sigma(2) == 5);  // thesis §3.3.1: σ(2|P) = 5
  CHECK(p.attr(3) == 2);   // attr(3|P) = 2
  CHECK(p.is_upper(1));
  CHECK(p.sign(1) == +1);
  CHECK(p.sign(2) == -1);
  CHECK(p.vertical(5) == kpo::level::lower);
  CHECK(p.reversed().reversed() == p);
  CHECK(std::unordered_set<pdata>{p, p.reversed(), p}.size() == 2);
}

namespace {

// The message of the invalid_pdata that `text` must raise (fails on any other outcome).
std::string pdata_error(const std::string& text) {
  try {
    (void)pdata::parse(text);
  } catch (const kpo::invalid_pdata& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no exception for:\n" << text);
  return {};
}

}  // namespace

TEST_CASE("bad P-data of every kind throws invalid_pdata naming the column",
          "[topology][pdata][error]") {
  using Catch::Contains;
  // not an involution: σ(1) = 2 but σ(2) = 3
  CHECK_THAT(pdata_error("1 2 3 4\n2 3 4 1\n3 4 3 4\n"),
             Contains("column 1") && Contains("not an involution"));
  // a fixed point
  CHECK_THAT(pdata_error("1 2 3 4\n2 1 3 3\n3 4 3 4\n"),
             Contains("column 3") && Contains("fixed point"));
  // two upper passages at one crossing (and two lower ones)
  CHECK_THAT(pdata_error("1 2 3 4\n2 1 4 3\n3 4 1 3\n"),
             Contains("column 3") && Contains("both upper"));
  CHECK_THAT(pdata_error("1 2\n2 1\n2 4\n"), Contains("column 1") && Contains("both lower"));
  // two signs at one crossing
  CHECK_THAT(pdata_error("1 2 3 4\n2 1 4 3\n3 4 3 2\n"),
             Contains("column 3") && Contains("different signs"));
  // rows of different lengths
  CHECK_THAT(pdata_error("1 2 3 4\n2 1 4 3\n3 4 3\n"),
             Contains("column 4") && Contains("row 3 has 3 columns"));
  CHECK_THAT(pdata_error("1 2 3 4\n2 1 4 3 5\n3 4 3 4\n"), Contains("column 5"));
  // ids not 1..n
  CHECK_THAT(pdata_error("1 3 2 4\n2 1 4 3\n3 4 3 4\n"),
             Contains("column 2") && Contains("id is 3"));
  CHECK_THAT(pdata_error("0 1\n2 1\n3 4\n"), Contains("column 1"));
  // non-numbers
  CHECK_THAT(pdata_error("1 2\n2 x\n3 4\n"), Contains("row 2, column 2") && Contains("'x'"));
  CHECK_THAT(pdata_error("1 2\n2 1\n3 4.0\n"), Contains("column 2") && Contains("'4.0'"));
  CHECK_THAT(pdata_error("1 2\n2 1\n3 99999999999\n"), Contains("column 2"));
  // odd n
  CHECK_THAT(pdata_error("1 2 3\n2 1 3\n3 4 3\n"),
             Contains("column 3") && Contains("odd number of columns"));
  // values out of range
  CHECK_THAT(pdata_error("1 2\n3 1\n3 4\n"), Contains("column 1") && Contains("sigma 3"));
  CHECK_THAT(pdata_error("1 2\n2 1\n3 5\n"), Contains("column 2") && Contains("attr 5"));
  CHECK_THAT(pdata_error("1 2\n2 1\n0 4\n"), Contains("column 1") && Contains("attr 0"));
  // wrong number of rows
  CHECK_THAT(pdata_error("1 2\n2 1\n"), Contains("three data rows"));
  CHECK_THAT(pdata_error("1 2\n2 1\n3 4\n1 2\n"), Contains("more than three"));
  // the column constructors validate too
  const std::vector<int> sigma{2, 1}, attr{3};
  CHECK_THROWS_AS(pdata::from_columns(sigma, attr), kpo::invalid_pdata);
  const std::vector<int> ids{1, 1}, attr2{3, 4};
  CHECK_THROWS_WITH(pdata::from_rows(ids, sigma, attr2), Contains("column 2"));
}

TEST_CASE("text form: comments, blanks and the empty state", "[topology][pdata][example]") {
  const pdata p = pdata::parse("# Fig. 3.3\n\n 1 2 3 4 5 6 \n\t4 5 6 1 2 3\r\n# attr\n3 1 2 4 2 1");
  CHECK(p.to_string() == "1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  CHECK(pdata::parse("").empty());
  CHECK(pdata::parse("# nothing\n\n\n\n").empty());
  CHECK(pdata::parse(pdata{}.to_string()) == pdata{});
  CHECK(pdata{}.reversed() == pdata{});
  CHECK(pdata{}.writhe() == 0);
}

TEST_CASE("reversal worked by hand on Fig. 3.3", "[topology][pdata][example]") {
  // σ'(p) = 7 − σ(7 − p), attr'(p) = attr(7 − p)
  const pdata p = pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  CHECK(p.reversed().to_string() == "1 2 3 4 5 6\n4 5 6 1 2 3\n1 2 4 2 1 3\n");
  CHECK(p.reversed().writhe() == p.writhe());
}

TEST_CASE("random P-data: print/parse round trip, reversal involution, hashing",
          "[topology][pdata][property]") {
  kpo::test::rng g(31337);
  std::unordered_set<pdata> seen;
  for (int trial = 0; trial < 300; ++trial) {
    const pdata p = kpo::test::random_state(g, kpo::test::uniform(g, 0, 30));
    CAPTURE(p);
    CHECK(pdata::parse(p.to_string()) == p);
    CHECK(p.reversed().reversed() == p);
    CHECK(p.reversed().size() == p.size());
    CHECK(p.reversed().writhe() == p.writhe());
    CHECK(std::hash<pdata>{}(p) == std::hash<pdata>{}(pdata::parse(p.to_string())));
    seen.insert(p);
  }
  CHECK(seen.size() > 250);  // the generator really varies its states
}
