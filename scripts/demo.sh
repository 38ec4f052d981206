#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds the kpo tool and the example
# programs it feeds on, and runs the main job end to end on bundled, generated inputs. Every
# picture lands in build/demo/ (open the .svg files in a browser).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset dev >/dev/null
targets=(kpo example_20_render_rope)
[[ -f examples/30_demonstrations.cpp ]] && targets+=(example_30_demonstrations)
cmake --build --preset dev --target "${targets[@]}"
kpo="$PWD/build/dev/examples/kpo"
out=build/demo
rm -rf "$out" && mkdir -p "$out" && cd "$out"

echo "== 1. vision: a rendered frame (RGB + height) of a random rope -> K-data -> P-data"
../dev/examples/example_20_render_rope >/dev/null
"$kpo" kdata --rgb rope_rgb.png --height rope_height.png --camera rope_camera.json \
  --debug stages --json >kdata.json
"$kpo" kdata --rgb rope_rgb.png --height rope_height.png --camera rope_camera.json >rope.pdata
cat rope.pdata
echo "   stage pictures: $out/stages/ ; ground truth drawn in $out/rope_kdata.svg"

echo "== 2. topology: which knot is it, closing the ends over / under?"
"$kpo" invariants rope.pdata

echo "== 3. the thesis' Fig. 3.3 state; a Cross move of the end terminal over segment 2"
"$kpo" apply ../../examples/data/fig3_3.pdata "Ce s=2 terminal=over sign=+" | tee after.pdata
echo "   identified as:"
"$kpo" identify ../../examples/data/fig3_3.pdata after.pdata

if [[ -x ../dev/examples/example_30_demonstrations ]] && "$kpo" help | grep -q "^  kpo plan"; then
  echo "== 4. planning: an overhand knot demonstrated in frames -> a plan of Cross moves"
  ../dev/examples/example_30_demonstrations >/dev/null
  frames=()
  for rgb in overhand_*_rgb.png; do frames+=("$rgb:${rgb%_rgb.png}_height.png"); done
  "$kpo" plan --camera camera.json --svg overhand_plan.svg "${frames[@]}"
  echo "   the plan drawn on the states: $out/overhand_plan.svg"
fi

echo "== 5. the PA10-7C arm: grasp pose above the table, hand pointing down"
"$kpo" pa10 ik --position 0.5 0.2 0.1 --rotation 1 0 0 0 -1 0 0 0 -1
echo "== 6. the closed loop: both simulated PA10s try to tie the overhand knot, seeing the rope through a camera"
rc=0
"$kpo" demo --knot overhand --out closed_loop || rc=$?
[[ $rc -eq 2 ]] && echo "   (kpo demo needs MuJoCo: scripts/install-deps.sh installs libmujoco-dev)"
[[ $rc -eq 1 ]] && echo "   not tied (exit 1): the report and docs/closed-loop.md say which step failed and why"
[[ $rc -ne 2 ]] && echo "   every frame, path, trajectory and decision: $out/closed_loop/report.html"
echo "demo done: pictures in $out/"
