#!/usr/bin/env bash
# The interactive viewer in a real browser: Debian's chromium, headless, loads the page made by
# `poegrasp view`, must log no console error, steps to the second grasp with a key press, and
# its screenshot must not be blank. Exit 77 (skipped) if chromium or node is absent.
# Usage: browser_test.sh POEGRASP MAKE_VIZ_FIXTURE WORKDIR [SCREENSHOT]
set -euo pipefail
bin=$1; mk=$2; dir=$3; shot=${4:-$3/viewer.png}
chromium=${POEGRASP_CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
if ! command -v node > /dev/null; then echo "viz_browser: SKIPPED: node is not installed (apt-get install nodejs)"; exit 77; fi
if [ -z "$chromium" ]; then echo "viz_browser: SKIPPED: chromium is not installed (apt-get install chromium)"; exit 77; fi
rm -rf "$dir" && mkdir -p "$dir"
"$mk" "$dir"
"$bin" view --grasps "$dir/grasps.json" --procedural mug --out "$dir/viewer.html"
node "$(dirname "$0")/browser_test.mjs" "$chromium" "$dir/viewer.html" "$shot" "$dir/profile"
