#!/usr/bin/env bash
# The JSON results of `ctamp solve` and `ctamp filter` against docs/formats/results.md: the
# keys each prints are exactly those its table lists (read from the doc, so that the doc and
# the output cannot drift), and the two speak one vocabulary (a culprit, times in seconds).
# Usage: bash results_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# keys_match FORMAT JSON-FILE: the top-level keys of the JSON equal the keys the table of the
# section "... format `FORMAT`" of results.md lists (every `key` in its first column).
keys_match() {
  python3 - "$src/docs/formats/results.md" "$1" "$2" <<'PY' || fail "$1: keys differ from results.md"
import json, re, sys
doc, fmt, out = sys.argv[1], sys.argv[2], sys.argv[3]
section, listed = None, set()
for line in open(doc):
    if line.startswith("## "):
        section = f"`{fmt}`" in line
    elif section and line.startswith("| `"):
        listed |= set(re.findall(r"`([a-z_]+)`", line.split("|")[1]))
j = json.load(open(out))
if not listed:
    sys.exit(f"results.md has no table for {fmt}")
if j.get("format") != fmt:
    sys.exit(f"format is {j.get('format')}, expected {fmt}")
missing, extra = listed - set(j), set(j) - listed
if missing or extra:
    sys.exit(f"{fmt}: documented but not printed: {sorted(missing)}; printed but not documented: {sorted(extra)}")
PY
}

# Consistent and solved: no culprit, in the same words.
expect_exit 0 solve --scene pick_place --sequence pick_place --maps "$maps" --json
cp "$tmp/out" "$tmp/solve.json"
keys_match ctamp-solve-result "$tmp/solve.json"
expect_exit 0 filter --scene pick_place --sequence pick_place --maps "$maps" --json \
  --export-lp "$tmp/p.lp" --graph "$tmp/g.dot"
cp "$tmp/out" "$tmp/filter.json"
keys_match ctamp-filter-result "$tmp/filter.json"
for f in solve filter; do
  json_check "$tmp/$f.json" "j['version'] == 1 and j['culprit_action'] is None and j['culprit_line'] is None and j['culprit_text'] is None and j['culprit_finals'] is False and j['culprit_final_lines'] == []"
  json_check "$tmp/$f.json" "j['time_s'] > 0 and not any(k.endswith('_ms') for k in j)"
  json_check "$tmp/$f.json" "j['scene'].endswith('data/scenes/pick_place.yaml') and j['sequence'].endswith('data/sequences/pick_place.txt')"
done

# Rejected by the filter: the same culprit, with line and text, from both.
for cmd in solve filter; do
  expect_exit 1 $cmd --scene pick_place --sequence pick_place --maps "$maps" \
    --object cup2=1.10,-0.7,0.80,0 --json
  cp "$tmp/out" "$tmp/$cmd.rejected.json"
  json_check "$tmp/$cmd.rejected.json" "j['culprit_action'] == 3 and j['culprit_line'] == 5 and j['culprit_text'].startswith('pick') and j['culprit_finals'] is False"
done
keys_match ctamp-solve-result "$tmp/solve.rejected.json"

# The final goals to blame: culprit_action null and the final lines, in both.
{ cat "$src/data/sequences/stacking.txt"; printf "final cup1 0\nfinal cup3 1.0\n"; } >"$tmp/finals.txt"
for cmd in solve filter; do
  expect_exit 1 $cmd --scene stacking --sequence "$tmp/finals.txt" --maps "$maps" --json
  json_check "j['culprit_action'] is None and j['culprit_finals'] is True and j['culprit_final_lines'] == [13]"
done

finish results_test
