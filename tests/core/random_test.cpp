// The library's engine draws the bits of std::mt19937_64 without including <random>
// (docs/compile-cost.md): the same words for any seed, so every seeded result stays what it was.
#include "kpo/core/random.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <random>

TEST_CASE("random_engine draws the words of std::mt19937_64 for any seed", "[core]") {
  for (const std::uint64_t seed :
       {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{5489}, std::uint64_t{123456789},
        std::uint64_t{0x9e3779b97f4a7c15}, ~std::uint64_t{0}}) {
    CAPTURE(seed);
    std::mt19937_64 reference(seed);
    kpo::random_engine engine(seed);
    std::uint64_t mismatches = 0;
    for (int i = 0; i < 2000; ++i)  // > 6 twists of the 312-word state
      if (engine.bits() != reference()) ++mismatches;
    CHECK(mismatches == 0);
  }
}

TEST_CASE("the engine's 10000th word from seed 5489 is the one the C++ standard fixes", "[core]") {
  kpo::random_engine engine(5489);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = engine();
  CHECK(x == 9981545732273789042ull);
}
