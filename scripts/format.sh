#!/bin/bash
# The C++ sources in the style of .clang-format (Google base, 100 columns).
#   scripts/format.sh          reformat every tracked .cc and .h file in place
#   scripts/format.sh --check  list the files that differ and exit 1 if any does (the ctest
#                              `style.clang_format`, registered when clang-format is installed)
# CLANG_FORMAT selects the binary (default: clang-format). Run from anywhere in the tree.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
mapfile -t files < <(git ls-files '*.cc' '*.h' 2>/dev/null || find src fuzz tests -name '*.cc' -o -name '*.h')
if [[ ${1:-} == --check ]]; then
  bad=0
  for f in "${files[@]}"; do
    if ! out=$("$clang_format" --dry-run -Werror "$f" 2>&1); then
      echo "not formatted: $f (scripts/format.sh reformats it)"
      printf '%s\n' "$out" | head -5
      bad=1
    fi
  done
  exit $bad
fi
"$clang_format" -i "${files[@]}"
