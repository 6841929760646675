#!/usr/bin/env bash
# End-to-end test of a 7-DoF arm that is not SRS (issue 17): data/robots/panda_dual, two
# Panda-like arms with offsets at the elbow and the wrist and mesh collisions, written by
# data/robots/make_panda_dual.py. Its arms get the semi-analytic IK; the maps are coarse here to
# keep the test short (seconds; the full maps are measured in docs/PERFORMANCE.md).
# Usage: bash panda_robot_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$src/tests/cli/lib.sh"
export CTAMP_CACHE_DIR=$tmp/cache
urdf=$src/data/robots/panda_dual/panda_dual.urdf

# The structure is detected from the joint axes: semi-analytic IK, 19 meshes, sampled pairs.
expect_exit 0 robot info --robot "$urdf" --json
json_check 'all(a["ik"] == "semi_analytic" for a in j["arms"])'
json_check 'j["collision"]["meshes"] == 19 and j["collision"]["sampled_configurations"] == 10000'

# FK -> IK -> FK round trips: at least 99.9% found, every solution exact (exit 1 reports the
# few misses the joint-7 sweep may have).
"$ctamp" robot check --robot "$urdf" --samples 3000 --seed 5 --json >"$tmp/out" 2>"$tmp/err"
[ $? -le 1 ] || fail "robot check crashed"
json_check 'all(a["solver"] == "semi_analytic" and a["success_rate"] >= 0.999 for a in j["arms"])'
json_check 'all(a["max_position_error_m"] < 1e-9 and a["max_orientation_error_rad"] < 1e-9 for a in j["arms"])'

# Coarse maps of the pairs the shipped tasks use, and their check against the reference IK: no
# reachable pose at a cell centre outside its cell's arc.
maps=$tmp/panda.ctkm
expect_exit 0 kinmap build --robot "$urdf" --resolution 0.1 --angle-step 0.2 --pair top/Oz1 \
  --quiet --out "$maps"
expect_exit 0 kinmap check "$maps" --robot "$urdf" --samples 400 --seed 2 --reference-restarts 20 \
  --json
json_check 'j["reference_ik"] == {"left": "reference", "right": "reference"}'
json_check 'j["feasible"] > 40 and j["violations_cells"] == 0 and j["violations_linear"] == 0'

# The shipped scene made for it, solved with both algorithms.
expect_exit 0 scene check panda_sort --robot "$urdf"
for algorithm in dfs saf; do
  expect_exit 0 solve --scene panda_sort --sequence panda_sort --robot "$urdf" --maps "$maps" \
    --algorithm "$algorithm" --json
  json_check 'j["outcome"] == "solved"'
done

# Experiment 1 (pick-place) on it: every instance DFS solves, SAF solves too (no false
# rejection).
# The shipped pick_place scene leaves the arms at zero, outside a Panda's joint-4 limits: the
# search starts at zero clamped into them.
expect_exit 0 experiment pick-place --robot "$urdf" --maps "$maps" --runs 6 --seed 3 \
  --algorithms dfs,saf --jobs 1 --max-configs 100 --path-checks 20000 --time-limit 120 \
  --path-time-limit 30 --no-plot --quiet --out "$tmp/exp"
json_check "$tmp/exp/summary.json" 'j["algorithms"]["dfs"]["outcomes"]["solved"] >= 4'
json_check "$tmp/exp/summary.json" 'j["algorithms"]["saf"]["outcomes"]["rejected"] == 0'
json_check "$tmp/exp/summary.json" 'j["algorithms"]["saf"]["outcomes"]["solved"] >= j["algorithms"]["dfs"]["outcomes"]["solved"]'
# The same robot with package:// mesh URIs (the ROS convention): without a package path it is
# exit 2 naming the file; with --package-path every command runs unchanged.
mkdir -p "$tmp/pkgs/panda_dual"
cp -r "$src/data/robots/panda_dual/meshes" "$tmp/pkgs/panda_dual/"
sed 's|filename="meshes/|filename="package://panda_dual/meshes/|' "$urdf" >"$tmp/pkg.urdf"
cp "$src/data/robots/panda_dual/panda_dual.profile.yaml" "$tmp/pkg.profile.yaml"
grep -q 'package://panda_dual/meshes/' "$tmp/pkg.urdf" || fail "the URDF has no package:// URI"
pkg=(--robot "$tmp/pkg.urdf" --package-path "$tmp/pkgs")
expect_exit 2 robot info --robot "$tmp/pkg.urdf"
expect_err "package://panda_dual/meshes/"
expect_exit 0 robot info "${pkg[@]}" --json
json_check 'j["collision"]["meshes"] == 19'
expect_exit 0 scene check panda_sort "${pkg[@]}"
expect_exit 0 kinmap build "${pkg[@]}" --resolution 0.1 --angle-step 0.2 --pair top/Oz1 --quiet \
  --out "$tmp/pkg.ctkm"
expect_exit 0 solve --scene panda_sort --sequence panda_sort "${pkg[@]}" --maps "$tmp/pkg.ctkm" \
  --algorithm saf --json
json_check 'j["outcome"] == "solved"'

finish panda_robot_test
