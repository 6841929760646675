# Helpers shared by the CLI end-to-end tests; sourced after `ctamp=$1`.
# Every check that fails is printed and counted; `finish NAME` ends the script accordingly.

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_exit CODE ARGS...: runs ctamp ARGS, stdout to $tmp/out, stderr to $tmp/err.
expect_exit() {
  local want=$1
  shift
  "$ctamp" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" != "$want" ]; then
    fail "ctamp $* exited $got, expected $want"
    sed 's/^/  | /' "$tmp/err" | head -5
  fi
}

# json_check [FILE] PYTHON-EXPRESSION: evaluates it with j = the JSON in FILE ($tmp/out).
json_check() {
  local file=$tmp/out
  if [ $# -eq 2 ]; then
    file=$1
    shift
  fi
  python3 -c "import json,sys; j=json.load(open('$file')); sys.exit(0 if ($1) else 1)" 2>/dev/null ||
    fail "JSON check failed on $file: $1"
}

# expect_err TEXT: the last command's stderr contains TEXT.
expect_err() {
  grep -q -- "$1" "$tmp/err" || { fail "stderr lacks '$1'"; sed 's/^/  | /' "$tmp/err" | head -3; }
}

# finish NAME: exit 1 when a check failed.
finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$1: $failures check(s) failed"
    exit 1
  fi
  echo "$1: all checks passed"
}
