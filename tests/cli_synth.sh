#!/usr/bin/env bash
# facetdb synth: deterministic for a seed, labels.csv lists every file with
# its class, --classes restricts the classes, shapes are closed meshes.
set -u
fdb=$1
tmp=${FCT_TEST_TMP:-/tmp}/cli_synth.$$
rm -rf "$tmp"; mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
"$fdb" synth "$tmp/a" --count 14 --seed 4 >/dev/null || fail "synth a"
"$fdb" synth "$tmp/b" --count 14 --seed 4 >/dev/null || fail "synth b"
"$fdb" synth "$tmp/c" --count 14 --seed 5 >/dev/null || fail "synth c"
diff -r "$tmp/a" "$tmp/b" >/dev/null || fail "same seed gave different files"
diff -q "$tmp/a/box_000.off" "$tmp/c/box_000.off" >/dev/null && fail "another seed gave the same box"
[ "$(head -1 "$tmp/a/labels.csv")" = "file,class" ] || fail "labels.csv header"
[ "$(tail -n +2 "$tmp/a/labels.csv" | wc -l)" -eq 14 ] || fail "labels.csv rows"
tail -n +2 "$tmp/a/labels.csv" | while IFS=, read -r file class; do
  [ -f "$tmp/a/$file" ] || fail "labels.csv names a missing file $file"
  case "$file" in "${class}_"*) ;; *) fail "$file labelled $class" ;; esac
done
[ "$(cut -d, -f2 "$tmp/a/labels.csv" | tail -n +2 | sort -u | wc -l)" -eq 7 ] || fail "not 7 classes"
"$fdb" synth "$tmp/d" --count 6 --seed 1 --classes torus,table >/dev/null || fail "synth --classes"
[ "$(cut -d, -f2 "$tmp/d/labels.csv" | tail -n +2 | sort -u | tr '\n' ' ')" = "table torus " ] || fail "--classes filter"
for f in "$tmp"/a/*.off; do
  "$fdb" check "$f" --json 2>/dev/null | grep -Eq '"closed": ?true' || fail "$f is not closed"
done
"$fdb" synth "$tmp/e" --classes nosuch 2>/dev/null; [ $? -eq 2 ] || fail "unknown class not a usage error"
[ $fails -eq 0 ] && echo "cli_synth: all passed" || echo "cli_synth: $fails failed"
[ $fails -eq 0 ]
