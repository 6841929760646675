#!/usr/bin/env bash
# End-to-end test of `ctamp view` and the inputs a solution records: it can be viewed from any
# folder (the scene and sequence are recorded as absolute paths, the --object overrides too),
# a missing scene is one error suggesting --scene, and a robot other than the solution's is
# refused (exit 2), while the same robot given by a URDF with its profile beside it is taken.
# Usage: bash view_test.sh <ctamp binary> <source dir>
set -u
ctamp=$(realpath "$1")
src=$(realpath "$2")
source "$(dirname "$0")/lib.sh"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

# A scene and a sequence of one's own, given by relative paths from their folder.
mkdir -p "$tmp/work" "$tmp/elsewhere"
cp "$src/data/scenes/pick_place.yaml" "$tmp/work/my_scene.yaml"
cp "$src/data/sequences/pick_place.txt" "$tmp/work/my_sequence.txt"
(cd "$tmp/work" && "$ctamp" solve --scene my_scene.yaml --sequence my_sequence.txt \
  --object cup1=0.6,0.1,0.8,0.3 --maps "$maps" --out sol.json >/dev/null 2>"$tmp/err") ||
  fail "solve in work/: $(cat "$tmp/err")"
json_check "$tmp/work/sol.json" "j['scene'] == '$tmp/work/my_scene.yaml' and j['sequence'] == '$tmp/work/my_sequence.txt'"
json_check "$tmp/work/sol.json" "j['object_overrides'] == ['cup1=0.6,0.1,0.8,0.3'] and len(j['robot']['identity']) > 0"

# Viewed from another folder, with the overrides it was made with.
cd "$tmp/elsewhere"
expect_exit 0 view ../work/sol.json --out plan.html --json
json_check "j['format'] == 'ctamp-view-result' and j['scene'] == '$tmp/work/my_scene.yaml' and j['frames'] > 0"
[ -s plan.html ] || fail "no viewer page written"
grep -q '0.6' plan.html || fail "the page lacks cup1's overridden position"

# The scene gone: one error naming the solution and suggesting --scene; --scene repairs it.
mv "$tmp/work/my_scene.yaml" "$tmp/moved.yaml"
expect_exit 2 view ../work/sol.json --out plan.html
expect_err "sol.json: scene: "
expect_err "pass --scene"
expect_exit 0 view ../work/sol.json --out plan.html --scene "$tmp/moved.yaml"

# The same robot by a URDF with its profile beside it: accepted (the same identity).
cp "$src/data/robots/justin_torso.urdf" "$tmp/same.urdf"
cp "$src/data/robots/justin_torso.profile.yaml" "$tmp/same.profile.yaml"
expect_exit 0 view ../work/sol.json --out plan.html --scene "$tmp/moved.yaml" --robot "$tmp/same.urdf"

# Another robot (one joint limit changed): refused, naming both identities.
sed "0,/lower=\"-2.96705972839036\"/s//lower=\"-2.9\"/" "$src/data/robots/justin_torso.urdf" >"$tmp/other.urdf"
cmp -s "$tmp/other.urdf" "$tmp/same.urdf" && fail "the test robot is not different"
cp "$tmp/same.profile.yaml" "$tmp/other.profile.yaml"
expect_exit 2 view ../work/sol.json --out other.html --scene "$tmp/moved.yaml" --robot "$tmp/other.urdf"
expect_err "robot.identity: the solution was made for robot justin_torso"
[ -e other.html ] && fail "a refused view wrote its page"

finish view_test
