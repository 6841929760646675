#!/usr/bin/env bash
# End-to-end test of `ctamp plan` and `ctamp pddl`: the shipped problems' outcomes, the files of
# --out and the round trips through `ctamp solve`, the PDDL export read back, purely symbolic
# planning of a textbook Blocksworld, candidate plans, bad input.
# Usage: bash plan_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# §III-B's second variant: two actions.
expect_exit 0 plan --scene regrasp_reachable --maps "$maps" --json
json_check "j['format'] == 'ctamp-plan-result' and j['outcome'] == 'solved' and j['length'] == 2 and all(k in j for k in ['plan','prefixes_filtered','prefixes_pruned','plans_searched','time_s','layers'])"

# The tray out of the left arm's reach: a regrasp, four actions; the files of --out.
# (A candidate whose exhaustive search takes long on these coarse maps is cut by
# --plan-time-limit; --plan-budget 0 so that no search depends on the machine's speed and the
# round trip below finds the same plan.)
expect_exit 0 plan --scene regrasp_tray --maps "$maps" --plan-time-limit 3 --plan-budget 0 --json --out "$tmp/tray"
cp "$tmp/out" "$tmp/tray.json"
json_check "j['outcome'] == 'solved' and j['length'] == 4 and j['plan'][-1].startswith('(place right_hand bottom tray oz2 cup1') and j['prefixes_pruned'] > 0"
for f in plan.txt plan.pddl solution.json; do [ -s "$tmp/tray/$f" ] || fail "--out did not write $f"; done
json_check "$tmp/tray/solution.json" "j['format'] == 'ctamp-solution' and len(j['steps']) == 4"
# The plan reproduces with `ctamp solve`, as a sequence and as a plan file.
expect_exit 0 solve --scene "$src/data/problems/regrasp_tray.yaml" --sequence "$tmp/tray/plan.txt" --maps "$maps" --json
json_check "j['outcome'] == 'solved'"
expect_exit 0 solve --scene "$src/data/problems/regrasp_tray.yaml" --plan "$tmp/tray/plan.pddl" --maps "$maps" --json
json_check "j['outcome'] == 'solved'"
# As the README's tour does it: the problem by its shipped name.
expect_exit 0 solve --scene regrasp_tray --sequence "$tmp/tray/plan.txt" --maps "$maps" --json
json_check "j['outcome'] == 'solved'"

# A goal in its own file (the scene has none); `view` shows the solution --out wrote, with the
# sequence beside it.
printf 'goal:\n  - {object: cup1, on: tray, orientation: Oz2}\n' >"$tmp/tray_goal.yaml"
expect_exit 0 plan --scene regrasp --goal "$tmp/tray_goal.yaml" --maps "$maps" --plan-time-limit 3 --plan-budget 0 --json --out "$tmp/goal"
json_check "j['outcome'] == 'solved' and j['plan'][-1].startswith('(place ') and j['plan'][-1].endswith(' tray oz2 cup1)')"
json_check "$tmp/goal/solution.json" "j['sequence'].endswith('goal/plan.txt')"
expect_exit 0 view "$tmp/goal/solution.json" --out "$tmp/goal/plan.html"
grep -q "not found" "$tmp/err" && fail "view did not find the plan's sequence: $(cat "$tmp/err")"
expect_exit 0 pddl --scene regrasp --goal "$tmp/tray_goal.yaml" --out "$tmp/goal_pddl"
grep -qi "(:goal" "$tmp/goal_pddl/problem.pddl" || fail "problem.pddl of a goal file lacks the goal"

# The PDDL round trip: export, plan from the files with the scene: the same plan.
expect_exit 0 pddl --scene regrasp_tray --out "$tmp/pddl"
grep -q "(define (domain ctamp)" "$tmp/pddl/domain.pddl" || fail "domain.pddl lacks the domain"
grep -qi "(fits cup1 tray oz2)" "$tmp/pddl/problem.pddl" || fail "problem.pddl lacks the fits facts"
expect_exit 0 plan --domain "$tmp/pddl/domain.pddl" --problem "$tmp/pddl/problem.pddl" \
  --scene regrasp_tray --maps "$maps" --plan-time-limit 3 --plan-budget 0 --json
python3 -c "import json,sys; a=json.load(open('$tmp/tray.json'))['plan']; b=json.load(open('$tmp/out'))['plan']; sys.exit(0 if a == b else 1)" ||
  fail "planning from the exported PDDL gave another plan"

# An infeasible goal: refuted by prefix filtering alone, with the bound.
expect_exit 1 plan --scene unreachable --maps "$maps" --max-length 6 --json
json_check "j['outcome'] == 'infeasible' and j['bound'] == 6 and j['searched_length'] == 6 and j['plans_searched'] == 0 and j['prefixes_pruned'] > 0"
expect_exit 1 plan --scene unreachable --maps "$maps" --max-length 6
grep -q "^infeasible: no executable plan of up to 6 actions" "$tmp/out" || fail "text output lacks the outcome"
grep -q "length 6:" "$tmp/out" || fail "text output lacks the layers"

# --time-limit: the baseline loop cannot prove `unreachable` and stops with timeout (exit 1).
expect_exit 1 plan --scene unreachable --algorithm dfs --maps "$maps" --time-limit 1 --json
json_check "j['outcome'] == 'timeout' and j['plans_searched'] > 0 and j['time_s'] < 10"
# The progress line: drawn when stderr is a terminal (script(1)), never into a file.
grep -q $'\r' "$tmp/err" && fail "progress line written to a file"
if command -v script >/dev/null; then
  script -qec "'$ctamp' plan --scene unreachable --algorithm dfs --maps '$maps' --time-limit 1" /dev/null >"$tmp/tty.out" 2>&1
  grep -q "plan: length [0-9]*, [0-9]* nodes, [0-9]* prefixes filtered, [0-9]* plans searched" "$tmp/tty.out" ||
    fail "no progress line on a terminal"
fi

# Purely symbolic: the Sussman anomaly in 6 steps, not in 5.
bw="$src/tests/data/pddl"
expect_exit 0 plan --domain "$bw/blocksworld_domain.pddl" --problem "$bw/blocksworld_sussman.pddl" --json
json_check "j['outcome'] == 'solved' and j['length'] == 6 and j['plans_searched'] == 0"
expect_exit 1 plan --domain "$bw/blocksworld_domain.pddl" --problem "$bw/blocksworld_sussman.pddl" --max-length 5 --json
json_check "j['outcome'] == 'infeasible'"

# Candidate plans from an external planner. The unreachable cup: the filter rejects the first
# candidate at its first action, the culprit; the third starts with it and is refused at once.
# Filterings: each of the first two candidates' network, then FindCulprit's two (the whole
# network and its first action's).
printf '(pick left_hand top oz1 cup1)\n(place left_hand top tray oz1 cup1)\n; cost = 2\n' >"$tmp/c1.plan"
printf '(pick left_hand side oz1 cup1)\n(place left_hand side tray oz1 cup1)\n' >"$tmp/c2.plan"
printf '(pick left_hand top oz1 cup1)\n(place left_hand top table ox1 cup1)\n' >"$tmp/c3.plan"
expect_exit 1 plan --scene unreachable --candidates "$tmp/c1.plan" "$tmp/c2.plan" "$tmp/c3.plan" --maps "$maps" --json
json_check "j['format'] == 'ctamp-candidates-result' and j['outcome'] == 'infeasible' and [c['verdict'] for c in j['candidates']] == ['rejected-by-filter', 'rejected-by-filter', 'rejected-by-no-good'] and [c['culprit'] for c in j['candidates']] == [1, 1, 1] and j['filtered'] == 6"
# Under the shelf: stacking cup2 on cup1 where it stands is a blocked placement (the board is in
# the way of every instance), rejected before any filtering, with the stack as the culprit;
# the plan that takes cup1 out first is solved.
printf '(pick left_hand top oz1 cup2 table)\n(stack left_hand top cup1 oz1 cup2)\n' >"$tmp/s1.plan"
printf '(pick left_hand side oz1 cup1 tray)\n(place left_hand side table oz1 cup1)\n(pick left_hand top oz1 cup2 table)\n(stack left_hand top cup1 oz1 cup2)\n' >"$tmp/s2.plan"
expect_exit 0 plan --scene tower_shelf --candidates "$tmp/s1.plan" "$tmp/s2.plan" --maps "$maps" --json
json_check "[c['verdict'] for c in j['candidates']] == ['rejected-by-filter', 'solved'] and j['candidates'][0]['culprit'] == 2 and j['filtered'] == 1"
# Fig. 3 in planner output form is solved; a later candidate is not evaluated.
sed -e '/^#/d' -e 's/^\([a-z_]*\) *\(.*\)$/(\1 \2)/' -e 's/  */ /g' "$src/data/sequences/regrasp_fig3.txt" >"$tmp/fig3.plan"
expect_exit 0 plan --scene regrasp --candidates "$tmp/fig3.plan" "$tmp/c1.plan" --maps "$maps" --json --out "$tmp/cand"
json_check "j['outcome'] == 'solved' and j['solved_index'] == 0 and j['candidates'][1]['verdict'] == 'not-evaluated'"
[ -s "$tmp/cand/solution.json" ] || fail "--candidates --out did not write the solution"

# Bad input: exit 2 with file, line and field.
expect_exit 2 plan --scene regrasp --maps "$maps"
expect_err "regrasp.yaml: goal: the scene has no goal"
printf 'goal:\n  - {object: cup1, on: tray}\n  - {object: cup1, on: table}\n' >"$tmp/two.yaml"
expect_exit 2 plan --scene regrasp --goal "$tmp/two.yaml" --maps "$maps"
expect_err "two.yaml:3: object: a second resting place for cup1"
printf 'goal:\n  - {object: cup7, on: tray}\n' >"$tmp/unknown.yaml"
expect_exit 2 pddl --scene regrasp --goal "$tmp/unknown.yaml" --out "$tmp/x"
expect_err "unknown.yaml:2: goal\[0\].object: unknown object 'cup7'"
expect_exit 2 plan --domain "$bw/blocksworld_domain.pddl" --maps "$maps"
expect_err "go together"
printf '(pick left_hand top oz1 cup1)\n(pick right_hand top oz1 cup1)\n' >"$tmp/bad.plan"
expect_exit 2 solve --scene regrasp --plan "$tmp/bad.plan" --maps "$maps"
expect_err "bad.plan:2: object: cup1 is held by the left_hand"
expect_exit 2 solve --scene regrasp --maps "$maps"
expect_err "exactly one of --sequence and --plan"
expect_exit 2 plan --scene regrasp_tray --eager-prefix-filter --prefix-filter-by-search --maps "$maps"
expect_err "prefix_filter_by_search: needs the adaptive prefix filter"

finish plan_test
