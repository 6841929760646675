#!/usr/bin/env bash
# The merge job of a sharded ctamp campaign (docs/cluster.md), run by submit.sh once every
# task of the array has ended (--dependency=afterany), whatever their exit status: the merge
# itself refuses (exit 2, naming the folder) when a shard is missing, failed or was killed.
#
#   sbatch --dependency=afterany:JOB merge.sbatch CAMPAIGN N CTAMP experiment|kinmap
#
# Experiments merge into CAMPAIGN/merged/ (runs.csv, instances.csv, summary.json, plots); map
# builds into CAMPAIGN/maps.ctkm.
#SBATCH --job-name=ctamp-merge
#SBATCH --ntasks=1
set -uo pipefail

if [[ $# -ne 4 ]]; then
  echo "usage: sbatch merge.sbatch CAMPAIGN N CTAMP experiment|kinmap" >&2
  exit 2
fi
campaign=$1 shards=$2 ctamp=$3 kind=$4
for ((k = 0; k < shards; ++k)); do
  marker=$campaign/shards/$k/slurm.exit
  if [[ ! -f $marker ]]; then
    echo "merge: shard $k/$shards left no $marker (never started, or its node died)" >&2
  elif ! grep -q '^exit status 0 ' "$marker"; then
    echo "merge: shard $k/$shards: $(cat "$marker")" >&2
  fi
done
case "$kind" in
  experiment)
    dirs=()
    for ((k = 0; k < shards; ++k)); do dirs+=("$campaign/shards/$k"); done
    "$ctamp" experiment merge "${dirs[@]}" --out "$campaign/merged"
    ;;
  kinmap)
    files=()
    for ((k = 0; k < shards; ++k)); do
      [[ -f $campaign/shards/$k/maps.ctkmshard ]] && files+=("$campaign/shards/$k/maps.ctkmshard")
    done
    if [[ ${#files[@]} -eq 0 ]]; then
      echo "merge: no shard file in $campaign/shards" >&2
      exit 2
    fi
    "$ctamp" kinmap merge "${files[@]}" --out "$campaign/maps.ctkm"
    ;;
  *)
    echo "merge.sbatch: expected experiment or kinmap, got '$kind'" >&2
    exit 2
    ;;
esac
status=$?
echo "exit status $status" >"$campaign/merge.exit"
exit "$status"
