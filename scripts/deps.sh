#!/usr/bin/env bash
# Install the Debian packages facetdb needs, only those that are missing.
#   scripts/deps.sh build   compiler, CMake, SQLite, FLANN, libpng
#   scripts/deps.sh test    the above plus what the test suite uses:
#                           chromium (HTML page test), libcgal-demo (CGAL's
#                           mesh corpus), clang + libFuzzer runtime (fuzz smoke),
#                           valgrind (leak check), xmllint (SVG well-formedness),
#                           python3 (the CLI tests' JSON, CSV and SQLite checks),
#                           python3-websocket (the web page's test drives
#                           Chromium over the DevTools protocol),
#                           clang-format 14 (the format check)
set -euo pipefail
want=(gcc make cmake libsqlite3-dev libflann-dev libpng-dev)
if [ "${1:-build}" = test ]; then
  want+=(chromium libcgal-demo clang libclang-rt-14-dev valgrind libxml2-utils python3
         python3-websocket clang-format-14)
fi
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
