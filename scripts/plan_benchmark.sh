#!/usr/bin/env bash
# The task-planning loop with SAF (and prefix filtering) against the loop with DFS (no filter) on
# the shipped problems, same bound and limits: one markdown row per run (docs/RESULTS.md, "The
# task-planning loop"). Usage: scripts/plan_benchmark.sh [ctamp binary] [extra plan options...]
# PROBLEMS overrides the problems; LOOPS the loops, each `name` or `name:option,option...`
# (the name is the --algorithm, the options are added), e.g.
# LOOPS="saf saf:--eager-prefix-filter dfs"; RUNS repeats each run.
set -u
ctamp=${1:-build/ctamp}
shift || true
out=$(mktemp)
trap 'rm -f "$out"' EXIT
problems=${PROBLEMS:-"regrasp_reachable regrasp_tray regrasp_upside_down unreachable fill_glass tower_shelf stack_three"}
loops=${LOOPS:-"saf dfs"}
runs=${RUNS:-1}
echo "| problem | loop | outcome | length | time s | CPU s | search s | filter s | candidates | plans searched | rejected | deferred / retried | prefixes filtered | prefixes pruned | rejected without search |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for p in $problems; do
  for loop in $loops; do
    algorithm=${loop%%:*}
    extra=()
    if [[ $loop == *:* ]]; then IFS=, read -r -a extra <<<"${loop#*:}"; fi
    for ((run = 0; run < runs; ++run)); do
      "$ctamp" plan --scene "$p" --algorithm "$algorithm" "${extra[@]}" --json --quiet "$@" \
        >"$out" 2>/dev/null
      python3 - "$p" "$loop" "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[3]))
loop = sys.argv[2].replace(":", " ").replace(",", " ")
print(f"| {sys.argv[1]} | {loop} | {j['outcome']} | {j['length'] if j['outcome'] == 'solved' else '-'} | "
      f"{j['time_s']:.2f} | {j['cpu_time_s']:.2f} | {j['search_time_s']:.2f} | {j['filter_time_s']:.2f} | {j['candidates']} | "
      f"{j['plans_searched']} | {j['plans_rejected']} | {j['plans_deferred']} / {j['plan_retries']} | "
      f"{j['prefixes_filtered']} | {j['prefixes_pruned']} | {100 * j['rejected_without_search']:.0f}% |")
PY
    done
  done
done
