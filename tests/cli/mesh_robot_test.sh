#!/usr/bin/env bash
# End-to-end test of a robot as users bring it (issue 17): a URDF whose collision geometry is
# meshes (STL, OBJ, DAE) referenced as package:// URIs, with and without an SRDF. Uses
# tests/data/robots/mesh_torso (the default robot's shapes as meshes, make_mesh_torso.py).
# Usage: bash mesh_robot_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$src/tests/cli/lib.sh"
export CTAMP_CACHE_DIR=$tmp/cache
unset ROS_PACKAGE_PATH
robots=$src/tests/data/robots
urdf=$robots/mesh_torso/mesh_torso.urdf

# A missing package: exit 2 naming the URDF, the link and the URI.
expect_exit 2 robot info --robot "$urdf"
expect_err "mesh_torso.urdf:"
expect_err "link 'base_plate' collision mesh"
expect_err "package://mesh_torso/meshes/base_plate_0.stl"
expect_err "ROS_PACKAGE_PATH"

# --package-path, and ROS_PACKAGE_PATH (a folder holding the package).
expect_exit 0 robot info --robot "$urdf" --package-path "$robots" --json
json_check 'j["collision"]["meshes"] == 19 and j["collision"]["shapes"] == 19'
json_check 'j["collision"]["sampled_configurations"] == 10000'
json_check 'j["collision"]["never_colliding_pairs"] > 0'
ls "$CTAMP_CACHE_DIR"/selfcollision-mesh_torso-*-s10000.json >/dev/null 2>&1 ||
  fail "the sampled self-collision pairs were not cached"
ROS_PACKAGE_PATH=/nonexistent:$robots expect_exit 0 robot info --robot "$urdf"
grep -q "19 meshes" "$tmp/out" || fail "robot info text lacks the mesh count"
grep -q "never collided in the samples" "$tmp/out" || fail "robot info text lacks the sampled pairs"

# The default robot of primitives has no meshes and samples nothing.
expect_exit 0 robot info --json
json_check 'j["collision"]["meshes"] == 0 and j["collision"]["sampled_configurations"] == 0'

# An SRDF replaces the sampling; an SRDF naming an unknown link is exit 2 with its line.
cat >"$tmp/ok.srdf" <<'SRDF'
<?xml version="1.0"?>
<robot name="mesh_torso">
  <disable_collisions link1="torso" link2="left_arm_link2" reason="Never"/>
</robot>
SRDF
expect_exit 0 robot info --robot "$urdf" --package-path "$robots" --srdf "$tmp/ok.srdf" --json
json_check 'j["collision"]["disabled_pairs"] == [{"link1": "left_arm_link2", "link2": "torso", "reason": "srdf: Never"}]'
json_check 'j["collision"]["sampled_configurations"] == 0'
printf '<robot name="x">\n  <disable_collisions link1="torso" link2="elbow"/>\n</robot>\n' >"$tmp/bad.srdf"
expect_exit 2 robot info --robot "$urdf" --package-path "$robots" --srdf "$tmp/bad.srdf"
expect_err "bad.srdf:2: disable_collisions link2: no link 'elbow'"

# The kinematics are the default robot's: FK -> IK -> FK round trips, and a scene check.
expect_exit 0 robot check --robot "$urdf" --package-path "$robots" --samples 200 --json
json_check 'all(a["success_rate"] == 1.0 for a in j["arms"])' 
expect_exit 0 scene check pick_place --robot "$urdf" --package-path "$robots"

# Maps (coarse, to keep the test short) and a solve with both algorithms.
expect_exit 0 kinmap build --robot "$urdf" --package-path "$robots" --resolution 0.1 \
  --angle-step 0.2 --out "$tmp/mesh.ctkm"
for algorithm in dfs saf; do
  expect_exit 0 solve --scene pick_place --sequence pick_place --robot "$urdf" \
    --package-path "$robots" --maps "$tmp/mesh.ctkm" --algorithm "$algorithm" --json
  json_check 'j["outcome"] == "solved"'
done

finish mesh_robot_test
