#!/usr/bin/env bash
# Reproduce the descriptor's retrieval numbers on the SHREC 2007 watertight
# benchmark (a local copy: its licence forbids redistribution).
#
#   bench/shrec_eval.sh FOLDER [LABELS.csv] [--robust]
#
# Builds a scratch facetdb database of FOLDER (facetdb index --labels), runs
# `facetdb eval` for every descriptor kind and prints the tables.  With
# --robust it also runs bench_descriptor for the perturbed-copy table (slow:
# minutes).  FACETDB and BENCH_DESCRIPTOR may point at the binaries
# (default: build/facetdb and build/bench/bench_descriptor); JOBS sets the
# worker count (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
if [ $# -lt 1 ]; then
  echo "usage: bench/shrec_eval.sh FOLDER [LABELS.csv] [--robust]" >&2
  exit 2
fi
folder=$1
shift
labels="$root/../shared/data/shrec07-labels.csv"
robust=0
for a in "$@"; do
  case "$a" in
    --robust) robust=1 ;;
    *) labels=$a ;;
  esac
done
facetdb=${FACETDB:-$root/build/facetdb}
bench=${BENCH_DESCRIPTOR:-$root/build/bench/bench_descriptor}
jobs=${JOBS:-2}
[ -d "$folder" ] || { echo "shrec_eval: no folder '$folder'" >&2; exit 1; }
[ -f "$labels" ] || { echo "shrec_eval: no labels file '$labels'" >&2; exit 1; }
[ -x "$facetdb" ] || { echo "shrec_eval: build facetdb first (or set FACETDB)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
db="$tmp/shrec07.db"
echo "== facetdb index ($jobs jobs)"
"$facetdb" index "$folder" --db "$db" --labels "$labels" --jobs "$jobs"
echo
echo "== facetdb eval (leave-one-out, every kind)"
"$facetdb" eval --db "$db"
if [ "$robust" = 1 ]; then
  [ -x "$bench" ] || { echo "shrec_eval: build bench_descriptor first (or set BENCH_DESCRIPTOR)" >&2; exit 1; }
  echo
  echo "== bench_descriptor (timings, leave-one-out, perturbed copies)"
  "$bench" "$folder" "$labels" --jobs "$jobs" --perturb all
fi
