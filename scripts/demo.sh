#!/usr/bin/env bash
# The main job on an embedded default: build facetdb, generate a labelled
# sample collection, index it into SQLite, and query it with shapes it has
# never seen (generated with another seed: new proportions, tessellations and
# poses), printing the answers and writing an HTML page of the first one.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target facetdb
fdb=build/facetdb
out=out/demo
rm -rf "$out" && mkdir -p "$out"
"$fdb" synth "$out/models" --count 60 --seed 1
"$fdb" index "$out/models" --db "$out/shapes.db" --labels "$out/models/labels.csv"
"$fdb" info --db "$out/shapes.db"
"$fdb" synth "$out/queries" --count 7 --seed 2
echo
echo "== the 5 stored models nearest to each new shape =="
first=""
for q in "$out"/queries/*.off; do
  [ -n "$first" ] || first=$q
  echo
  echo "query: $q"
  "$fdb" query "$q" --db "$out/shapes.db" -k 5
done
"$fdb" query "$first" --db "$out/shapes.db" -k 8 --html "$out/results.html" >/dev/null
echo
echo "pictures of the first query's answer: $out/results.html"
