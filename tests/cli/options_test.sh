#!/usr/bin/env bash
# The options every command shares (README, docs/CLI.md): each command takes --json and
# --robot/--profile; one robot-file rule everywhere (the profile beside the URDF is found by
# scene check and kinmap as by solve); solve has experiment's search options; experiment names
# take '_' as well as '-'.
# Usage: bash options_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"
export CTAMP_CACHE_DIR=$tmp/cache

# Every command: --json and --robot in its help.
for cmd in "robot info" "robot fk" "robot ik" "robot check" "scene check" "kinmap build" \
  "kinmap info" "kinmap check" "kinmap export" "kinmap plot" filter solve view experiment demo; do
  # shellcheck disable=SC2086
  "$ctamp" $cmd --help >"$tmp/help" 2>&1 || fail "$cmd --help failed"
  for option in --json --robot --profile; do
    grep -q -- "$option" "$tmp/help" || fail "$cmd has no $option"
  done
done

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# A copy of the default robot as mine.urdf with mine.profile.yaml beside it, and a URDF alone.
cp "$src/data/robots/justin_torso.urdf" "$tmp/mine.urdf"
cp "$src/data/robots/justin_torso.profile.yaml" "$tmp/mine.profile.yaml"
cp "$src/data/robots/justin_torso.urdf" "$tmp/lonely.urdf"
robot=(--robot "$tmp/mine.urdf")
expect_exit 0 robot info "${robot[@]}" --json
json_check "j['profile'] == '$tmp/mine.profile.yaml'"
expect_exit 0 scene check pick_place "${robot[@]}"
expect_exit 0 kinmap info "$maps" "${robot[@]}" --json
json_check "j['format'] == 'ctamp-kinmap-info' and j['resolution'] == 0.1"
"$ctamp" kinmap check "$maps" "${robot[@]}" --samples 50 >"$tmp/out" 2>"$tmp/err"
[ $? -le 1 ] || fail "kinmap check --robot mine.urdf: $(cat "$tmp/err")"
expect_exit 0 kinmap build "${robot[@]}" --resolution 0.2 --angle-step 0.5 --pair top/Oz1 \
  --quiet --out "$tmp/mine.ctkm" --json
json_check "j['format'] == 'ctamp-kinmap-build' and j['file'] == '$tmp/mine.ctkm'"
expect_exit 0 filter --scene pick_place --sequence pick_place --maps "$maps" "${robot[@]}"
for cmd in "scene check pick_place" "kinmap build --quiet --out $tmp/x.ctkm" \
  "kinmap check $maps" "filter --scene pick_place --sequence pick_place --maps $maps" \
  "solve --scene pick_place --sequence pick_place --maps $maps"; do
  # shellcheck disable=SC2086
  expect_exit 2 $cmd --robot "$tmp/lonely.urdf"
  expect_err "RobotFiles.profile: profile: not given, and no $tmp/lonely.profile.yaml beside the URDF"
done
[ -e "$tmp/x.ctkm" ] && fail "a refused build wrote a file"
expect_exit 2 scene check pick_place --profile "$tmp/mine.profile.yaml"
expect_err "needs the robot's URDF"

# kinmap export and plot with --json.
expect_exit 0 kinmap export "$maps" --arm left --pair top/Oz1 --json
json_check "j['format'] == 'ctamp-kinmap-cells' and j['num_cells'] == len(j['cells']) > 0"
json_check "all((c['gamma_min'] is None) == (not c['reachable']) for c in j['cells'])"

# solve takes experiment's --pour-samples and --path-checks.
expect_exit 0 solve --scene fill_glass --sequence fill_glass --maps "$maps" --pour-samples 40 \
  --path-checks 100000 --json
json_check "j['outcome'] == 'solved'"
expect_exit 2 solve --scene fill_glass --sequence fill_glass --maps "$maps" --path-checks -1
expect_err "path_checks"

# experiment: pick_place as well as pick-place; --json prints the summary.
expect_exit 0 experiment pick_place --runs 1 --algorithms saf --maps "$maps" --no-plot --quiet \
  --out "$tmp/exp" --json
json_check "j['experiment'] == 'pick-place' and j['runs'] == 1"
[ -s "$tmp/exp/summary.json" ] || fail "experiment wrote no summary.json"
expect_exit 2 experiment pick_plaice --runs 1 --out "$tmp/exp2"

finish options_test
