#!/usr/bin/env bash
# End-to-end test of a 6-DoF dual-arm robot (issue 17): data/robots/ur_dual, two UR5e-like arms
# with mesh collisions (make_ur_dual.py). robot info/check/fk/ik, coarse kinematic maps, scene
# check, solve with both algorithms, the viewer and experiment 1 without false rejections.
# Usage: bash ur_robot_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$src/tests/cli/lib.sh"
export CTAMP_CACHE_DIR=$tmp/cache
urdf=$src/data/robots/ur_dual/ur_dual.urdf
robot=(--robot "$urdf")

# The arms: 6 joints each, the analytic UR-like IK.
expect_exit 0 robot info "${robot[@]}" --json
json_check 'all(len(a["joints"]) == 6 and a["ik"] == "analytic_ur" for a in j["arms"])'
json_check 'j["collision"]["meshes"] == j["collision"]["shapes"] == 25'
expect_exit 0 robot info "${robot[@]}"
grep -q "IK analytic (UR-like, all branches)" "$tmp/out" || fail "robot info text lacks the IK"

# FK -> IK -> FK round trips.
expect_exit 0 robot check "${robot[@]}" --samples 500 --json
json_check 'all(a["success_rate"] == 1.0 and a["solver"] == "analytic_ur" and a["max_position_error_m"] < 1e-9 for a in j["arms"])'

# FK takes 6 angles; IK lists every branch, the original configuration among them.
expect_exit 2 robot fk "${robot[@]}" --arm left --q 0,0,0,0,0,0,0
expect_err "expected 6 comma-separated numbers, got 7"
expect_exit 0 robot fk "${robot[@]}" --arm left --q 0.3,-1.1,1.4,-0.6,1.2,0.4 --json
json_check 'len(j["q"]) == 6 and len(j["joint_names"]) == 6 and j["within_limits"]'
pose=$(python3 -c "import json; t = json.load(open('$tmp/out'))['tcp']; print(','.join(str(x) for x in t['position'] + t['quaternion']))")
expect_exit 0 robot ik "${robot[@]}" --arm left --pose "$pose" --all --json
json_check 'len(j["solutions"]) == 8 and all(len(s["q"]) == 6 for s in j["solutions"])'
json_check 'any(max(abs(a - b) for a, b in zip(s["q"], [0.3, -1.1, 1.4, -0.6, 1.2, 0.4])) < 1e-6 for s in j["solutions"])'

# A scene's initial_q must give each arm its number of angles.
sed 's/left: \[0, -1.2, 1.6, -0.4, 1.57, 0\]/left: [0, -1.2, 1.6, -0.4, 1.57, 0, 0]/' \
  "$src/data/scenes/ur_bimanual.yaml" >"$tmp/seven.yaml"
expect_exit 2 scene check "$tmp/seven.yaml" "${robot[@]}"
expect_err "seven.yaml:"
expect_err "initial_q.left: gives 7 joint angles; the left arm of robot 'ur_dual' has 6"

# The shipped scene, maps (coarse: seconds), and a solve with both algorithms.
expect_exit 0 scene check ur_bimanual "${robot[@]}" --json
json_check 'j["collision_free"] is True'
expect_exit 0 kinmap build "${robot[@]}" --resolution 0.1 --angle-step 0.2 --out "$tmp/ur.ctkm"
# Against the exact IK: no reachable pose at a cell centre is marked unreachable.
expect_exit 0 kinmap check "$tmp/ur.ctkm" "${robot[@]}" --samples 400 --seed 2 --json
json_check 'j["exact_ik"] and j["reference_ik"] == {"left": "analytic_ur", "right": "analytic_ur"}'
json_check 'j["feasible"] > 40 and j["violations_cells"] == 0 and j["violations_linear"] == 0'
for algorithm in dfs saf; do
  expect_exit 0 solve --scene ur_bimanual --sequence ur_bimanual "${robot[@]}" \
    --maps "$tmp/ur.ctkm" --algorithm "$algorithm" --out "$tmp/$algorithm.json"
  json_check "$tmp/$algorithm.json" 'j["outcome"] == "solved" and len(j["joint_names"]["left"]) == 6'
  json_check "$tmp/$algorithm.json" 'all(len(s["q"]) == 6 and all(len(w) == 6 for w in s["path"]) for s in j["steps"])'
done
expect_exit 0 view "$tmp/saf.json" "${robot[@]}" --out "$tmp/saf.html"
[ -s "$tmp/saf.html" ] || fail "view wrote no page"

# Experiment 1 (the shipped pick_place scene) on this robot: SAF never rejects what DFS solves.
expect_exit 0 experiment pick-place --out "$tmp/exp" --runs 2 --seed 3 --max-configs 40 \
  --place-samples 40 --time-limit 120 --path-time-limit 30 --path-checks 20000 --quiet --no-plot \
  "${robot[@]}" --maps "$tmp/ur.ctkm"
json_check "$tmp/exp/summary.json" 'j["comparison"]["false_rejections"] == 0'
json_check "$tmp/exp/summary.json" 'j["algorithms"]["dfs"]["outcomes"]["solved"] + j["algorithms"]["saf"]["outcomes"]["solved"] > 0'

# The same arms with package:// mesh URIs, found through ROS_PACKAGE_PATH.
mkdir -p "$tmp/ros/ur_dual"
cp -r "$src/data/robots/ur_dual/meshes" "$tmp/ros/ur_dual/"
sed 's|filename="meshes/|filename="package://ur_dual/meshes/|' "$urdf" >"$tmp/ur_pkg.urdf"
cp "$src/data/robots/ur_dual/ur_dual.profile.yaml" "$tmp/ur_pkg.profile.yaml"
grep -q 'package://ur_dual/meshes/' "$tmp/ur_pkg.urdf" || fail "the URDF has no package:// URI"
expect_exit 2 robot info --robot "$tmp/ur_pkg.urdf"
expect_err "package://ur_dual/meshes/"
export ROS_PACKAGE_PATH=$tmp/ros
expect_exit 0 robot info --robot "$tmp/ur_pkg.urdf" --json
json_check 'all(a["ik"] == "analytic_ur" for a in j["arms"])'
expect_exit 0 scene check ur_bimanual --robot "$tmp/ur_pkg.urdf"
unset ROS_PACKAGE_PATH

finish ur_robot_test
