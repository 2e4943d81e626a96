#!/usr/bin/env bash
# Fail when a C source or header differs from what clang-format 14 makes of
# it with the repository's .clang-format (clang-format --dry-run -Werror).
#   scripts/check_format.sh           check every tracked .c and .h file
#   scripts/check_format.sh --fix     rewrite them in place instead
# Without clang-format 14 the check is skipped (exit 77), unless
# FCT_REQUIRE_FORMAT is set (scripts/test.sh sets it: deps.sh installs it).
set -uo pipefail
cd "$(dirname "$0")/.."
cf=""
for c in clang-format-14 clang-format; do
    if command -v "$c" >/dev/null 2>&1 && "$c" --version | grep -q "version 14\."; then
        cf=$c
        break
    fi
done
if [ -z "$cf" ]; then
    echo "format: clang-format 14 is not installed (apt-get install clang-format-14)" >&2
    [ -n "${FCT_REQUIRE_FORMAT:-}" ] && exit 1
    exit 77
fi
# Tracked sources when this is a git checkout, else every .c and .h here.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files '*.c' '*.h')
else
    mapfile -t files < <(find . -path ./build\* -prune -o \( -name '*.c' -o -name '*.h' \) -print)
fi
[ ${#files[@]} -gt 0 ] || { echo "format: no sources found" >&2; exit 1; }
if [ "${1:-}" = --fix ]; then
    "$cf" -i "${files[@]}"
    exit $?
fi
if ! "$cf" --dry-run -Werror "${files[@]}" 2>"${TMPDIR:-/tmp}/fct-format.$$"; then
    grep -E "^[^ ].*: (error|warning):" "${TMPDIR:-/tmp}/fct-format.$$" | cut -d: -f1 | sort -u |
        sed 's/^/format: differs: /' >&2
    rm -f "${TMPDIR:-/tmp}/fct-format.$$"
    echo "format: run scripts/check_format.sh --fix" >&2
    exit 1
fi
rm -f "${TMPDIR:-/tmp}/fct-format.$$"
echo "format: ${#files[@]} files clean"
