#!/usr/bin/env bash
# Crash safety and concurrency of facetdb index:
#  - kill -9 at random points, >= 20 times: integrity ok, every model reported
#    committed is present exactly once, the next index completes the set;
#  - queries while index writes return consistent answers;
#  - two index processes at once: both finish (one waits on the other's
#    batches within the busy timeout) or one fails with a clear message;
#    nothing is duplicated or corrupted.
source "$(dirname "$0")/lib/cli_common.sh"
count=${FCT_SANITIZED:+120}
count=${count:-240}
col=$TMP/models
db=$TMP/shapes.db
"$BIN" synth "$col" --count "$count" --seed 11 >/dev/null && ok || bad "synth"
# Two pools of the same file names with other shapes: before each round some
# files get the other pool's content, so every run has models to (re)write
# however fast the machine is.
"$BIN" synth "$TMP/pool0" --count "$count" --seed 11 >/dev/null
"$BIN" synth "$TMP/pool1" --count "$count" --seed 12 >/dev/null
names=($(cd "$col" && ls *.off))

# ---- kill -9 at random points ------------------------------------------
: > "$TMP/committed"
kills=0 round=0
while [ "$kills" -lt 20 ] && [ "$round" -lt 40 ]; do
  round=$((round + 1))
  if [ "$round" -gt 3 ]; then
    for i in $(seq 1 60); do
      n=${names[$((RANDOM % ${#names[@]}))]}
      cp "$TMP/pool$((RANDOM % 2))/$n" "$col/$n"
    done
  fi
  before=$(wc -l < "$TMP/committed")
  "$BIN" index "$col" --db "$db" --batch 4 --jobs 2 -v >> "$TMP/committed" 2>"$TMP/err.$round" &
  pid=$!
  if [ $((round % 2)) -eq 0 ]; then
    # Every other round waits for the run's first commit and kills it a
    # little later: mid-index however fast the machine is.
    for _ in $(seq 1 500); do
      [ "$(wc -l < "$TMP/committed")" -gt "$before" ] && break
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.01
    done
    sleep "0.0$((RANDOM % 5))"
  else
    sleep "0.$((RANDOM % 3))$((RANDOM % 10))"
  fi
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2>/dev/null
  if ! "$BIN" info --db "$db" --check > "$TMP/info" 2>&1; then
    # Killed before the schema was committed: no database yet is a valid state.
    if grep -qE "does not exist|is empty" "$TMP/info" && ! grep -q . "$TMP/committed"; then
      ok
      continue
    fi
    bad "round $round: $(cat "$TMP/info")"
    break
  fi
  ok
  "$BIN" list --db "$db" --json | grep -o '"path":"[^"]*"' | sed 's/^"path":"//; s/"$//' | sort > "$TMP/listed"
  dups=$(uniq -d "$TMP/listed" | wc -l)
  [ "$dups" -eq 0 ] && ok || bad "round $round: $dups duplicate paths"
  # A killed process may leave a partial last line: keep whole lines only.
  grep -E '^(added|updated|moved) /.*\.off$' "$TMP/committed" | sed 's/^[a-z]* //' | sort -u > "$TMP/reported"
  missing=$(comm -23 "$TMP/reported" "$TMP/listed" | wc -l)
  [ "$missing" -eq 0 ] && ok || bad "round $round: $missing committed models missing"
done
[ "$kills" -ge 20 ] && ok || bad "only $kills of $round runs were killed mid-index"
out=$("$BIN" index "$col" --db "$db") && ok || bad "final index: $out"
n=$("$BIN" list --db "$db" --json | grep -o '"id":' | wc -l)
[ "$n" -eq "$count" ] && ok || bad "after the final index: $n of $count models"
"$BIN" info --db "$db" --check | grep -q "integrity     ok" && ok || bad "final integrity"
echo "killed $kills of $round index runs; $(grep -c . "$TMP/committed") commits reported before the last run"

# ---- queries while index writes ----------------------------------------
db2=$TMP/live.db
mkdir -p "$TMP/a"
for f in "$col"/box_*.off; do mv "$f" "$TMP/a/"; done
"$BIN" index "$TMP/a" --db "$db2" >/dev/null && ok || bad "index of part a"
"$BIN" index "$col" "$TMP/pool1" --db "$db2" --batch 2 --jobs 1 >/dev/null 2>"$TMP/bg.err" &
bg=$!
q=0
for f in "$TMP"/a/*.off; do
  top=$("$BIN" query "$f" --db "$db2" -k 2 2>>"$TMP/q.err" | awk 'NR == 2 { print $2, $NF }')
  [ "$top" = "0 $(realpath "$f")" ] && ok || bad "query during index: $f -> '$top' $(tail -1 "$TMP/q.err")"
  q=$((q + 1))
done
kill -0 "$bg" 2>/dev/null && echo "$q queries answered while index was running" || echo "$q queries (index finished before the last)"
wait "$bg" && ok || bad "background index: $(cat "$TMP/bg.err")"

# ---- two index processes at once --------------------------------------
db3=$TMP/two.db
"$BIN" index "$TMP/a" --db "$db3" --jobs 1 > "$TMP/one.out" 2> "$TMP/one.err" &
p1=$!
"$BIN" index "$TMP/a" --db "$db3" --jobs 1 > "$TMP/two.out" 2> "$TMP/two.err" &
p2=$!
wait "$p1"; r1=$?
wait "$p2"; r2=$?
for r in 1 2; do
  rc=$([ $r = 1 ] && echo $r1 || echo $r2)
  if [ "$rc" -ne 0 ]; then
    grep -q "locked by another process" "$TMP/$([ $r = 1 ] && echo one || echo two).err" && ok ||
      bad "index $r failed without a clear message: $(cat "$TMP/$([ $r = 1 ] && echo one || echo two).err")"
  fi
done
"$BIN" info --db "$db3" --check | grep -q "integrity     ok" && ok || bad "two writers: integrity"
! "$BIN" list --db "$db3" --json | grep -o '"path":"[^"]*"' | sort | uniq -d | grep -q . && ok || bad "two writers: duplicates"
"$BIN" index "$TMP/a" --db "$db3" >/dev/null && ok || bad "index after two writers"
n=$("$BIN" list --db "$db3" --json | grep -o '"id":' | wc -l)
n_files=$(ls "$TMP/a"/*.off | wc -l)
[ "$n" -eq "$n_files" ] && ok || bad "two writers: $n models for $n_files files"
echo "two writers: exit codes $r1 and $r2"

# ---- counts of an index whose snapshot another index overtook -----------
# The second index takes its snapshot (an empty database), then its one
# worker waits on a FIFO named first; meanwhile another index adds every
# model.  Its writes then replace rows that exist: updates, not adds (not
# "N added", counting what the first process had added).
rm -f "$TMP/late.db"*
mkfifo "$TMP/0late.off"
"$BIN" index "$TMP/0late.off" "$TMP/a" --db "$TMP/late.db" --jobs 1 > "$TMP/late.out" 2> "$TMP/late.err" &
p2=$!
exec 3> "$TMP/0late.off" # returns once the worker opened the FIFO: after the snapshot
"$BIN" index "$TMP/a" --db "$TMP/late.db" > "$TMP/first.out" 2>&1 && ok || bad "overtaking index: $(cat "$TMP/first.out")"
write_cube "$TMP/cube.off"
cat "$TMP/cube.off" >&3
exec 3>&-
wait "$p2" && ok || bad "overtaken index: $(cat "$TMP/late.err")"
n_files=$(ls "$TMP/a"/*.off | wc -l)
has "$(cat "$TMP/first.out")" "^$n_files added, 0 updated, 0 skipped, 0 failed"
has "$(cat "$TMP/late.out")" "^1 added, $n_files updated, 0 skipped, 0 failed"

# ---- two processes creating one new database at once (schema race) ------
mkdir -p "$TMP/few"; cp "$TMP"/a/box_0[0-4]*.off "$TMP/few/" 2>/dev/null || cp "$TMP"/a/*.off "$TMP/few/"
nbad=0
for i in $(seq 1 10); do
  rm -f "$TMP/new.db"*
  "$BIN" index "$TMP/few" --db "$TMP/new.db" --jobs 1 >/dev/null 2>"$TMP/n1.err" &
  p1=$!
  "$BIN" index "$TMP/few" --db "$TMP/new.db" --jobs 1 >/dev/null 2>"$TMP/n2.err"; r2=$?
  wait "$p1"; r1=$?
  [ $r1 -eq 0 ] && [ $r2 -eq 0 ] || { nbad=$((nbad + 1)); cat "$TMP/n1.err" "$TMP/n2.err" >&2; }
done
[ $nbad -eq 0 ] && ok || bad "two processes creating one database: $nbad of 10 failed"

finish
