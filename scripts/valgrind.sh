#!/usr/bin/env bash
# The test suite under valgrind: no memory error and no leak.  Builds a plain RelWithDebInfo tree (no sanitizer) in
# build-valgrind, then runs every unit test binary (tests/test_*) under
#   valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect
#            --error-exitcode=99 --track-fds=no
# (and scripts/valgrind.supp: FLANN writes bytes it never initialised) with
# FCT_SANITIZED=1 (tests shrink their sizes) and, unless
# FCT_VALGRIND_NO_CLI=1, every tests/cli_*.sh with the facetdb binary wrapped
# by valgrind (a wrapper script passed as the scripts' $1; valgrind's reports
# go to build-valgrind/vg/ so the scripts' own stderr checks are not
# disturbed).  cli_db_crash.sh is left out by default: it SIGKILLs index at
# random points and races processes, which under valgrind measures valgrind
# (FCT_VALGRIND_ALL=1 runs it too).
#   scripts/valgrind.sh [TEST_NAME_REGEX]     (default: every test)
# Prints each test's time and result; exits 1 when any test failed or
# valgrind reported an error or a definite/indirect leak.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
filter=${1:-.}
jobs=${FCT_VALGRIND_JOBS:-$(nproc)}
command -v valgrind >/dev/null || { echo "valgrind: not installed (apt-get install valgrind)" >&2; exit 1; }
bd=$root/build-valgrind
cmake -S . -B "$bd" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFCT_SANITIZE=OFF -DFCT_BUILD_BENCH=OFF >/dev/null || exit 1
cmake --build "$bd" -j"$jobs" >"$bd/build.log" 2>&1 ||
    { tail -n 30 "$bd/build.log" >&2; echo "valgrind: build failed" >&2; exit 1; }
vg=(valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99
    --track-fds=no --suppressions="$root/scripts/valgrind.supp")
rm -rf "$bd/vg" && mkdir -p "$bd/vg" "$bd/tests/tmp"
export FCT_SANITIZED=1 FCT_TEST_TMP=$bd/tests/tmp FCT_SOURCE_DIR=$root
export FCT_SHARED_DATA=${FCT_SHARED_DATA:-$root/../shared/data}
# facetdb under valgrind for the cli scripts: one log per process
wrap=$bd/facetdb-valgrind
printf '#!/bin/sh\nexec %s --log-file=%s/vg/facetdb.%%p.log %s "$@"\n' \
    "${vg[*]}" "$bd" "$bd/facetdb" >"$wrap"
chmod +x "$wrap"

one() { # one NAME COMMAND...: run, print "NAME rc seconds", keep the output
    local name=$1 t0 rc
    shift
    t0=$(date +%s%N)
    "$@" >"$bd/vg/$name.out" 2>&1
    rc=$?
    # Nanoseconds in bash arithmetic: bc is not on a fresh Debian.
    local ds=$(( ($(date +%s%N) - t0) / 100000000 ))
    printf '%-28s rc=%-3s %4d.%ds\n' "$name" "$rc" $((ds / 10)) $((ds % 10))
}
export -f one
export bd

list=()
for t in "$bd"/tests/test_*; do
    [ -x "$t" ] && [ -f "$t" ] || continue
    n=$(basename "$t")
    [[ $n =~ $filter ]] && list+=("$n" "${vg[*]} $t")
done
if [ -z "${FCT_VALGRIND_NO_CLI:-}" ]; then
    for s in tests/cli_*.sh; do
        n=$(basename "$s" .sh)
        [[ $n =~ $filter ]] || continue
        [ "$n" = cli_db_crash ] && [ -z "${FCT_VALGRIND_ALL:-}" ] && continue
        list+=("$n" "bash $root/$s $wrap")
    done
fi
t0=$(date +%s)
printf '%s\0%s\0' "${list[@]}" |
    xargs -0 -n2 -P"$jobs" bash -c 'one "$0" $1' | tee "$bd/vg/summary.txt"
secs=$(($(date +%s) - t0))
failed=0
while read -r name rc _; do
    rc=${rc#rc=}
    # 77 = skipped
    if [ "$rc" != 0 ] && [ "$rc" != 77 ]; then
        failed=1
        echo "--- $name (rc $rc):" >&2
        tail -n 30 "$bd/vg/$name.out" >&2
    fi
done <"$bd/vg/summary.txt"
for log in "$bd"/vg/facetdb.*.log; do
    [ -s "$log" ] || continue
    failed=1
    echo "--- valgrind report of a facetdb process ($log):" >&2
    head -n 40 "$log" >&2
done
n=$(wc -l <"$bd/vg/summary.txt")
if [ "$failed" = 0 ]; then
    echo "valgrind: $n tests clean in ${secs}s (-j$jobs)" >&2
else
    echo "valgrind: FAILED ($n tests, ${secs}s)" >&2
fi
exit "$failed"
