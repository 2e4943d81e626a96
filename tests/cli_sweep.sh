#!/usr/bin/env bash
# End-to-end test of `facetdb sweep`: one Table I row per eps as a table, CSV
# (the columns of the paper's table1.csv) and JSON; exit codes.
source "$(dirname "$0")/lib/cli_common.sh"

# An octagonal prism: 8 side quads and two octagon caps, read as triangles.
awk 'BEGIN {
    pi = atan2(0, -1); print "OFF"; print 16, 10, 0
    for (z = 0; z <= 1; z++) for (i = 0; i < 8; i++) print cos(2 * pi * i / 8), sin(2 * pi * i / 8), z
    for (i = 0; i < 8; i++) { j = (i + 1) % 8; print 4, i, j, j + 8, i + 8 }
    printf "8"; for (i = 7; i >= 0; i--) printf " %d", i; print ""
    printf "8"; for (i = 0; i < 8; i++) printf " %d", i + 8; print ""
}' >"$TMP/prism.off"

run 0 sweep --format csv "$TMP/prism.off"
eq "$(head -n 1 <<<"$out")" "object,eps,area,dA_pct,volume,dV_pct,vertices,polygons,polygon_space,compression" "csv header"
eq "$(wc -l <<<"$out" | tr -d ' ')" "5" "header and four rows"
# eps 1: 8 quads + 2 octagons; 0.905 (25 degrees) still keeps the 45-degree sides apart.
has "$out" '^prism,1\.000,.*,16,10,48,'
has "$out" '^prism,0\.905,.*,16,10,48,'

run 0 sweep --eps 0.5,0.2 --format csv "$TMP/prism.off"
eq "$(wc -l <<<"$out" | tr -d ' ')" "3" "two rows"
has "$out" '^prism,0\.500,'
has "$out" '^prism,0\.200,'

# The object field is quoted as RFC 4180 wants: a comma, a quote or a line
# break in the file name split the row (11 fields, or two lines).
odd=$'a,b "q"\nline 2'
cp "$TMP/prism.off" "$TMP/$odd.off"
run 0 sweep --eps 1,0.9 --format csv "$TMP/$odd.off"
python3 -c '
import csv, io, sys
rows = list(csv.reader(io.StringIO(sys.stdin.read())))
assert len(rows) == 3, rows
assert all(len(r) == 10 for r in rows), rows
assert [r[0] for r in rows[1:]] == [sys.argv[1]] * 2, rows
' "$odd" <"$TMP/out" 2>"$TMP/py" && ok || bad "sweep csv of an odd file name: $(cat "$TMP/py")"

# eps prints as the shortest form (three decimals at least) that reads back:
# with %.3f, 1 and 0.9999 were both 1.000 and 0.9855 was 0.986.
run 0 sweep --eps 1,0.9999,0.9855,1e-30 --format csv "$TMP/prism.off"
eq "$(tail -n +2 <<<"$out" | cut -d, -f2 | tr '\n' ' ')" "1.000 0.9999 0.9855 1e-30 " "csv eps column"
run 0 sweep --eps 1,0.9999,0.9855,0.25 "$TMP/prism.off"
eq "$(awk '{ print $2 }' <<<"$out" | tr '\n' ' ')" "eps 1.000 0.9999 0.9855 0.250 " "table eps column"
# Every column is right-aligned on the header's: all lines are as long.
eq "$(awk '{ print length($0) }' <<<"$out" | sort -u | wc -l | tr -d ' ')" 1 "table lines of one length"

run 0 sweep "$TMP/prism.off"
has "$out" '^object +eps +A +%dA +V +%dV +#v +#P +P_s +C'
has "$out" '^prism +0\.985 '

run 0 sweep --format json --eps 1 "$TMP/prism.off"
has "$out" '^\[\{"object": "prism", "eps": 1, "area": '
has "$out" '"polygons": 10, "polygon_space": 48'
has "$out" '\}\]$'

# --plot - writes the SVG to stdout in place of the rows (it made a file
# named '-'); with --format as well both would go there: a usage error.
# From inside $TMP, so that a file named '-' is seen (and left nowhere else).
BIN=$(realpath "$BIN")
cd "$TMP" || exit 1
run 0 sweep --plot - prism.off
eq "$(head -n 1 "$TMP/out")" '<?xml version="1.0" encoding="UTF-8"?>' "sweep --plot -: the SVG first"
eq "$(tail -n 1 "$TMP/out")" '</svg>' "sweep --plot -: the SVG last"
hasnt "$out" '^object '
run 0 sweep --plot "$TMP/p.svg" "$TMP/prism.off"
has "$out" '^object '
has "$(cat "$TMP/p.svg")" '^<svg '
run 2 sweep --plot - --format csv "$TMP/prism.off"
has "$err" "--plot - and --format would both write to stdout"
eq "$out" "" "no output after the usage error"
[ ! -e "$TMP/-" ] && ok || bad "sweep --plot - made a file named '-'"

run 2 sweep
run 2 sweep --eps 1,x "$TMP/prism.off"
run 2 sweep --eps 3 "$TMP/prism.off"
run 2 sweep --format xml "$TMP/prism.off"
run 1 sweep "$TMP/missing.off"
has "$err" '^facetdb: '

finish
