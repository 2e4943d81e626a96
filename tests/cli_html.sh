#!/usr/bin/env bash
# The HTML page of `facetdb render --html` in headless Chromium: every
# picture loads (the page's own check script marks <body data-images>), a
# page with a corrupted picture is caught, and the screenshot is not blank.
# Skipped (exit 77) when Chromium is not installed.
source "$(dirname "$0")/lib/cli_common.sh"
need_chromium

# Chromium without network, GPU, sandbox (containers) or first-run chatter;
# a fresh profile per run.
browse() {
    local profile
    profile=$(mktemp -d "$TMP/profile.XXXXXX")
    timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic \
        --no-first-run --disable-background-networking --disable-component-update \
        --disable-sync --disable-dev-shm-usage --user-data-dir="$profile" "$@" 2>>"$TMP/chromium.log"
}

cat >"$TMP/prism.off" <<'EOF'
OFF
12 8 0
0 0 0
2 0 0
2 1 0
1 1 0
1 2 0
0 2 0
0 0 1
2 0 1
2 1 1
1 1 1
1 2 1
0 2 1
6 5 4 3 2 1 0
6 6 7 8 9 10 11
4 0 1 7 6
4 1 2 8 7
4 2 3 9 8
4 3 4 10 9
4 4 5 11 10
4 5 0 6 11
EOF

if "$BIN" render "$TMP/prism.off" --html "$TMP/page.html" --size 240x180 2>"$TMP/err"; then ok; else
    bad "facetdb render --html failed: $(cat "$TMP/err")"
fi

# All pictures decoded: the page's script sets data-images="ok N" on load.
dom=$(browse --virtual-time-budget=10000 --dump-dom "file://$TMP/page.html")
marker=$(grep -o 'data-images="[^"]*"' <<<"$dom" | head -1)
if [ "$marker" = 'data-images="ok 5"' ]; then ok; else bad "images: got '$marker', want ok 5"; fi

# The check itself can fail: corrupt the first picture's data.
sed '0,/base64,/s//base64,!!!!corrupt/' "$TMP/page.html" >"$TMP/broken.html"
dom=$(browse --virtual-time-budget=10000 --dump-dom "file://$TMP/broken.html")
marker=$(grep -o 'data-images="[^"]*"' <<<"$dom" | head -1)
if [ "$marker" = 'data-images="broken 1 of 5"' ]; then ok; else
    bad "corrupted picture: got '$marker', want broken 1 of 5"
fi

# A screenshot of the page: it exists and holds more than a blank page.
(cd "$TMP" && browse --screenshot="$TMP/shot.png" --window-size=1200,900 "file://$TMP/page.html") >/dev/null
if [ -s "$TMP/shot.png" ]; then ok; else bad "no screenshot"; fi
size=$(wc -c <"$TMP/shot.png" 2>/dev/null || echo 0)
# A blank 1200x900 page compresses to a few kilobytes; ours has pictures.
if [ "$size" -gt 30000 ]; then ok; else bad "screenshot looks blank ($size bytes)"; fi
if [ -n "${FCT_KEEP_SCREENSHOT:-}" ]; then cp "$TMP/shot.png" "$FCT_KEEP_SCREENSHOT"; fi

[ "$fail" -eq 0 ] || { echo "chromium log:" >&2; tail -20 "$TMP/chromium.log" >&2; }
finish
