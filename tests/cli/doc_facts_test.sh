#!/usr/bin/env bash
# Facts the docs state, compared with what the commands print (issue 21, item 15): the
# shoulders' position (docs/formats/scene.md, docs/cli/robot.md) against `robot info`; the
# unreachable cells of `kinmap export` against docs/formats/kinmap.md; `--help` shows plain
# option names and types; counts of one are singular.
# Usage: bash doc_facts_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$src/tests/cli/lib.sh"

# The shoulders: the x that robot info prints ("SRS: shoulder X Y Z" per arm), and the docs'.
expect_exit 0 robot info
shoulder=$(sed -n 's/.*SRS: shoulder \([-0-9.]*\) .*/\1/p' "$tmp/out" | sort -u |
  awk '{ printf "%.2f\n", $1 }' | sort -u)
[ "$(wc -l <<<"$shoulder")" = 1 ] && [ -n "$shoulder" ] ||
  fail "robot info: not one shoulder x for both arms ('$shoulder')"
grep -q "shoulders 1.48 m high at x = $shoulder" "$src/docs/formats/scene.md" ||
  fail "docs/formats/scene.md does not give the shoulders' x as robot info does ($shoulder)"
grep -q "The shoulders are at ($shoulder, ±0.256, 1.48)" "$src/docs/cli/robot.md" ||
  fail "docs/cli/robot.md does not give the shoulders as robot info does ($shoulder)"

# Unreachable cells in `kinmap export`: the doc's example row has the same fields.
expect_exit 0 kinmap build --pair top/Oz1 --resolution 0.2 --angle-step 0.5 \
  --out "$tmp/maps.ctkm" --quiet
expect_exit 0 kinmap export "$tmp/maps.ctkm" --arm left --pair top/Oz1
exported=$(awk -F, 'NR > 1 && $4 == 0 { print $5 "," $6; exit }' "$tmp/out")
documented=$(grep -E '^[-0-9.]+,[-0-9.]+,[-0-9.]+,0,' "$src/docs/formats/kinmap.md" | head -1 |
  cut -d, -f5,6)
[ -n "$exported" ] || fail "kinmap export printed no unreachable cell"
[ "$exported" = "$documented" ] ||
  fail "kinmap export prints unreachable cells as '$exported', docs/formats/kinmap.md as '$documented'"
grep -q 'prints them as `nan`' "$src/docs/formats/kinmap.md" ||
  fail "docs/formats/kinmap.md does not say that kinmap export prints unreachable cells as nan"

# --help: CLI11 must not print a validator's name after the type, nor a flag's default value.
for cmd in solve experiment demo; do
  expect_exit 0 "$cmd" --help
  grep -qE -- '--seed UINT[ =]' "$tmp/out" || fail "$cmd --help: --seed is not shown as 'UINT'"
  ! grep -q 'UINT:UINT' "$tmp/out" || fail "$cmd --help shows 'UINT:UINT'"
  ! grep -q '{false}\|{true}' "$tmp/out" || fail "$cmd --help shows a flag's {default}"
done
for cmd in solve experiment; do
  expect_exit 0 "$cmd" --help
  grep -q -- '--no-lookahead ' "$tmp/out" || fail "$cmd --help lacks --no-lookahead"
done

# One action: singular in filter and solve.
scene=$src/data/scenes/pick_place.yaml
echo "pick left_hand top Oz1 cup1" >"$tmp/one.txt"
expect_exit 0 filter --scene "$scene" --sequence "$tmp/one.txt" --maps "$tmp/maps.ctkm"
grep -q ': 1 action, 0 final orientations' "$tmp/out" ||
  fail "filter: no '1 action, 0 final orientations' in: $(grep '^sequence' "$tmp/out")"
! grep -q '1 actions' "$tmp/out" || fail "filter prints '1 actions'"
"$ctamp" solve --scene "$scene" --sequence "$tmp/one.txt" --maps "$tmp/maps.ctkm" \
  --algorithm dfs >"$tmp/out" 2>"$tmp/err"
if grep -q 'solved' "$tmp/out"; then
  grep -q '1 action instantiated' "$tmp/out" ||
    fail "solve: no '1 action instantiated' in: $(head -3 "$tmp/out")"
else
  fail "solve of one pick did not solve: $(head -3 "$tmp/out")"
fi
! grep -q '1 actions' "$tmp/out" || fail "solve prints '1 actions'"
# --no-lookahead still turns the look-ahead off.
expect_exit 0 solve --scene "$scene" --sequence "$tmp/one.txt" --maps "$tmp/maps.ctkm" \
  --no-lookahead --json

finish doc_facts_test
