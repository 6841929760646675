#!/usr/bin/env bash
# The viewer in a real browser: solve a shipped sequence, write its page with `ctamp view`,
# open it in headless Chromium at two animation times and check that
#  * the page reports "ok" in its status line and logs no error,
#  * the robot is drawn (robot shapes > 0, non-background pixels in the 3-D view),
#  * the two screenshots of the 3-D view differ;
# then the page of a rejected sequence: status ok, the culprit object drawn in red, the reason
# and the locations in the data; in every page no robot shape under the panel.
#
# Usage: viewer_test.sh CTAMP SOURCE_DIR [WORK_DIR]   (CTest: LABELS e2e;viewer)
set -euo pipefail

ctamp=$(realpath "$1")
source_dir=$(realpath "$2")
work=${3:-$(mktemp -d)}
mkdir -p "$work"
work=$(realpath "$work")
cd "$work"
png_stats="python3 $source_dir/tests/viewer/png_stats.py"
failures=0
passes=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1
  shift
  if "$@"; then
    echo "ok: $name"
    passes=$((passes + 1))
  else
    echo "FAIL: $name"
    failures=$((failures + 1))
  fi
}

chromium=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$chromium" ]]; then
  echo "FAIL: chromium not found (scripts/setup.sh installs Debian's chromium)"
  exit 1
fi

# Coarse maps: enough for the filter and quick to build; kept between runs until the binary
# changes.
if [[ ! -s maps.ctkm || "$ctamp" -nt maps.ctkm ]]; then
  "$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out maps.ctkm --quiet >/dev/null
fi

# A solved plan: the stacking sequence, or pick_place while stacking does not solve (DFS
# exhausts its 20 s on stacking with these coarse maps as of this writing).
solved=""
for name in stacking pick_place; do
  if "$ctamp" solve --scene "$name" --sequence "$name" --algorithm dfs --maps maps.ctkm --time-limit 20 \
      --out solution.json >solve.log 2>&1; then
    solved=$name
    break
  fi
done
if [[ -z "$solved" ]]; then
  cat solve.log
  echo "FAIL: neither stacking nor pick_place solved"
  exit 1
fi
echo "solved: $solved"
"$ctamp" view solution.json --filter --maps maps.ctkm --out plan.html

# One page, one time: screenshot (WIDTHxHEIGHT) and the browser's log.
window=1000,700
panel=370  # the panel's right edge in pixels: only the 3-D view right of it is compared
shoot() {  # shoot HTML FRAGMENT PNG
  local profile
  profile=$(mktemp -d)
  timeout 180 "$chromium" --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader \
    --disable-background-networking --disable-component-update --disable-sync --no-first-run \
    --disable-dev-shm-usage --user-data-dir="$profile" --enable-logging=stderr --v=0 \
    --virtual-time-budget=10000 --window-size=$window --hide-scrollbars \
    --screenshot="$3" "file://$work/$1#$2" >"$3.log" 2>&1 </dev/null || true
  rm -rf "$profile"
}
status_of() {  # the last status the page logged
  grep -o 'ctamp-viewer status: [^"]*' "$1" | tail -1 | sed 's/ctamp-viewer status: //'
}
no_errors() {  # no error the page or three.js logged, no uncaught exception
  ! grep -E 'CONSOLE.*(Uncaught|THREE\.)|ctamp-viewer status: error' "$1"
}

shoot plan.html "t=0" t0.png
shoot plan.html "u=0.5" t1.png
for shot in t0 t1; do
  status=$(status_of $shot.png.log)
  echo "$shot: status '$status'"
  check "$shot: page status ok" test "${status%% *}" = ok
  check "$shot: no console errors" no_errors $shot.png.log
  check "$shot: screenshot written" test -s $shot.png
  robot=$(sed -n 's/.*robot=\([0-9]*\).*/\1/p' <<<"$status")
  check "$shot: robot shapes drawn ($robot)" test "${robot:-0}" -gt 0
  under=$(sed -n 's/.*under_panel=\([0-9]*\).*/\1/p' <<<"$status")
  check "$shot: no robot shape under the panel (${under:-none})" test "${under:-1}" -eq 0
  if [[ -s $shot.png ]]; then
    stats=$($png_stats stats $shot.png --left $panel)
    echo "$shot: $stats"
    drawn=$(python3 -c "import json,sys; print(int(json.loads(sys.argv[1])['non_background'] > 0.05))" "$stats")
    check "$shot: more than 5% of the view is not background" test "$drawn" = 1
  fi
done
if [[ -s t0.png && -s t1.png ]]; then
  d=$($png_stats diff t0.png t1.png --left $panel)
  echo "t0 vs t1: $d"
  differ=$(python3 -c "import json,sys; print(int(json.loads(sys.argv[1])['differ'] > 0.002))" "$d")
  check "the two times differ in the 3-D view" test "$differ" = 1
fi
grep -q 't=0.000' <(status_of t0.png.log) && check "t=0 sets the time" true ||
  check "t=0 sets the time" false

# A rejected sequence: pick_place with cup2 at the far right end of the table, out of the left
# arm's reach.
set +e
"$ctamp" solve --scene pick_place --sequence pick_place --algorithm saf --maps maps.ctkm \
  --object cup2=1.10,-0.7,0.8,0 --out rejected.json >rejected.log 2>&1
rc=$?
set -e
check "the moved cup makes solve reject (exit 1)" test $rc -eq 1
if [[ -s rejected.json ]]; then
  "$ctamp" view rejected.json --object cup2=1.10,-0.7,0.8,0 --out rejected.html
  shoot rejected.html "t=0" rejected.png
  status=$(status_of rejected.png.log)
  echo "rejected: status '$status'"
  check "rejected: page status ok" test "${status%% *}" = ok
  check "rejected: no console errors" no_errors rejected.png.log
  under=$(sed -n 's/.*under_panel=\([0-9]*\).*/\1/p' <<<"$status")
  check "rejected: no robot shape under the panel (${under:-none})" test "${under:-1}" -eq 0
  check "rejected: culprit named in the page" grep -q '"culprit":{"action":3' rejected.html
  check "rejected: the reason is in the page" grep -q '"reason":"[^"]' rejected.html
  check "rejected: the locations are in the page" grep -q '"locations":\[{"body":"table"' rejected.html
  if [[ -s rejected.png ]]; then
    stats=$($png_stats stats rejected.png --left $panel)
    echo "rejected: $stats"
    red=$(python3 -c "import json,sys; print(int(json.loads(sys.argv[1])['red'] > 0.0001))" "$stats")
    check "rejected: the culprit object is drawn in red" test "$red" = 1
  fi
fi

# Bad input: exit code 2 and one message naming the file.
expect_bad_input() {  # expect_bad_input NAME ARGS...
  local name=$1 rc=0
  shift
  "$ctamp" view "$@" >bad.out 2>bad.err || rc=$?
  check "bad input: $name (exit $rc, $(head -c 120 bad.err))" test $rc -eq 2
}
echo '{"format": "something else"}' >not_a_solution.json
echo '{"format": ' >broken.json
expect_bad_input "missing solution file" no_such_solution.json --out bad.html
expect_bad_input "not a solution" not_a_solution.json --out bad.html
expect_bad_input "malformed JSON" broken.json --out bad.html
expect_bad_input "negative speed" solution.json --out bad.html --speed -1
expect_bad_input "unknown scene" solution.json --out bad.html --scene no_such_scene

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
