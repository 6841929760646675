#!/usr/bin/env bash
# Runs each libFuzzer target of a CTAMP_FUZZ build for a fixed time (`make fuzz`).
# Usage: fuzz/run.sh BUILD_DIR SECONDS TARGET...
# Each target starts from its seeds (fuzz/corpus/<target>/, never written to) and from what
# earlier runs found (BUILD_DIR/fuzz/corpus/<target>/). A crashing input is written to
# BUILD_DIR/fuzz/artifacts/<target>/; it becomes a regression input under
# tests/data/bad/fuzz/<target>/ (docs/RELIABILITY.md). Exits 1 when any target failed.
set -uo pipefail
build=$(realpath "$1")
seconds=$2
shift 2
source_dir=$(realpath "$(dirname "$0")/..")
failed=()
for t in "$@"; do
  corpus=$build/fuzz/corpus/$t
  artifacts=$build/fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  echo "== fuzz $t: ${seconds} s"
  # -timeout: one input taking longer is a hang; -rss_limit_mb: a huge allocation is a bug.
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} "$build/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "$source_dir/fuzz/corpus/$t" \
    >"$build/fuzz/$t.log" 2>&1
  rc=$?
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' \
    "$build/fuzz/$t.log" | sed 's/^/  /'
  if [[ $rc -ne 0 ]]; then
    failed+=("$t")
    echo "  FAILED (exit $rc): see $build/fuzz/$t.log and $artifacts/"
    grep -E 'ERROR|runtime error|terminate|Test unit written' "$build/fuzz/$t.log" | head -5 | sed 's/^/  | /'
  fi
done
if [[ ${#failed[@]} -ne 0 ]]; then
  echo "fuzz: failed: ${failed[*]}"
  exit 1
fi
echo "fuzz: no crash in $*"
