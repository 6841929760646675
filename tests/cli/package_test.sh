#!/usr/bin/env bash
# The CMake package: `cmake --install` into a temporary prefix, then a separate project finds it
# with find_package(ctamp), links ctamp::ctamp and runs; so does the README's example (examples/).
# Usage: bash package_test.sh <ctamp binary> <source dir>
set -euo pipefail
build=$(dirname "$1")
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
test -f "$tmp/prefix/lib/cmake/ctamp/ctampConfig.cmake"
test -f "$tmp/prefix/include/ctamp/robot/robot_model.h"
test -x "$tmp/prefix/bin/ctamp"
cmake -S "$src/tests/package" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" -j2 >/dev/null
out=$(CTAMP_DATA_DIR="$tmp/prefix/share/ctamp" "$tmp/consumer/consumer")
echo "$out"
[[ "$out" == "justin_torso Oz1 ik ok" ]]

# The README's library example (examples/): built against the installed package like any
# other program, then run on the shipped stacking task (the maps from the cache, built if
# missing): it filters, solves with SAF and prints both summaries.
cmake -S "$src/examples" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/example" -j2 >/dev/null
out=$(CTAMP_DATA_DIR="$tmp/prefix/share/ctamp" "$tmp/example/solve_sequence" 2>/dev/null)
echo "$out"
grep -q '^filter: ' <<<"$out"
grep -q '^solve:  solved' <<<"$out"
# Bad input is reported, not crashed on: exit 2 naming the file.
rc=0
err=$(CTAMP_DATA_DIR="$tmp/prefix/share/ctamp" "$tmp/example/solve_sequence" \
  /nonexistent/scene.yaml /nonexistent/sequence.txt 2>&1 >/dev/null) || rc=$?
echo "$err"
[[ $rc -eq 2 && "$err" == *"/nonexistent/scene.yaml"* ]]
