#!/usr/bin/env bash
# facetdb synth: deterministic for a seed, labels.csv lists every file with
# its class, --classes restricts the classes, shapes are closed meshes.
source "$(dirname "$0")/lib/cli_common.sh"

"$BIN" synth "$TMP/a" --count 14 --seed 4 >/dev/null && ok || bad "synth a"
"$BIN" synth "$TMP/b" --count 14 --seed 4 >/dev/null && ok || bad "synth b"
"$BIN" synth "$TMP/c" --count 14 --seed 5 >/dev/null && ok || bad "synth c"
diff -r "$TMP/a" "$TMP/b" >/dev/null && ok || bad "same seed gave different files"
! diff -q "$TMP/a/box_000.off" "$TMP/c/box_000.off" >/dev/null && ok || bad "another seed gave the same box"
[ "$(head -1 "$TMP/a/labels.csv")" = "file,class" ] && ok || bad "labels.csv header"
[ "$(tail -n +2 "$TMP/a/labels.csv" | wc -l)" -eq 14 ] && ok || bad "labels.csv rows"
# Read through a redirection, not a pipe: the loop must run in this shell
# for its checks to count.
while IFS=, read -r file class; do
  [ -f "$TMP/a/$file" ] && ok || bad "labels.csv names a missing file $file"
  case "$file" in "${class}_"*) ok ;; *) bad "$file labelled $class" ;; esac
done < <(tail -n +2 "$TMP/a/labels.csv")
[ "$(cut -d, -f2 "$TMP/a/labels.csv" | tail -n +2 | sort -u | wc -l)" -eq 7 ] && ok || bad "not 7 classes"
"$BIN" synth "$TMP/d" --count 6 --seed 1 --classes torus,table >/dev/null && ok || bad "synth --classes"
[ "$(cut -d, -f2 "$TMP/d/labels.csv" | tail -n +2 | sort -u | tr '\n' ' ')" = "table torus " ] && ok || bad "--classes filter"
for f in "$TMP"/a/*.off; do
  "$BIN" check "$f" --json 2>/dev/null | grep -Eq '"closed": ?true' && ok || bad "$f is not closed"
done
"$BIN" synth "$TMP/e" --classes nosuch 2>/dev/null; [ $? -eq 2 ] && ok || bad "unknown class not a usage error"
msg=$("$BIN" synth "$TMP/e" --count 1000001 2>&1 >/dev/null); rc=$?
[ $rc -eq 2 ] && grep -q "count wants a number from 1 to 1000000" <<<"$msg" && ok || bad "--count range: $rc $msg"
finish
