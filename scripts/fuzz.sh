#!/usr/bin/env bash
# Build the libFuzzer targets with clang and run each for SECONDS (default 60)
# on a copy of its seed corpus, so new inputs never land in the repository.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: off ply obj stl poly (default all)
# A crash leaves its input in build-fuzz/artifacts/ and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(off ply obj stl poly)
command -v clang >/dev/null || { echo "fuzz: clang is not installed (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFCT_FUZZ=ON -DFCT_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null
mkdir -p build-fuzz/artifacts
for t in "${targets[@]}"; do
  work=build-fuzz/corpus-$t
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/"$t"/* "$work"/
  echo "fuzz_$t: ${secs}s" >&2
  build-fuzz/tests/fuzz/fuzz_"$t" -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/"$t"- "$work" 2>build-fuzz/fuzz_"$t".log \
    || { tail -n 40 build-fuzz/fuzz_"$t".log >&2; echo "fuzz_$t: FAILED (input in build-fuzz/artifacts/)" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|cov:" build-fuzz/fuzz_"$t".log | tail -n 2 >&2
done
echo "fuzz: all targets ran ${secs}s without a finding" >&2
