#!/usr/bin/env bash
# End-to-end test of `ctamp experiment`: bad options exit 2; small runs of every experiment write
# a well-formed runs.csv and summary.json without false rejections; the same seed gives the same
# rows (times aside) with 1 or 2 jobs and from `all`; filter-scaling writes its CSV; the progress
# bar appears on a terminal only; plots when matplotlib works.
# Usage: bash experiment_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"
export CTAMP_PLOT_SCRIPT="$src/scripts/plot_experiment.py"

# Bad input: exit 2 with a message naming the option.
expect_exit 2 experiment juggling --out "$tmp/x"
grep -q "NAME" "$tmp/err" || fail "unknown experiment: message does not name NAME"
expect_exit 2 experiment stacking --out "$tmp/x" --runs 0
grep -q -- "--runs" "$tmp/err" || fail "--runs 0: message does not name --runs"
expect_exit 2 experiment stacking --out "$tmp/x" --algorithms dfs,bfs
expect_exit 2 experiment stacking --out "$tmp/x" --jobs 0
expect_exit 2 experiment stacking --out "$tmp/x" --time-limit -1
expect_exit 2 experiment stacking

# Small runs whose limits are budgets (configurations, collision checks per path), not seconds
# (those are generous): rows are the same on a loaded machine and under the sanitizers.
small=(--runs 2 --seed 5 --place-samples 40 --pour-samples 40 --max-configs 40 --time-limit 120
       --path-time-limit 30 --path-checks 20000 --quiet)

check_dir() {  # check_dir DIR NAME
  python3 - "$1" "$2" <<'PY' || fail "$2: output check failed (malformed, or false rejections: see the assertion)"
import csv, json, sys
d, name = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(d + "/runs.csv")))
assert list(rows[0].keys()) == ["run", "seed", "algorithm", "outcome", "configs", "samples",
    "time_s", "overhead_s", "filter_time_s", "path_time_s", "ik_calls", "collision_checks",
    "cpu_time_s"], rows[0]
assert [(r["run"], r["algorithm"]) for r in rows] == [("0", "dfs"), ("0", "saf"), ("1", "dfs"), ("1", "saf")]
assert all(r["outcome"] in ("solved", "rejected", "cutoff", "timeout") for r in rows)
assert all(int(r["configs"]) <= 40 and float(r["time_s"]) >= 0 for r in rows)
s = json.load(open(d + "/summary.json"))
assert s["experiment"] == name and s["runs"] == 2
for a in ("dfs", "saf"):
    for k in ("configs", "time_s"):
        assert all(q in s["algorithms"][a][k] for q in ("mean", "median", "p10", "p90"))
c = s["comparison"]
assert c["false_rejections"] == 0, c
assert "same_solution_rate" in c
PY
}

for name in pick-place stacking fill-glass reject-pick-place reject-stacking reject-fill-glass; do
  expect_exit 0 experiment "$name" --out "$tmp/$name" "${small[@]}" --jobs 2 --no-plot
  check_dir "$tmp/$name" "$name"
done

# Determinism: the same seed with one job gives the same rows but for the times.
expect_exit 0 experiment stacking --out "$tmp/stacking-1" "${small[@]}" --jobs 1 --no-plot
strip() { cut -d, -f1-6,11,12 "$1"; }
diff <(strip "$tmp/stacking/runs.csv") <(strip "$tmp/stacking-1/runs.csv") >/dev/null ||
  fail "stacking: rows differ between --jobs 2 and --jobs 1 with the same seed"

# The instance order (fixed unless --seeded-order), IK alternatives and look-ahead are recorded.
expect_exit 0 experiment stacking --out "$tmp/stacking-seeded" "${small[@]}" --seeded-order --ik-alternatives 4 --no-lookahead --no-plot
check_dir "$tmp/stacking-seeded" stacking
json_check "$tmp/stacking-seeded/summary.json" "j['shuffle_instances'] is True and j['ik_alternatives'] == 4 and j['lookahead'] is False"
json_check "$tmp/stacking/summary.json" "j['shuffle_instances'] is False and j['ik_alternatives'] == 8 and j['lookahead'] is True and j['backjump'] is True and j['lazy_domain_list'] is False and j['linearize_memory'] is True"
expect_exit 2 experiment stacking --out "$tmp/x" --ik-alternatives -1

# Shards (docs/cluster.md): the two shards of the stacking runs merge into the rows, instances
# and summary of the whole run (times aside); bad, mixed or missing shards exit 2 naming the
# folder.
for k in 0 1; do
  expect_exit 0 experiment stacking --out "$tmp/shards/$k" "${small[@]}" --jobs 1 --shard $k/2
  json_check "$tmp/shards/$k/shard.json" "j['status'] == 'complete' and j['shard']['index'] == $k"
done
[ -e "$tmp/shards/0/summary.json" ] && fail "a shard wrote summary.json"
expect_exit 0 experiment merge "$tmp/shards/1" "$tmp/shards/0" --out "$tmp/merged" --no-plot --quiet
same_but_times() {  # same_but_times DIR DIR
  python3 - "$1" "$2" <<'PY'
import json, sys
times = {"wall_time_s", "time_s", "overhead_s_mean", "solved_time_s_mean", "rejected_time_s_mean",
         "time_ratio_dfs_over_saf", "median_time_ratio_dfs_over_saf", "cpu_time_s",
         "cpu_time_ratio_dfs_over_saf", "median_cpu_time_ratio_dfs_over_saf"}
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in times}
    return [strip(x) for x in j] if isinstance(j, list) else j
a, b = (strip(json.load(open(d + "/summary.json"))) for d in sys.argv[1:])
sys.exit(0 if a == b else 1)
PY
}
diff <(strip "$tmp/stacking-1/runs.csv") <(strip "$tmp/merged/runs.csv") >/dev/null ||
  fail "merge: rows differ from the unsharded run"
cmp -s "$tmp/stacking-1/instances.csv" "$tmp/merged/instances.csv" ||
  fail "merge: instances.csv differs from the unsharded run"
same_but_times "$tmp/stacking-1" "$tmp/merged" || fail "merge: summary.json differs from the unsharded run"
expect_exit 2 experiment merge "$tmp/shards/0" --out "$tmp/m"
expect_err "shard 1/2 is missing"
expect_exit 2 experiment merge "$tmp/shards/0" "$tmp/shards/1" "$tmp/shards/0" --out "$tmp/m"
expect_err "$tmp/shards/0: shard.index: shard 0/2 is also"
other_seed=("${small[@]}")
other_seed[3]=6  # --seed 6
expect_exit 0 experiment stacking --out "$tmp/shards/seed6" "${other_seed[@]}" --jobs 1 --shard 1/2
expect_exit 2 experiment merge "$tmp/shards/0" "$tmp/shards/seed6" --out "$tmp/m"
expect_err "$tmp/shards/seed6: options.seed"
cp -r "$tmp/shards/1" "$tmp/shards/killed"
sed -i 's/"status": "complete"/"status": "running"/' "$tmp/shards/killed/shard.json"
echo "exit status 137 (job 7_1 on node3, 2026-12-18T09:00:00Z)" >"$tmp/shards/killed/slurm.exit"
expect_exit 2 experiment merge "$tmp/shards/0" "$tmp/shards/killed" --out "$tmp/m"
expect_err "$tmp/shards/killed: status: the shard did not complete (status running; Slurm: exit status 137"
expect_exit 2 experiment merge "$tmp/shards/0" "$tmp/nowhere" --out "$tmp/m"
expect_err "$tmp/nowhere"
[ -e "$tmp/m" ] && fail "a refused merge wrote its folder"
expect_exit 2 experiment stacking --out "$tmp/x" "${small[@]}" --shard 2/2
expect_err "--shard"
expect_exit 2 experiment all --out "$tmp/x" "${small[@]}" --shard 0/2
expect_exit 2 experiment merge "$tmp/shards/0"

# `all`: the six experiments into their folders (the same rows as one by one), then
# filter-scaling.
expect_exit 0 experiment all --out "$tmp/all" "${small[@]}" --jobs 2 --no-plot --max-actions 2 --repeats 1
for name in pick-place stacking fill-glass reject-pick-place reject-stacking reject-fill-glass; do
  check_dir "$tmp/all/$name" "$name"
  diff <(strip "$tmp/$name/runs.csv") <(strip "$tmp/all/$name/runs.csv") >/dev/null ||
    fail "all: $name rows differ from the experiment run alone"
done
[ -s "$tmp/all/filter-scaling/filter_scaling.csv" ] || fail "all: no filter-scaling CSV"

# The progress bar: drawn when stderr is a terminal (script(1), from Debian's essential
# bsdutils, gives the command one), never into a file.
tty_args="experiment pick-place --out $tmp/tty --runs 2 --seed 5 --place-samples 40 --max-configs 40 --no-plot"
expect_exit 0 $tty_args
grep -q $'\r' "$tmp/err" && fail "progress bar written to a file"
if command -v script >/dev/null; then
  script -qec "'$ctamp' $tty_args" /dev/null >"$tmp/tty.out" 2>&1 || fail "experiment under script(1) failed"
  grep -q "experiment pick-place \[.*100% 4/4" "$tmp/tty.out" || fail "no progress bar on a terminal"
fi

# Plots, when matplotlib is present.
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
if $py -c "import matplotlib" 2>/dev/null; then
  $py "$src/scripts/plot_experiment.py" "$tmp/stacking" || fail "plot script failed"
  [ -s "$tmp/stacking/experiment.png" ] || fail "no experiment.png"
fi

# The filtering-time study.
expect_exit 0 experiment filter-scaling --out "$tmp/scaling" --max-actions 3 --repeats 1 --quiet --no-plot
python3 - "$tmp/scaling/filter_scaling.csv" <<'PY' || fail "filter-scaling: malformed CSV"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 6, rows
assert list(rows[0].keys())[:5] == ["task", "num_actions", "num_variables", "num_constraints", "filter_ms"]
assert rows[0]["num_variables"] == "32"
PY
expect_exit 2 experiment filter-scaling --out "$tmp/scaling" --max-actions 11

finish experiment_test
