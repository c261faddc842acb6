#!/usr/bin/env bash
# The render, view and plot commands end to end, and their exit codes for bad input.
# Usage: cli_test.sh POEGRASP MAKE_VIZ_FIXTURE WORKDIR
set -uo pipefail
bin=$1; mk=$2; dir=$3
rm -rf "$dir" && mkdir -p "$dir"
fail=0
check() {  # check NAME EXPECTED_RC EXPECTED_TEXT -- command...
  local name=$1 want=$2 text=$3; shift 4
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [ "$rc" != "$want" ]; then echo "FAIL $name: exit $rc, wanted $want: $out"; fail=1; return; fi
  if [ -n "$text" ] && ! grep -qF -- "$text" <<< "$out"; then echo "FAIL $name: no '$text' in: $out"; fail=1; return; fi
  echo "ok   $name"
}
isPng() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
"$mk" "$dir" || { echo "FAIL fixture"; exit 1; }
G="$dir/grasps.json"
check render-top 0 "" -- "$bin" render --grasps "$G" --top 2 --procedural mug --width 320 --height 240 --out "$dir/top.png"
isPng "$dir/top.png" || { echo "FAIL top.png is not a PNG"; fail=1; }
check render-rank 0 "" -- "$bin" render --grasps "$G" --rank 2 --view front --no-cloud --out "$dir/rank2.png"
check render-bad-view 2 "'back' is not one of front, top, side, iso" -- "$bin" render --grasps "$G" --view back --out "$dir/x.png"
check render-bad-rank 2 "has only 2 grasps" -- "$bin" render --grasps "$G" --rank 5 --out "$dir/x.png"
check render-missing 2 "missing.json" -- "$bin" render --grasps "$dir/missing.json" --out "$dir/x.png"
check view 0 "" -- "$bin" view --grasps "$G" --procedural mug --out "$dir/viewer.html"
grep -q 'id="poegrasp-scene"' "$dir/viewer.html" || { echo "FAIL viewer.html has no scene"; fail=1; }
check view-no-bundle 2 "scripts/build-viewer" -- "$bin" view --grasps "$G" --bundle "$dir/none.js" --out "$dir/v2.html"
[ -e "$dir/v2.html" ] && { echo "FAIL view wrote a page without a bundle"; fail=1; }
check plot-model-missing 2 "nomodel.json" -- "$bin" plot-model --model "$dir/nomodel.json" --out-dir "$dir/plots"
if [ "$fail" != 0 ]; then echo "viz_cli: FAILED"; exit 1; fi
echo "viz_cli: all passed"
