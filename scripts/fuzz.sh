#!/usr/bin/env bash
# Builds the libFuzzer target with clang (ASan + UBSan) in build-fuzz/ and fuzzes the scenario
# reader, validator and one planning step for FUZZ_SECONDS (default 60) from fuzz/corpus.
# Usage: scripts/fuzz.sh [seconds]. New inputs go to build-fuzz/corpus, never into the repo's
# seeds; a crash leaves its input in build-fuzz/ (crash-*) and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${FUZZ_SECONDS:-60}}"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEISP_FUZZ=ON -DEISP_SANITIZE=ON \
  -DEISP_BUILD_TESTS=OFF -DEISP_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" >/dev/null
cmake --build build-fuzz --target fuzz_scenario -j"$(nproc)"
mkdir -p build-fuzz/corpus
# halt_on_error: the first sanitizer report stops the run with a non-zero exit.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
./build-fuzz/fuzz/fuzz_scenario build-fuzz/corpus fuzz/corpus \
  -max_total_time="$seconds" -max_len=8192 -timeout=20 -rss_limit_mb=2048 \
  -dict=fuzz/scenario.dict -artifact_prefix=build-fuzz/ -print_final_stats=1
