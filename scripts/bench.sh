#!/usr/bin/env bash
# Every benchmark, each printing its measurements next to its target.
#   scripts/bench.sh [--quick] [SHREC_FOLDER]
# --quick uses small sizes (a smoke run).  SHREC_FOLDER, a local copy of the
# SHREC 2007 watertight models (1.off .. 400.off; see ../shared/data/README.md;
# never committed), adds the retrieval evaluation and index throughput.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=""
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
shrec=${1:-}
scripts/deps.sh build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
b=build/bench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "== mesh reading (bench_io)";        $b/bench_io ${quick:+quick} "$tmp"
echo "== half-edge build (bench_halfedge)"; $b/bench_halfedge ${quick:+--quick}
if [ -n "$quick" ]; then
  echo "== polygonization (bench_poly)";  $b/bench_poly --sizes 100000 --tmp "$tmp"
  echo "== database (bench_db)";          $b/bench_db --sizes 1000,10000 --dir "$tmp"
else
  echo "== polygonization (bench_poly)";  $b/bench_poly --tmp "$tmp"
  echo "== database (bench_db)";          $b/bench_db --dir "$tmp"
fi
echo "== rendering (bench_render)";       $b/bench_render
if [ -n "$shrec" ]; then
  echo "== SHREC 2007: index, leave-one-out eval per kind, robustness (bench/shrec_eval.sh)"
  FACETDB=build/facetdb BENCH_DESCRIPTOR=$b/bench_descriptor bench/shrec_eval.sh "$shrec" --robust
fi
