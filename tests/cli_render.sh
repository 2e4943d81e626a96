#!/usr/bin/env bash
# End-to-end test of `facetdb render`: PNG size and bytes (deterministic),
# SVG well-formed with one path per polygon, the four-threshold row, side by
# side, the HTML page, exit codes 0 / 1 (unreadable) / 2 (usage).
source "$(dirname "$0")/lib/cli_common.sh"

# Width and height of a PNG from its IHDR chunk ("W H"), or "" when the file
# does not start with the PNG signature.
png_size() {
    local sig
    sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
    [ "$sig" = "89504e470d0a1a0a" ] || { echo ""; return; }
    local w h
    w=$(od -An -tu1 -j16 -N4 "$1" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
    h=$(od -An -tu1 -j20 -N4 "$1" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
    echo "$w $h"
}

# A cube of quads: six polygons at any threshold.
write_cube "$TMP/cube.off"

run 0 render "$TMP/cube.off" -o "$TMP/a.png" --size 200x150
eq "$(png_size "$TMP/a.png")" "200 150" "png size"
run 0 render "$TMP/cube.off" -o "$TMP/b.png" --size 200x150
if cmp -s "$TMP/a.png" "$TMP/b.png"; then ok; else bad "two renders differ"; fi
run 0 render "$TMP/cube.off" -o "$TMP/c.png" --size 200x150 --view front
if cmp -s "$TMP/a.png" "$TMP/c.png"; then bad "iso and front views are the same picture"; else ok; fi
run 0 render "$TMP/cube.off" -o "$TMP/o.png" --size 120x100 --original --edges --supersample 1
eq "$(png_size "$TMP/o.png")" "120 100" "original size"
run 0 render "$TMP/cube.off" -o "$TMP/s.png" --size 160x120 --side-by-side
eq "$(png_size "$TMP/s.png")" "320 120" "side-by-side size"

# The row of four thresholds: 4 tiles of 400 plus 5 gaps of 16 pixels.
run 0 render "$TMP/cube.off" --sweep -o "$TMP/g.png"
eq "$(png_size "$TMP/g.png" | cut -d' ' -f1)" "1680" "sweep width"
run 0 render "$TMP/cube.off" --sweep --eps-list 1,0.9 --size 100x80 -o "$TMP/g2.png"
eq "$(png_size "$TMP/g2.png" | cut -d' ' -f1)" "224" "two-tile sweep width (2 x 100 + 3 x 8)"

# SVG: one path per polygon, well-formed.
run 0 render "$TMP/cube.off" -o "$TMP/p.svg" --size 300x200
svg=$(cat "$TMP/p.svg")
has "$svg" '^<\?xml'
eq "$(grep -c '^<path ' "$TMP/p.svg")" "6" "svg polygons"
if command -v xmllint >/dev/null 2>&1; then
    if xmllint --noout "$TMP/p.svg" 2>"$TMP/xerr"; then ok; else bad "xmllint: $(cat "$TMP/xerr")"; fi
fi
run 0 render "$TMP/cube.off" -o "$TMP/q.svg" --original
eq "$(grep -c '^<path ' "$TMP/q.svg")" "12" "svg triangles"

# The HTML page: the input and four thresholds, inline, no network.
run 0 render "$TMP/cube.off" --html "$TMP/page.html" --size 160x120
page=$(cat "$TMP/page.html")
has "$page" '^<!DOCTYPE html>'
eq "$(grep -o '<img ' "$TMP/page.html" | wc -l | tr -d ' ')" "5" "html pictures"
eq "$(grep -o 'src="data:image/png;base64,' "$TMP/page.html" | wc -l | tr -d ' ')" "5" "data uris"
has "$page" '#P=6 '
has "$page" '<th>P_s</th>'
eq "$(grep -o '<tr>' "$TMP/page.html" | wc -l | tr -d ' ')" "5" "measure rows (header + 4)"
has "$page" '<svg xmlns'
if grep -Eq 'src="https?:|href="https?:' "$TMP/page.html"; then bad "page loads from the network"; else ok; fi

# Failures and usage errors.
run 1 render "$TMP/missing.off" -o "$TMP/x.png"
has "$err" "^facetdb: cannot open '.*missing.off': No such file"
run 1 render "$TMP/cube.off" -o "$TMP/no-such-dir/x.png"
has "$err" "cannot write"
run 2 render "$TMP/cube.off"
has "$err" "missing -o"
run 2 render "$TMP/cube.off" -o "$TMP/x.jpg"
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --view diagonal
has "$err" "diagonal"
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --size 800by600
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --size 4x4
run 2 render "$TMP/cube.off" -o "$TMP/x.svg" --sweep
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --original --sweep
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --eps 2
run 2 render "$TMP/cube.off" -o "$TMP/x.png" --supersample 9
# Options that no output of the run takes are usage errors naming them, not
# ignored: --edges without --original (or into an SVG), --eps-list
# without --sweep or --html, --eps / --original / --side-by-side without a
# single picture.  Nothing is written.
run 2 render "$TMP/cube.off" -o "$TMP/u1.png" --edges
has "$err" "--edges outlines the input faces: it needs --original"
run 2 render "$TMP/cube.off" -o "$TMP/u2.svg" --original --edges
has "$err" "--edges draws into PNG only"
run 2 render "$TMP/cube.off" -o "$TMP/u3.png" --eps-list 1,0.9
has "$err" "--eps-list is for --sweep and --html"
run 2 render "$TMP/cube.off" --sweep -o "$TMP/u4.png" --eps 0.9
has "$err" "--eps, --original and --side-by-side are for the single picture"
run 2 render "$TMP/cube.off" --html "$TMP/u5.html" --side-by-side
has "$err" "--eps, --original and --side-by-side are for the single picture"
run 2 render "$TMP/cube.off" --html "$TMP/u6.html" --original --edges
eq "$(ls "$TMP" | grep -c '^u[0-9]')" 0 "no file written on a usage error"
# Their right uses still work: --eps-list with --html, --eps with -o beside --html.
run 0 render "$TMP/cube.off" -o "$TMP/w.png" --eps 0.9 --html "$TMP/w.html" --eps-list 1,0.9 \
    --size 64x48
eq "$(grep -o '<img ' "$TMP/w.html" | wc -l | tr -d ' ')" "3" "page of two thresholds"

# Thresholds keep the digits that tell them apart (with %.3f, 1 and 0.9999
# both read 1.000, 0.9855 read 0.986): the cards' labels and the table.
run 0 render "$TMP/cube.off" --html "$TMP/e.html" --eps-list 1,0.9999,0.9855 --size 64x48
page=$(cat "$TMP/e.html")
for e in 1.000 0.9999 0.9855; do
    eq "$(grep -Fc "eps ${e}<" <<<"$page")" 1 "card label eps $e"
    eq "$(grep -Fc "<td>${e}</td>" <<<"$page")" 1 "table row eps $e"
done

run 0 render --help
has "$(cat "$TMP/out")" "usage: facetdb render"
# A --sweep grid too wide is refused before any tile is drawn (13 tiles of
# 8192 x 8192 would take seconds and gigabytes first).
start=$(date +%s)
run 2 render "$TMP/cube.off" -o "$TMP/wide.png" --size 8192x8192 --sweep \
    --eps-list 1,0.99,0.98,0.97,0.96,0.95,0.94,0.93,0.92,0.91,0.9,0.8,0.7
has "$err" "makes a grid 106720 pixels wide"
[ $(( $(date +%s) - start )) -lt 5 ] && ok || bad "the refusal took $(( $(date +%s) - start )) s"

finish
