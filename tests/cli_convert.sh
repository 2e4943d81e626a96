#!/usr/bin/env bash
# facetdb convert end to end: every writer, stdin/stdout, exit codes, messages.
source "$(dirname "$0")/lib/cli_common.sh"
B=$BIN
T=$TMP
# check NAME EXPR: one check that the shell expression EXPR succeeds.
check() { if eval "$2"; then ok; else bad "$1"; fi; }

# a cube of 6 quads with colours
cat > "$T/cube.off" <<'EOM'
OFF
# a comment
8 6 0
-1 -1 -1
-1 1 -1
1 1 -1
1 -1 -1
-1 -1 1
-1 1 1
1 1 1
1 -1 1
4 0 1 2 3 255 0 0
4 4 7 6 5 0 255 0
4 0 4 5 1 0 0 255
4 1 5 6 2 1.0 1.0 0.0
4 2 6 7 3 0 255 255
4 3 7 4 0 255 0 255
EOM
for f in off obj ply stl; do
  check "convert to $f" '"$B" convert "$T/cube.off" "$T/c.$f" >/dev/null 2>&1'
  check "convert back from $f" '"$B" convert "$T/c.$f" "$T/back_$f.off" >/dev/null 2>&1'
done
check "off and ply agree" 'cmp -s "$T/back_off.off" "$T/back_ply.off"'
check "obj keeps quads" 'grep -c "^f .* .* .* .*" "$T/c.obj" | grep -qx 6'
check "stl has 12 triangles" '[ "$(grep -c "endfacet" "$T/c.stl")" = 12 ]'
check "stl welded back to 8 vertices" 'sed -n 2p "$T/back_stl.off" | grep -q "^8 12 "'
check "binary ply" '"$B" convert "$T/cube.off" "$T/b.ply" --binary && head -c 200 "$T/b.ply" | grep -q binary_little_endian'
check "big-endian ply" '"$B" convert "$T/cube.off" "$T/be.ply" --big-endian && head -c 200 "$T/be.ply" | grep -q binary_big_endian'
check "binary round trip" '"$B" convert "$T/be.ply" "$T/be.off" && cmp -s "$T/be.off" "$T/back_off.off"'
check "colours kept" 'grep -q "^4 0 1 2 3 255 0 0 255$" "$T/back_off.off"'
check "no-colors" '"$B" convert "$T/cube.off" "$T/nc.off" --no-colors && grep -q "^4 0 1 2 3$" "$T/nc.off"'
check "stdin to stdout" '"$B" convert - - --format obj < "$T/cube.off" | grep -c "^v " | grep -qx 8'
check "sniff without extension" 'cp "$T/c.ply" "$T/noext" && "$B" convert "$T/noext" "$T/n.off"'
"$B" convert "$T/missing.off" "$T/x.off" 2> "$T/err"; rc=$?
check "missing file exits 1" '[ $rc = 1 ]'
check "missing file message" 'grep -q "^facetdb: cannot open .*missing.off.: No such file" "$T/err"'
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' > "$T/bad.off"
"$B" convert "$T/bad.off" "$T/x.off" 2> "$T/err"; rc=$?
check "bad index exits 1" '[ $rc = 1 ]'
check "bad index message names line" 'grep -q "bad.off.*line 6.*out of range" "$T/err"'
"$B" convert "$T/cube.off" 2>/dev/null; rc=$?
check "one argument is a usage error" '[ $rc = 2 ]'
"$B" convert --format xyz "$T/cube.off" "$T/x" 2>/dev/null; rc=$?
check "unknown format is a usage error" '[ $rc = 2 ]'
check "help" '"$B" convert --help | grep -q "usage: facetdb convert"'
printf 'OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n' | "$B" convert - "$T/x.off" 2> "$T/err"; rc=$?
check "stdin error exits 1" '[ $rc = 1 ]'
check "stdin error names stdin and line" 'grep -q "cannot read .<stdin>.: line 4: .*not finite" "$T/err"'
"$B" convert "$T" "$T/x.off" 2> "$T/err"; rc=$?
check "directory refused" '[ $rc = 1 ] && grep -q "is a directory" "$T/err"'

# Coordinates outside the range the engine computes in are refused where
# they are, not turned into NaN areas later.
printf 'OFF\n3 1 0\n0 0 0\n1e200 0 0\n0 1 0\n3 0 1 2\n' > "$T/far.off"
"$B" check "$T/far.off" 2> "$T/err"; rc=$?
check "coordinate beyond 1e100 refused" '[ $rc = 1 ] && grep -q "far.off.: line 4: vertex 1: coordinate 1e+200 is beyond" "$T/err"'
printf 'OFF\n3 1 0\n0 0 0\n1e-120 0 0\n0 1e-120 0\n3 0 1 2\n' > "$T/speck.off"
"$B" polygonize "$T/speck.off" 2> "$T/err"; rc=$?
check "mesh below 1e-100 across refused" '[ $rc = 1 ] && grep -q "speck.off.: the vertices span only 1e-120" "$T/err"'

# A failed write leaves an existing output as it was, neither truncated nor
# removed: the bytes go to a file beside it first.
mkdir -p "$T/keep"
echo precious > "$T/keep/k.stl"
printf 'OFF\n3 1 0\n0 0 0\n1e50 0 0\n0 1 0\n3 0 1 2\n' > "$T/keep/huge.off"
"$B" convert "$T/keep/huge.off" "$T/keep/k.stl" --binary 2> "$T/err"; rc=$?
check "refused write exits 1" '[ $rc = 1 ] && grep -q "beyond binary STL" "$T/err"'
check "refused write keeps the old file" '[ "$(cat "$T/keep/k.stl")" = precious ]'
"$B" convert "$T/cube.off" "$T/keep/k.stl" >/dev/null 2>&1
check "a good write then replaces it" 'grep -q endsolid "$T/keep/k.stl"'
echo old > "$T/keep/real.off"
chmod 640 "$T/keep/real.off"
ln -sf real.off "$T/keep/link.off"
"$B" convert "$T/cube.off" "$T/keep/link.off" >/dev/null 2>&1
check "through a symlink: the link stays" '[ -L "$T/keep/link.off" ] && cmp -s "$T/keep/real.off" "$T/back_off.off"'
check "the replaced file keeps its mode" '[ "$(stat -c %a "$T/keep/real.off")" = 640 ]'
check "no temporary file left" '[ -z "$(ls "$T/keep" | grep tmp)" ]'
finish
