#!/usr/bin/env bash
# End-to-end test of `ctamp demo` (what `make demo` runs): both algorithms solve the stacking
# task, the files it announces exist and are well formed, the same seed writes the same
# solution, bad output folders are refused.
# Usage: bash demo_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
source "$(dirname "$0")/lib.sh"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

expect_exit 0 demo --out "$tmp/demo" --maps "$maps"
cp "$tmp/out" "$tmp/demo.txt"
grep -Eq '^  outcome +solved +solved$' "$tmp/demo.txt" || fail "demo: both algorithms should solve"
for f in solution.json plan.html comparison.csv; do
  grep -q "wrote $tmp/demo/$f" "$tmp/demo.txt" || fail "demo does not announce $f"
  [ -s "$tmp/demo/$f" ] || fail "demo: no $f"
done
json_check "$tmp/demo/solution.json" "j['format'] == 'ctamp-solution' and len(j['steps']) == 6 and all(len(s['q']) == 7 for s in j['steps'])"
grep -q '<html' "$tmp/demo/plan.html" || fail "plan.html is not HTML"
python3 - "$tmp/demo/comparison.csv" "$tmp/demo.txt" <<'PY' || fail "comparison.csv disagrees with the printed table"
import csv, re, sys
rows = {r["algorithm"]: r for r in csv.DictReader(open(sys.argv[1]))}
text = open(sys.argv[2]).read()
dfs, saf = re.search(r"configs explored +(\d+) +(\d+)", text).groups()
assert set(rows) == {"dfs", "saf"}
assert rows["dfs"]["outcome"] == rows["saf"]["outcome"] == "solved"
assert (rows["dfs"]["configs"], rows["saf"]["configs"]) == (dfs, saf)
assert int(saf) <= int(dfs), "SAF explored more configurations than DFS"
PY
# The plot is there when matplotlib is (it is installed by the set-up).
if python3 -c "import matplotlib" 2>/dev/null; then
  head -c 8 "$tmp/demo/comparison.png" | od -An -c | grep -q 'P   N   G' || fail "comparison.png is not a PNG"
fi

# The same seed: the same solution, byte for byte.
expect_exit 0 demo --out "$tmp/again" --maps "$maps"
cmp -s "$tmp/demo/solution.json" "$tmp/again/solution.json" || fail "demo: the same seed wrote another solution"

# An output folder that cannot be made, and a missing map file: one error, exit 2.
touch "$tmp/file"
expect_exit 2 demo --out "$tmp/file/sub" --maps "$maps"
expect_err "$tmp/file/sub"
expect_exit 2 demo --out "$tmp/x" --maps "$tmp/no_such.ctkm"
expect_err "no_such.ctkm"

finish demo_test
