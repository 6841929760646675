#!/usr/bin/env bash
# One task of a sharded ctamp campaign (docs/cluster.md): task K of an array of N runs shard K/N
# of an experiment or a kinematic-map build into CAMPAIGN/shards/K/. Submitted by submit.sh:
#
#   sbatch --array=0-(N-1) shard.sbatch CAMPAIGN N CTAMP experiment NAME [options...]
#   sbatch --array=0-(N-1) shard.sbatch CAMPAIGN N CTAMP kinmap build [options...]
#
# Whatever happens, CAMPAIGN/shards/K/slurm.exit ends up saying how the task ended
# ("exit status S (job J_K on NODE, DATE)"): 0 done, 2 bad input, 130 interrupted, 143 killed
# by Slurm (time limit, scancel); `ctamp experiment merge` shows it for a shard that did not
# complete. Re-run one shard alone with `sbatch --array=K ...` (submit.sh --only K).
#SBATCH --job-name=ctamp-shard
#SBATCH --ntasks=1
set -uo pipefail

if [[ $# -lt 5 || -z ${SLURM_ARRAY_TASK_ID:-} ]]; then
  echo "usage: sbatch --array=0-(N-1) shard.sbatch CAMPAIGN N CTAMP experiment|kinmap ..." >&2
  exit 2
fi
campaign=$1 shards=$2 ctamp=$3
shift 3
k=$SLURM_ARRAY_TASK_ID
dir=$campaign/shards/$k
mkdir -p "$dir"
rm -f "$dir/slurm.exit"

child=0
finish() {
  local status=$1
  printf 'exit status %s (job %s_%s on %s, %s)\n' "$status" "${SLURM_ARRAY_JOB_ID:-?}" "$k" \
    "$(hostname)" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" >"$dir/slurm.exit.tmp.$$" &&
    mv -f "$dir/slurm.exit.tmp.$$" "$dir/slurm.exit"
  exit "$status"
}
# Slurm ends a task at its time limit or on scancel with SIGTERM (then SIGKILL): pass it on,
# and record 143.
on_term() {
  [[ $child -gt 0 ]] && kill -TERM "$child" 2>/dev/null
  finish 143
}
trap on_term TERM INT

case "$1" in
  experiment) out=(--out "$dir" --quiet --no-plot) ;;
  kinmap) out=(--out "$dir/maps.ctkmshard" --quiet) ;;
  *)
    echo "shard.sbatch: expected experiment or kinmap, got '$1'" >&2
    finish 2
    ;;
esac
echo "ctamp shard $k/$shards on $(hostname): $ctamp $* --shard $k/$shards ${out[*]}"
"$ctamp" "$@" --shard "$k/$shards" "${out[@]}" &
child=$!
wait "$child"
status=$?
child=0
finish "$status"
