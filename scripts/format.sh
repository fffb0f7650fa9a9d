#!/usr/bin/env bash
# clang-format over the C++ sources: --check (default) lists files that differ and fails, --fix rewrites.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:---check}
mapfile -t files < <(git ls-files -co --exclude-standard -- '*.h' '*.hpp' '*.cpp' 2>/dev/null || find include src test -name '*.[ch]pp' -o -name '*.h')
[ ${#files[@]} -eq 0 ] && exit 0
if [ "$mode" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
existing=()
for f in "${files[@]}"; do [ -f "$f" ] && existing+=("$f"); done
# One clang-format for all files (a start each took most of the time): --dry-run -Werror reports
# "<file>:<line>:<col>: error: code should be clang-formatted" for every difference.
rc=0
report=$(clang-format --dry-run -Werror "${existing[@]}" 2>&1 >/dev/null) || rc=$?
mapfile -t bad < <(printf '%s\n' "$report" |
  sed -n 's/^\(.*\):[0-9][0-9]*:[0-9][0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
if [ "$rc" -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
  echo "format-check: clang-format failed (exit ${rc}; is it installed? make deps):"
  printf '%s\n' "$report" | head -20
  exit 1
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "format-check: these files differ from .clang-format (run 'make format'):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "format-check: ${#files[@]} files clean"
