#!/usr/bin/env bash
# End-to-end test of `ctamp robot`: exit codes, JSON keys, error messages.
# Usage: bash robot_test.sh <ctamp binary> <source dir>
set -u
CTAMP="$1"
SRC="$2"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_rc <code> <args...>: runs ctamp, keeps stdout in $OUT and stderr in $ERR.
expect_rc() {
  local want="$1"; shift
  OUT="$("$CTAMP" "$@" 2>/tmp/ctamp_robot_test_err.$$)"
  local rc=$?
  ERR="$(cat /tmp/ctamp_robot_test_err.$$)"
  [ "$rc" -eq "$want" ] || fail "ctamp $* exited $rc, expected $want; stderr: $ERR"
}
# json_has <key path...>: every dotted path exists in $OUT.
json_has() {
  python3 - "$@" <<PY || fail "JSON lacks one of: $* (got: ${OUT:0:300})"
import json, sys
d = json.loads('''$OUT''')
for path in sys.argv[1:]:
    x = d
    for k in path.split('.'):
        x = x[int(k)] if isinstance(x, list) else x[k]
PY
}

# info
expect_rc 0 robot info --json
json_has robot identity arms.0.joints.6.upper arms.1.ik arms.0.reach_m arms.0.srs.shoulder_to_elbow_m
echo "$OUT" | grep -q '"ik": "analytic_srs"' || fail "default robot should use the analytic IK"
expect_rc 0 robot info
echo "$OUT" | grep -q "left_arm_joint7" || fail "text info lacks joint names"
expect_rc 0 robot info --robot "$SRC/tests/data/robots/offset_arms.urdf" --json
echo "$OUT" | grep -q '"ik": "numeric"' || fail "offset_arms should use the numeric IK"

# fk: q2 = 90 degrees points the left arm forward: TCP at shoulder + (1.008, 0, 0).
expect_rc 0 robot fk --arm left --q 0,1.5707963267948966,0,0,0,0,0 --json
json_has tcp.position tcp.quaternion flange.position joint_names.6 within_limits
python3 -c "
import json, sys
d = json.loads(sys.argv[1])
p = d['tcp']['position']
assert abs(p[0] - 1.358) < 1e-9 and abs(p[1] - 0.256) < 1e-9 and abs(p[2] - 1.48) < 1e-9, p
" "$OUT" || fail "fk TCP position"

# ik: a top grasp above the table is reachable; the answer reproduces the pose.
expect_rc 0 robot ik --arm left --pose 0.7,0.3,0.95,0,1,0,0 --json
json_has exists solution.6 feasible_arm_angles.0.psi_lo solver near
Q="$(python3 -c "import json,sys; print(','.join(repr(v) for v in json.loads(sys.argv[1])['solution']))" "$OUT")"
expect_rc 0 robot fk --arm left --q "$Q" --json
python3 -c "
import json, sys
p = json.loads(sys.argv[1])['tcp']['position']
assert abs(p[0] - 0.7) < 1e-9 and abs(p[1] - 0.3) < 1e-9 and abs(p[2] - 0.95) < 1e-9, p
" "$OUT" || fail "ik solution does not reproduce the pose"
expect_rc 0 robot ik --arm right --pose 0.7,-0.3,0.95,0,1,0,0 --all --samples 12 --json
json_has solutions.0.psi solutions.0.q samples
expect_rc 0 robot ik --arm left --pose 0.7,0.3,0.95,0,1,0,0 --near 0,0.5,0,1,0,0.5,0
# out of reach: a normal negative answer
expect_rc 1 robot ik --arm left --pose 2.5,0.3,0.95,0,1,0,0
expect_rc 1 robot ik --arm left --pose 2.5,0.3,0.95,0,1,0,0 --json
echo "$OUT" | grep -q '"exists": false' || fail "unreachable pose should report exists false"

# check
expect_rc 0 robot check --samples 200 --seed 3 --json
json_has arms.0.samples arms.0.success_rate arms.0.max_position_error_m \
  arms.0.max_orientation_error_rad arms.0.mean_ik_us arms.1.success_rate ok
python3 -c "
import json, sys
for a in json.loads(sys.argv[1])['arms']:
    assert a['success_rate'] == 1.0 and a['max_position_error_m'] < 1e-9, a
" "$OUT" || fail "check on the default robot"

# bad input: exit 2 with a clear message
expect_rc 2 robot fk --arm middle --q 0,0,0,0,0,0,0
echo "$ERR" | grep -q "expected left or right, got .middle." || fail "unknown arm message: $ERR"
expect_rc 2 robot fk --arm left --q 0,0,0,0,0,0
echo "$ERR" | grep -q "expected 7 comma-separated numbers, got 6" || fail "count message: $ERR"
expect_rc 2 robot fk --arm left --q 0,0,0,x,0,0,0
echo "$ERR" | grep -q "'x' is not a number" || fail "non-number message: $ERR"
expect_rc 2 robot fk --arm left --q 0,0,0,nan,0,0,0
expect_rc 2 robot ik --arm left --pose 0.7,0.3,0.95,0,2,0,0
echo "$ERR" | grep -q "quaternion" || fail "quaternion message: $ERR"
expect_rc 2 robot ik --arm left --pose 0.7,0.3,0.95,0,1,0,0 --near 1,2
expect_rc 2 robot check --samples 0
expect_rc 2 robot info --robot "$SRC/data/robots/justin_torso.urdf" \
  --profile "$SRC/tests/data/bad/robot/unknown_key.profile.yaml"
echo "$ERR" | grep -q "unknown_key.profile.yaml:6: arms.left.colour: unknown key" ||
  fail "profile error message: $ERR"
expect_rc 2 robot info --robot /nonexistent/robot.urdf --profile "$SRC/data/robots/justin_torso.profile.yaml"
echo "$ERR" | grep -q "/nonexistent/robot.urdf: file: cannot open the URDF file: no such file" || fail "unreadable: $ERR"
expect_rc 2 robot ik --arm left --robot "$SRC/tests/data/robots/offset_arms.urdf" \
  --pose 0.5,0.3,1.2,1,0,0,0 --all
expect_rc 2 robot

rm -f /tmp/ctamp_robot_test_err.$$
if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "robot_test: all passed"
