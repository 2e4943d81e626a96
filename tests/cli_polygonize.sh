#!/usr/bin/env bash
# End-to-end test of `facetdb polygonize`: report (human, JSON), polygon mesh
# (bridged, triangulated, coloured), labels, exit codes 0 / 1 / 2.
source "$(dirname "$0")/lib/cli_common.sh"

# A cube of quads (12 triangles once read).
write_cube "$TMP/cube.off"
# A flat 4x4 grid of quads at z = 0 with the middle 2x2 cells missing.
awk 'BEGIN {
    print "OFF"; nf = 0
    for (i = 0; i < 4; i++) for (j = 0; j < 4; j++)
        if (!(i >= 1 && i <= 2 && j >= 1 && j <= 2)) f[nf++] = i * 5 + j
    print 25, nf, 0
    for (i = 0; i <= 4; i++) for (j = 0; j <= 4; j++) print i, j, 0
    for (k = 0; k < nf; k++) { a = f[k]; print 4, a, a + 5, a + 6, a + 1 }
}' >"$TMP/ring.off"

run 0 polygonize "$TMP/cube.off"
has "$out" 'faces / polygons #P +12 +6'
has "$out" 'vertices #v +8 +8'
has "$out" 'polygon space P_s +36 +24'
has "$out" 'mesh check +closed'

run 0 polygonize --json -e 1 "$TMP/cube.off"
has "$out" '"polygons": 6,'
has "$out" '"polygon_space": 24,'
has "$out" '"area": 24,'
has "$out" '"volume": (8,|8\.0|7\.9999)'
has "$out" '"compression": '

# eq. 2 with other sizes: (8*3*8 + 24*4) / (8*3*8 + 12*3*4) = 288/336
run 0 polygonize --json --float-bytes 8 --int-bytes 4 "$TMP/cube.off"
has "$out" '"compression": 0\.857142857'

# Polygon mesh: one hexagon-free square per side, read back by check.
run 0 polygonize "$TMP/cube.off" -o "$TMP/cube-poly.off" --colors --labels "$TMP/cube.seg"
eq "$(sed -n 2p "$TMP/cube-poly.off" | awk '{print $1, $2}')" "8 6" "cube polygon mesh header"
eq "$(wc -l <"$TMP/cube.seg" | tr -d ' ')" "6" "one label per input face"
eq "$(sort -u "$TMP/cube.seg" | wc -l | tr -d ' ')" "6" "six distinct regions"
run 0 check --json "$TMP/cube-poly.off"
has "$out" '"closed": true'

# The ring: one polygon with a hole, bridged (16 + 8 + 2 ring vertices).
run 0 polygonize --json "$TMP/ring.off" -o "$TMP/ring-poly.off"
has "$out" '"polygons": 1,'
has "$out" '"holes": 1,'
has "$out" '"area": 12,'
has "$out" '"volume": null'
eq "$(sed -n 2p "$TMP/ring-poly.off" | awk '{print $1, $2}')" "24 1" "ring header"
eq "$(tail -n 1 "$TMP/ring-poly.off" | awk '{print $1}')" "26" "bridged ring size"
run 0 check --json "$TMP/ring-poly.off"
has "$out" '"area": 12(,|\.0*[0-9]?,)'
# Triangulated: 26 - 2 triangles, area kept.
run 0 polygonize "$TMP/ring.off" -o "$TMP/ring-tri.ply" --triangulate --binary
run 0 check --json "$TMP/ring-tri.ply"
has "$out" '"faces": 24,'
has "$out" '"area": 12(,|\.0*[0-9]?,)'

# STL output: the bridged ring split into triangles (the n-gon writers skip that step).
run 0 polygonize "$TMP/ring.off" -o "$TMP/ring-poly.stl"
run 0 check --json "$TMP/ring-poly.stl"
has "$out" '"faces": 24,'
has "$out" '"area": 12(,|\.0*[0-9]?,)'

# STL from a closed input is closed and manifold: the ear-clipped polygons,
# not the bridged n-gons split as input faces, whose bridge edges would be
# non-manifold (synth seed 3's sphere_001 has 8 such edges).
"$BIN" synth "$TMP/syn" --count 14 --seed 3 >/dev/null
for f in "$TMP"/syn/*.off; do
    run 0 polygonize "$f" -o "$TMP/syn.stl" --binary
    run 0 check --json "$TMP/syn.stl"
    has "$out" '"closed": true'
    has "$out" '"nonmanifold_edges": 0,'
done

# stdout: the mesh or the labels, not both; the report then goes to stderr.
run 2 polygonize "$TMP/cube.off" -o - --labels -
has "$err" 'both write to stdout'
run 0 polygonize --json "$TMP/cube.off" -o -
has "$out" '^OFF'
has "$err" '"polygons": 6,'
run 0 polygonize "$TMP/cube.off" --labels -
has "$out" '^0$'
has "$err" 'faces / polygons #P +12 +6'
# Options that would be ignored are usage errors.
run 2 polygonize "$TMP/cube.off" -o "$TMP/x.off" --binary
has "$err" 'binary is for PLY and STL'
run 2 polygonize "$TMP/cube.off" --dist-relative
has "$err" 'dist-relative needs --dist'

# Options.
run 0 polygonize --rule mean --place lsq --lsq-weight 0.5 --smooth 2 --dist 0.1 --dist-relative \
    "$TMP/cube.off"
has "$out" 'rule mean, place lsq weight 0.5, smooth 2, dist'

# Errors: usage (2) and failures (1).
run 2 polygonize
run 2 polygonize -e 2 "$TMP/cube.off"
run 2 polygonize -e 1e400 "$TMP/cube.off"
has "$err" "eps '1e400' is not a number in \\[-1, 1\\]"
# Too small for a double is the nearest double, as in awk or Python: 0.
run 0 polygonize --json -e -1e-400 "$TMP/cube.off"
has "$out" '"eps": 0,'
run 2 polygonize --rule median "$TMP/cube.off"
run 2 polygonize --place nearest "$TMP/cube.off"
run 2 polygonize --triangulate "$TMP/cube.off"
run 2 polygonize --bogus "$TMP/cube.off"
run 2 polygonize "$TMP/cube.off" extra
run 1 polygonize "$TMP/missing.off"
has "$err" "^facetdb: .*missing.off"
run 1 polygonize "$TMP/cube.off" -o "$TMP/no/such/dir/x.off"
has "$err" "^facetdb: "

# A report that cannot be written is a failure, not exit 0.
if [ -c /dev/full ]; then
    "$BIN" polygonize "$TMP/cube.off" >/dev/full 2>"$TMP/err"; rc=$?
    eq "$rc" 1 "polygonize to a full stdout: exit status"
    has "$(cat "$TMP/err")" "^facetdb: cannot write standard output: "
fi

finish
