#!/usr/bin/env bash
# Installs what kpo's build, tests and demo need on Debian 12 (as root), or prints the exact
# command to run when not root. Optional peers for the benchmarks: pass --bench; clang and
# libFuzzer for scripts/fuzz.sh: --fuzz.
set -euo pipefail
# libqhull-dev: Debian's MuJoCo CMake package names /usr/include/libqhull_r as an include
# directory of mujoco::mujoco without depending on the package that provides it.
pkgs=(cmake ninja-build g++ libeigen3-dev catch2 libpng-dev nlohmann-json3-dev ccache libmujoco-dev libqhull-dev)
if [[ "${1:-}" == "--bench" ]]; then
  pkgs+=(libbenchmark-dev libopencv-contrib-dev liborocos-kdl-dev regina-normal-dev)
fi
if [[ "${1:-}" == "--fuzz" ]]; then  # scripts/fuzz.sh: clang with libFuzzer
  pkgs+=(clang libclang-rt-14-dev)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then exit 0; fi
if [[ $(id -u) -eq 0 ]]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "kpo needs: ${missing[*]}. Run as root:" >&2
  echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi
