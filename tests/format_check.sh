#!/usr/bin/env bash
# Every C++ source and header of the project is formatted by the checked-in .clang-format.
# Usage: format_check.sh ROOT
set -euo pipefail
root=$1
cd "$root"
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
mapfile -t files < <(find include src app bench tests examples python viewer -name '*.cpp' -o -name '*.h' 2>/dev/null | sort)
[ ${#files[@]} -gt 0 ] || { echo "format_check: no source found under $root" >&2; exit 1; }
if clang-format --dry-run --Werror "${files[@]}" 2> /tmp/format_check.$$; then
  echo "format_check: ${#files[@]} files formatted as .clang-format says"
  rm -f /tmp/format_check.$$
else
  grep -o '^[^:]*\.\(cpp\|h\)' /tmp/format_check.$$ | sort -u | sed 's/^/format_check: not formatted: /' >&2
  rm -f /tmp/format_check.$$
  echo "format_check: run clang-format -i on the files above" >&2
  exit 1
fi
