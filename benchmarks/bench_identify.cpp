// Movement primitive identification: the linear production version against the thesis'
// try-every-candidate oracle and against the floor, a plain element-wise pass over the two
// P-data. One transition per move kind on random states of n = 10..10,000 passages, plus the
// degenerate ropes of identical curls / identical R2 folds where every insertion point gives
// the same state. Medians of 5 repetitions. The oracle is O(n²): it runs up to n = 2,000
// (n = 5,000 for the Δn = 2 kinds).
//
// glibc gives freed blocks above 128 KiB back to the kernel, so a call whose scratch or result
// crosses that size page-faults on every call — in a sandboxed VM at ~25 µs a page. main() raises
// M_TRIM_THRESHOLD / M_MMAP_THRESHOLD so the figures measure the algorithm; set
// KPO_BENCH_DEFAULT_MALLOC=1 to measure with glibc's defaults.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kpo/topology.hpp"

namespace {

// A random valid P-data with n passages: a random perfect matching, random levels and signs.
kpo::pdata random_pdata(int n, std::mt19937& g) {
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i + 1;
  std::shuffle(order.begin(), order.end(), g);
  std::vector<int> sigma(static_cast<std::size_t>(n)), attr(static_cast<std::size_t>(n));
  for (std::size_t c = 0; c + 1 < order.size(); c += 2) {
    const int a = order[c], b = order[c + 1];
    const int sign = (g() & 1) ? 1 : -1;
    const kpo::level v = (g() & 2) ? kpo::level::upper : kpo::level::lower;
    sigma[static_cast<std::size_t>(a - 1)] = b;
    sigma[static_cast<std::size_t>(b - 1)] = a;
    attr[static_cast<std::size_t>(a - 1)] = kpo::attr_code(v, sign);
    attr[static_cast<std::size_t>(b - 1)] = kpo::attr_code(kpo::opposite(v), sign);
  }
  return kpo::pdata::from_columns(sigma, attr);
}

// `p` with a type A triangle (all signs +, legal) inserted around its middle segments.
kpo::pdata with_triangle(const kpo::pdata& p) {
  const int s = p.size() / 3 + 1, t = 2 * p.size() / 3 + 1;
  // top strand passages c, c+1; middle d, d+1; bottom e, e+1 (result numbering)
  const int c = s, d = t + 2, e = p.size() + 5;
  const std::array<int, 6> cols{c, c + 1, d, d + 1, e, e + 1};
  const std::array<int, 6> sigma{d, e, c, e + 1, c + 1, d + 1};  // type A: σ(i-1)=j-1 ...
  const std::array<std::uint8_t, 6> attr{3, 3, 4, 3, 4, 4};
  return kpo::detail::insert_columns(p, cols, sigma, attr);
}

enum class kind { r1, r2, r3, cs, ce, curls, folds };
const char* kind_name(kind k) {
  switch (k) {
    case kind::r1:
      return "R1";
    case kind::r2:
      return "R2";
    case kind::r3:
      return "R3";
    case kind::cs:
      return "Cs";
    case kind::ce:
      return "Ce";
    case kind::curls:
      return "curls";
    default:
      return "folds";
  }
}

struct transition {
  kpo::pdata before, after;
};

// A transition of the given kind whose `after` has about n passages.
transition make(kind k, int n) {
  std::mt19937 g(static_cast<unsigned>(n) * 7u + static_cast<unsigned>(k));
  if (k == kind::curls || k == kind::folds) {
    const std::string step = k == kind::curls ? "R1 s=1 first=upper sign=+"
                                              : "R2 s=1 u=1 top=s pairing=antiparallel sign=+";
    const kpo::move m = kpo::parse_move(step);
    const int per = k == kind::curls ? 2 : 4;
    std::vector<int> sigma, attr;
    const kpo::pdata block = kpo::apply(kpo::pdata{}, m);
    for (int c = 0; c < n / per; ++c)
      for (int x = 1; x <= per; ++x) {
        sigma.push_back(block.sigma(x) + c * per);
        attr.push_back(block.attr(x));
      }
    const kpo::pdata before = kpo::pdata::from_columns(sigma, attr);
    return {before, kpo::apply(before, m)};
  }
  if (k == kind::r3) {
    const kpo::pdata before = with_triangle(random_pdata(n - 6, g));
    const auto all = kpo::r3_moves(before);
    return {before, kpo::apply(before, all.front())};
  }
  const int nb = k == kind::r2 ? n - 4 : n - 2;
  const kpo::pdata before = random_pdata(nb, g);
  // The move a third of the way along (R2: from a third to two thirds): the sweeps stop near
  // the move, so a fixed relative position makes the times of different n comparable.
  const int third = nb / 3 + 1;
  kpo::move m;
  if (k == kind::r1) m = kpo::r1_move{third, kpo::level::upper, 1};
  if (k == kind::cs) m = kpo::cs_move{third, kpo::level::lower, -1};
  if (k == kind::ce) m = kpo::ce_move{third, kpo::level::upper, 1};
  if (k == kind::r2) m = kpo::r2_move{third, 2 * nb / 3 + 1, kpo::r2_top::u,
                                      kpo::r2_pairing::antiparallel, 1};
  return {before, kpo::apply(before, m)};
}

// The floor: one element-wise pass over both P-data (σ and attr of every common column).
int elementwise(const kpo::pdata& a, const kpo::pdata& b) {
  const std::size_t n = std::min(a.sigma_row().size(), b.sigma_row().size());
  const int* sa = a.sigma_row().data();
  const int* sb = b.sigma_row().data();
  const std::uint8_t* aa = a.attr_row().data();
  const std::uint8_t* ab = b.attr_row().data();
  int same = 0;
  for (std::size_t c = 0; c < n; ++c) same += (sa[c] == sb[c]) & (aa[c] == ab[c]);
  return same;
}

void bench_fast(benchmark::State& st, kind k) {
  const transition t = make(k, static_cast<int>(st.range(0)));
  std::size_t answers = 0;
  for (auto _ : st) {
    auto r = kpo::identify(t.before, t.after);
    answers = r.size();
    benchmark::DoNotOptimize(r);
  }
  st.counters["answers"] = static_cast<double>(answers);
  if (answers == 0) st.SkipWithError("the transition was not identified");
}

void bench_reference(benchmark::State& st, kind k) {
  const transition t = make(k, static_cast<int>(st.range(0)));
  std::size_t answers = 0;
  for (auto _ : st) {
    auto r = kpo::identify_reference(t.before, t.after);
    answers = r.size();
    benchmark::DoNotOptimize(r);
  }
  st.counters["answers"] = static_cast<double>(answers);
}

void bench_floor(benchmark::State& st, kind k) {
  const transition t = make(k, static_cast<int>(st.range(0)));
  for (auto _ : st) {
    benchmark::DoNotOptimize(t.before);
    benchmark::DoNotOptimize(elementwise(t.before, t.after));
  }
}

// operator== of two equal P-data of n passages (vector compares, i.e. memcmp): the very floor.
void bench_equal(benchmark::State& st) {
  std::mt19937 g(1);
  const kpo::pdata a = random_pdata(static_cast<int>(st.range(0)), g);
  const kpo::pdata b = a;
  for (auto _ : st) {
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(a == b);
  }
}

void sizes(benchmark::internal::Benchmark* b, int max_n) {
  for (const int n : {10, 100, 1000, 2000, 5000, 10000})
    if (n <= max_n) b->Arg(n);
  b->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.05)->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  if (std::getenv("KPO_BENCH_DEFAULT_MALLOC") == nullptr) {
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
  }
  for (const kind k :
       {kind::r1, kind::r2, kind::r3, kind::cs, kind::ce, kind::curls, kind::folds}) {
    const std::string name = kind_name(k);
    sizes(benchmark::RegisterBenchmark(("fast/" + name).c_str(), bench_fast, k), 10000);
    const bool two = k == kind::r1 || k == kind::cs || k == kind::ce;
    sizes(benchmark::RegisterBenchmark(("reference/" + name).c_str(), bench_reference, k),
          two ? 5000 : 2000);
    sizes(benchmark::RegisterBenchmark(("floor/" + name).c_str(), bench_floor, k), 10000);
  }
  sizes(benchmark::RegisterBenchmark("equal", bench_equal), 10000);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
