#!/usr/bin/env bash
# Crash safety and concurrency of facetdb index (issue 7):
#  - kill -9 at random points, >= 20 times: integrity ok, every model reported
#    committed is present exactly once, the next index completes the set;
#  - queries while index writes return consistent answers;
#  - two index processes at once: both finish (one waits on the other's
#    batches within the busy timeout) or one fails with a clear message;
#    nothing is duplicated or corrupted.
set -u
fdb=$1
tmp=${FCT_TEST_TMP:-/tmp}/cli_db_crash.$$
rm -rf "$tmp"; mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
count=${FCT_SANITIZED:+120}
count=${count:-240}
col=$tmp/models
db=$tmp/shapes.db
"$fdb" synth "$col" --count "$count" --seed 11 >/dev/null || fail "synth"
# Two pools of the same file names with other shapes: before each round some
# files get the other pool's content, so every run has models to (re)write
# however fast the machine is.
"$fdb" synth "$tmp/pool0" --count "$count" --seed 11 >/dev/null
"$fdb" synth "$tmp/pool1" --count "$count" --seed 12 >/dev/null
names=($(cd "$col" && ls *.off))

# ---- kill -9 at random points ------------------------------------------
: > "$tmp/committed"
kills=0 round=0
while [ "$kills" -lt 20 ] && [ "$round" -lt 40 ]; do
  round=$((round + 1))
  if [ "$round" -gt 3 ]; then
    for i in $(seq 1 30); do
      n=${names[$((RANDOM % ${#names[@]}))]}
      cp "$tmp/pool$((RANDOM % 2))/$n" "$col/$n"
    done
  fi
  "$fdb" index "$col" --db "$db" --batch 4 --jobs 2 -v >> "$tmp/committed" 2>"$tmp/err.$round" &
  pid=$!
  sleep "0.$((RANDOM % 3))$((RANDOM % 10))"
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2>/dev/null
  if ! "$fdb" info --db "$db" --check > "$tmp/info" 2>&1; then
    # Killed before the schema was committed: no database yet is a valid state.
    if grep -qE "does not exist|is empty" "$tmp/info" && ! grep -q . "$tmp/committed"; then
      continue
    fi
    fail "round $round: $(cat "$tmp/info")"
    break
  fi
  "$fdb" list --db "$db" --json | grep -o '"path":"[^"]*"' | sed 's/^"path":"//; s/"$//' | sort > "$tmp/listed"
  dups=$(uniq -d "$tmp/listed" | wc -l)
  [ "$dups" -eq 0 ] || fail "round $round: $dups duplicate paths"
  # A killed process may leave a partial last line: keep whole lines only.
  grep -E '^(added|updated|moved) /.*\.off$' "$tmp/committed" | sed 's/^[a-z]* //' | sort -u > "$tmp/reported"
  missing=$(comm -23 "$tmp/reported" "$tmp/listed" | wc -l)
  [ "$missing" -eq 0 ] || fail "round $round: $missing committed models missing"
done
[ "$kills" -ge 20 ] || fail "only $kills of $round runs were killed mid-index"
out=$("$fdb" index "$col" --db "$db") || fail "final index: $out"
n=$("$fdb" list --db "$db" --json | grep -o '"id":' | wc -l)
[ "$n" -eq "$count" ] || fail "after the final index: $n of $count models"
"$fdb" info --db "$db" --check | grep -q "integrity     ok" || fail "final integrity"
echo "killed $kills of $round index runs; $(grep -c . "$tmp/committed") commits reported before the last run"

# ---- queries while index writes ----------------------------------------
db2=$tmp/live.db
mkdir -p "$tmp/a"
for f in "$col"/box_*.off; do mv "$f" "$tmp/a/"; done
"$fdb" index "$tmp/a" --db "$db2" >/dev/null || fail "index of part a"
"$fdb" index "$col" "$tmp/pool1" --db "$db2" --batch 2 --jobs 1 >/dev/null 2>"$tmp/bg.err" &
bg=$!
q=0
for f in "$tmp"/a/*.off; do
  top=$("$fdb" query "$f" --db "$db2" -k 2 2>>"$tmp/q.err" | awk 'NR == 2 { print $2, $NF }')
  [ "$top" = "0 $(realpath "$f")" ] || fail "query during index: $f -> '$top' $(tail -1 "$tmp/q.err")"
  q=$((q + 1))
done
kill -0 "$bg" 2>/dev/null && echo "$q queries answered while index was running" || echo "$q queries (index finished before the last)"
wait "$bg" || fail "background index: $(cat "$tmp/bg.err")"

# ---- two index processes at once --------------------------------------
db3=$tmp/two.db
"$fdb" index "$tmp/a" --db "$db3" --jobs 1 > "$tmp/one.out" 2> "$tmp/one.err" &
p1=$!
"$fdb" index "$tmp/a" --db "$db3" --jobs 1 > "$tmp/two.out" 2> "$tmp/two.err" &
p2=$!
wait "$p1"; r1=$?
wait "$p2"; r2=$?
for r in 1 2; do
  rc=$([ $r = 1 ] && echo $r1 || echo $r2)
  if [ "$rc" -ne 0 ]; then
    grep -q "locked by another process" "$tmp/$([ $r = 1 ] && echo one || echo two).err" ||
      fail "index $r failed without a clear message: $(cat "$tmp/$([ $r = 1 ] && echo one || echo two).err")"
  fi
done
"$fdb" info --db "$db3" --check | grep -q "integrity     ok" || fail "two writers: integrity"
"$fdb" list --db "$db3" --json | grep -o '"path":"[^"]*"' | sort | uniq -d | grep -q . && fail "two writers: duplicates"
"$fdb" index "$tmp/a" --db "$db3" >/dev/null || fail "index after two writers"
n=$("$fdb" list --db "$db3" --json | grep -o '"id":' | wc -l)
n_files=$(ls "$tmp/a"/*.off | wc -l)
[ "$n" -eq "$n_files" ] || fail "two writers: $n models for $n_files files"
echo "two writers: exit codes $r1 and $r2"

# ---- two processes creating one new database at once (schema race) ------
mkdir -p "$tmp/few"; cp "$tmp"/a/box_0[0-4]*.off "$tmp/few/" 2>/dev/null || cp "$tmp"/a/*.off "$tmp/few/"
bad=0
for i in $(seq 1 10); do
  rm -f "$tmp/new.db"*
  "$fdb" index "$tmp/few" --db "$tmp/new.db" --jobs 1 >/dev/null 2>"$tmp/n1.err" &
  p1=$!
  "$fdb" index "$tmp/few" --db "$tmp/new.db" --jobs 1 >/dev/null 2>"$tmp/n2.err"; r2=$?
  wait "$p1"; r1=$?
  [ $r1 -eq 0 ] && [ $r2 -eq 0 ] || { bad=$((bad + 1)); cat "$tmp/n1.err" "$tmp/n2.err" >&2; }
done
[ $bad -eq 0 ] || fail "two processes creating one database: $bad of 10 failed"

[ $fails -eq 0 ] && echo "cli_db_crash: all passed" || echo "cli_db_crash: $fails failed"
[ $fails -eq 0 ]
