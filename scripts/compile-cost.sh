#!/usr/bin/env bash
# What including kpo costs: times, side by side in one run, a one-line translation unit per
# umbrella header (kpo/kpo.hpp and every kpo/<layer>.hpp) next to <Eigen/Dense>, and prints a
# Markdown table (median CPU and wall time of N runs, ratio to <Eigen/Dense>). The figures and
# what they mean are in docs/compile-cost.md.
#
#   scripts/compile-cost.sh [--cxx g++] [--runs 3] [--flags "-O2"] [--time-report] [HEADER...]
#
#   --cxx CXX        compiler to time (default: g++; not the ccache launcher, which would hide it)
#   --runs N         runs per unit; the median is reported (default 3)
#   --flags FLAGS    compile flags (default "-O2"); -std=c++20 and the include paths are added
#   --time-report    also compile each unit once with -ftime-report (GCC) and print its phase
#                    summary (parsing, template instantiation, optimisation and generation)
#   --keep DIR       keep each unit's source and object in DIR (unitN.cpp, unitN.o), e.g. for
#                    clang's -ftime-trace, which writes unitN.json next to the object
#   HEADER...        headers to time instead of the default set (e.g. kpo/robot/pa10.hpp, or
#                    an absolute path such as /tmp/floor.hpp: a header of several includes)
#
# Runs one compiler at a time (the machine is shared), the units round robin; without --keep
# nothing is written outside a temporary directory, which is removed at exit.
set -euo pipefail

cxx=g++
runs=3
flags="-O2"
time_report=0
keep=""
headers=()
while (($#)); do
  case "$1" in
    --cxx) cxx="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --flags) flags="$2"; shift 2 ;;
    --time-report) time_report=1; shift ;;
    --keep) keep="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "compile-cost.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) headers+=("$1"); shift ;;
  esac
done
if ! [[ "$runs" =~ ^[1-9][0-9]*$ ]]; then
  echo "compile-cost.sh: --runs wants a positive integer, got '$runs'" >&2; exit 2
fi
command -v "$cxx" >/dev/null || { echo "compile-cost.sh: compiler '$cxx' not found" >&2; exit 2; }

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
eigen_dir=""
for d in /usr/include/eigen3 /usr/local/include/eigen3; do
  [[ -f "$d/Eigen/Dense" ]] && { eigen_dir="$d"; break; }
done
[[ -n "$eigen_dir" ]] || { echo "compile-cost.sh: Eigen 3 headers not found" >&2; exit 2; }

if ((${#headers[@]} == 0)); then
  headers=("Eigen/Dense" "kpo/kpo.hpp")
  for f in "$root"/include/kpo/*.hpp; do
    h="kpo/$(basename "$f")"
    [[ "$h" == kpo/kpo.hpp ]] || headers+=("$h")
  done
fi

if [[ -n "$keep" ]]; then
  mkdir -p "$keep" && tmp="$(cd "$keep" && pwd)"
else
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
fi

# shellcheck disable=SC2206
flag_array=($flags)
compile() {  # compile <tu> [extra flags...]
  local tu="$1"; shift
  "$cxx" -std=c++20 "${flag_array[@]}" -I"$root/include" -I"$eigen_dir" "$@" \
    -c "$tu" -o "${tu%.cpp}.o"
}

median() {
  sort -g | awk '{ v[NR] = $1 }
    END { printf "%.2f\n", (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

declare -A cpus walls secs wall
TIMEFORMAT="%3U %3S %3R"
i=0
for h in "${headers[@]}"; do
  i=$((i + 1))
  printf '#include <%s>\n' "$h" >"$tmp/unit$i.cpp"
done
# Round robin: run r of every unit before run r+1 of any, so that a change in the machine's load
# during the run affects every unit alike and the ratios stay comparable.
for ((r = 0; r < runs; r++)); do
  i=0
  for h in "${headers[@]}"; do
    i=$((i + 1))
    if ! { time compile "$tmp/unit$i.cpp" 2>"$tmp/err"; } 2>"$tmp/time"; then
      echo "compile-cost.sh: <$h> does not compile:" >&2; head -20 "$tmp/err" >&2; exit 1
    fi
    read -r u s w <"$tmp/time"
    cpus[$h]+="$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }') "
    walls[$h]+="$w "
  done
  echo "  run $((r + 1)) of $runs done" >&2
done
for h in "${headers[@]}"; do
  secs[$h]=$(printf '%s\n' ${cpus[$h]} | median)
  wall[$h]=$(printf '%s\n' ${walls[$h]} | median)
  echo "  <$h>: cpu ${cpus[$h]}s, wall ${walls[$h]}s" >&2
done

base="${secs[Eigen/Dense]:-}"
echo
echo "$("$cxx" --version | head -1), flags: -std=c++20 $flags; $(nproc) cores; median of $runs;" \
     "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
if [[ -n "$base" ]]; then
  echo "| unit | CPU s (user+sys) | × \`<Eigen/Dense>\` | wall s |"
  echo "|---|---:|---:|---:|"
else
  echo "| unit | CPU s (user+sys) | wall s |"
  echo "|---|---:|---:|"
fi
for h in "${headers[@]}"; do
  if [[ -n "$base" ]]; then
    ratio=$(awk -v a="${secs[$h]}" -v b="$base" 'BEGIN { printf "%.1f", a / b }')
    echo "| \`#include <$h>\` | ${secs[$h]} | $ratio | ${wall[$h]} |"
  else
    echo "| \`#include <$h>\` | ${secs[$h]} | ${wall[$h]} |"
  fi
done

if ((time_report)); then
  echo
  echo "-ftime-report (one run each; user CPU seconds of the main phases — the report's own"
  echo "timer calls inflate them, so compare shares, not the seconds above; template"
  echo "instantiation is counted inside parsing and deferred):"
  echo
  echo "| unit | parsing | of which template instantiation | lang. deferred |" \
       "opt and generate | total |"
  echo "|---|---:|---:|---:|---:|---:|"
  i=0
  for h in "${headers[@]}"; do
    i=$((i + 1))
    compile "$tmp/unit$i.cpp" -ftime-report 2>"$tmp/report" || true
    # GCC 12 prints "<phase> : <usr> (<%>) <sys> (<%>) <wall> (<%>) <mem> (<%>)".
    awk -v h="$h" '
      function cpu(line,   f, n) {
        sub(/^[^:]*:/, "", line); gsub(/\([^)]*\)/, "", line); n = split(line, f, " ")
        return (n >= 1) ? sprintf("%.2f", f[1]) : "?"
      }
      /^ *phase parsing/          { p = cpu($0) }
      /^ *template instantiation/ { t = cpu($0) }
      /^ *phase lang. deferred/   { d = cpu($0) }
      /^ *phase opt and generate/ { o = cpu($0) }
      /^ *TOTAL/                  { T = cpu($0) }
      END { printf "| `<%s>` | %s | %s (%.0f %%) | %s | %s | %s |\n",
                   h, p, t, (T > 0) ? 100 * t / T : 0, d, o, T }' "$tmp/report"
  done
fi
