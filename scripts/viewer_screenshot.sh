#!/usr/bin/env bash
# Regenerates docs/images/viewer.png, the picture of the viewer in the README and
# docs/viewer.md, from what `make demo` writes, so that it always shows the shipped stacking
# sequence as the current code solves and draws it.
#
#   scripts/viewer_screenshot.sh [BUILD_DIR] [OUT_PNG]
#     BUILD_DIR  the build tree holding the `ctamp` binary (default: build)
#     OUT_PNG    where the picture goes (default: docs/images/viewer.png)
#
# Runs `BUILD_DIR/ctamp demo --out TMP` (the maps come from the cache, built on first use, as
# for `make demo`), then opens TMP/plan.html in headless Chromium (software WebGL, the flags of
# tests/viewer/viewer_test.sh) at SCREENSHOT_FRAGMENT (default `u=0.62&boxes=1`: during the
# stack of the second cup, TCP boxes on), 1200x720 pixels, and checks that the page reported
# "ok" before it copies the picture into place. Needs chromium (scripts/setup.sh installs it).
set -euo pipefail

source_dir=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$source_dir/build}")
out=$(realpath -m "${2:-$source_dir/docs/images/viewer.png}")
fragment=${SCREENSHOT_FRAGMENT:-u=0.62&boxes=1}
window=${SCREENSHOT_WINDOW:-1200,720}

ctamp="$build/ctamp"
[[ -x "$ctamp" ]] || { echo "viewer_screenshot: no $ctamp (run make build first)" >&2; exit 2; }
chromium=$(command -v chromium || command -v chromium-browser || true)
[[ -n "$chromium" ]] || { echo "viewer_screenshot: chromium not found (scripts/setup.sh)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$ctamp" demo --out "$work/demo" >"$work/demo.log" 2>&1 || {
  cat "$work/demo.log" >&2
  echo "viewer_screenshot: ctamp demo failed" >&2
  exit 1
}
mkdir "$work/profile"
timeout 180 "$chromium" --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader \
  --disable-background-networking --disable-component-update --disable-sync --no-first-run \
  --disable-dev-shm-usage --user-data-dir="$work/profile" --enable-logging=stderr --v=0 \
  --virtual-time-budget=10000 --window-size="$window" --hide-scrollbars \
  --screenshot="$work/viewer.png" "file://$work/demo/plan.html#$fragment" \
  >"$work/chromium.log" 2>&1 </dev/null || true
status=$(grep -o 'ctamp-viewer status: [^"]*' "$work/chromium.log" | tail -1 |
  sed 's/ctamp-viewer status: //' || true)
if [[ "${status%% *}" != ok || ! -s "$work/viewer.png" ]]; then
  cat "$work/chromium.log" >&2
  echo "viewer_screenshot: the page did not report ok (status '$status')" >&2
  exit 1
fi
mkdir -p "$(dirname "$out")"
cp "$work/viewer.png" "$out"
echo "viewer_screenshot: $out ($status; $(grep -m1 'plan.html' "$work/demo.log" | sed 's/^ *//'))"
