#!/usr/bin/env bash
# The viewer in a real browser: makes the quick hallway run (simulate, map, colour, score),
# serves it with `evgrid view --port 0` and lets drive_viewer.mjs check the page in Debian's
# chromium. Exit 77 (ctest: skipped) when node, chromium or the built page is missing.
#   browser_test.sh EVGRID WEB_DIR OUT_DIR
set -euo pipefail
evgrid=$1 web=$2 out=$3
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
chromium="${EVG_CHROMIUM:-/usr/bin/chromium}"
skip() { echo "SKIPPED: $*"; exit 77; }
command -v node >/dev/null || skip "node is not installed (scripts/install-deps installs it)"
[ -x "$chromium" ] || skip "no chromium at $chromium (scripts/install-deps installs it)"
[ -f "$web/index.html" ] || skip "the viewer page is not built ($web: node or npm were missing)"

rm -rf "$out"
mkdir -p "$out"
run="$out/run"
"$evgrid" simulate "$root/scenes/hallway.scene" --quick --out "$run/dataset" --no-pictures >"$out/simulate.log" 2>&1
"$evgrid" map "$run/dataset" --out "$run/map.evg" >"$out/map.log" 2>&1
"$evgrid" render "$run/map.evg" --dataset "$run/dataset" --colours-out "$run/map.colour.evc" >"$out/render.log" 2>&1
"$evgrid" score "$run/map.evg" --truth "$run/dataset" --json "$run/scores.json" >"$out/score.log" 2>&1

"$evgrid" view "$run" --port 0 >"$out/view.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1 300); do
  url=$(grep -o 'http://127\.0\.0\.1:[0-9]*/' "$out/view.log" || true)
  [ -n "$url" ] && break
  kill -0 "$server" 2>/dev/null || { cat "$out/view.log"; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { echo "evgrid view printed no address"; cat "$out/view.log"; exit 1; }
echo "serving at $url"
node "$here/drive_viewer.mjs" check --url "$url" --run "$run" --chromium "$chromium" \
  --screenshots "$out/screenshots"
kill -INT "$server"
wait "$server"  # Ctrl-C stops the server cleanly (exit 0) and removes its scratch folder
echo "the server stopped on SIGINT"
