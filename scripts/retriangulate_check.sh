#!/usr/bin/env bash
# Does `facetdb polygonize --triangulate` keep a mesh closed and manifold?
#   scripts/retriangulate_check.sh [-e 0.985,0.945,0.905] [-- POLYGONIZE_OPTIONS] PATH...
# PATH: mesh files or folders (their .off, .ply, .obj, .stl files), for
# example a local copy of the SHREC 2007 watertight models (never committed;
# see ../shared/data/README.md).  For every mesh and eps it checks the input
# and the re-triangulated output with `facetdb check --json` and prints a line
# for each output with more misoriented or non-manifold edges than its input,
# or open although the input is closed; then a summary.  Exit 1 if any.
# Uses $FACETDB or build/facetdb (built in Release when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
eps="0.985,0.945,0.905"
extra=()
paths=()
while [ $# -gt 0 ]; do
  case "$1" in
    -e) eps=$2; shift 2 ;;
    --) shift; while [ $# -gt 0 ] && [ "$1" != "--" ]; do extra+=("$1"); shift; done
        [ $# -gt 0 ] && shift ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) paths+=("$1"); shift ;;
  esac
done
if [ ${#paths[@]} -eq 0 ]; then
  echo "usage: scripts/retriangulate_check.sh [-e EPS,...] [-- OPTIONS --] PATH..." >&2
  exit 2
fi
bin=${FACETDB:-build/facetdb}
if [ ! -x "$bin" ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$(nproc)" --target facetdb >/dev/null
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# field N of check --json (numbers and booleans only)
field() { sed -n "s/.*\"$1\": \([a-z0-9.]*\).*/\1/p" "$2"; }
runs=0 bad=0 failed=0
while IFS= read -r f; do
  "$bin" check --json "$f" > "$tmp/in.json" 2>/dev/null || { echo "unreadable: $f"; continue; }
  for e in ${eps//,/ }; do
    runs=$((runs + 1))
    if ! "$bin" polygonize "$f" -e "$e" "${extra[@]}" --triangulate -o "$tmp/out.off" \
        >/dev/null 2>"$tmp/err"; then
      failed=$((failed + 1)); echo "FAILED $f at $e: $(cat "$tmp/err")"; continue
    fi
    "$bin" check --json "$tmp/out.off" > "$tmp/out.json"
    mi=$(field misoriented_edges "$tmp/in.json"); mo=$(field misoriented_edges "$tmp/out.json")
    ni=$(field nonmanifold_edges "$tmp/in.json"); no=$(field nonmanifold_edges "$tmp/out.json")
    ci=$(field closed "$tmp/in.json"); co=$(field closed "$tmp/out.json")
    if [ "$mo" -gt "$mi" ] || [ "$no" -gt "$ni" ] || { [ "$ci" = true ] && [ "$co" != true ]; }; then
      bad=$((bad + 1))
      echo "$f at $e: misoriented $mi -> $mo, non-manifold $ni -> $no, closed $ci -> $co"
    fi
  done
done < <(for p in "${paths[@]}"; do
           if [ -d "$p" ]; then find "$p" -maxdepth 1 -type f \( -name '*.off' -o -name '*.ply' \
             -o -name '*.obj' -o -name '*.stl' \) | sort -V; else echo "$p"; fi
         done)
echo "$runs runs, $bad outputs worse than their input, $failed failed"
[ "$bad" -eq 0 ] && [ "$failed" -eq 0 ]
