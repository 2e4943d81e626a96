#!/usr/bin/env bash
# The main job on an embedded default: build facetdb, generate a labelled
# sample collection, index it into SQLite, and query it with one shape.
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
query=$(ls "$out"/models/*.off | head -n 1)
echo "query: $query (rotated, rescaled copy)"
"$fdb" convert "$query" "$out/query.ply"
"$fdb" query "$out/query.ply" --db "$out/shapes.db" -k 5
