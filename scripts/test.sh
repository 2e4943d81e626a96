#!/usr/bin/env bash
# The whole test suite on a fresh Debian machine: install what is missing,
# build (warnings as errors) and run every test with CTest; run each reader's
# libFuzzer target and the read-polygonize one for 30 s; run the suite under
# valgrind (no memory error, no leak); then run the whole suite again under
# AddressSanitizer + UndefinedBehaviorSanitizer with the debug invariant
# checks on (FCT_ASSERT; its CTest summary closes the output).  The format
# check (clang-format) is one of the CTest tests.
#   FCT_NO_SANITIZE=1  skip the sanitizer pass
#   FCT_NO_FUZZ=1      skip the fuzz pass (FCT_FUZZ_SECONDS sets its length)
#   FCT_NO_VALGRIND=1  skip the valgrind pass
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh test
export FCT_REQUIRE_FORMAT=1 # deps.sh installed clang-format: the format test may not skip
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFCT_WERROR=ON >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
if [ -z "${FCT_NO_FUZZ:-}" ]; then
  scripts/fuzz.sh "${FCT_FUZZ_SECONDS:-30}"
fi
if [ -z "${FCT_NO_VALGRIND:-}" ]; then
  scripts/valgrind.sh
fi
if [ -z "${FCT_NO_SANITIZE:-}" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFCT_WERROR=ON -DFCT_SANITIZE=ON \
        -DFCT_DEBUG_CHECKS=ON -DFCT_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  (cd build-asan && FCT_SANITIZED=1 ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j"$jobs")
fi
