#!/usr/bin/env bash
# End-to-end test of `facetdb signature`: the polygon-size signature of a
# mesh file and of stored models, as CSV and JSON; exact numbers on a cube;
# decreasing area, shares summing to one and consecutive ranks on generated
# models; the stored signature equal to the one computed from the file.
source "$(dirname "$0")/lib/cli_common.sh"

write_cube "$TMP/cube.off"

# The cube: six polygons of area 4, share 1/6, perimeter 8, four vertices,
# compactness 4 pi 4 / 8^2 = pi / 4, unit axis normals.
run 0 signature "$TMP/cube.off" --eps 0.985 --format csv
has "$out" '^model,id,eps,rank,area,area_share,perimeter,n_vertices,n_holes,n_triangles,compactness,elongation,nx,ny,nz,cx,cy,cz$'
eq "$(tail -n +2 "$TMP/out" | wc -l | tr -d ' ')" 6 "cube polygons"
python3 - "$TMP/out" <<'PY' && ok || bad "cube signature numbers"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [int(r["rank"]) for r in rows] == list(range(6)), "ranks"
for r in rows:
    assert abs(float(r["area"]) - 4) < 1e-9, r
    assert abs(float(r["area_share"]) - 1 / 6) < 1e-9, r
    assert abs(float(r["perimeter"]) - 8) < 1e-9, r
    assert int(r["n_vertices"]) == 4 and int(r["n_holes"]) == 0 and int(r["n_triangles"]) == 2, r
    assert abs(float(r["compactness"]) - math.pi / 4) < 1e-9, r
    n = [float(r[k]) for k in ("nx", "ny", "nz")]
    assert sorted(abs(x) for x in n) == [0, 0, 1], n
normals = sorted(tuple(round(float(r[k])) for k in ("nx", "ny", "nz")) for r in rows)
assert len(set(normals)) == 6, normals
PY

# Generated models at the three default thresholds, CSV and JSON agree.
run 0 synth "$TMP/models" --count 14 --seed 11
model=$(ls "$TMP"/models/*.off | sed -n 3p)
run 0 signature "$model" --format csv
cp "$TMP/out" "$TMP/sig.csv"
run 0 signature "$model" --format json
cp "$TMP/out" "$TMP/sig.json"
python3 - "$TMP/sig.csv" "$TMP/sig.json" <<'PY' && ok || bad "signature order, shares, ranks or csv/json agreement"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
js = json.load(open(sys.argv[2]))
assert len(rows) == len(js) > 0, (len(rows), len(js))
by_eps = {}
for r in rows:
    by_eps.setdefault(r["eps"], []).append(r)
assert sorted(by_eps) == ["0.905", "0.945", "0.985"], sorted(by_eps)
for eps, rs in by_eps.items():
    areas = [float(r["area"]) for r in rs]
    assert all(a >= b for a, b in zip(areas, areas[1:])), eps
    assert [int(r["rank"]) for r in rs] == list(range(len(rs))), eps
    assert abs(sum(float(r["area_share"]) for r in rs) - 1) < 1e-6, eps
    assert all(0 < float(r["compactness"]) <= 1 + 1e-9 for r in rs), eps
for r, j in zip(rows, js):
    assert abs(float(r["area"]) - j["area"]) <= 1e-9 * max(1, j["area"]), (r, j)
    assert int(r["rank"]) == j["rank"] and int(r["n_vertices"]) == j["n_vertices"]
PY

# Stored signatures: every model, and one model's equal to its file's.
run 0 index "$TMP/models" --db "$TMP/s.db" --labels "$TMP/models/labels.csv"
run 0 signature --db "$TMP/s.db" --all --format csv
cp "$TMP/out" "$TMP/all.csv"
eq "$(tail -n +2 "$TMP/all.csv" | cut -d, -f2 | sort -u | wc -l | tr -d ' ')" 14 "models in --all"
id=$(awk -F, -v m="$model" 'NR > 1 && $1 == m { print $2; exit }' "$TMP/all.csv")
[ -n "$id" ] && ok || bad "model $model not in --all"
run 0 signature --db "$TMP/s.db" --id "$id" --format csv
python3 - "$TMP/out" "$TMP/sig.csv" <<'PY' && ok || bad "stored signature differs from the file's"
import csv, sys
stored = list(csv.DictReader(open(sys.argv[1])))
fresh = list(csv.DictReader(open(sys.argv[2])))
key = ("eps", "rank", "n_vertices", "n_holes", "n_triangles")
num = ("area", "area_share", "perimeter", "compactness", "elongation")
assert 0 < len(stored) <= len(fresh), (len(stored), len(fresh))
fresh_by = {(r["eps"], r["rank"]): r for r in fresh}
for s in stored:
    f = fresh_by[(s["eps"], s["rank"])]
    assert all(s[k] == f[k] for k in key), (s, f)
    assert all(abs(float(s[k]) - float(f[k])) <= 1e-9 * max(1.0, abs(float(f[k]))) for k in num), (s, f)
PY

# A database that fails part way: stdout is still one JSON value (the array
# was left open), the exit status and stderr say it is not all.
cp "$TMP/s.db" "$TMP/bad.db"
python3 - "$TMP/bad.db" <<'PY' && ok || bad "could not damage the polygons table"
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
page = c.execute("PRAGMA page_size").fetchone()[0]
root = c.execute("SELECT rootpage FROM sqlite_master WHERE name = 'polygons'").fetchone()[0]
c.close()
with open(sys.argv[1], "r+b") as f:
    f.seek((root - 1) * page)
    f.write(b"\x5a" * page)
PY
run 1 signature --db "$TMP/bad.db" --all --format json
has "$err" "is corrupt \(reading polygons: database disk image is malformed\); .facetdb info --check. lists the damage"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$TMP/out" && ok \
  || bad "signature --format json on a damaged database: not JSON: $(head -c 200 "$TMP/out")"
# The check the message points to reports the damage (info's summary used
# to fail before the check ran).
run 1 info --db "$TMP/bad.db" --check
has "$err" "failed its integrity check"

# Options the form does not take are usage errors, not ignored: --eps with
# --db (the stored thresholds are the database's), --all / --id with MESH.
run 2 signature --db "$TMP/s.db" --all --eps 0.9
has "$err" "--eps is for MESH"
eq "$out" "" "signature --db --eps: no output"
run 2 signature --db "$TMP/s.db" --id "$id" --eps 0.9
run 2 signature "$TMP/cube.off" --all
has "$err" "--all and --id need --db"
eq "$out" "" "signature MESH --all: no output"
run 2 signature "$TMP/cube.off" --id 1

# Errors and usage.
run 2 signature
run 2 signature "$TMP/cube.off" --format xml
# eps out of range is a usage error as in polygonize, sweep and render (exit 1 before).
run 2 signature "$TMP/cube.off" --eps 0.985,1.5
has "$err" '^facetdb signature: eps 1\.5 is not in \[-1, 1\]$'
eq "$out" "" "no output for an eps out of range"
run 1 signature "$TMP/nope.off"
has "$err" "^facetdb: cannot (open|read) '.*nope.off'"
run 1 signature --db "$TMP/missing.db" --all
# An id the database does not hold is an error (it printed an empty list, exit 0).
run 1 signature --db "$TMP/s.db" --id 999999 --format json
has "$err" "has no model 999999"
eq "$out" "" "signature of a missing id: no output"
has "$err" '^facetdb: '

finish
