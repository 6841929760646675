#!/usr/bin/env bash
# End-to-end test of `ctamp solve`: outcomes and exit codes, JSON keys, the solution file and
# its determinism, the trace, bad input.
# Usage: bash solve_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# Solved, with the three algorithms; the JSON summary has the documented keys.
for algorithm in saf saf-paper dfs; do
  expect_exit 0 solve --scene stacking --sequence stacking --algorithm $algorithm --maps "$maps" \
    --json --out "$tmp/$algorithm.json" --trace "$tmp/$algorithm.trace"
  cp "$tmp/out" "$tmp/$algorithm.summary"
  json_check "$tmp/$algorithm.summary" "j['outcome'] == 'solved' and all(k in j for k in ['configs','samples','time_s','overhead_s','filter_time_s','path_time_s','rejected_ik','backtracks'])"
  json_check "$tmp/$algorithm.json" "j['format'] == 'ctamp-solution' and len(j['steps']) == 6 and all(len(s['q']) == 7 and len(s['path']) >= 2 for s in j['steps'])"
  json_check "$tmp/$algorithm.json" "all(abs(sum(c*c for c in s['tcp']['quaternion']) - 1) < 1e-9 for s in j['steps']) and len(j['joint_names']['left']) == 7"
  # One trace line per sample, the last ones accepted.
  samples=$(python3 -c "import json; print(json.load(open('$tmp/$algorithm.summary'))['samples'])")
  lines=$(wc -l <"$tmp/$algorithm.trace")
  [ "$samples" = "$lines" ] || fail "$algorithm: $samples samples but $lines trace lines"
  python3 -c "import json; [json.loads(l) for l in open('$tmp/$algorithm.trace')]" || fail "trace is not JSON lines"
done
json_check "$tmp/saf.summary" "j['num_variables'] > 0 and j['domains_created'] == 9"

# Same inputs and seed: the same bytes.
expect_exit 0 solve --scene stacking --sequence stacking --maps "$maps" --out "$tmp/saf2.json"
cmp -s "$tmp/saf.json" "$tmp/saf2.json" || fail "two runs with the same seed wrote different solutions"

# A final goal is met by both algorithms: cup1 ends at yaw 1.0 (Oz1: the angle about z).
{ cat "$src/data/sequences/stacking.txt"; echo "final cup1 1.0"; } >"$tmp/final.txt"
for algorithm in saf dfs; do
  expect_exit 0 solve --scene stacking --sequence "$tmp/final.txt" --algorithm $algorithm \
    --maps "$maps" --out "$tmp/final_$algorithm.json"
  json_check "$tmp/final_$algorithm.json" "abs(j['steps'][1]['sampled'][2] - 1.0) < 1e-12 and abs(2 * __import__('math').atan2(j['steps'][1]['object_pose']['quaternion'][3], j['steps'][1]['object_pose']['quaternion'][0]) - 1.0) < 1e-9"
done

# Goals that contradict the equal-orientation stacks: SAF blames the final lines; a goal on an
# object that never moves, missed by its initial angle, rejects both algorithms without search.
{ cat "$src/data/sequences/stacking.txt"; printf "final cup1 0\nfinal cup3 1.0\n"; } >"$tmp/finals.txt"
expect_exit 1 solve --scene stacking --sequence "$tmp/finals.txt" --maps "$maps" --json
json_check "$tmp/out" "j['outcome'] == 'rejected' and j['configs'] == 0 and j['culprit_action'] is None and j['culprit_finals']"
expect_exit 1 solve --scene stacking --sequence "$tmp/finals.txt" --maps "$maps"
grep -q "culprit: the final goal on line 13" "$tmp/out" || fail "text output lacks the final-goal culprit"
# Of two goals only one (on an object the sequence never moves) cannot be met: it alone is named.
{ grep -v cup3 "$src/data/sequences/stacking.txt"; printf "final cup3 2.0\nfinal cup1 0.5\n"; } >"$tmp/one_bad.txt"
expect_exit 1 solve --scene stacking --sequence "$tmp/one_bad.txt" --maps "$maps"
bad_line=$(grep -n "final cup3" "$tmp/one_bad.txt" | cut -d: -f1)
grep -q "culprit: the final goal on line $bad_line;" "$tmp/out" || fail "the culprit is not the one unmet goal: $(cat "$tmp/out")"
{ grep -v cup3 "$src/data/sequences/stacking.txt"; echo "final cup3 2.0"; } >"$tmp/unmoved.txt"
for algorithm in saf dfs; do
  expect_exit 1 solve --scene stacking --sequence "$tmp/unmoved.txt" --algorithm $algorithm --maps "$maps" --json
  json_check "$tmp/out" "j['outcome'] == 'rejected' and j['samples'] == 0 and 'cup3 (line' in j['message']"
done

# Rejected without search: cup2 out of the left arm's reach; the culprit is named.
expect_exit 1 solve --scene pick_place --sequence pick_place --maps "$maps" \
  --object cup2=1.10,-0.7,0.80,0 --json
json_check "$tmp/out" "j['outcome'] == 'rejected' and j['configs'] == 0 and j['culprit_action'] == 3"
expect_exit 1 solve --scene pick_place --sequence pick_place --maps "$maps" --object cup2=1.10,-0.7,0.80,0
grep -q "culprit: action 3" "$tmp/out" || fail "text output lacks the culprit"

# Angles are wrapped where they enter: yaw 45 rad through --object, 90 rad in a scene file and
# a goal of 7 rad solve like their wraps (they were rejected by SAF's initial filtering).
for algorithm in saf dfs; do
  expect_exit 0 solve --scene pick_place --sequence pick_place --maps "$maps" --algorithm $algorithm \
    --object cup2=0.66,0.02,0.8,45 --json
  json_check "j['outcome'] == 'solved'"
done
sed 's/pose: {x: 0.66, y: 0.02, yaw_deg: 30}/pose: {x: 0.66, y: 0.02, yaw: 90}/' \
  "$src/data/scenes/pick_place.yaml" >"$tmp/yaw90.yaml"
grep -q "yaw: 90" "$tmp/yaw90.yaml" || fail "sed did not set yaw 90"
expect_exit 0 solve --scene "$tmp/yaw90.yaml" --sequence pick_place --maps "$maps" --json
json_check "j['outcome'] == 'solved'"
{ cat "$src/data/sequences/stacking.txt"; echo "final cup1 7"; } >"$tmp/final7.txt"
expect_exit 0 solve --scene stacking --sequence "$tmp/final7.txt" --maps "$maps" --out "$tmp/final7.json"
json_check "$tmp/final7.json" "abs(j['steps'][1]['sampled'][2] - (7 - 2 * __import__('math').pi)) < 1e-12"

# move_away writes the TCP pose its configuration reaches, not the origin.
expect_exit 0 solve --scene fill_glass --sequence fill_glass --maps "$maps" --out "$tmp/fill.json"
json_check "$tmp/fill.json" "j['steps'][2]['action'] == 3 and j['steps'][2]['tcp']['position'] != [0, 0, 0] and j['steps'][2]['tcp']['quaternion'] != [1, 0, 0, 0] and j['steps'][2]['tcp']['position'][2] > 0.5"

# The initial state must be collision free and every object on its location: exit 2, the pair
# or the object and location named.
expect_exit 2 solve --scene pick_place --sequence pick_place --maps "$maps" --object cup2=0.60,0.12,0.80,0
expect_err "cup1/cup2"
expect_exit 2 solve --scene pick_place --sequence pick_place --maps "$maps" --object cup3=0.70,-0.45,0.80,0
expect_err "cup3/tray"
expect_exit 2 solve --scene pick_place --sequence pick_place --maps "$maps" --object cup2=1.3,0.02,0.80,0
expect_err "cup2: (1.3, 0.02) does not lie inside the rectangle of location 'table'"
expect_exit 2 solve --scene pick_place --sequence pick_place --maps "$maps" --object cup2=0.66,0.02,0.95,0
expect_err "is not on location 'table'"

# A location too small for the object a sequence places there: exit 2, both sizes named.
sed 's/size: \[0.20, 0.40\]/size: [0.04, 0.40]/' "$src/data/scenes/stacking.yaml" >"$tmp/narrow.yaml"
expect_exit 2 solve --scene "$tmp/narrow.yaml" --sequence stacking --maps "$maps"
expect_err "location 'stack_area' (0.04 x 0.4 m) is too small for cup1 in Oz1, whose footprint is 0.08 x 0.08 m"

# A cutoff is an outcome, not an error.
expect_exit 1 solve --scene stacking --sequence stacking --algorithm dfs --maps "$maps" --max-configs 2 --json
json_check "$tmp/out" "j['outcome'] == 'cutoff' and j['configs'] == 2"

# The paper's planner, RRT, as an option.
expect_exit 0 solve --scene stacking --sequence stacking --planner rrt --maps "$maps" --json
json_check "$tmp/out" "j['outcome'] == 'solved'"

# Bad input: exit 2 with the option or file named.
# Seeded instance orders: the same seed, the same search; seed 0 is the default order. The
# paper's greedy IK choice (no alternatives on collision) rejects at least as many samples by
# collision as the default collision-aware choice.
for run in a b; do
  expect_exit 0 solve --scene stacking --sequence stacking --algorithm dfs --maps "$maps" \
    --instance-seed 7 --no-smooth --json
  cp "$tmp/out" "$tmp/seed7.$run"
done
json_check "$tmp/seed7.b" "all(j[k] == json.load(open('$tmp/seed7.a'))[k] for k in ('configs', 'samples', 'rejected_ik', 'rejected_collision'))"
expect_exit 0 solve --scene stacking --sequence stacking --algorithm dfs --maps "$maps" --instance-seed 0 --no-smooth --json
json_check "$tmp/out" "j['configs'] == json.load(open('$tmp/dfs.summary'))['configs']"
expect_exit 0 solve --scene stacking --sequence stacking --algorithm dfs --maps "$maps" --ik-alternatives 0 --no-smooth --json
json_check "$tmp/out" "j['outcome'] == 'solved' and j['rejected_collision'] >= json.load(open('$tmp/dfs.summary'))['rejected_collision']"
expect_exit 2 solve --scene stacking --sequence stacking --maps "$maps" --ik-alternatives -1

expect_exit 2 solve --scene stacking --sequence stacking --planner prm --maps "$maps"
expect_err "--planner"
expect_exit 2 solve --scene stacking --sequence stacking --algorithm bfs --maps "$maps"
expect_err "--algorithm"
expect_exit 2 solve --scene stacking --sequence stacking --maps "$maps" --object cup1=1,2
expect_err "ProblemSpec.objects: cup1: expected NAME=x,y,z,yaw"
expect_exit 2 solve --scene stacking --sequence stacking --maps "$maps" --object mug=1,2,3,0
expect_err "mug"
expect_exit 2 solve --scene no_such_scene --sequence stacking --maps "$maps"
expect_err "no_such_scene"
printf 'pick left_hand top Oz1 cup1\nplace left_hand top shelf Oz1 cup1\n' >"$tmp/bad.txt"
expect_exit 2 solve --scene stacking --sequence "$tmp/bad.txt" --maps "$maps"
expect_err "bad.txt:2"
expect_exit 2 solve --scene stacking --sequence stacking --maps "$maps" --time-limit -1
expect_err "--time-limit"
expect_exit 2 solve --scene stacking --sequence stacking --maps "$tmp/missing.ctkm"

finish solve_test
