#!/usr/bin/env bash
# End-to-end test of `facetdb eval`: leave-one-out scores over a labelled
# synthetic collection, as text and JSON, the PSB matrix and class files, the
# --html page and the usage and failure exits.
source "$(dirname "$0")/lib/cli_common.sh"

N=28 # models: 4 in each of the 7 synth classes
CLASSES=7
run 0 synth "$TMP/m" --count $N --seed 3
run 0 index "$TMP/m" --db "$TMP/d.db" --labels "$TMP/m/labels.csv" --jobs 2
has "$out" "^$N added"

# Text: for every kind a header and a micro row of six scores in [0, 1].
run 0 eval --db "$TMP/d.db"
text=$out
num='[01]\.[0-9]{3}'
for k in poly d2 combo; do
    has "$text" "^kind $k \(version [0-9]+, dim [0-9]+\): $N labelled models, $CLASSES classes$"
    # The micro row follows its kind's header and the column names.
    micro=$(awk -v k="$k" '$1 == "kind" { cur = $2 } $1 == "micro" && cur == k' <<<"$text")
    has "$micro" "^micro +$N( +$num){6}$"
done
has "$text" "NN +FT +ST +E +DCG +mAP"
eq "$(grep -c '^kind ' <<<"$text")" 3 "kinds in the text output"
# One row per class under each kind.
eq "$(grep -Ec "^(box|sphere|cylinder|cone|torus|table|dumbbell) +4( +$num){6}$" <<<"$text")" \
    $((3 * CLASSES)) "per-class rows (7 classes x 3 kinds)"

# Nearest Neighbour of poly.  Measured on --count 28: seed 3 gives 0.857 and
# seeds 1-7 give 0.75-0.93, so 0.8 would be one model's miss away from
# failing and is not asserted.  A chance ranking scores 3/27 = 0.11; 0.5
# still fails when the descriptor or the leave-one-out loses the classes.
nn=$(awk '$1 == "kind" { cur = $2 } $1 == "micro" && cur == "poly" { print $3 }' <<<"$text")
awk -v x="$nn" 'BEGIN { exit !(x >= 0.5) }' && ok || bad "poly NN $nn < 0.5"

# JSON: parses and holds the fields, with the same micro NN as the text.
run 0 eval --db "$TMP/d.db" --json
python3 -c '
import json, sys
d = json.load(sys.stdin)
n, c, nn = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
assert [k["kind"] for k in d["kinds"]] == ["poly", "d2", "combo"], d["kinds"]
for k in d["kinds"]:
    assert k["models"] == n and k["classes"] == c and k["dim"] > 0 and k["version"] > 0, k
    for key in ("micro", "macro"):
        assert sorted(k[key]) == sorted(["nn", "ft", "st", "e", "dcg", "map"]), k[key]
        assert all(0 <= v <= 1 for v in k[key].values()), k[key]
    assert len(k["per_class"]) == c, k["per_class"]
    assert sum(p["size"] for p in k["per_class"]) == n
    assert all(set(p) == {"class", "size", "scores"} for p in k["per_class"])
assert abs(d["kinds"][0]["micro"]["nn"] - nn) < 0.0005, (d["kinds"][0]["micro"], nn)
' $N $CLASSES "$nn" <<<"$out" 2>"$TMP/py" && ok || bad "eval --json: $(cat "$TMP/py")"

# --matrix / --cla: N x N float32 (symmetric, zero diagonal) and a PSB 1 class
# file with the class and model counts.
run 0 eval --db "$TMP/d.db" --kind poly --matrix "$TMP/f.bin" --cla "$TMP/f.cla"
eq "$(stat -c %s "$TMP/f.bin")" $((N * N * 4)) "matrix file size"
python3 -c '
import struct, sys
n = int(sys.argv[2])
m = struct.unpack("<%df" % (n * n), open(sys.argv[1], "rb").read())
assert all(m[i * n + i] == 0 for i in range(n)), "diagonal"
assert all(m[i * n + j] == m[j * n + i] for i in range(n) for j in range(n)), "symmetry"
assert all(m[i * n + j] > 0 for i in range(n) for j in range(n) if i != j), "off-diagonal"
' "$TMP/f.bin" $N 2>"$TMP/py" && ok || bad "matrix contents: $(cat "$TMP/py")"
eq "$(head -1 "$TMP/f.cla")" "PSB 1" "cla magic"
eq "$(sed -n 2p "$TMP/f.cla")" "$CLASSES $N" "cla counts"
# Class headers "name parent size" then size model ids each: the sizes add up
# to N and the id lines number N.
cla=$(awk 'NR > 2 && NF == 3 { c++; s += $3 } NR > 2 && NF == 1 { ids++ } END { print c, s, ids }' "$TMP/f.cla")
eq "$cla" "$CLASSES $N $N" "cla classes, size sum, id lines"
run 2 eval --db "$TMP/d.db" --matrix "$TMP/g.bin"
has "$err" "need a single --kind"

# --html: every <img> inline as a PNG data URI; one table row per class (plus
# micro and macro) and one query row per class of 1 + 6 pictures.
run 0 eval --db "$TMP/d.db" --kind poly --html "$TMP/e.html"
page=$(cat "$TMP/e.html")
has "$page" "^<!DOCTYPE html>"
has "$page" "</html>"
imgs=$(grep -o '<img[^>]*>' <<<"$page" | wc -l)
inline=$(grep -Eo '<img[^>]* src="data:image/png;base64,iVBORw0KGgo[A-Za-z0-9+/]*=*"' <<<"$page" | wc -l)
eq "$imgs" $((CLASSES * 7)) "pictures on the page"
eq "$inline" "$imgs" "pictures inline as PNG data URIs"
hasnt "$page" 'src="(https?:|file:|/)'
for c in box sphere cylinder cone torus table dumbbell; do
    eq "$(grep -c "<tr><td>$c</td><td>4</td>" <<<"$page")" 1 "table rows of class $c"
    eq "$(grep -c "<h2>$c</h2>" <<<"$page")" 1 "query rows of class $c"
done
eq "$(grep -c '<tr><td>' <<<"$page")" $((CLASSES + 2)) "table body rows"
# The table's micro NN is the text output's.
has "$page" "<tr><td>all \(micro\)</td><td>$N</td><td>$nn</td>"
# The query of each class is one of its models: a card marked query whose label is the heading.
eq "$(grep -Ec '<div class="card query"><img alt="([a-z]+)".*<span class="label">\1</span>' <<<"$page")" \
    $CLASSES "query cards labelled with their class"
# In headless Chromium every picture of the page decodes (the page's script
# sets <body data-images="ok N">); without Chromium this one check is left
# out with a notice (tests/cli_html.sh covers the page machinery itself).
if command -v chromium >/dev/null 2>&1; then
    profile=$(mktemp -d "$TMP/profile.XXXXXX")
    dom=$(timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --disable-dev-shm-usage --user-data-dir="$profile" --virtual-time-budget=10000 \
        --dump-dom "file://$TMP/e.html" 2>"$TMP/chromium.log")
    eq "$(grep -o 'data-images="[^"]*"' <<<"$dom" | head -1)" "data-images=\"ok $((CLASSES * 7))\"" \
        "pictures decoded by chromium"
else
    echo "notice: chromium is not installed; the page was not opened in a browser"
fi
# --kind all writes one page, of the first kind (poly).
run 0 eval --db "$TMP/d.db" --html "$TMP/all.html"
has "$(cat "$TMP/all.html")" "<title>facetdb eval: poly</title>"
# '-' writes the page to stdout instead of the table (a page after the
# table was no HTML document); not together with --json.
run 0 eval --db "$TMP/d.db" --kind d2 --html -
eq "$(head -n 1 "$TMP/out")" "<!DOCTYPE html>" "eval --html -: the page comes first"
hasnt "$out" "^kind d2 "
has "$out" "<title>facetdb eval: d2</title>"
run 2 eval --db "$TMP/d.db" --json --html -
# An unwritable page fails with a message.
run 1 eval --db "$TMP/d.db" --kind poly --html "$TMP/no/such/dir/e.html"
has "$err" "^facetdb: cannot write '$TMP/no/such/dir/e.html'"

# A class of one model is not a query: its row is '-' (null in JSON), not
# scores of 0, and neither average counts it (micro is over the other
# models, macro over the other classes).  Three of the four cones become
# boxes: cone has one model, box seven.
sed -E 's/^(cone_0(10|17|24)\.off),cone$/\1,box/' "$TMP/m/labels.csv" >"$TMP/lone.csv"
eq "$(grep -c ',cone$' "$TMP/lone.csv")" 1 "one cone left in the labels"
run 0 index "$TMP/m" --db "$TMP/lone.db" --labels "$TMP/lone.csv" --jobs 2
run 0 eval --db "$TMP/lone.db" --kind poly
has "$out" "^kind poly .*: $N labelled models, $CLASSES classes \(1 of one model, not scored\)$"
has "$out" '^cone +1  -  +-  +-  +-  +-  +-$'
hasnt "$out" '^cone .*0\.000'
has "$out" "^micro +$((N - 1))( +$num){6}$"
has "$out" "^box +7( +$num){6}$"
run 0 eval --db "$TMP/lone.db" --kind poly --json
python3 -c '
import json, sys
k = json.load(sys.stdin)["kinds"][0]
names = ("nn", "ft", "st", "e", "dcg", "map")
cone = [p for p in k["per_class"] if p["class"] == "cone"]
assert len(cone) == 1 and cone[0]["size"] == 1, cone
assert all(cone[0]["scores"][m] is None for m in names), cone
assert k["models"] == int(sys.argv[1]) and k["queries"] == int(sys.argv[1]) - 1, k
rest = [p for p in k["per_class"] if p["size"] > 1]
for m in names:
    macro = sum(p["scores"][m] for p in rest) / len(rest)
    micro = sum(p["size"] * p["scores"][m] for p in rest) / sum(p["size"] for p in rest)
    assert abs(k["macro"][m] - macro) < 1e-9, (m, k["macro"][m], macro)
    assert abs(k["micro"][m] - micro) < 1e-9, (m, k["micro"][m], micro)
' $N <<<"$out" 2>"$TMP/py" && ok || bad "eval --json with a class of one model: $(cat "$TMP/py")"
run 0 eval --db "$TMP/lone.db" --kind poly --html "$TMP/lone.html"
has "$(cat "$TMP/lone.html")" '<tr><td>cone</td><td>1</td>(<td>-</td>){6}</tr>'
has "$(cat "$TMP/lone.html")" "<tr><td>all \(micro\)</td><td>$((N - 1))</td>"

# Usage errors exit 2, a missing database exits 1.
run 2 eval
has "$err" "--db is required"
run 2 eval --db "$TMP/d.db" --kind bogus
has "$err" "bogus"
run 2 eval --db "$TMP/d.db" stray
run 2 eval --db "$TMP/d.db" --no-such-option
run 1 eval --db "$TMP/missing.db"
has "$err" "^facetdb: .*missing\.db"
eq "$out" "" "no output for a missing database"

# A database without labels has nothing to evaluate: a failure, not a crash.
run 0 index "$TMP/m/box_000.off" "$TMP/m/cone_003.off" --db "$TMP/u.db" --jobs 1
run 1 eval --db "$TMP/u.db"
has "$err" "^facetdb: "
run 1 eval --db "$TMP/u.db" --kind poly
has "$err" "^facetdb: eval: database has 0 labelled models"

finish
