#!/usr/bin/env bash
# `make test-cluster` (docs/cluster.md): a single-node Slurm cluster on this machine (munged,
# slurmctld, slurmd; loopback only; a munge key made for the test; every file, socket and
# state folder in one temporary folder), then through scripts/slurm/submit.sh:
#   1. a sharded experiment campaign: merged result == the unsharded run (timing columns aside);
#   2. a shard killed on its first attempt: visible (slurm.exit, status running), the merge job
#      refuses it (exit 2 naming the folder), re-submitted alone, then the merge is right;
#   3. a sharded kinematic-map build: merged file == the unsharded build (build time aside).
# Everything is stopped and removed at the end, also on failure (the logs are printed first).
#
#   tests/cluster/test_cluster.sh [BUILD_DIR]     (default build/)
set -euo pipefail

src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
ctamp=$build/ctamp
[[ -x $ctamp ]] || { echo "test-cluster: no $ctamp (make build first)" >&2; exit 1; }
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$tool" >/dev/null || { echo "test-cluster: $tool missing (scripts/setup.sh cluster)" >&2; exit 1; }
done
[[ $(id -u) -eq 0 ]] || echo "test-cluster: not root: slurmd may be unable to start jobs" >&2

tmp=$(mktemp -d /tmp/ctamp-cluster.XXXXXX)
chmod 755 "$tmp"  # munged demands that every folder above its socket be searchable by all
mkdir -p "$tmp/munge" "$tmp/run" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge"
export SLURM_CONF=$tmp/slurm.conf
started=()
failures=0
fail() { echo "test-cluster: FAIL: $*" >&2; failures=$((failures + 1)); }

teardown() {
  local rc=$?
  set +e
  if [[ $rc -ne 0 || $failures -gt 0 ]]; then
    for f in "$tmp"/log/*.log "$tmp"/campaign*/logs/*.out; do
      [[ -f $f ]] && { echo "== $f"; tail -n 30 "$f"; }
    done >&2
  fi
  scancel --user "$(id -un)" >/dev/null 2>&1
  for pidfile in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/munged.pid"; do
    [[ -f $pidfile ]] && kill "$(cat "$pidfile")" 2>/dev/null
  done
  for pid in "${started[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
  exit "$rc"
}
trap teardown EXIT

# Two free loopback ports for slurmctld and slurmd.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mungekey --create --keyfile "$tmp/munge/munge.key"
munged --key-file="$tmp/munge/munge.key" --socket="$tmp/run/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/munge.seed"
started+=("$(cat "$tmp/munge/munged.pid")")
munge -S "$tmp/run/munge.socket" -n | unmunge -S "$tmp/run/munge.socket" >/dev/null ||
  { echo "test-cluster: munge does not work" >&2; exit 1; }

cat >"$SLURM_CONF" <<EOF
ClusterName=ctamptest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/run/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
PlugStackConfig=$tmp/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1,bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
: >"$tmp/plugstack.conf"

slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
started+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
started+=($!)
for _ in $(seq 60); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.5
done
[[ $(sinfo -h -o %T 2>/dev/null) == idle ]] || { echo "test-cluster: the node did not come up" >&2; exit 1; }
echo "test-cluster: single-node Slurm up (slurmctld :$ctld_port, slurmd :$d_port, $tmp)"

# Waits until no job of the given ids is queued or running (at most 5 minutes).
wait_jobs() {
  for _ in $(seq 600); do
    [[ -z $(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null) ]] && return 0
    sleep 0.5
  done
  echo "test-cluster: jobs $* still queued after 5 minutes" >&2
  squeue >&2
  return 1
}

# Compares two experiment folders: instances.csv byte for byte, runs.csv and summary.json with
# the timing columns and keys dropped.
same_experiment() {
  python3 - "$1" "$2" <<'PY'
import csv, json, sys
a, b = sys.argv[1:3]
timing_cols = {"time_s", "overhead_s", "filter_time_s", "path_time_s", "cpu_time_s"}
timing_keys = {"wall_time_s", "time_s", "overhead_s_mean", "solved_time_s_mean",
               "rejected_time_s_mean", "time_ratio_dfs_over_saf", "median_time_ratio_dfs_over_saf",
               "cpu_time_s", "cpu_time_ratio_dfs_over_saf", "median_cpu_time_ratio_dfs_over_saf"}
def rows(d):
    with open(f"{d}/runs.csv") as f:
        r = list(csv.DictReader(f))
    return [{k: v for k, v in row.items() if k not in timing_cols} for row in r]
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in timing_keys}
    return [strip(x) for x in j] if isinstance(j, list) else j
def summary(d):
    with open(f"{d}/summary.json") as f:
        return strip(json.load(f))
ok = True
if rows(a) != rows(b): print("runs.csv differs"); ok = False
if open(f"{a}/instances.csv").read() != open(f"{b}/instances.csv").read():
    print("instances.csv differs"); ok = False
if summary(a) != summary(b):
    print("summary.json differs:", json.dumps(summary(a)), json.dumps(summary(b))); ok = False
if len(rows(a)) == 0: print("no rows"); ok = False
sys.exit(0 if ok else 1)
PY
}

experiment=(experiment pick-place --runs 6 --seed 1000 --time-limit 120 --path-time-limit 30)

# 1. The unsharded run (also fills the map cache the shards then share), and the campaign.
"$ctamp" "${experiment[@]}" --jobs 1 --out "$tmp/whole" --quiet --no-plot
read -r job merge < <("$src/scripts/slurm/submit.sh" --out "$tmp/campaign" --shards 3 \
  --cpus 1 --time 10:00 --partition test -- "${experiment[@]}")
wait_jobs "$job" "$merge"
for k in 0 1 2; do
  grep -q '^exit status 0 ' "$tmp/campaign/shards/$k/slurm.exit" ||
    fail "shard $k: $(cat "$tmp/campaign/shards/$k/slurm.exit" 2>/dev/null || echo no slurm.exit)"
done
[[ -f $tmp/campaign/merged/summary.json ]] || fail "the merge job wrote no summary.json"
same_experiment "$tmp/whole" "$tmp/campaign/merged" ||
  fail "the merged campaign differs from the unsharded run"
[[ $(wc -l <"$tmp/campaign/merged/runs.csv") -eq 13 ]] || fail "merged runs.csv: not 12 rows"
echo "test-cluster: sharded experiment (3 shards) == unsharded run"

# 2. Shard 1 killed (SIGKILL, as by the OOM killer) on its first attempt only. The kill must
# land while the shard runs (its shard.json says running); a shard this small may finish
# within milliseconds, so the wrapper watches without sleeping and, should the shard still
# complete first, clears its folder and starts it again (at most 50 times).
cat >"$tmp/flaky-ctamp" <<EOF
#!/usr/bin/env bash
if [[ " \$* " == *" --shard 1/3 "* && ! -e $tmp/killed-once ]]; then
  touch $tmp/killed-once
  args=("\$@")
  for ((i = 0; i < \${#args[@]}; ++i)); do [[ \${args[i]} == --out ]] && out=\${args[i + 1]}; done
  for _ in \$(seq 50); do
    find "\$out" -mindepth 1 -maxdepth 1 ! -name 'slurm.exit*' -exec rm -rf {} +
    "$ctamp" "\$@" &
    pid=\$!
    until [[ -e \$out/shard.json ]] || ! kill -0 \$pid 2>/dev/null; do :; done
    kill -KILL \$pid 2>/dev/null
    wait \$pid
    status=\$?
    grep -q '"status": "running"' "\$out/shard.json" 2>/dev/null && exit \$status
  done
  echo "flaky-ctamp: the shard completed before every kill" >&2
  exit 1
fi
exec "$ctamp" "\$@"
EOF
chmod +x "$tmp/flaky-ctamp"
read -r job merge < <("$src/scripts/slurm/submit.sh" --out "$tmp/campaign2" --shards 3 \
  --ctamp "$tmp/flaky-ctamp" --time 10:00 -- "${experiment[@]}")
wait_jobs "$job" "$merge"
grep -q '^exit status 137 ' "$tmp/campaign2/shards/1/slurm.exit" ||
  fail "killed shard: slurm.exit says $(cat "$tmp/campaign2/shards/1/slurm.exit" 2>/dev/null)"
grep -q '"status": "running"' "$tmp/campaign2/shards/1/shard.json" ||
  fail "killed shard: its shard.json does not say running"
[[ $(cat "$tmp/campaign2/merge.exit" 2>/dev/null) == "exit status 2" ]] ||
  fail "the merge of a killed shard: $(cat "$tmp/campaign2/merge.exit" 2>/dev/null)"
grep -q "campaign2/shards/1: status: the shard did not complete (status running; Slurm: exit status 137" \
  "$tmp"/campaign2/logs/merge-"$merge".out || fail "the merge's message does not name the killed shard"
[[ -e $tmp/campaign2/merged/runs.csv ]] && fail "the refused merge wrote runs.csv"
read -r job merge < <("$src/scripts/slurm/submit.sh" --out "$tmp/campaign2" --shards 3 \
  --ctamp "$tmp/flaky-ctamp" --time 10:00 --only 1 -- "${experiment[@]}")
wait_jobs "$job" "$merge"
same_experiment "$tmp/whole" "$tmp/campaign2/merged" ||
  fail "after re-running the killed shard, the merge differs from the unsharded run"
echo "test-cluster: a killed shard is reported, refused by the merge, re-run alone, merged"

# 3. A sharded map build (coarse: seconds), against the unsharded build.
kinmap=(kinmap build --resolution 0.2 --angle-step 0.5)
"$ctamp" "${kinmap[@]}" --threads 1 --out "$tmp/whole.ctkm" --quiet >/dev/null
read -r job merge < <("$src/scripts/slurm/submit.sh" --out "$tmp/maps" --shards 4 \
  --time 10:00 -- "${kinmap[@]}")
wait_jobs "$job" "$merge"
python3 - "$tmp/whole.ctkm" "$tmp/maps/maps.ctkm" <<'PY' || fail "the merged maps differ from the unsharded build"
import struct, sys
def body(path):
    d = open(path, "rb").read()  # format version 4 (docs/formats/kinmap.md)
    header = struct.unpack_from("<Q", d, 20)[0]
    n = struct.unpack_from("<I", d, 28)[0]
    i = 32 + n
    m = struct.unpack_from("<I", d, i)[0]
    t = i + 4 + m + 8 + 8 + 4  # resolution, angle step, samples: then the build time
    # without the build time and the header's checksum
    return d[:t] + d[t + 8:header] + d[header + 8:]
a, b = body(sys.argv[1]), body(sys.argv[2])
sys.exit(0 if a == b and len(a) > 1000 else 1)
PY
"$ctamp" kinmap info "$tmp/maps/maps.ctkm" >/dev/null || fail "the merged maps do not load"
echo "test-cluster: sharded map build (4 shards) == unsharded build"

if [[ $failures -gt 0 ]]; then
  echo "test-cluster: $failures failure(s)" >&2
  exit 1
fi
echo "test-cluster: all passed"
