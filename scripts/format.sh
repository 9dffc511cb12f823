#!/usr/bin/env bash
# Checks (default) or applies (--fix) the repository's .clang-format to our C++ sources with
# Debian's clang-format. The check fails naming every file that is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.h' '*.cpp' 2>/dev/null || find apps bench examples fuzz include python src tests -name '*.h' -o -name '*.cpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "format: ${#files[@]} files formatted as .clang-format says"
