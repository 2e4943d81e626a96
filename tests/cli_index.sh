#!/usr/bin/env bash
# facetdb index / query / list / info / remove end to end on a synth
# collection: round trip, unchanged re-run, changed file, moved file, a
# rotated+scaled+re-ordered copy, odd paths, failing files, refused --eps,
# corrupt and future databases.
source "$(dirname "$0")/lib/cli_common.sh"
db=$TMP/shapes.db
col=$TMP/models

"$BIN" synth "$col" --count 21 --seed 3 >/dev/null && ok || bad "synth"
[ "$(ls "$col"/*.off | wc -l)" -eq 21 ] && ok || bad "synth wrote $(ls "$col" | wc -l) files"
out=$("$BIN" index "$col" --db "$db" --labels "$col/labels.csv" --jobs 2) && ok || bad "index: $out"
echo "$out" | grep -q "^21 added, 0 updated, 0 skipped, 0 failed" && ok || bad "first index: $out"

# Round trip: every stored model, queried by its own file, comes back first at 0.
for f in "$col"/*.off; do
  top=$("$BIN" query "$f" --db "$db" -k 3 | awk 'NR == 2 { print $2, $NF }')
  [ "$top" = "0 $(realpath "$f")" ] && ok || bad "round trip of $f: got '$top'"
done
# The same through --path and --id.
first=$(realpath "$col/box_000.off")
top=$("$BIN" query --path "$col/box_000.off" --db "$db" -k 1 | awk 'NR == 2 { print $NF }')
[ "$top" = "$first" ] && ok || bad "query --path: '$top'"
id=$("$BIN" list --db "$db" | awk -v p="$first" '$NF == p { print $1 }')
top=$("$BIN" query --id "$id" --db "$db" -k 1 --json | grep -o '"path":"[^"]*"' | head -1)
[ "$top" = "\"path\":\"$first\"" ] && ok || bad "query --id $id: '$top'"
# -k out of range says the range, for 100001 too.
for k in 0 100001; do
  run 2 query --id "$id" --db "$db" -k $k
  has "$err" "-k wants a number from 1 to 100000$"
done
run 0 query --id "$id" --db "$db" -k 100000
"$BIN" query --id "$id" --db "$db" --exact --method kdtree >/dev/null 2>&1
[ $? = 2 ] && ok || bad "query --exact --method kdtree is a usage error"
# --html -: the page alone on stdout, no list before it.
first_line=$("$BIN" query --id "$id" --db "$db" -k 2 --html - | head -n 1)
[ "$first_line" = "<!DOCTYPE html>" ] && ok || bad "query --html -: first line '$first_line'"
"$BIN" query --id "$id" --db "$db" --json --html - >/dev/null 2>&1
[ $? = 2 ] && ok || bad "query --json --html - is a usage error"

# Unchanged folder: nothing changes, not even the generation.
gen0=$("$BIN" info --db "$db" --json | grep -o '"generation":[0-9]*')
out=$("$BIN" index "$col" --db "$db" --labels "$col/labels.csv")
echo "$out" | grep -q "^0 added, 0 updated, 21 skipped, 0 failed" && ok || bad "re-run: $out"
gen1=$("$BIN" info --db "$db" --json | grep -o '"generation":[0-9]*')
[ "$gen0" = "$gen1" ] && ok || bad "unchanged re-run moved the generation: $gen0 -> $gen1"

# A changed file is re-indexed under its id.
"$BIN" synth "$TMP/other" --count 2 --seed 99 --classes sphere >/dev/null
cp "$TMP/other/sphere_001.off" "$col/cone_003.off"
out=$("$BIN" index "$col" --db "$db")
echo "$out" | grep -q "^0 added, 1 updated, 20 skipped, 0 failed" && ok || bad "changed file: $out"
id2=$("$BIN" list --db "$db" | awk -v p="$(realpath "$col/cone_003.off")" '$NF == p { print $1 }')
top=$("$BIN" query "$col/cone_003.off" --db "$db" -k 1 | awk 'NR == 2 { print $2, $3 }')
[ "$top" = "0 $id2" ] && ok || bad "changed file is not found as itself: '$top'"

# A moved file is updated, not duplicated.
mkdir -p "$col/sub"
mv "$col/torus_004.off" "$col/sub/moved.off"
out=$("$BIN" index "$col" --db "$db")
echo "$out" | grep -q "^0 added, 1 updated, 20 skipped, 0 failed" && ok || bad "moved file: $out"
n=$("$BIN" list --db "$db" --json | grep -o '"id":' | wc -l)
[ "$n" -eq 21 ] && ok || bad "after the move the database holds $n models"
"$BIN" list --db "$db" | grep -q "sub/moved.off" && ok || bad "moved path missing from list"
! "$BIN" list --db "$db" | grep -q "torus_004.off" && ok || bad "old path still listed"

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
mkdir -p "$TMP/q"
found=0; total=0
for f in "$col"/box_000.off "$col"/sphere_001.off "$col"/cylinder_002.off "$col"/table_005.off "$col"/dumbbell_006.off; do
  xform "$f" "$TMP/q/copy.off"
  total=$((total + 1))
  top=$("$BIN" query "$TMP/q/copy.off" --db "$db" -k 1 | awk 'NR == 2 { print $NF }')
  if [ "$top" = "$(realpath "$f")" ]; then found=$((found + 1)); ok; else bad "copy of $f found $top"; fi
done

# Odd paths round-trip: quotes, spaces, unicode, a newline.
odd=$TMP/odd
mkdir -p "$odd"
names=("it's a \"quoted\" name.off" "two  spaces.OFF" "ünïcödé-形状.off" $'new\nline.off')
for i in 0 1 2 3; do cp "$col/sphere_00$((1 + 7 * (i % 2))).off" "$odd/${names[$i]}" 2>/dev/null || cp "$col/sphere_001.off" "$odd/${names[$i]}"; done
odb=$TMP/odd.db
out=$("$BIN" index "$odd" --db "$odb") && ok || bad "index of odd names: $out"
echo "$out" | grep -q "^4 added" && ok || bad "odd names: $out"
for i in 0 1 2 3; do
  p=$(realpath "$odd/${names[$i]}")
  j=$(printf '%s' "$p" | sed 's/\\/\\\\/g; s/"/\\"/g' | awk 'BEGIN { ORS = "" } NR > 1 { print "\\n" } { print }')
  "$BIN" list --db "$odb" --json | grep -qF "\"path\":\"$j\"" && ok || bad "path '${names[$i]}' did not round-trip"
  "$BIN" query --path "$odd/${names[$i]}" --db "$odb" -k 1 >/dev/null && ok || bad "query --path '${names[$i]}'"
done
# In the text table a newline or a quote in a name is quoted as git quotes
# paths, one row per model (a newline may not split its row in two).
rows=$("$BIN" list --db "$odb" | wc -l)
[ "$rows" -eq 5 ] && ok || bad "list: $rows lines for 4 models"
"$BIN" list --db "$odb" | grep -qF '"'"$(realpath "$odd")"'/new\nline.off"' && ok || bad "newline not quoted in list"
"$BIN" list --db "$odb" | grep -qF 'it'"'"'s a \"quoted\" name.off"' && ok || bad "quote not escaped in list"
"$BIN" list --db "$odb" | grep -qF "$(realpath "$odd")/two  spaces.OFF" && ok || bad "plain name quoted"
"$BIN" remove --db "$odb" "$odd/${names[3]}" >/dev/null && ok || bad "remove by odd path"
n=$("$BIN" list --db "$odb" --json | grep -o '"id":' | wc -l)
[ "$n" -eq 3 ] && ok || bad "after remove: $n models"
# A deleted file by its relative path (there is no realpath any more).
rm "$odd/${names[2]}"
bin_abs=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
(cd "$odd/.." && "$bin_abs" query --db "$odb" --path "$(basename "$odd")/${names[2]}" -k 1) >/dev/null 2>"$TMP/err" &&
  ok || bad "query --path of a deleted file by relative path: $(cat "$TMP/err")"
(cd "$odd/.." && "$bin_abs" remove --db "$odb" "$(basename "$odd")/${names[2]}") >/dev/null 2>"$TMP/err" &&
  ok || bad "remove a deleted file by relative path: $(cat "$TMP/err")"
n=$("$BIN" list --db "$odb" --json | grep -o '"id":' | wc -l)
[ "$n" -eq 2 ] && ok || bad "after removing the deleted file: $n models"

# A failing file is reported and the rest go on.
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' > "$col/broken.off"
out=$("$BIN" index "$col" --db "$db" 2>"$TMP/err"); rc=$?
[ $rc -eq 1 ] && ok || bad "index with a broken file exited $rc"
echo "$out" | grep -q "0 added, 0 updated, 21 skipped, 1 failed" && ok || bad "broken file summary: $out"
grep -q "broken.off" "$TMP/err" && ok || bad "broken file not named: $(cat "$TMP/err")"
rm "$col/broken.off"

# A path that does not exist, alone: no database is created (not even an
# empty one), and the summary does not count it as a failed file (no "1
# failed (0 files").  Beside a good file it is counted apart.
run 1 index "$TMP/nonexist" --db "$TMP/none.db"
has "$err" "cannot open '$TMP/nonexist'"
has "$out" '^0 added, 0 updated, 0 skipped, 0 failed, 1 path unreadable \(0 files, '
[ ! -e "$TMP/none.db" ] && ok || bad "index of a missing path created $(ls "$TMP"/none.db*)"
run 1 index "$TMP/nonexist" "$col/box_000.off" --db "$TMP/none.db"
has "$out" '^1 added, 0 updated, 0 skipped, 0 failed, 1 path unreadable \(1 files, '

# A repeated threshold is a usage error (it stored every polygonization twice).
run 2 index "$col" --db "$TMP/rep.db" --eps 0.9,0.945,0.90
has "$err" "--eps gives 0.9 twice: list each threshold once"
[ ! -e "$TMP/rep.db" ] && ok || bad "--eps with a repeat created a database"

# Other thresholds are refused.
out=$("$BIN" index "$col" --db "$db" --eps 0.99 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "other thresholds" && ok || bad "--eps change not refused: $out"

# Remove by id; a model named twice is removed once (the second is not an
# error "has no model N").
run 0 remove --db "$db" "$id" "$id" "$first"
has "$out" "^1 model removed$"
eq "$err" "" "remove of a repeated id: stderr"
! "$BIN" list --db "$db" | awk '{ print $1 }' | grep -qx "$id" && ok || bad "model $id still listed"
! "$BIN" remove --db "$db" 99999 >/dev/null 2>&1 && ok || bad "removing a missing id succeeded"
# One missing id removes nothing (the others are not removed either).
id_a=$("$BIN" list --db "$db" | awk 'NR == 2 { print $1 }')
id_b=$("$BIN" list --db "$db" | awk 'NR == 3 { print $1 }')
n0=$("$BIN" list --db "$db" --json | grep -o '"id":' | wc -l)
run 1 remove --db "$db" "$id_a" 99999 "$id_b" "$TMP/no such.off"
has "$err" "has no model 99999$"
has "$err" "holds no model with path '$TMP/no such.off'$"
has "$err" "nothing removed: 2 of 4 arguments name no model$"
eq "$out" "" "remove with a missing id: stdout"
n1=$("$BIN" list --db "$db" --json | grep -o '"id":' | wc -l)
eq "$n1" "$n0" "models after a refused remove"

# A corrupt database file gives a clear error.
head -c 20000 /dev/urandom > "$TMP/garbage.db"
out=$("$BIN" info --db "$TMP/garbage.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "not a facetdb database or is corrupt" && ok || bad "garbage db: $out"
out=$("$BIN" index "$col" --db "$TMP/garbage.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "not a facetdb database or is corrupt" && ok || bad "index into garbage: $out"
out=$("$BIN" query "$first" --db "$TMP/missing.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "does not exist" && ok || bad "missing db: $out"

# A database from a newer facetdb (user_version at byte 60 of the header).
cp "$odb" "$TMP/future.db"
printf '\x00\x00\x00\x63' | dd of="$TMP/future.db" bs=1 seek=60 conv=notrunc 2>/dev/null
out=$("$BIN" list --db "$TMP/future.db" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "newer than this facetdb" && ok || bad "future db: $out"

"$BIN" info --db "$db" --check | grep -q "integrity     ok" && ok || bad "integrity check"
echo "copies found first: $found/$total"

# labels.csv: a row with an empty class, or two rows giving one file two
# classes, stop the index before anything is written; extra columns, files
# without a row and rows without a file are warned about, none passes in
# silence, and no row wins a conflict.
lab=$TMP/lab
mkdir -p "$lab"
cp "$col/box_000.off" "$col/cone_001.off" "$col/sphere_002.off" "$lab/" 2>/dev/null ||
    cp $(ls "$col"/*.off | head -3) "$lab/"
set -- $(cd "$lab" && ls *.off)
printf '%s,a\n%s,\n' "$1" "$2" > "$lab/empty.csv"
"$BIN" index "$lab" --db "$TMP/lab.db" --labels "$lab/empty.csv" 2>"$TMP/err"; rc=$?
[ $rc = 1 ] && grep -q "empty.csv': line 2: empty class for '$2'" "$TMP/err" && [ ! -e "$TMP/lab.db" ] &&
    ok || bad "empty class: rc $rc, $(cat "$TMP/err")"
printf '%s,a\n%s,b\n%s,c\n' "$1" "$2" "$1" > "$lab/conflict.csv"
"$BIN" index "$lab" --db "$TMP/lab.db" --labels "$lab/conflict.csv" 2>"$TMP/err"; rc=$?
[ $rc = 1 ] && grep -q "line 3 gives '$(realpath "$lab/$1")' the class 'c', line 1 gave it 'a'" "$TMP/err" &&
    [ ! -e "$TMP/lab.db" ] && ok || bad "conflicting rows: rc $rc, $(cat "$TMP/err")"
printf 'file,class\n%s,a,note\n%s,b\n%s,b\nmissing/x.off,c\n' "$1" "$2" "$2" > "$lab/loose.csv"
out=$("$BIN" index "$lab" --db "$TMP/lab.db" --labels "$lab/loose.csv" 2>"$TMP/err"); rc=$?
[ $rc = 0 ] && echo "$out" | grep -q "^3 added" && ok || bad "loose labels: rc $rc, $out $(cat "$TMP/err")"
grep -q "columns after the class are ignored (line 2)" "$TMP/err" && ok || bad "extra column warning: $(cat "$TMP/err")"
grep -q "1 of 3 files have no class in '$lab/loose.csv' (first: $(realpath "$lab/$3"))" "$TMP/err" &&
    ok || bad "unlabelled warning: $(cat "$TMP/err")"
grep -q "1 row of '$lab/loose.csv' names no file being indexed (first: line 5, 'missing/x.off')" "$TMP/err" &&
    ok || bad "unused row warning: $(cat "$TMP/err")"
[ "$(grep -c warning "$TMP/err")" = 3 ] && ok || bad "a repeated row is not unused: $(cat "$TMP/err")"
n_a=$("$BIN" list --db "$TMP/lab.db" | awk '$2 == "a"' | wc -l)
n_b=$("$BIN" list --db "$TMP/lab.db" | awk '$2 == "b"' | wc -l)
[ "$n_a" = 1 ] && [ "$n_b" = 1 ] && ok || bad "labels stored: a $n_a, b $n_b"

# A database the user may read but not write (another user's file, a
# read-only mount): list, info and query read it (no "needs recovery after
# a crashed writer").  Needs root to play another user,
# and the plain binary: under valgrind (FCT_SANITIZED) the wrapper's logs are
# root's.
if [ "$(id -u)" = 0 ] && [ -z "${FCT_SANITIZED:-}" ] && command -v runuser >/dev/null &&
    id nobody >/dev/null 2>&1; then
    ro=$TMP/ro
    n_rw=$("$BIN" list --db "$db" | wc -l)
    mkdir -p "$ro" && cp "$db" "$ro/r.db" && chmod 755 "$ro" && chmod 644 "$ro/r.db"
    if runuser -u nobody -- test -r "$ro/r.db" 2>/dev/null; then
        n_ro=$(runuser -u nobody -- "$BIN" list --db "$ro/r.db" 2>"$TMP/err" | wc -l)
        [ "$n_ro" = "$n_rw" ] && [ "$n_rw" -gt 1 ] && ok || bad "read-only list: $n_ro of $n_rw lines: $(cat "$TMP/err")"
        some=$("$BIN" list --db "$db" | awk 'NR == 2 { print $1 }')
        runuser -u nobody -- "$BIN" query --id "$some" --db "$ro/r.db" -k 1 >/dev/null 2>"$TMP/err" &&
            ok || bad "read-only query: $(cat "$TMP/err")"
        [ -z "$(ls "$ro" | grep -v '^r.db$')" ] && ok || bad "read-only reads left files: $(ls "$ro")"
    else
        echo "read-only check skipped: '$ro' is not readable by nobody"
    fi
fi
finish
