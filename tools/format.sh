#!/usr/bin/env bash
# Lays out every tracked C++ and CUDA file (.h, .cpp, .cu) as .clang-format says, with Debian
# 12's clang-format-14.
#   tools/format.sh           rewrite the files in place
#   tools/format.sh --check   change nothing; name each file and line that differs, exit 1
# ./tsg test runs the check (the ctest test clang_format).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format-14 >/dev/null || {
  echo "format.sh: clang-format-14 not found (apt-get install clang-format-14)" >&2
  exit 2
}
mapfile -t files < <(git ls-files -- '*.h' '*.cpp' '*.cu')
if [ ${#files[@]} -eq 0 ]; then
  echo "format.sh: no tracked C++ files (not a git checkout?)" >&2
  exit 2
fi
case "${1:-}" in
  --check) clang-format-14 --dry-run --Werror "${files[@]}" ;;
  "") clang-format-14 -i "${files[@]}" ;;
  *) echo "usage: tools/format.sh [--check]" >&2; exit 2 ;;
esac
