#!/usr/bin/env bash
# facetdb index / query / list / info / remove end to end on a synth
# collection: round trip, unchanged re-run, changed file, moved file, a
# rotated+scaled+re-ordered copy, odd paths, failing files, refused --eps,
# corrupt and future databases.
set -u
fdb=$1
tmp=${FCT_TEST_TMP:-/tmp}/cli_index.$$
rm -rf "$tmp"; mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
db=$tmp/shapes.db
col=$tmp/models

"$fdb" synth "$col" --count 21 --seed 3 >/dev/null || fail "synth"
[ "$(ls "$col"/*.off | wc -l)" -eq 21 ] || fail "synth wrote $(ls "$col" | wc -l) files"
out=$("$fdb" index "$col" --db "$db" --labels "$col/labels.csv" --jobs 2) || fail "index: $out"
echo "$out" | grep -q "^21 added, 0 updated, 0 skipped, 0 failed" || fail "first index: $out"

# Round trip: every stored model, queried by its own file, comes back first at 0.
for f in "$col"/*.off; do
  top=$("$fdb" query "$f" --db "$db" -k 3 | awk 'NR == 2 { print $2, $NF }')
  [ "$top" = "0 $(realpath "$f")" ] || fail "round trip of $f: got '$top'"
done
# The same through --path and --id.
first=$(realpath "$col/box_000.off")
top=$("$fdb" query --path "$col/box_000.off" --db "$db" -k 1 | awk 'NR == 2 { print $NF }')
[ "$top" = "$first" ] || fail "query --path: '$top'"
id=$("$fdb" list --db "$db" | awk -v p="$first" '$NF == p { print $1 }')
top=$("$fdb" query --id "$id" --db "$db" -k 1 --json | grep -o '"path":"[^"]*"' | head -1)
[ "$top" = "\"path\":\"$first\"" ] || fail "query --id $id: '$top'"

# Unchanged folder: nothing changes, not even the generation.
gen0=$("$fdb" info --db "$db" --json | grep -o '"generation":[0-9]*')
out=$("$fdb" index "$col" --db "$db" --labels "$col/labels.csv")
echo "$out" | grep -q "^0 added, 0 updated, 21 skipped, 0 failed" || fail "re-run: $out"
gen1=$("$fdb" info --db "$db" --json | grep -o '"generation":[0-9]*')
[ "$gen0" = "$gen1" ] || fail "unchanged re-run moved the generation: $gen0 -> $gen1"

# A changed file is re-indexed under its id.
"$fdb" synth "$tmp/other" --count 2 --seed 99 --classes sphere >/dev/null
cp "$tmp/other/sphere_001.off" "$col/cone_003.off"
out=$("$fdb" index "$col" --db "$db")
echo "$out" | grep -q "^0 added, 1 updated, 20 skipped, 0 failed" || fail "changed file: $out"
id2=$("$fdb" list --db "$db" | awk -v p="$(realpath "$col/cone_003.off")" '$NF == p { print $1 }')
top=$("$fdb" query "$col/cone_003.off" --db "$db" -k 1 | awk 'NR == 2 { print $2, $3 }')
[ "$top" = "0 $id2" ] || fail "changed file is not found as itself: '$top'"

# A moved file is updated, not duplicated.
mkdir -p "$col/sub"
mv "$col/torus_004.off" "$col/sub/moved.off"
out=$("$fdb" index "$col" --db "$db")
echo "$out" | grep -q "^0 added, 1 updated, 20 skipped, 0 failed" || fail "moved file: $out"
n=$("$fdb" list --db "$db" --json | grep -o '"id":' | wc -l)
[ "$n" -eq 21 ] || fail "after the move the database holds $n models"
"$fdb" list --db "$db" | grep -q "sub/moved.off" || fail "moved path missing from list"
"$fdb" list --db "$db" | grep -q "torus_004.off" && fail "old path still listed"

# A rotated, scaled, translated copy with reversed face order finds its original.
xform() { # OFF in -> OFF out
  awk 'BEGIN { a = 0.7; c = cos(a); s = sin(a); k = 2.5 }
       NR == 1 { print; next }
       NR == 2 { nv = $1; nf = $2; print; next }
       NR <= 2 + nv { x = $1; y = $2; z = $3
                      printf "%.17g %.17g %.17g\n", k * (c * x - s * z) + 3, k * y - 1, k * (s * x + c * z); next }
       { face[++n] = $0 }
       END { for (i = n; i >= 1; i--) print face[i] }' "$1" > "$2"
}
mkdir -p "$tmp/q"
found=0; total=0
for f in "$col"/box_000.off "$col"/sphere_001.off "$col"/cylinder_002.off "$col"/table_005.off "$col"/dumbbell_006.off; do
  xform "$f" "$tmp/q/copy.off"
  total=$((total + 1))
  top=$("$fdb" query "$tmp/q/copy.off" --db "$db" -k 1 | awk 'NR == 2 { print $NF }')
  if [ "$top" = "$(realpath "$f")" ]; then found=$((found + 1)); else fail "copy of $f found $top"; fi
done

# Odd paths round-trip: quotes, spaces, unicode, a newline.
odd=$tmp/odd
mkdir -p "$odd"
names=("it's a \"quoted\" name.off" "two  spaces.OFF" "ünïcödé-形状.off" $'new\nline.off')
for i in 0 1 2 3; do cp "$col/sphere_00$((1 + 7 * (i % 2))).off" "$odd/${names[$i]}" 2>/dev/null || cp "$col/sphere_001.off" "$odd/${names[$i]}"; done
odb=$tmp/odd.db
out=$("$fdb" index "$odd" --db "$odb") || fail "index of odd names: $out"
echo "$out" | grep -q "^4 added" || fail "odd names: $out"
for i in 0 1 2 3; do
  p=$(realpath "$odd/${names[$i]}")
  j=$(printf '%s' "$p" | sed 's/\\/\\\\/g; s/"/\\"/g' | awk 'BEGIN { ORS = "" } NR > 1 { print "\\n" } { print }')
  "$fdb" list --db "$odb" --json | grep -qF "\"path\":\"$j\"" || fail "path '${names[$i]}' did not round-trip"
  "$fdb" query --path "$odd/${names[$i]}" --db "$odb" -k 1 >/dev/null || fail "query --path '${names[$i]}'"
done
"$fdb" remove --db "$odb" "$odd/${names[3]}" >/dev/null || fail "remove by odd path"
n=$("$fdb" list --db "$odb" --json | grep -o '"id":' | wc -l)
[ "$n" -eq 3 ] || fail "after remove: $n models"

# A failing file is reported and the rest go on.
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' > "$col/broken.off"
out=$("$fdb" index "$col" --db "$db" 2>"$tmp/err"); rc=$?
[ $rc -eq 1 ] || fail "index with a broken file exited $rc"
echo "$out" | grep -q "0 added, 0 updated, 21 skipped, 1 failed" || fail "broken file summary: $out"
grep -q "broken.off" "$tmp/err" || fail "broken file not named: $(cat "$tmp/err")"
rm "$col/broken.off"

# Other thresholds are refused.
out=$("$fdb" index "$col" --db "$db" --eps 0.99 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "other thresholds" || fail "--eps change not refused: $out"

# Remove by id.
"$fdb" remove --db "$db" "$id" >/dev/null || fail "remove $id"
"$fdb" list --db "$db" | awk '{ print $1 }' | grep -qx "$id" && fail "model $id still listed"
"$fdb" remove --db "$db" 99999 >/dev/null 2>&1 && fail "removing a missing id succeeded"

# A corrupt database file gives a clear error.
head -c 20000 /dev/urandom > "$tmp/garbage.db"
out=$("$fdb" info --db "$tmp/garbage.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "not a facetdb database or is corrupt" || fail "garbage db: $out"
out=$("$fdb" index "$col" --db "$tmp/garbage.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "not a facetdb database or is corrupt" || fail "index into garbage: $out"
out=$("$fdb" query "$first" --db "$tmp/missing.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "does not exist" || fail "missing db: $out"

# A database from a newer facetdb (user_version at byte 60 of the header).
cp "$odb" "$tmp/future.db"
printf '\x00\x00\x00\x63' | dd of="$tmp/future.db" bs=1 seek=60 conv=notrunc 2>/dev/null
out=$("$fdb" list --db "$tmp/future.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "newer than this facetdb" || fail "future db: $out"

"$fdb" info --db "$db" --check | grep -q "integrity     ok" || fail "integrity check"
echo "copies found first: $found/$total"
[ $fails -eq 0 ] && echo "cli_index: all passed" || echo "cli_index: $fails failed"
[ $fails -eq 0 ]
