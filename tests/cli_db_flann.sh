#!/usr/bin/env bash
# The FLANN index file next to the database is never trusted blindly: a
# missing, truncated, bit-flipped, stale (older than the database) or
# other-database file is detected and rebuilt with a notice on stderr, and
# the answers stay those of the exact scan.
set -u
fdb=$1
tmp=${FCT_TEST_TMP:-/tmp}/cli_db_flann.$$
rm -rf "$tmp"; mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
col=$tmp/models
db=$tmp/shapes.db
ix=$db.poly.flann
"$fdb" synth "$col" --count 28 --seed 5 >/dev/null
"$fdb" index "$col" --db "$db" >/dev/null || fail "index"
q=$col/table_005.off
want=$("$fdb" query "$q" --db "$db" -k 5 --exact | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')

# run EXPECT: query through the kd-forest; EXPECT is a notice pattern or "none".
run() {
  local got
  got=$("$fdb" query "$q" --db "$db" -k 5 --method kdtree 2>"$tmp/err" | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')
  [ "$got" = "$want" ] || fail "$2: answers '$got', exact '$want'"
  if [ "$1" = none ]; then
    [ ! -s "$tmp/err" ] || fail "$2: unexpected notice: $(cat "$tmp/err")"
  else
    grep -q "notice: index file .*$1.*rebuilt" "$tmp/err" || fail "$2: no '$1' notice: $(cat "$tmp/err")"
  fi
  [ -s "$ix" ] || fail "$2: no index file afterwards"
}
run "is missing" "first use"
run none "second use"
cp "$ix" "$tmp/good.flann"
size=$(stat -c %s "$ix")

truncate -s $((size / 2)) "$ix";             run "truncated or corrupt" "truncated"
run none "after the truncated rebuild"
cp "$tmp/good.flann" "$ix"
truncate -s $((size - 1)) "$ix";             run "trailer" "one byte short"
cp "$tmp/good.flann" "$ix"
b=$(od -An -tu1 -j $((size / 3)) -N1 "$ix" | tr -d ' ')
printf "$(printf '\\%03o' $(( (b + 1) % 256 )))" | dd of="$ix" bs=1 seek=$((size / 3)) conv=notrunc 2>/dev/null
cmp -s "$ix" "$tmp/good.flann" && fail "bit flip did not change the file"
run "corrupt" "bit-flipped"
rm -f "$ix";                                  run "is missing" "deleted"
head -c "$size" /dev/urandom > "$ix";         run "trailer" "garbage"

# Another database over the same files: its index file is not ours.
db2=$tmp/other.db
"$fdb" index "$col" --db "$db2" >/dev/null
"$fdb" query "$q" --db "$db2" -k 5 --method kdtree >/dev/null 2>&1
cp "$db2.poly.flann" "$ix";                   run "another database" "other database"

# Stale: the database changed after the file was written.
cp "$ix" "$tmp/before.flann"
"$fdb" synth "$tmp/more" --count 3 --seed 77 --classes torus >/dev/null
"$fdb" index "$tmp/more" --db "$db" >/dev/null
want=$("$fdb" query "$q" --db "$db" -k 5 --exact | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')
run "stale" "stale"
cp "$tmp/before.flann" "$ix"
[ "$ix" -nt "$db" ] && touch -d '-1 min' "$ix"
run "stale" "older than the database"

[ $fails -eq 0 ] && echo "cli_db_flann: all passed" || echo "cli_db_flann: $fails failed"
[ $fails -eq 0 ]
