# Shared preamble and helpers of the end-to-end tests tests/cli_*.sh. This
# file is not a test itself (it lies outside the cli_*.sh glob that CTest
# runs); a test sources it first:
#
#     source "$(dirname "$0")/lib/cli_common.sh"
#
# It sets
#   BIN   the facetdb binary: the script's first argument (usage error without)
#   TMP   a fresh scratch folder $FCT_TEST_TMP/<script name>.<pid> (or under
#         /tmp), removed when the script exits
#   pass, fail   the counts of passed and failed checks
# and defines the helpers below. Every helper that checks counts exactly one
# check, so "N passed" is the number of checks made.
set -u
BIN=${1:?usage: $(basename "$0") FACETDB}
TMP=${FCT_TEST_TMP:-/tmp}/$(basename "$0" .sh).$$
rm -rf "$TMP"
mkdir -p "$TMP" || exit 1
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

# ok: one check passed. bad MESSAGE: one check failed, "FAIL: MESSAGE" on stderr.
# Use them as `CONDITION && ok || bad "what went wrong"`.
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# cli_show TEXT: TEXT for a failure message, cut after 1000 characters (an
# SVG or HTML page would bury the message).
cli_show() {
    if [ "${#1}" -gt 1000 ]; then printf '%s...' "${1:0:1000}"; else printf '%s' "$1"; fi
}

# run EXPECTED_RC ARGS...: runs "$BIN" ARGS; one check that it exits
# EXPECTED_RC. Keeps the exit code in $rc, stdout in $TMP/out and $out,
# stderr in $TMP/err and $err.
run() {
    local want=$1
    shift
    "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    out=$(cat "$TMP/out")
    err=$(cat "$TMP/err")
    if [ "$rc" -eq "$want" ]; then ok; else bad "facetdb $* -> exit $rc, want $want ($err)"; fi
}

# has TEXT ERE / hasnt TEXT ERE: one check that some line of TEXT matches /
# no line of TEXT matches the extended regular expression ERE.
has() { if grep -Eq -- "$2" <<<"$1"; then ok; else bad "output lacks /$2/: $(cli_show "$1")"; fi; }
hasnt() { if grep -Eq -- "$2" <<<"$1"; then bad "output has /$2/: $(cli_show "$1")"; else ok; fi; }

# eq GOT WANT WHAT: one check that the strings GOT and WANT are equal.
eq() { if [ "$1" = "$2" ]; then ok; else bad "$3: got '$1', want '$2'"; fi; }

# write_cube FILE: the cube [-1, 1]^3 as six outward quads in OFF (8
# vertices, 12 triangles once read, volume 8, area 24).
write_cube() {
    cat >"$1" <<'EOF'
OFF
8 6 0
-1 -1 -1
1 -1 -1
1 1 -1
-1 1 -1
-1 -1 1
1 -1 1
1 1 1
-1 1 1
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 2 3 7 6
4 1 2 6 5
4 0 4 7 3
EOF
}

# need_chromium: sets CHROMIUM to the first of chromium, chromium-browser,
# google-chrome on the PATH; without one the script is skipped (exit 77).
need_chromium() {
    local c
    CHROMIUM=""
    for c in chromium chromium-browser google-chrome; do
        if command -v "$c" >/dev/null 2>&1; then CHROMIUM=$(command -v "$c"); break; fi
    done
    if [ -z "$CHROMIUM" ]; then
        echo "skipped: chromium is not installed (apt-get install chromium)"
        exit 77
    fi
}

# finish: the closing line "N passed, N failed"; exits 1 when a check failed
# (or when none ran: a script that checks nothing proves nothing), else 0.
finish() {
    if [ $((pass + fail)) -eq 0 ]; then bad "no checks ran"; fi
    echo "$pass passed, $fail failed"
    if [ "$fail" -ne 0 ]; then exit 1; fi
    exit 0
}
