#!/usr/bin/env bash
# End-to-end test of `ctamp filter`: exit codes, JSON keys, messages, --graph, --export-lp.
# Usage: bash filter_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

# Coarse maps, built in seconds.
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --quiet --out "$tmp/maps.ctkm" \
  >/dev/null 2>"$tmp/err" || { cat "$tmp/err"; echo "FAIL: kinmap build"; exit 1; }
maps=(--maps "$tmp/maps.ctkm")

# A consistent sequence: exit 0, the documented keys.
expect_exit 0 filter --scene "$src/data/scenes/pick_place.yaml" \
  --sequence "$src/data/sequences/pick_place.txt" "${maps[@]}" --json
json_check "all(k in j for k in ['consistent', 'num_variables', 'num_constraints', \
'domains_created', 'domains_kept', 'intervals', 'culprit_action', 'time_s', 'lp_solves'])"
json_check "j['consistent'] is True and j['culprit_action'] is None"
json_check "j['num_variables'] == 12 + 6 * 4 + 3 * 4 and j['domains_created'] == 1"
json_check "len(j['intervals']) == j['num_variables']"
json_check "j['intervals']['cup1.x@0'] == [0.58, 0.58]"
json_check "all(lo <= hi for lo, hi in j['intervals'].values())"

# Shipped names work in place of paths; text output.
expect_exit 0 filter --scene stacking --sequence stacking "${maps[@]}"
grep -q "CONSISTENT" "$tmp/out" || fail "text output lacks CONSISTENT"
grep -q "k@stack4" "$tmp/out" || fail "text output lacks the stack variable"

# The stacking sequence creates 9 domains (two stacks with equal orientation).
expect_exit 0 filter --scene stacking --sequence stacking "${maps[@]}" --json
json_check "j['domains_created'] == 9 and 1 <= j['domains_kept'] <= 9"

# Out of reach: cup2 at the far right end of the table. Inconsistent, culprit = action 3 (line 5).
expect_exit 1 filter --scene pick_place --sequence pick_place "${maps[@]}" \
  --object cup2=1.10,-0.7,0.80,0 --json
json_check "j['consistent'] is False and j['culprit_action'] == 3"
json_check "j['culprit_line'] == 5 and j['culprit_text'].startswith('pick')"
json_check "j['intervals'] == {} and j['domains_kept'] == 0"
expect_exit 1 filter --scene pick_place --sequence pick_place "${maps[@]}" \
  --object cup2=1.10,-0.7,0.80,0
grep -q "culprit   action 3 (line 5)" "$tmp/out" || fail "text output lacks the culprit"

# A yaw of 45 rad is wrapped (the fixed angle domains used to make this inconsistent).
expect_exit 0 filter --scene pick_place --sequence pick_place "${maps[@]}" \
  --object cup2=0.66,0.02,0.8,45 --json
json_check "j['consistent'] is True and abs(j['intervals']['cup2.gamma@0'][0] - (45 - 14 * __import__('math').pi)) < 1e-9"

# The initial state is checked: overlapping cups, a cup inside the tray, a cup off its location.
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup2=0.60,0.12,0.80,0
expect_err "cup1/cup2"
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup3=0.70,-0.45,0.80,0
expect_err "cup3/tray"
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup2=1.3,0.02,0.80,0
expect_err "location 'table'"

# Two final goals, of which only one (on cup3, which never moves) cannot be met: it is named.
{ grep -v cup3 "$src/data/sequences/stacking.txt"; printf "final cup3 2.0\nfinal cup1 0.5\n"; } >"$tmp/one_bad.txt"
expect_exit 1 filter --scene stacking --sequence "$tmp/one_bad.txt" "${maps[@]}" --json
bad_line=$(grep -n "final cup3" "$tmp/one_bad.txt" | cut -d: -f1)
json_check "j['culprit_action'] is None and j['culprit_final_lines'] == [$bad_line]"
expect_exit 1 filter --scene stacking --sequence "$tmp/one_bad.txt" "${maps[@]}"
grep -q "culprit   the final orientation on line $bad_line\$" "$tmp/out" || fail "text culprit: $(grep culprit "$tmp/out")"

# --graph and --export-lp.
expect_exit 0 filter --scene fill_glass --sequence fill_glass "${maps[@]}" \
  --graph "$tmp/g.dot" --export-lp "$tmp/p.lp"
head -1 "$tmp/g.dot" | grep -q "^graph " || fail "--graph did not write DOT"
grep -q '"C_Pour1(5)"' "$tmp/g.dot" || fail "the DOT lacks the pour constraint"
if command -v dot >/dev/null; then
  grep -q "<svg" "$tmp/g.svg" || fail "no SVG beside the DOT although dot is installed"
fi
grep -qi "subject to" "$tmp/p.lp" || fail "--export-lp did not write an LP"

# --export-lp on an inconsistent sequence writes the LP that proves it (not the feasible LP of
# the initial domain) and names the domain and the constraint: cup2 out of the left arm's
# reach, action 3's C_K is unreachable once a pass has put the TCP box on the cup.
expect_exit 1 filter --scene pick_place --sequence pick_place "${maps[@]}" \
  --object cup2=1.10,-0.7,0.80,0 --export-lp "$tmp/reject.lp" --json
json_check "j['export_lp']['infeasible'] is True and j['export_lp']['domain'] == 1"
json_check "[c['label'] for c in j['export_lp']['constraints']] == ['C_K(3) left top/Oz1 (no reachable cell in the TCP box)']"
grep -qF "\\ domain 1 of 1 (every one is proved empty); INFEASIBLE" "$tmp/reject.lp" ||
  fail "the LP's header lacks the verdict: $(head -3 "$tmp/reject.lp")"
# The two contradictory rows (gamma >= 1, gamma <= 0 on the same variable) are in the file.
python3 - "$tmp/reject.lp" <<'PY' || fail "the exported LP lacks its contradiction"
import re, sys
rows = dict(re.findall(r"^ (ck\d+_unreachable_(?:lo|hi)): (.*)$", open(sys.argv[1]).read(), re.M))
lo = {k[:-3]: v for k, v in rows.items() if k.endswith("_lo")}
assert lo, "no unreachable rows"
for name, expr in lo.items():
    var = expr.split(" >= ")[0]
    assert expr == f"{var} >= 1" and rows[name + "_hi"] == f"{var} <= 0", (expr, rows)
PY
expect_exit 1 filter --scene pick_place --sequence pick_place "${maps[@]}" \
  --object cup2=1.10,-0.7,0.80,0 --export-lp "$tmp/reject.lp"
grep -q "wrote     $tmp/reject.lp: the infeasible LP of domain 1 of 1 after [0-9]* pass.*: C_K(3) left top/Oz1" "$tmp/out" ||
  fail "text output lacks the LP's verdict: $(grep wrote "$tmp/out")"

# Bad input: exit 2 with a message naming the file, line and field.
expect_exit 2 filter --scene pick_place --sequence "$src/tests/data/bad/sequence/unknown_object.txt" \
  "${maps[@]}"
grep -q "unknown_object.txt:3: object: unknown object 'cup9'" "$tmp/err" ||
  fail "bad sequence message: $(cat "$tmp/err")"
expect_exit 2 filter --scene "$tmp/no_such_scene.yaml" --sequence pick_place "${maps[@]}"
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup1=1,2,3
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup1=1,2,3,x
expect_exit 2 filter --scene pick_place --sequence pick_place "${maps[@]}" --object cup7=1,2,3,0
expect_exit 2 filter --scene pick_place --sequence pick_place --maps "$tmp/no_such_maps.ctkm"
expect_exit 2 filter --scene pick_place
printf 'not a map file' >"$tmp/bad.ctkm"
expect_exit 2 filter --scene pick_place --sequence pick_place --maps "$tmp/bad.ctkm"

# A map file of version 4 is checked chunk by chunk as the filter reads it: a corrupted map it
# never reads (the right arm's pour) leaves the answer alone, one it reads (the left arm's
# top/Oz1, all of pick_place's) is refused, naming the map. One byte flipped per chunk.
corrupt_map() {  # corrupt_map IN OUT ARM PAIR (docs/formats/kinmap.md, version 4)
  /usr/bin/env python3 - "$@" <<'PY'
import struct, sys
src, dst, arm, pair = sys.argv[1:]
b = bytearray(open(src, 'rb').read())
assert struct.unpack_from('<I', b, 8)[0] == 4
header = struct.unpack_from('<Q', b, 20)[0]
pos = 28
def take(fmt):
    global pos
    v = struct.unpack_from(fmt, b, pos); pos += struct.calcsize(fmt)
    return v
def string():
    global pos
    n, = take('<I'); pos += n
    return bytes(b[pos - n:pos]).decode()
string(); string(); take('<ddId')
pairs = []
for _ in range(take('<I')[0]):
    pairs.append(string()); take('<12d')
cells = []
for a in range(2):
    _, size = take('<3i'), take('<3i')
    take('<4d'); take('<%dI' % len(pairs))
    cells.append(size[0] * size[1] * size[2])
pos = (header + 8 + 63) // 64 * 64
align = lambda p: (p + 7) // 8 * 8
for a in range(2):
    for name in pairs:
        n = cells[a]
        flags = align(pos); gmin = align(flags + n); gmax = align(gmin + 4 * n); pos = gmax + 4 * n
        if ['left', 'right'][a] == arm and name == pair:
            for first in range(0, n, 4096):
                b[gmax + 4 * first] ^= 0x40
open(dst, 'wb').write(b)
PY
}
corrupt_map "$tmp/maps.ctkm" "$tmp/pour_bad.ctkm" right pour || fail "corrupt_map"
corrupt_map "$tmp/maps.ctkm" "$tmp/top_bad.ctkm" left top/Oz1 || fail "corrupt_map"
expect_exit 0 filter --scene pick_place --sequence pick_place "${maps[@]}" --json
grep -v '_time_s\|"time_s"' "$tmp/out" >"$tmp/good.json"
expect_exit 0 filter --scene pick_place --sequence pick_place --maps "$tmp/pour_bad.ctkm" --json
grep -v '_time_s\|"time_s"' "$tmp/out" | cmp -s - "$tmp/good.json" ||
  fail "a corrupted map the filter does not read changed its answer"
expect_exit 2 filter --scene pick_place --sequence pick_place --maps "$tmp/top_bad.ctkm"
expect_err "checksum mismatch in chunk"
expect_err "of map left top/Oz1"
expect_exit 2 kinmap info "$tmp/pour_bad.ctkm"
expect_err "of map right pour"

finish filter_test
