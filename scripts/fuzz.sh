#!/usr/bin/env bash
# Builds kpo's libFuzzer harnesses (tests/fuzz/) with clang in build/fuzz and runs each for
# SECONDS (default 60) from its seed corpus, one after the other:
#   scripts/fuzz.sh [SECONDS] [NAME...]        e.g. scripts/fuzz.sh 600 png plan_json
# New interesting inputs go to build/fuzz/corpus/<name>/ (not the repository); a finding is
# saved as build/fuzz/findings/<name>-crash-… and the script exits 1. Without clang and
# libFuzzer it tries scripts/install-deps.sh --fuzz, and skips with a message if that fails.
# KPO_FUZZ_JOBS sets the build's parallelism (default 1); KPO_FUZZ_SEED fixes libFuzzer's seed
# (default 0: a new one each run), so that CI's short run does the same work every time.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
all=(pdata_text move_text pdata_json camera_json kdata_json plan_json png vision_frame pa10_ik)
names=("$@")
((${#names[@]})) || names=("${all[@]}")

find_clang() {
  for c in clang++ clang++-14 clang++-15 clang++-16; do
    if command -v "$c" >/dev/null &&
       echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
         "$c" -x c++ -fsanitize=fuzzer -o /dev/null - 2>/dev/null; then
      echo "$c"
      return 0
    fi
  done
  return 1
}
cxx="$(find_clang || true)"
if [[ -z "$cxx" ]]; then
  scripts/install-deps.sh --fuzz >&2 || true
  cxx="$(find_clang || true)"
fi
if [[ -z "$cxx" ]]; then
  echo "scripts/fuzz.sh: skipping the fuzzers: no clang++ with libFuzzer (-fsanitize=fuzzer)." >&2
  echo "  Debian 12: apt-get install clang libclang-rt-14-dev" >&2
  exit 0
fi
scripts/install-deps.sh
cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DKPO_BUILD_FUZZERS=ON -DKPO_BUILD_TESTS=OFF \
  -DKPO_BUILD_EXAMPLES=OFF >/dev/null
targets=()
for n in "${names[@]}"; do targets+=("kpo_fuzz_$n"); done
cmake --build build/fuzz -j"${KPO_FUZZ_JOBS:-1}" --target "${targets[@]}"
mkdir -p build/fuzz/findings
status=0
for n in "${names[@]}"; do
  mkdir -p "build/fuzz/corpus/$n"
  echo "== fuzzing $n for ${seconds}s"
  if ! ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1}" \
      "build/fuzz/tests/fuzz/kpo_fuzz_$n" -max_total_time="$seconds" -seed="${KPO_FUZZ_SEED:-0}" -timeout=30 \
        -rss_limit_mb=2560 -max_len=8192 -print_final_stats=1 \
        -artifact_prefix="build/fuzz/findings/$n-" \
        "build/fuzz/corpus/$n" "tests/fuzz/corpus/$n" 2> "build/fuzz/$n.log"; then
    echo "!! $n: a finding (see build/fuzz/$n.log and build/fuzz/findings/)" >&2
    tail -n 40 "build/fuzz/$n.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "build/fuzz/$n.log" | tail -n 2
  fi
done
exit "$status"
