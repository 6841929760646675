#!/usr/bin/env bash
# Submits a sharded ctamp campaign to Slurm (docs/cluster.md): an array job of N shard tasks
# (shard.sbatch), then a merge job (merge.sbatch) that runs once every task has ended.
#
#   scripts/slurm/submit.sh --out CAMPAIGN --shards N [knobs] -- experiment NAME [options...]
#   scripts/slurm/submit.sh --out CAMPAIGN --shards N [knobs] -- kinmap build [options...]
#
# Knobs (each passed to sbatch for the shard tasks; the merge job gets the partition and
# account, one CPU and --merge-time):
#   --partition P     Slurm partition (default: the cluster's default)
#   --account A       Slurm account
#   --time T          time limit of one shard task (sbatch --time; default 1:00:00)
#   --cpus C          CPUs per shard task (default 1); ctamp gets --jobs C (experiment) or
#                     --threads C (kinmap build) unless the options already say
#   --mem M           memory per shard task (sbatch --mem; default: the cluster's default)
#   --merge-time T    time limit of the merge job (default 0:30:00)
#   --only K[,K...]   submit only these shards (re-run a failed or killed one), then the merge
#   --ctamp PATH      the ctamp binary (default: ctamp beside this script's build, build/ctamp,
#                     else the one on PATH); must be reachable from the compute nodes
#   --sbatch ARG      any further sbatch argument for the shard tasks (repeatable)
#   --dry-run         print the sbatch commands instead of running them
#
# Prints the two job ids ("SHARDS_JOB MERGE_JOB") on stdout; logs go to CAMPAIGN/logs/. CAMPAIGN must be on a file system that the
# compute nodes share (the shards write there and the merge reads it).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
usage() { sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

out="" shards="" partition="" account="" time_limit=1:00:00 cpus=1 mem="" merge_time=0:30:00
only="" ctamp="" dry_run=0
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --partition) partition=$2; shift 2 ;;
    --account) account=$2; shift 2 ;;
    --time) time_limit=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --merge-time) merge_time=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --ctamp) ctamp=$2; shift 2 ;;
    --sbatch) extra+=("$2"); shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --) shift; break ;;
    -h | --help) usage ;;
    *) echo "submit.sh: unknown option '$1' (options end with --)" >&2; exit 2 ;;
  esac
done
[[ -n $out && -n $shards && $# -ge 1 ]] || usage
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards must be a positive integer, got '$shards'" >&2; exit 2; }
[[ $cpus =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --cpus must be a positive integer, got '$cpus'" >&2; exit 2; }
case "$1" in
  experiment) kind=experiment ;;
  kinmap)
    [[ ${2:-} == build ]] || { echo "submit.sh: expected 'kinmap build ...'" >&2; exit 2; }
    kind=kinmap
    ;;
  *) echo "submit.sh: expected 'experiment NAME ...' or 'kinmap build ...' after --, got '$1'" >&2; exit 2 ;;
esac
case " $* " in
  *" --shard "* | *" --out "*) echo "submit.sh: leave --shard and --out to the script" >&2; exit 2 ;;
esac
if [[ $kind == experiment ]]; then
  case " $* " in *" --jobs "*) ;; *) set -- "$@" --jobs "$cpus" ;; esac
else
  case " $* " in *" --threads "*) ;; *) set -- "$@" --threads "$cpus" ;; esac
fi

if [[ -z $ctamp ]]; then
  if [[ -x $here/../../build/ctamp ]]; then
    ctamp=$here/../../build/ctamp
  else
    ctamp=$(command -v ctamp || true)
  fi
fi
[[ -n $ctamp && -x $ctamp ]] || { echo "submit.sh: no ctamp binary (give --ctamp PATH)" >&2; exit 2; }
ctamp=$(cd "$(dirname "$ctamp")" && pwd)/$(basename "$ctamp")
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)

if [[ -n $only ]]; then
  [[ $only =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "submit.sh: --only takes K[,K...], got '$only'" >&2; exit 2; }
  for k in ${only//,/ }; do
    [[ $k -lt $shards ]] || { echo "submit.sh: shard $k is not below --shards $shards" >&2; exit 2; }
  done
  array=$only
else
  array=0-$((shards - 1))
fi

common=()
[[ -n $partition ]] && common+=(--partition "$partition")
[[ -n $account ]] && common+=(--account "$account")
shard_args=("${common[@]}" --array "$array" --time "$time_limit" --cpus-per-task "$cpus"
  --output "$out/logs/shard-%A_%a.out" --error "$out/logs/shard-%A_%a.out")
[[ -n $mem ]] && shard_args+=(--mem "$mem")
shard_args+=("${extra[@]}")
merge_args=("${common[@]}" --time "$merge_time" --cpus-per-task 1
  --output "$out/logs/merge-%j.out" --error "$out/logs/merge-%j.out")

# What was submitted, for re-submitting a shard by hand.
{
  printf 'submitted %s:' "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  printf ' %q' "$0" --out "$out" --shards "$shards" --ctamp "$ctamp" -- "$@"
  printf '\n'
} >>"$out/campaign.txt"

if [[ $dry_run -eq 1 ]]; then
  printf 'sbatch'; printf ' %q' --parsable "${shard_args[@]}" "$here/shard.sbatch" "$out" "$shards" "$ctamp" "$@"; printf '\n'
  printf 'sbatch'; printf ' %q' --parsable "${merge_args[@]}" --dependency afterany:JOBID "$here/merge.sbatch" "$out" "$shards" "$ctamp" "$kind"; printf '\n'
  exit 0
fi
job=$(sbatch --parsable "${shard_args[@]}" "$here/shard.sbatch" "$out" "$shards" "$ctamp" "$@")
job=${job%%;*}
merge=$(sbatch --parsable "${merge_args[@]}" --dependency "afterany:$job" \
  "$here/merge.sbatch" "$out" "$shards" "$ctamp" "$kind")
merge=${merge%%;*}
echo "submitted shards as job $job (array $array), merge as job $merge" >&2
echo "shards $job $array" >>"$out/campaign.txt"
echo "merge $merge" >>"$out/campaign.txt"
echo "$job $merge"
