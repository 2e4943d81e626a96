#!/usr/bin/env bash
# End-to-end test of `facetdb check`: human and JSON output, --orient,
# exit codes 0 (readable), 1 (unreadable), 2 (usage).
source "$(dirname "$0")/lib/cli_common.sh"

# A cube of quads [-1, 1]^3, outward; and a tetrahedron wound inward.
write_cube "$TMP/cube.off"
cat >"$TMP/tet_in.off" <<'EOF'
OFF
4 4 0
0 0 0
1 0 0
0 1 0
0 0 1
3 0 1 2
3 0 3 1
3 0 2 3
3 1 3 2
EOF
# Two triangles sharing an edge, open: one border loop of 4 edges.
cat >"$TMP/open.off" <<'EOF'
OFF
4 2 0
0 0 0
1 0 0
1 1 0
0 1 0
3 0 1 2
3 0 2 3
EOF
printf 'OFF\n4 1 0\n0 0 0\n1 0 0\n0 1\n3 0 1 2\n' >"$TMP/short.off"

# Human table.
run 0 check "$TMP/cube.off"
has "$out" '^vertices +8$'
has "$out" '^faces +6$'
has "$out" '^triangles +12$'
has "$out" '^edges +18$'
has "$out" '^border loops +0$'
has "$out" '^closed +yes$'
has "$out" '^orientable +yes$'
has "$out" '^euler +2$'
has "$out" '^genus +0$'
has "$out" '^volume +8$'
has "$out" '^area +24$'
has "$out" '^bbox min +-1 -1 -1$'

run 0 check "$TMP/open.off"
has "$out" '^border edges +4$'
has "$out" '^border loops +1$'
has "$out" '^closed +no$'
has "$out" '^genus +-$'
has "$out" '^volume +-$'

# JSON.
run 0 check --json "$TMP/cube.off"
has "$out" '^\{.*\}$'
has "$out" '"vertices": 8,'
has "$out" '"closed": true'
has "$out" '"genus": 0,'
has "$out" '"volume": 8'
has "$out" '"bbox_max": \[1, 1, 1\]'
[ "$(wc -l <"$TMP/out")" -eq 1 ] && ok || bad "json is not one line"
run 0 check --json "$TMP/open.off"
has "$out" '"genus": null'
has "$out" '"volume": null'
has "$out" '"border_loops": 1,'
# python3 is a test dependency (scripts/deps.sh test): without it these
# checks fail rather than pass by being skipped.
if ! command -v python3 >/dev/null; then
    bad "python3 is missing: run scripts/deps.sh test"
else
    run 0 check --json "$TMP/tet_in.off"
    if python3 -c 'import json,sys; d=json.load(sys.stdin); sys.exit(0 if d["triangles"]==4 and d["volume"]<0 else 1)' <"$TMP/out"; then ok; else bad "json does not parse or is wrong: $out"; fi
    # A file name that is not UTF-8 still gives valid JSON (U+FFFD for each
    # stray byte), never the raw bytes.
    odd=$(printf "$TMP/odd\\xff\\xfe.off")
    cp "$TMP/cube.off" "$odd"
    run 0 check --json "$odd"
    if python3 -c 'import json,sys; d=json.loads(sys.stdin.buffer.read().decode("utf-8")); sys.exit(0 if d["mesh"].endswith("odd\ufffd\ufffd.off") else 1)' <"$TMP/out"; then ok; else bad "non-UTF-8 name: json not valid UTF-8 or wrong: $out"; fi
fi

# Standard input.
run 0 check - <"$TMP/cube.off"
has "$out" '^closed +yes$'

# Re-orientation.
run 0 check --orient "$TMP/tet_in.off"
has "$out" '^flipped triangles +4$'
has "$out" '^volume after orient +0.1666666'
run 0 check --orient --json "$TMP/cube.off"
has "$out" '"orient": \{"flipped": 0,'
run 0 check --orient -o "$TMP/tet_out.off" "$TMP/tet_in.off"
has "$out" "^written +$TMP/tet_out.off"
run 0 check --json "$TMP/tet_out.off"
has "$out" '"misoriented_edges": 0'
has "$out" '"volume": 0.1666'
# Polygon faces are written reversed with their triangles.
run 0 check --orient -o "$TMP/cube_out.ply" "$TMP/cube.off"
has "$out" '^flipped triangles +0$'
run 0 check "$TMP/cube_out.ply"
has "$out" '^faces +6$'
has "$out" '^volume +8$'
# One quad wound the wrong way: --orient fixes it in the written polygons.
sed 's/^4 4 5 6 7$/4 4 7 6 5/' "$TMP/cube.off" >"$TMP/cube_bad.off"
run 0 check "$TMP/cube_bad.off"
has "$out" '^misoriented edges +4$'
has "$out" '^volume +-$'
run 0 check --orient -o "$TMP/cube_fixed.off" "$TMP/cube_bad.off"
has "$out" '^flipped triangles +2$'
has "$out" '^volume after orient +8$'
run 0 check "$TMP/cube_fixed.off"
has "$out" '^misoriented edges +0$'
has "$out" '^faces +6$'
has "$out" '^volume +8$'
# "-o -": the mesh on standard output, the report on standard error.
run 0 check --orient -o - "$TMP/tet_in.off"
has "$(head -1 "$TMP/out")" '^OFF'
has "$err" '^flipped triangles +4$'
cp "$TMP/out" "$TMP/tet_stdout.off"
run 0 check "$TMP/tet_stdout.off"
has "$out" '^volume +0.1666'
# Writing where it cannot: exit 1.
run 1 check --orient -o "$TMP/no/such/dir/x.off" "$TMP/cube.off"
has "$err" "^facetdb: .*no/such/dir"

# Unreadable input: exit 1 with a "cannot read" message.
run 1 check "$TMP/missing.off"
has "$err" "^facetdb: cannot (read|open) '$TMP/missing.off'"
run 1 check "$TMP"
has "$err" "^facetdb: .*'$TMP'"
run 1 check "$TMP/short.off"
has "$err" "^facetdb: cannot read '$TMP/short.off': line [0-9]+: "
[ -z "$out" ] && ok || bad "stdout not empty on failure: $out"

# Usage errors: exit 2.
run 2 check
has "$err" 'usage: facetdb check'
run 2 check --bogus "$TMP/cube.off"
run 2 check "$TMP/cube.off" "$TMP/open.off"
run 2 check -o "$TMP/x.off" "$TMP/cube.off"
run 2 check --orient -o
run 0 help check
has "$out" '--orient'
# The top-level commands: help, version.
run 0 --version
has "$out" '^facetdb version [0-9]+\.[0-9]+'
run 0 version
run 0 help version
has "$out" 'usage: facetdb version'
run 2 --version extra
run 0 help help
run 2 help nosuchcommand
run 2 nosuchcommand
has "$err" "'nosuchcommand' is not a facetdb command"
# One wording of option errors in every command (half of them printed
# getopt's 'unrecognized option' / 'invalid option -- ' instead).
for cmd in check convert polygonize sweep render synth index query signature list info remove eval; do
    run 2 $cmd --bogus
    has "$err" "^facetdb $cmd: unknown option '--bogus'"
    hasnt "$err" 'unrecognized|invalid option'
done
run 2 index -Z
has "$err" "^facetdb index: unknown option '-Z'"
# Every command's help states its exit statuses (only four did).
for cmd in check convert polygonize sweep render synth index query signature list info remove eval; do
    run 0 help $cmd
    has "$out" '^Exit status: 0 '
done
run 2 query --db
has "$err" "^facetdb query: option '--db' needs a value"
run 2 list --json=1 --db x.db
has "$err" "^facetdb list: option '--json' takes no value"

# A device is refused at once, not read until memory runs out.
if [ -c /dev/zero ]; then
    timeout 20 "$BIN" check /dev/zero >/dev/null 2>"$TMP/err"; rc=$?
    eq "$rc" 1 "check /dev/zero: exit status"
    has "$(cat "$TMP/err")" "cannot read '/dev/zero': is a device"
fi

finish
