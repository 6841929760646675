#!/usr/bin/env bash
# SIGINT (docs/RELIABILITY.md "Interrupts"): `ctamp experiment`, `ctamp solve`, `ctamp plan`
# and `ctamp kinmap build` stop cleanly on Ctrl-C with exit code 130; the experiment writes the
# runs done so far, the solve its summary and solution with outcome interrupted, the plan its
# summary of what was searched, and the map build leaves neither a map nor a temporary file.
# Usage: bash interrupt_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"
export CTAMP_CACHE_DIR="$tmp/cache"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# wait_for SECONDS CONDITION...: polls CONDITION every 0.1 s; false when it never held.
wait_for() {
  local tries=$(($1 * 10))
  shift
  while [ "$tries" -gt 0 ]; do
    "$@" && return 0
    sleep 0.1
    tries=$((tries - 1))
  done
  return 1
}
has_lines() { [ -s "$1" ]; }
exited() { ! kill -0 "$1" 2>/dev/null; }

# interrupt PID: one SIGINT, then the exit code of PID (which must stop within 60 s).
interrupt() {
  kill -INT "$1"
  if ! wait_for 60 exited "$1"; then
    fail "pid $1 still running 60 s after SIGINT"
    kill -KILL "$1"
  fi
  wait "$1"
}

# --- experiment: DFS runs into its 1 s time limit on every instance (the cup is out of
# reach), SAF rejects at once; 50 runs would take about a minute.
out="$tmp/experiment"
"$ctamp" experiment reject-pick-place --runs 50 --time-limit 1 --maps "$maps" --out "$out" \
  --no-plot >"$tmp/exp.out" 2>"$tmp/exp.err" &
pid=$!
sleep 3
interrupt "$pid"
code=$?
[ "$code" = 130 ] || { fail "experiment exited $code after SIGINT, expected 130"; sed 's/^/  | /' "$tmp/exp.err" | head -5; }
if [ -f "$out/summary.json" ] && [ -f "$out/runs.csv" ]; then
  json_check "$out/summary.json" "j['interrupted'] is True and j['runs_requested'] == 50 and 0 <= j['runs'] < 50"
  runs=$(python3 -c "import json; print(json.load(open('$out/summary.json'))['runs'])")
  rows=$(($(wc -l <"$out/runs.csv") - 1))
  [ "$rows" = $((2 * runs)) ] || fail "runs.csv has $rows rows for $runs runs of 2 algorithms"
  python3 - "$out/runs.csv" <<'EOF' || fail "runs.csv is not well-formed"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert all(r["outcome"] in ("solved", "rejected", "cutoff", "timeout") for r in rows), rows
runs = [int(r["run"]) for r in rows]
assert runs == sorted(runs) and all(runs.count(r) == 2 for r in runs), runs
EOF
  grep -q "interrupted" "$tmp/exp.out" || fail "the printed summary does not say interrupted"
else
  fail "experiment wrote no summary.json/runs.csv after SIGINT"
fi

# --- solve: DFS on an unreachable cup, no time limit: a long search. SIGINT once the trace
# shows that the search has started.
"$ctamp" solve --scene pick_place --sequence pick_place --object cup2=1.10,-0.7,0.80,0 \
  --algorithm dfs --maps "$maps" --json --out "$tmp/solution.json" --trace "$tmp/trace.jsonl" \
  >"$tmp/solve.out" 2>"$tmp/solve.err" &
pid=$!
wait_for 60 has_lines "$tmp/trace.jsonl" || fail "the solve wrote no trace line within 60 s"
interrupt "$pid"
code=$?
[ "$code" = 130 ] || { fail "solve exited $code after SIGINT, expected 130"; sed 's/^/  | /' "$tmp/solve.err" | head -5; }
json_check "$tmp/solve.out" "j['outcome'] == 'interrupted' and j['samples'] > 0"
json_check "$tmp/solution.json" "j['outcome'] == 'interrupted' and j['steps'] == []"
python3 -c "import json; [json.loads(l) for l in open('$tmp/trace.jsonl')]" ||
  fail "the trace is not JSON lines after SIGINT"

# --- plan: without a time budget per search (--plan-budget 0), the loop gets stuck in the
# exhaustive search of a four-action plan whose last place is out of the left arm's reach
# (hours). SIGINT once the trace shows that the two-action plans were refuted: exit 130, and
# the JSON summary keeps what was found so far.
"$ctamp" plan --scene regrasp_upside_down --plan-budget 0 --maps "$maps" --json \
  --trace "$tmp/plan_trace.jsonl" >"$tmp/plan.out" 2>"$tmp/plan.err" &
pid=$!
two_refuted() { [ "$(grep -c '"verdict":"rejected","what":"plan"' "$tmp/plan_trace.jsonl" 2>/dev/null)" -ge 2 ]; }
wait_for 60 two_refuted || fail "the plan refuted no two plans within 60 s"
sleep 1
interrupt "$pid"
code=$?
[ "$code" = 130 ] || { fail "plan exited $code after SIGINT, expected 130"; sed 's/^/  | /' "$tmp/plan.err" | head -5; }
json_check "$tmp/plan.out" "j['outcome'] == 'interrupted' and j['plan'] == [] and j['plans_rejected'] >= 2 and j['plans_searched'] == j['plans_rejected'] + 1 and j['prefixes_filtered'] > 0 and j['searched_length'] >= 2 and 'interrupted' in j['message']"
python3 -c "import json; [json.loads(l) for l in open('$tmp/plan_trace.jsonl')]" ||
  fail "the plan trace is not JSON lines after SIGINT"
# The text form prints the summary too.
"$ctamp" plan --scene regrasp_upside_down --plan-budget 0 --maps "$maps" \
  --trace "$tmp/plan_trace2.jsonl" >"$tmp/plan2.out" 2>"$tmp/plan2.err" &
pid=$!
two_refuted2() { [ "$(grep -c '"verdict":"rejected","what":"plan"' "$tmp/plan_trace2.jsonl" 2>/dev/null)" -ge 2 ]; }
wait_for 60 two_refuted2 || fail "the plan refuted no two plans within 60 s"
interrupt "$pid"
code=$?
[ "$code" = 130 ] || fail "plan (text) exited $code after SIGINT, expected 130"
grep -q "^interrupted: interrupted in the layer of" "$tmp/plan2.out" || fail "the text output lacks the outcome: $(head -3 "$tmp/plan2.out")"
grep -q "geometry: .* prefixes checked" "$tmp/plan2.out" || fail "the text output lacks the counts"

# --- kinmap build at 2 cm (minutes of work): no map and no temporary file afterwards.
mapdir="$tmp/fine"
mkdir -p "$mapdir"
"$ctamp" kinmap build --resolution 0.02 --out "$mapdir/fine.ctkm" >"$tmp/build.out" \
  2>"$tmp/build.err" &
pid=$!
sleep 2
interrupt "$pid"
code=$?
[ "$code" = 130 ] || { fail "kinmap build exited $code after SIGINT, expected 130"; sed 's/^/  | /' "$tmp/build.err" | head -5; }
grep -q "interrupted" "$tmp/build.err" || fail "kinmap build did not say it was interrupted"
[ -z "$(ls -A "$mapdir")" ] || fail "kinmap build left files behind: $(ls "$mapdir")"

finish interrupt_test
