#!/usr/bin/env bash
# Run two facetdb binaries over the same inputs and compare what they write,
# byte for byte: standard output, standard error, the exit code and every
# file a command writes.  A refactoring must leave all of it identical.
#
#   scripts/compare_outputs.sh OLD_BIN NEW_BIN [DATA_DIR]
#
# DATA_DIR (default ../shared/data beside the repository) holds cgal/ and
# paper/ meshes; generated ones (facetdb synth) are added to them.  Each case
# runs in the same scratch folder for both binaries, so paths in the outputs
# agree; only timings and wall-clock stamps are masked (see mask()), and
# database and FLANN files (which hold a random id and the time of indexing)
# are compared through what list, info, query and eval print of them.
# Prints one line per differing case with its first differing lines and a
# closing "N cases: identical" or "N cases, M differ"; exits 1 when any
# differs.  FCT_COMPARE_KEEP=1 keeps the scratch folder (its path is printed).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 OLD_BIN NEW_BIN [DATA_DIR]" >&2; exit 2; }
old_bin=$(realpath "$1") || exit 2
new_bin=$(realpath "$2") || exit 2
data=$(realpath "${3:-$root/../shared/data}") || exit 2
[ -x "$old_bin" ] && [ -x "$new_bin" ] || { echo "compare: both binaries must be executable" >&2; exit 2; }
[ -d "$data/cgal" ] || { echo "compare: no meshes in $data/cgal" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/fct-compare.XXXXXX")
[ -n "${FCT_COMPARE_KEEP:-}" ] && echo "compare: scratch folder $work" >&2
[ -z "${FCT_COMPARE_KEEP:-}" ] && trap 'rm -rf "$work"' EXIT
in=$work/in
run=$work/run
mkdir -p "$in" "$work/old" "$work/new"
n_cases=0
n_diff=0

# Timings and stamps: the only fields that may differ between two runs (and
# the size of a FLANN file, whose randomized trees differ from run to run).
mask() {
    sed -E -i \
        -e 's/^(time {2,}).*/\1<time>/' \
        -e 's/"time": \{[^}]*\}/"time": <time>/g' \
        -e 's/"(open|analyse|search|read|poly|desc|total)_ms": ?[-0-9.e+]+/"\1_ms":<t>/g' \
        -e 's/(open|analysis|search) [0-9.]+ ms/\1 <t> ms/g' \
        -e 's/[0-9]+\.[0-9]+ s, ([0-9]+ jobs?)/<t> s, \1/' \
        -e 's/"added": ?[-0-9.e+]+/"added":<t>/g' \
        -e 's/"index_files":\{[^}]*\}/"index_files":<sizes>/' \
        "$@"
}

# r NAME ARGS...: inside a case, run the binary under test with ARGS; its
# stdout, stderr and exit code go to NAME.out, NAME.err and NAME.rc.
r() {
    local name=$1
    shift
    "$BIN" "$@" >"$name.out" 2>"$name.err"
    echo $? >"$name.rc"
}
# ri NAME INPUT ARGS...: the same with INPUT on standard input.
ri() {
    local name=$1 input=$2
    shift 2
    "$BIN" "$@" <"$input" >"$name.out" 2>"$name.err"
    echo $? >"$name.rc"
}

# case_ NAME BODY: run the shell code BODY once per binary (BIN set, in an
# empty $run), keep what it leaves, mask it and compare.
case_() {
    local name=$1 body=$2 side
    n_cases=$((n_cases + 1))
    for side in old new; do
        if [ $side = old ]; then BIN=$old_bin; else BIN=$new_bin; fi
        rm -rf "$run" && mkdir -p "$run"
        (cd "$run" && eval "$body") >/dev/null 2>&1
        find "$run" \( -name '*.db' -o -name '*.db-*' -o -name '*.flann' \) -delete
        find "$run" -type f \( -name '*.out' -o -name '*.err' -o -name '*.json' -o -name '*.csv' \
            -o -name '*.txt' -o -name '*.html' \) -print0 | xargs -0 -r sed -i "s#$work#<work>#g"
        local f
        while IFS= read -r -d '' f; do mask "$f"; done < <(find "$run" -type f \( -name '*.out' \
            -o -name '*.err' -o -name '*.json' \) -print0)
        rm -rf "$work/$side/$name" && mv "$run" "$work/$side/$name"
    done
    if ! diff -r "$work/old/$name" "$work/new/$name" >"$work/diff.txt" 2>&1; then
        n_diff=$((n_diff + 1))
        echo "DIFFERS: $name"
        head -n 12 "$work/diff.txt" | sed 's/^/    /'
    fi
    rm -rf "$work/old/$name" "$work/new/$name"
}

# ---- inputs ---------------------------------------------------------------
meshes=()
for f in "$data"/cgal/* "$data"/paper/*; do
    case "${f,,}" in *.off | *.ply | *.obj | *.stl) meshes+=("$f") ;; esac
done
"$old_bin" synth "$in/gen" --count 14 --seed 7 --classes box,sphere,cylinder,torus,table,dumbbell,cone \
    >/dev/null || { echo "compare: synth failed" >&2; exit 2; }
"$old_bin" synth "$in/db" --count 21 --seed 3 >/dev/null
"$old_bin" synth "$in/db2" --count 6 --seed 11 --classes sphere,box >/dev/null
for f in "$in"/gen/*.off; do meshes+=("$f"); done
# Conversions give PLY (ASCII, binary both ways), OBJ and STL inputs too.
"$old_bin" convert "$in/gen/sphere_001.off" "$in/sphere_le.ply" --binary >/dev/null
"$old_bin" convert "$in/gen/box_000.off" "$in/box_be.ply" --big-endian >/dev/null
"$old_bin" convert "$in/gen/torus_004.off" "$in/torus.obj" >/dev/null
"$old_bin" convert "$in/gen/cone_003.off" "$in/cone.stl" --binary >/dev/null
"$old_bin" convert "$in/gen/table_005.off" "$in/table.stl" >/dev/null
meshes+=("$in/sphere_le.ply" "$in/box_be.ply" "$in/torus.obj" "$in/cone.stl" "$in/table.stl")
# Bad input: empty, garbage, cut short, a folder, a missing file, bad counts.
: >"$in/empty.off"
printf 'this is not a mesh\n' >"$in/garbage.off"
head -c 300 "$in/sphere_le.ply" >"$in/short.ply"
head -c 200 "$in/cone.stl" >"$in/short.stl"
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n3 0 1 2\n' >"$in/badindex.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n' >"$in/nan.off"
printf 'OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n' >"$in/nofaces.off"
printf 'OFF\n99999999 1 0\n0 0 0\n' >"$in/toomany.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n' >"$in/badply.ply"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 7\n' >"$in/badobj.obj"
mkdir -p "$in/folder.off"
bad=("$in/empty.off" "$in/garbage.off" "$in/short.ply" "$in/short.stl" "$in/badindex.off"
     "$in/nan.off" "$in/nofaces.off" "$in/toomany.off" "$in/badply.ply" "$in/badobj.obj"
     "$in/folder.off" "$in/missing.off")

# ---- per mesh -------------------------------------------------------------
i=0
for m in "${meshes[@]}"; do
    i=$((i + 1))
    b=$(basename "$m")
    case_ "mesh$i-$b-polygonize" "
        r p1 polygonize '$m' -o p1.off
        r p2 polygonize '$m' --json -e 0.945 --rule mean --place lsq -o p2.ply --binary
        r p3 polygonize '$m' -e 1 --smooth 2 --dist 0.01 --dist-relative -o p3.obj --colors --labels p3.seg
        r p4 polygonize '$m' -e 0.905 --triangulate -o p4.stl
        r p5 polygonize '$m' -e 0.9 --place lsq --lsq-weight 0.5 -o p5.stl --binary --float-bytes 8 --int-bytes 4
        r p6 polygonize '$m' --triangulate --colors -o p6.ply
        r p7 polygonize '$m' -o - --labels p7.seg
        r p8 polygonize '$m' --dist 0.001 --json --labels -"
    case_ "mesh$i-$b-sweep-check" "
        r s1 sweep '$m'
        r s2 sweep '$m' --format csv --eps 1,0.99,0.95,0.8,0.5
        r s3 sweep '$m' --format json --rule mean --place lsq --smooth 1
        r s4 sweep '$m' --plot s4.svg
        r c1 check '$m'
        r c2 check '$m' --json
        r c3 check '$m' --orient -o c3.off
        r c4 check '$m' --orient --json"
    case_ "mesh$i-$b-signature-convert" "
        r g1 signature '$m'
        r g2 signature '$m' --format json --eps 0.985,0.9
        r v1 convert '$m' v1.ply --binary
        r v2 convert '$m' v2.ply --big-endian --no-colors
        r v3 convert '$m' v3.obj
        r v4 convert '$m' v4.stl
        r v5 convert '$m' v5.stl --binary
        r v6 convert '$m' - --format off"
done
# Rendering is the slowest: every mesh once small, a few in every mode.
for m in "${meshes[@]}"; do
    i=$((i + 1))
    b=$(basename "$m")
    case_ "mesh$i-$b-render" "
        r d1 render '$m' -o d1.png --size 160x120
        r d2 render '$m' -o d2.svg --size 160x120 -e 0.945"
done
for m in "$data"/cgal/elephant-with-holes.off "$data"/cgal/fandisk.off "$data"/paper/*.off \
         "$in/gen/table_005.off"; do
    [ -f "$m" ] || continue
    i=$((i + 1))
    b=$(basename "$m")
    case_ "mesh$i-$b-render-all" "
        r d3 render '$m' -o d3.png
        r d4 render '$m' -o d4.png --original --edges --view front --size 300x200
        r d5 render '$m' -o d5.svg --side-by-side --view side --size 300x200
        r d6 render '$m' -o d6.png --sweep --size 200x160 --supersample 1 --line-width 0
        r d7 render '$m' --html d7.html --size 200x160 --eps-list 0.99,0.9
        r d8 render '$m' -o d8.png --view top --supersample 4 --size 120x90 --original"
done

# ---- standard input and output ------------------------------------------
case_ "stdin" "
    ri i1 '$in/gen/box_000.off' polygonize -
    ri i2 '$in/gen/box_000.off' check - --json
    ri i3 '$in/sphere_le.ply' convert - i3.obj
    ri i4 '$in/cone.stl' sweep -
    ri i5 '$in/gen/box_000.off' polygonize - -o - --triangulate"

# ---- bad input and usage errors ------------------------------------------
body=""
for m in "${bad[@]}"; do
    b=$(basename "$m")
    body+="r bad-$b-p polygonize '$m'
r bad-$b-c check '$m'
r bad-$b-v convert '$m' out.ply
r bad-$b-s sweep '$m'
r bad-$b-g signature '$m'
r bad-$b-r render '$m' -o x.png
"
done
case_ "bad-input" "$body"
g=$in/gen/box_000.off
case_ "usage" "
    r u0
    r u1 --version
    r u2 version
    r u3 help
    r u4 nosuchcommand
    r u5 help polygonize
    r u6 help nosuch
    r u7 version extra
    for c in check convert polygonize sweep synth index query signature list info remove eval render; do
        r h-\$c \$c --help
        r x-\$c \$c --no-such-option
        r y-\$c \$c
    done
    r e1 polygonize '$g' -e 2
    r e2 polygonize '$g' -e -1.5
    r e3 polygonize '$g' -e abc
    r e4 polygonize '$g' -e nan
    r e5 polygonize '$g' -e 0
    r e6 polygonize '$g' -e -1
    r e7 polygonize '$g' --rule x
    r e8 polygonize '$g' --place x
    r e9 polygonize '$g' --smooth -1
    r e10 polygonize '$g' --float-bytes 3
    r e11 polygonize '$g' --dist -1
    r e12 polygonize '$g' -o x.xyz
    r e13 polygonize '$g' --lsq-weight nan
    r e14 polygonize '$g' '$g'
    r e15 polygonize '$g' --json --labels - -o -
    r e16 polygonize '$g' -o /nonexistent/dir/x.off
    r w1 sweep '$g' --eps 1,2
    r w2 sweep '$g' --eps 0
    r w3 sweep '$g' --eps -1,-0.5
    r w4 sweep '$g' --eps abc
    r w5 sweep '$g' --eps 1,,2
    r w6 sweep '$g' --eps 0.9,0.9
    r w7 sweep '$g' --eps 1,0.9,0.8,0.7,0.6,0.5,0.4,0.3,0.2,0.1,0.05,0.01,0.001,0.0001,0.00001,0.000001,1e-7
    r w8 sweep '$g' --format xml
    r w9 sweep '$g' --plot - --format csv
    r w10 sweep '$g' --eps 1e-400
    r w11 sweep '$g' --eps 1e400
    r w12 sweep '$g' --eps ' 0.9'
    r w13 sweep '$g' --eps '0.9,'
    r w14 sweep '$g' --plot -
    r s1 signature '$g' --eps 1.5
    r s2 signature '$g' --eps 0
    r s3 signature '$g' --eps -1
    r s4 signature '$g' --eps abc
    r s5 signature '$g' --eps 0.9,0.9
    r s6 signature '$g' --eps 1,0.9,0.8,0.7,0.6,0.5,0.4,0.3,0.2
    r s7 signature '$g' --format x
    r s8 signature --all
    r s9 signature '$g' --db x.db
    r d1 render '$g' -e 1.1 -o x.png
    r d2 render '$g' --eps-list 0,1 --sweep -o x.png --size 80x60
    r d3 render '$g' --eps-list 2 --sweep -o x.png
    r d4 render '$g' --eps-list -1 --sweep -o x.png --size 80x60
    r d5 render '$g' -o x.gif
    r d6 render '$g' --size 0x10 -o x.png
    r d7 render '$g' --supersample 5 -o x.png
    r d8 render '$g' --view x -o x.png
    r d9 render '$g' --original --sweep -o x.png
    r d10 render '$g'
    r d11 render '$g' --eps-list 0.9,0.9 --sweep -o x.png --size 80x60
    r d12 render '$g' --line-width -1 -o x.png
    r n1 synth s1 --count 0
    r n2 synth s2 --classes box,nothing
    r n3 synth s3 --count 3 --seed 9 --classes cone
    r c1 convert '$g' x.abc
    r c2 convert '$g' x.off --from xyz
    r c3 convert '$g'
    r c4 check '$g' -o x.off"

# ---- a small database -----------------------------------------------------
case_ "db" "
    r i1 index '$in/db' --db d.db --labels '$in/db/labels.csv' --jobs 1
    r i2 index '$in/db' --db d.db --labels '$in/db/labels.csv' --jobs 1 -v
    r i3 index '$in/db2' '$g' --db d.db --jobs 1 --verbose
    r l1 list --db d.db
    r l2 list --db d.db --json
    r f1 info --db d.db
    r f2 info --db d.db --json
    r f3 info --db d.db --check
    r q1 query '$in/db/box_000.off' --db d.db
    r q2 query '$in/db/box_000.off' --db d.db -k 5 --json
    r q3 query --id 3 --db d.db -k 4 --kind d2
    r q4 query --path '$in/db/cone_003.off' --db d.db -k 2 --kind combo --json
    r q5 query '$in/gen/sphere_001.off' --db d.db --exact -k 7
    r q6 query '$in/gen/torus_004.off' --db d.db --method kdtree -k 6
    r q7 query '$in/gen/torus_004.off' --db d.db --method kdtree -k 6 --json
    r q8 query --id 5 --db d.db -k 3 --html q8.html
    r q9 query --id 999 --db d.db
    r q10 query --path /no/such.off --db d.db
    r q11 query '$in/garbage.off' --db d.db
    r q12 query '$g' --db d.db -k 0
    r q13 query '$g' --db d.db --kind nosuch
    r q14 query '$g' --db nosuch.db
    r q15 query '$g' --db d.db --method x
    r g1 signature --db d.db --all
    r g2 signature --db d.db --id 4 --format json
    r g3 signature --db d.db --id 999
    r e1 eval --db d.db
    r e2 eval --db d.db --json
    r e3 eval --db d.db --kind d2 --matrix e3.bin --cla e3.cla
    r e4 eval --db d.db --kind poly --html e4.html
    r e5 eval --db d.db --kind combo --json
    r e6 eval --db d.db --matrix e6.bin
    r e7 eval --db d.db --kind nosuch
    r m1 remove --db d.db 2 '$in/db/torus_004.off'
    r m2 remove --db d.db 999
    r m3 remove --db d.db 2
    r l3 list --db d.db
    r f4 info --db d.db --json
    r e8 eval --db d.db --kind poly
    r x1 index '$in/db' --db d.db --eps 0.9
    r x2 index '$in/db' --db d2.db --eps 2
    r x3 index '$in/db' --db d2.db --eps 0
    r x4 index '$in/db' --db d2.db --eps 0.9,0.9
    r x5 index '$in/db' --db d2.db --eps 1,0.9,0.8,0.7,0.6,0.5,0.4,0.3,0.2
    r x6 index '$in/db' --db d2.db --eps -0.5
    r x7 index '$in/db'
    r x8 index --db d2.db
    r x9 index '$in/db' --db d2.db --jobs 0
    r x10 index '$in/db' --db d2.db --labels /no/labels.csv
    r x11 index '$in/db2' --db d3.db --eps 0.99,0.95 --max-polygons 5 --batch 2 --jobs 1
    r x12 list --db d3.db --json
    r x13 info --db d3.db
    r x14 signature --db d3.db --all --format json
    r x15 query '$in/db2/box_000.off' --db d3.db -k 6
    # Several jobs commit in no fixed order, so ids differ from run to run:
    # compare what does not depend on them.
    r j1 index '$in/db' --db dj.db --labels '$in/db/labels.csv' --jobs 2
    r j2 info --db dj.db
    \"\$BIN\" list --db dj.db | awk 'NR > 1 { \$1 = \"\"; print }' | sort >j3.out
    r x16 list --db nosuch.db
    r x17 info --db '$in/garbage.off'
    printf 'file,class\nbox_000.off,box\nbox_000.off,sphere\n' >two.csv
    r x18 index '$in/db' --db d4.db --labels two.csv
    printf 'file,class\n\"unterminated,box\n' >bad.csv
    r x19 index '$in/db' --db d5.db --labels bad.csv
    printf 'file,class\nsphere_001.off,\n' >empty.csv
    r x20 index '$in/db' --db d6.db --labels empty.csv
    r x21 index '$in/db2' '$in/garbage.off' '$in/empty.off' '$in/missing.off' --db d7.db --jobs 1"

if [ "$n_diff" -eq 0 ]; then
    echo "compare: $n_cases cases: identical"
    exit 0
fi
echo "compare: $n_cases cases, $n_diff differ"
exit 1
