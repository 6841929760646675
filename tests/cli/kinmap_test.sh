#!/usr/bin/env bash
# End-to-end test of `ctamp kinmap`: bash kinmap_test.sh <ctamp binary> <source dir>.
# Builds coarse maps (10 cm, 0.2 rad, three pairs) in a few seconds.
set -uo pipefail
ctamp=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export CTAMP_CACHE_DIR=$tmp/cache
failures=0

fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
# expect CODE PATTERN -- command...: exit code CODE and PATTERN in stdout+stderr.
expect() {
  local code=$1 pattern=$2
  shift 3
  "$@" >"$tmp/out" 2>&1
  local rc=$?
  [[ $rc -eq $code ]] || fail "'$*' exited $rc, expected $code: $(head -c 400 "$tmp/out")"
  [[ -z $pattern ]] || grep -q -- "$pattern" "$tmp/out" || fail "'$*' output lacks '$pattern': $(head -c 400 "$tmp/out")"
}
json_get() { /usr/bin/env python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {}, {'d': d}))" "$@"; }

maps=$tmp/coarse.ctkm
expect 0 "wrote $maps" -- "$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 \
  --pair top/Oz1 --pair side/Oz1 --pair pour --quiet --out "$maps"
[[ -f $maps ]] || fail "no map file written"
ls "$tmp" | grep -q '\.tmp' && fail "temporary file left behind"

expect 0 "justin_torso" -- "$ctamp" kinmap info "$maps"
expect 0 "format:      version 4" -- "$ctamp" kinmap info "$maps"
expect 0 "side/Oz1" -- "$ctamp" kinmap info "$maps"
"$ctamp" kinmap info "$maps" --json >"$tmp/info.json" || fail "info --json"
[[ $(json_get "$tmp/info.json" "len(d['pairs'])") == 3 ]] || fail "info --json: pairs"
[[ $(json_get "$tmp/info.json" "d['resolution']") == 0.1 ]] || fail "info --json: resolution"
[[ $(json_get "$tmp/info.json" "d['pairs'][0]['reachable_cells']['left'] > 0") == True ]] ||
  fail "info --json: reachable cells"

# Without FILE, info, export, plot and check take the cached maps of the default robot (the
# file solve uses); an empty cache is one error naming the file and how to make it.
expect 2 "kinmap build" -- "$ctamp" kinmap info
expect 2 "no kinematic maps of robot justin_torso" -- "$ctamp" kinmap export --arm left --pair top/Oz1
"$ctamp" robot info --json >"$tmp/robot.json" || fail "robot info --json"
cached=$CTAMP_CACHE_DIR/kinmap-justin_torso-$(json_get "$tmp/robot.json" "d['identity']")-r0.0500-a0.1000-v4.ctkm
mkdir -p "$CTAMP_CACHE_DIR" && cp "$maps" "$cached"
expect 0 "file: *$cached" -- "$ctamp" kinmap info
expect 0 "" -- "$ctamp" kinmap export --arm left --pair top/Oz1 --csv "$tmp/default.csv"
"$ctamp" kinmap export "$maps" --arm left --pair top/Oz1 --csv "$tmp/named.csv" &&
  cmp -s "$tmp/default.csv" "$tmp/named.csv" || fail "export without FILE differs from the cached file's"
expect 0 "" -- "$ctamp" kinmap check --samples 200 --seed 5
rm -f "$cached"

"$ctamp" kinmap check "$maps" --samples 3000 --seed 5 --json >"$tmp/check.json"
rc=$?
[[ $rc -eq 0 || $rc -eq 1 ]] || fail "check exited $rc"
for key in samples feasible violations_cells violations_linear off_grid; do
  [[ $(json_get "$tmp/check.json" "'$key' in d") == True ]] || fail "check --json lacks $key"
done
[[ $(json_get "$tmp/check.json" "d['samples']") == 3000 ]] || fail "check: samples"
[[ $(json_get "$tmp/check.json" "d['feasible'] > 50") == True ]] || fail "check: too few feasible"
# At cell centres only angles inside arcs narrower than the step can be missed: well under 1%.
[[ $(json_get "$tmp/check.json" "d['violations_cells'] <= d['feasible'] // 100") == True ]] ||
  fail "check: too many violations at cell centres: $(cat "$tmp/check.json")"
expected_rc=$(json_get "$tmp/check.json" "0 if d['violations_cells'] + d['violations_linear'] == 0 else 1")
[[ $rc -eq $expected_rc ]] || fail "check exited $rc, expected $expected_rc"
"$ctamp" kinmap check "$maps" --samples 3000 --seed 5 --json >"$tmp/check2.json"
cmp -s <(grep -v time_s "$tmp/check.json") <(grep -v time_s "$tmp/check2.json") ||
  fail "check is not reproducible for a fixed seed"

expect 0 "" -- "$ctamp" kinmap export "$maps" --arm left --pair top/Oz1 --csv "$tmp/top.csv"
[[ $(head -1 "$tmp/top.csv") == "x,y,z,reachable,gamma_min,gamma_max" ]] || fail "export header"
cells=$(json_get "$tmp/info.json" "d['arms']['left']['cells']")
[[ $(($(wc -l <"$tmp/top.csv") - 1)) -eq $cells ]] || fail "export: not every cell"
grep -q ',1,' "$tmp/top.csv" || fail "export: no reachable cell"
"$ctamp" kinmap export "$maps" --arm right --pair pour >"$tmp/pour.csv" || fail "export to stdout"
[[ $(wc -l <"$tmp/pour.csv") -eq $((cells + 1)) ]] || fail "export to stdout: not every cell"

if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  expect 0 "wrote $tmp/slice.png" -- "$ctamp" kinmap plot "$maps" --arm left --pair top/Oz1 \
    --z 0.9 --out "$tmp/slice.png"
  [[ $(head -c 4 "$tmp/slice.png" | tail -c 3) == PNG ]] || fail "plot: not a PNG"
fi

# Bad files: refused with exit 2 and a message naming what is wrong.
head -c 100 "$maps" >"$tmp/cut.ctkm"
expect 2 "truncated at byte 100" -- "$ctamp" kinmap info "$tmp/cut.ctkm"
cp "$maps" "$tmp/flip.ctkm"
printf '\x55' | dd of="$tmp/flip.ctkm" bs=1 seek=5000 conv=notrunc status=none
expect 2 "checksum mismatch" -- "$ctamp" kinmap info "$tmp/flip.ctkm"
cp "$maps" "$tmp/v9.ctkm"
printf '\x09' | dd of="$tmp/v9.ctkm" bs=1 seek=8 conv=notrunc status=none
expect 2 "format version 9 not supported" -- "$ctamp" kinmap info "$tmp/v9.ctkm"
expect 2 "bad magic" -- "$ctamp" kinmap info "$src/tests/data/bad/kinmap/not_a_map.ctkm"
expect 2 "truncated" -- "$ctamp" kinmap info "$src/tests/data/bad/kinmap/short_header.ctkm"
expect 2 "cannot open" -- "$ctamp" kinmap info "$tmp/missing.ctkm"
# Maps of another robot: a small version-2 file (the same layout without padding, with a
# CRC-32, which Python's zlib computes) with its identity string rewritten.
v2=$src/tests/data/kinmap/v2_top_oz1_r0.4.ctkm
/usr/bin/env python3 - "$v2" "$tmp/other.ctkm" <<'PY'
import struct, sys, zlib
data = bytearray(open(sys.argv[1], "rb").read()[:-4])
assert struct.unpack_from("<I", data, 8)[0] == 2
name_len = struct.unpack_from("<I", data, 20)[0]
ident_at = 24 + name_len + 4
data[ident_at] = ord("0") if data[ident_at] != ord("0") else ord("1")
open(sys.argv[2], "wb").write(bytes(data) + struct.pack("<I", zlib.crc32(bytes(data))))
PY
expect 2 "built for robot hash" -- "$ctamp" kinmap check "$tmp/other.ctkm" --samples 10
# A version-2 file still loads.
expect 0 "format:      version 2" -- "$ctamp" kinmap info "$v2"
[[ $(head -c 12 "$maps" | tail -c 4 | od -A n -t u4 | tr -d ' ') == 4 ]] || fail "kinmap build did not write version 4"

# A sharded build (docs/cluster.md): three shards of the same build merge into the same maps
# as the unsharded build (the bytes but for the build time and the header's checksum).
coarse=(--resolution 0.1 --angle-step 0.2 --pair top/Oz1 --pair side/Oz1 --pair pour --quiet)
for k in 0 1 2; do
  expect 0 "built shard $k/3" -- "$ctamp" kinmap build "${coarse[@]}" --shard $k/3 --out "$tmp/part$k.ctkmshard"
done
expect 0 "merged 3 shards" -- "$ctamp" kinmap merge "$tmp/part2.ctkmshard" "$tmp/part0.ctkmshard" \
  "$tmp/part1.ctkmshard" --out "$tmp/merged.ctkm"
/usr/bin/env python3 - "$maps" "$tmp/merged.ctkm" <<'PY' || fail "merged shards differ from the whole build"
import struct, sys
def body(path):
    d = open(path, "rb").read()
    header = struct.unpack_from("<Q", d, 20)[0]
    n = struct.unpack_from("<I", d, 28)[0]
    i = 32 + n
    t = i + 4 + struct.unpack_from("<I", d, i)[0] + 8 + 8 + 4  # then the build time
    return d[:t] + d[t + 8:header] + d[header + 8:]
a, b = body(sys.argv[1]), body(sys.argv[2])
sys.exit(0 if a == b and len(a) > 1000 else 1)
PY
expect 2 "shard 1/3 is missing" -- "$ctamp" kinmap merge "$tmp/part0.ctkmshard" "$tmp/part2.ctkmshard" --out "$tmp/m.ctkm"
expect 2 "$tmp/part0.ctkmshard: shard.index: shard 0/3 is also" -- "$ctamp" kinmap merge \
  "$tmp/part0.ctkmshard" "$tmp/part1.ctkmshard" "$tmp/part2.ctkmshard" "$tmp/part0.ctkmshard" --out "$tmp/m.ctkm"
cp "$tmp/part1.ctkmshard" "$tmp/flip.ctkmshard"
printf '\x55' | dd of="$tmp/flip.ctkmshard" bs=1 seek=300 conv=notrunc status=none
expect 2 "$tmp/flip.ctkmshard: checksum: checksum mismatch" -- "$ctamp" kinmap merge \
  "$tmp/part0.ctkmshard" "$tmp/flip.ctkmshard" "$tmp/part2.ctkmshard" --out "$tmp/m.ctkm"
head -c 1000 "$tmp/part1.ctkmshard" >"$tmp/cut.ctkmshard"
expect 2 "$tmp/cut.ctkmshard: size: truncated at byte 1000" -- "$ctamp" kinmap merge \
  "$tmp/part0.ctkmshard" "$tmp/cut.ctkmshard" "$tmp/part2.ctkmshard" --out "$tmp/m.ctkm"
expect 0 "" -- "$ctamp" kinmap build --resolution 0.2 --angle-step 0.2 --pair top/Oz1 --pair side/Oz1 \
  --pair pour --quiet --shard 1/3 --out "$tmp/other.ctkmshard"
expect 2 "$tmp/other.ctkmshard: resolution" -- "$ctamp" kinmap merge "$tmp/part0.ctkmshard" \
  "$tmp/other.ctkmshard" "$tmp/part2.ctkmshard" --out "$tmp/m.ctkm"
expect 2 "bad magic" -- "$ctamp" kinmap merge "$maps" --out "$tmp/m.ctkm"
[[ -e $tmp/m.ctkm ]] && fail "a refused merge wrote a file"
expect 2 "shard" -- "$ctamp" kinmap build "${coarse[@]}" --shard 3/3 --out "$tmp/x.ctkmshard"
expect 2 "needs --out" -- "$ctamp" kinmap build "${coarse[@]}" --shard 0/3

# Bad options.
expect 2 "resolution" -- "$ctamp" kinmap build --resolution -1 --out "$tmp/x.ctkm" --quiet
expect 2 "angle_step" -- "$ctamp" kinmap build --angle-step 0 --out "$tmp/x.ctkm" --quiet
expect 2 "unknown map pair" -- "$ctamp" kinmap build --pair top/Oz7 --out "$tmp/x.ctkm" --quiet
expect 2 "left or right" -- "$ctamp" kinmap export "$maps" --arm middle --pair top/Oz1
expect 2 "no map pair" -- "$ctamp" kinmap export "$maps" --arm left --pair side/Ox1
expect 2 "outside" -- "$ctamp" kinmap plot "$maps" --arm left --pair top/Oz1 --z 9 --out "$tmp/p.png"
expect 2 "samples" -- "$ctamp" kinmap check "$maps" --samples 0
cp "$src/data/robots/justin_torso.urdf" "$tmp/lonely.urdf"
expect 2 "no $tmp/lonely.profile.yaml beside the URDF" -- "$ctamp" kinmap build --robot "$tmp/lonely.urdf" --out "$tmp/x.ctkm"
[[ -e $tmp/x.ctkm ]] && fail "a refused build wrote a file"

# A PNG that cannot be written is bad input, with the reason (no traceback, no matplotlib hint).
expect 2 "/nonexistent/x.png: --out: cannot write: No such file or directory" -- \
  "$ctamp" kinmap plot "$maps" --arm left --pair top/Oz1 --z 0.9 --out /nonexistent/x.png
grep -q -e Traceback -e matplotlib "$tmp/out" && fail "plot to a missing folder: $(cat "$tmp/out")"
# A plot, with --json.
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  expect 0 '"format": "ctamp-kinmap-plot"' -- "$ctamp" kinmap plot "$maps" --arm left --pair top/Oz1 \
    --z 0.9 --out "$tmp/slice.png" --json
  [[ -s $tmp/slice.png ]] || fail "no PNG written"
fi

if [[ $failures -gt 0 ]]; then
  echo "kinmap_test: $failures failure(s)" >&2
  exit 1
fi
echo "kinmap_test: all passed"
