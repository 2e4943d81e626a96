#!/usr/bin/env bash
# The FLANN index file next to the database is never trusted blindly: a
# missing, truncated, bit-flipped, stale (older than the database) or
# other-database file is detected and rebuilt with a notice on stderr, and
# the answers stay those of the exact scan.
source "$(dirname "$0")/lib/cli_common.sh"
col=$TMP/models
db=$TMP/shapes.db
ix=$db.poly.flann
"$BIN" synth "$col" --count 28 --seed 5 >/dev/null
"$BIN" index "$col" --db "$db" >/dev/null && ok || bad "index"
q=$col/table_005.off
want=$("$BIN" query "$q" --db "$db" -k 5 --exact | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')

# kd_query EXPECT WHAT: query through the kd-forest; EXPECT is a notice pattern or "none".
kd_query() {
  local got
  got=$("$BIN" query "$q" --db "$db" -k 5 --method kdtree 2>"$TMP/err" | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')
  [ "$got" = "$want" ] && ok || bad "$2: answers '$got', exact '$want'"
  if [ "$1" = none ]; then
    [ ! -s "$TMP/err" ] && ok || bad "$2: unexpected notice: $(cat "$TMP/err")"
  else
    grep -q "notice: index file .*$1.*rebuilt" "$TMP/err" && ok || bad "$2: no '$1' notice: $(cat "$TMP/err")"
  fi
  [ -s "$ix" ] && ok || bad "$2: no index file afterwards"
}
# FLANN is loaded when the first kd-tree is needed: a missing library is a
# clear error naming it (exit 1), and exact answers do not need it.
FACETDB_FLANN=/nonexistent/libflann.so "$BIN" query "$q" --db "$db" -k 5 --method kdtree \
  >/dev/null 2>"$TMP/err"
[ $? -eq 1 ] && ok || bad "missing FLANN: exit status not 1"
grep -q "cannot load FLANN ('/nonexistent/libflann.so'.*libflann1.9" "$TMP/err" && ok \
  || bad "missing FLANN: message: $(cat "$TMP/err")"
got=$(FACETDB_FLANN=/nonexistent/libflann.so "$BIN" query "$q" --db "$db" -k 5 --exact \
  | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')
[ "$got" = "$want" ] && ok || bad "exact query without FLANN: '$got', want '$want'"
# No file yet: a collection this small is scanned, and info says why.
run 0 info --db "$db"
has "$out" '^index poly +exact scan \(fewer than 2000 models; no index file\)$'
kd_query "is missing" "first use"
kd_query none "second use"
cp "$ix" "$TMP/good.flann"
size=$(stat -c %s "$ix")

truncate -s $((size / 2)) "$ix";             kd_query "truncated or corrupt" "truncated"
kd_query none "after the truncated rebuild"
cp "$TMP/good.flann" "$ix"
truncate -s $((size - 1)) "$ix";             kd_query "trailer" "one byte short"
cp "$TMP/good.flann" "$ix"
b=$(od -An -tu1 -j $((size / 3)) -N1 "$ix" | tr -d ' ')
printf "$(printf '\\%03o' $(( (b + 1) % 256 )))" | dd of="$ix" bs=1 seek=$((size / 3)) conv=notrunc 2>/dev/null
! cmp -s "$ix" "$TMP/good.flann" && ok || bad "bit flip did not change the file"
kd_query "corrupt" "bit-flipped"
rm -f "$ix";                                  kd_query "is missing" "deleted"
head -c "$size" /dev/urandom > "$ix";         kd_query "trailer" "garbage"

# Temporary files of killed saves are swept at the next save when their
# process is gone; a running process's is left alone.
dead=$(sh -c 'echo $$')
echo partial > "$ix.tmp.$dead"
echo partial > "$ix.tmp.$$"
rm -f "$ix";                                  kd_query "is missing" "deleted, with old temporaries"
[ ! -e "$ix.tmp.$dead" ] && ok || bad "a dead process's temporary index file was kept"
[ -e "$ix.tmp.$$" ] && ok || bad "a running process's temporary index file was removed"
rm -f "$ix.tmp.$$"

# Another database over the same files: its index file is not ours.
db2=$TMP/other.db
"$BIN" index "$col" --db "$db2" >/dev/null
"$BIN" query "$q" --db "$db2" -k 5 --method kdtree >/dev/null 2>&1
cp "$db2.poly.flann" "$ix";                   kd_query "another database" "other database"
# Another kind's file of this database: bad, not "stale" with equal numbers.
"$BIN" query "$q" --db "$db" -k 5 --method kdtree --kind d2 >/dev/null 2>&1
cp "$db.d2.flann" "$ix"
run 0 info --db "$db"
has "$out" '^index poly +kd-forest file is the index of kind d2, not poly: the next kd-tree query rebuilds it$'
run 0 info --db "$db" --json
has "$out" '"index_state":\{"poly":"bad",'
kd_query "is the index of kind d2, not poly" "another kind"

# Stale: the database changed after the file was written.
cp "$ix" "$TMP/before.flann"
"$BIN" synth "$TMP/more" --count 3 --seed 77 --classes torus >/dev/null
"$BIN" index "$TMP/more" --db "$db" >/dev/null
# info tells a stale file from a current one (not "present" for both).
run 0 info --db "$db"
has "$out" '^index poly +kd-forest file is stale \(generation [0-9]+, 28 vectors; the database is at [0-9]+, 31 vectors\): the next kd-tree query rebuilds it$'
run 0 info --db "$db" --json
has "$out" '"index_state":\{"poly":"stale",'
want=$("$BIN" query "$q" --db "$db" -k 5 --exact | awk 'NR > 1 && NR <= 6 { print $3 }' | tr '\n' ' ')
kd_query "stale" "stale"
run 0 info --db "$db"
has "$out" '^index poly +kd-forest file present and current$'
run 0 info --db "$db" --json
has "$out" '"index_state":\{"poly":"current",'
cp "$TMP/before.flann" "$ix"
[ "$ix" -nt "$db" ] && touch -d '-1 min' "$ix"
kd_query "stale" "older than the database"

# The method reported is the one that answered: k > 250 is answered by the
# scan even with --method kdtree (the query says "exact", not "kd-forest").
big=$TMP/big
"$BIN" synth "$big" --count 260 --seed 2 >/dev/null
"$BIN" index "$big" --db "$TMP/big.db" --jobs 2 >/dev/null && ok || bad "index of 260 models"
run 0 query "$big/box_000.off" --db "$TMP/big.db" -k 251 --method kdtree --json
has "$out" '"method":"exact"'
run 0 query "$big/box_000.off" --db "$TMP/big.db" -k 251 --method kdtree
has "$out" '^251 nearest of 260 models by .poly. \(exact\)'
run 0 query "$big/box_000.off" --db "$TMP/big.db" -k 5 --method kdtree --json
has "$out" '"method":"kd-forest"'

finish
