#!/usr/bin/env bash
# The bad-input corpus (docs/RELIABILITY.md "Bad inputs"): every case of
# tests/data/bad/cases.txt must exit with code 2 exactly and print one error line on stderr,
# `ctamp: error: FILE[:LINE]: [FIELD: ]WHAT`, containing the case's expected text, and must
# not crash (no signal, no "terminate called", no sanitizer report).
# Usage: bash bad_input_test.sh <ctamp binary> <source dir>
set -u
ctamp=$1
src=$2
source "$(dirname "$0")/lib.sh"

bad="$src/tests/data/bad"
cases="$bad/cases.txt"
# A cache of its own: no case may build maps, and none may touch the user's cache.
export CTAMP_CACHE_DIR="$tmp/cache"

maps="$tmp/coarse.ctkm"
"$ctamp" kinmap build --resolution 0.1 --angle-step 0.2 --out "$maps" --quiet >/dev/null 2>&1 ||
  fail "could not build coarse maps"

count=0
lineno=0
while IFS= read -r line || [ -n "$line" ]; do
  lineno=$((lineno + 1))
  case "$line" in '' | '#'*) continue ;; esac
  if [[ "$line" != *' | '* ]]; then
    fail "cases.txt:$lineno: expected 'EXPECTED | ARGUMENTS'"
    continue
  fi
  expected=${line%% | *}
  arguments=${line#* | }
  for var in expected arguments; do
    value=${!var}
    value=${value//@BAD@/$bad}
    value=${value//@DATA@/$src/data}
    value=${value//@MAPS@/$maps}
    value=${value//@TMP@/$tmp}
    printf -v "$var" '%s' "$value"
  done
  read -r -a argv <<<"$arguments"
  count=$((count + 1))

  timeout 120 "$ctamp" "${argv[@]}" >"$tmp/out" 2>"$tmp/err"
  code=$?
  where="cases.txt:$lineno (ctamp ${argv[*]})"
  if [ "$code" -ne 2 ]; then
    fail "$where: exit code $code, expected 2"
    sed 's/^/  | /' "$tmp/err" | head -5
    continue
  fi
  if grep -a -q -E 'terminate called|Aborted|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|internal error' "$tmp/err"; then
    fail "$where: crash or internal error on stderr"
    sed 's/^/  | /' "$tmp/err" | head -5
    continue
  fi
  lines=$(wc -l <"$tmp/err")
  if [ "$lines" -ne 1 ]; then
    fail "$where: $lines lines on stderr, expected one error line"
    sed 's/^/  | /' "$tmp/err" | head -5
    continue
  fi
  # FILE[:LINE]: then what is wrong; FILE is a path or an --option.
  if ! grep -a -q -E '^ctamp: error: [^ :]+(:[0-9]+)?: .+' "$tmp/err"; then
    fail "$where: the error line is not 'ctamp: error: FILE[:LINE]: [FIELD: ]WHAT'"
    sed 's/^/  | /' "$tmp/err"
    continue
  fi
  if ! grep -a -q -F -- "$expected" "$tmp/err"; then
    fail "$where: stderr lacks '$expected'"
    sed 's/^/  | /' "$tmp/err"
  fi
done <"$cases"

# The corpus is not allowed to shrink silently.
[ "$count" -ge 100 ] || fail "only $count cases in cases.txt"
echo "bad_input_test: $count cases"
# No case built or wrote maps.
[ -z "$(ls -A "$CTAMP_CACHE_DIR" 2>/dev/null)" ] || fail "a case wrote to the map cache"

finish bad_input_test
