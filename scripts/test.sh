#!/usr/bin/env bash
# Set up, build everything and run the whole test suite (what CI runs):
# the Release suite (unit, contract, end-to-end and browser tests), then the suite again under
# AddressSanitizer + UndefinedBehaviorSanitizer, then a short libFuzzer run.
# EISP_FUZZ_SECONDS (default 60) sets the fuzzing time; 0 skips it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/format.sh
bash scripts/build.sh -DEISP_BUILD_TESTS=ON -DEISP_BUILD_BENCHMARKS=ON
bash scripts/python_install.sh  # `import eisp` from any folder (docs/python.md)
ctest --test-dir build --output-on-failure --no-tests=error -j"$(nproc)"
bash scripts/sanitize.sh
fuzz_seconds="${EISP_FUZZ_SECONDS:-60}"
if [ "$fuzz_seconds" -gt 0 ]; then bash scripts/fuzz.sh "$fuzz_seconds"; fi
echo "test.sh: all suites passed"
