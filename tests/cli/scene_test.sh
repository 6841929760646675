#!/usr/bin/env bash
# End-to-end test of `ctamp scene check`: exit codes, JSON keys, messages.
# Usage: bash scene_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

# Every shipped scene starts collision free, and each task object is reachable by its arm.
for s in pick_place stacking fill_glass; do
  expect_exit 0 scene check "$src/data/scenes/$s.yaml" --json
  json_check "j['collision_free'] is True and j['colliding_pairs'] == []"
  json_check "all(k in j for k in ['scene', 'file', 'robot', 'bodies', 'locations', 'objects', 'angles'])"
  json_check "all(k in o for o in j['objects'] for k in ['name', 'kind', 'radius', 'height', \
'location', 'orientation', 'position', 'angle', 'stackable', 'grasps', 'reach'])"
done
expect_exit 0 scene check "$src/data/scenes/pick_place.yaml" --json
json_check "all(o['reach']['left']['top']['reachable'] > 0 for o in j['objects'])"
json_check "[l['name'] for l in j['locations']] == ['table', 'rack', 'tray']"
expect_exit 0 scene check "$src/data/scenes/fill_glass.yaml" --json
json_check "{o['name']: o['reach']['left']['top']['reachable'] for o in j['objects'] if o['name'] == 'glass'}['glass'] > 0"
json_check "[o for o in j['objects'] if o['name'] == 'bottle'][0]['reach']['right']['side']['reachable'] > 0"
json_check "'pour' in [o for o in j['objects'] if o['name'] == 'bottle'][0]"
expect_exit 0 scene check "$src/data/scenes/stacking.yaml" --angles 12 --json
json_check "j['angles'] == 12 and all(o['reach']['left']['top']['reachable'] <= 12 for o in j['objects'])"

# A shipped scene by name (as the README's tour runs it), from any folder: the same report as
# its file; a name that is neither a file nor a shipped scene is one error, exit 2.
(cd "$tmp" && "$ctamp" scene check stacking --angles 12 --json >"$tmp/by_name" 2>"$tmp/err") ||
  fail "scene check stacking (a shipped name) failed: $(head -1 "$tmp/err")"
json_check "$tmp/by_name" "j['scene'] == 'stacking' and j['file'].endswith('scenes/stacking.yaml')"
expect_exit 0 scene check "$src/data/scenes/stacking.yaml" --angles 12 --json
python3 -c "import json,sys; a=json.load(open('$tmp/by_name')); b=json.load(open('$tmp/out')); sys.exit(0 if a['objects'] == b['objects'] else 1)" ||
  fail "scene check by name and by file disagree"
expect_exit 2 scene check no_such_scene
expect_err "no_such_scene"

# Text output lists the objects and the verdict.
expect_exit 0 scene check "$src/data/scenes/pick_place.yaml"
grep -q "initial state: collision free" "$tmp/out" || fail "no collision verdict in the text output"
grep -q "cup3" "$tmp/out" || fail "cup3 not listed"

# An object moved into another: exit 1, the pair named.
expect_exit 1 scene check "$src/data/scenes/pick_place.yaml" --object cup1=0.66,0.02,0.8,0 --json
json_check "j['collision_free'] is False and ['cup1', 'cup2'] in j['colliding_pairs']"
expect_exit 1 scene check "$src/data/scenes/pick_place.yaml" --object cup1=0.66,0.02,0.8,0
grep -q "IN COLLISION: cup1/cup2" "$tmp/out" || fail "colliding pair not printed"

# Bad input: exit 2 with file, line and key.
expect_exit 2 scene check "$src/tests/data/bad/scene/nan_height.yaml"
grep -q "nan_height.yaml:16: objects.cup1.height: must be finite" "$tmp/err" ||
  fail "unexpected message: $(cat "$tmp/err")"
expect_exit 2 scene check "$src/tests/data/bad/scene/unknown_location.yaml"
grep -q "objects.cup1.location: unknown location 'shelf'" "$tmp/err" || fail "unknown location message"
expect_exit 2 scene check "$src/data/scenes/no_such_scene.yaml"
expect_exit 2 scene check "$src/data/scenes/pick_place.yaml" --object cup9=0,0,0,0
grep -q "cup9" "$tmp/err" || fail "unknown --object not named"
expect_exit 2 scene check "$src/data/scenes/pick_place.yaml" --object cup1=0,0,0
expect_exit 2 scene check "$src/data/scenes/pick_place.yaml" --angles 0
# --robot alone takes the profile beside the URDF, as every command does; none beside it is
# one error naming the file looked for.
expect_exit 0 scene check "$src/data/scenes/pick_place.yaml" --robot "$src/data/robots/justin_torso.urdf"
cp "$src/data/robots/justin_torso.urdf" "$tmp/lonely.urdf"
expect_exit 2 scene check "$src/data/scenes/pick_place.yaml" --robot "$tmp/lonely.urdf"
expect_err "no $tmp/lonely.profile.yaml beside the URDF"
expect_exit 2 scene check
expect_exit 0 scene check --help

finish scene_test
