#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and
# runs it there. The eisp binary that the end-to-end tests run is sanitized
# too. Browser, SLURM and rendering tests, benchmarks and the CBC-heavy suites (oracle, evaluation,
# milp: their time is spent inside CBC, which is not instrumented) are left out to keep this
# within a few minutes on two cores; the milp backend is still exercised by the contract and
# safety suites.
set -euo pipefail
cd "$(dirname "$0")/.."
# -Wno-restrict: GCC 12 reports false -Wrestrict errors inside std::string when sanitizing
# (GCC bug 105329); the normal build keeps the warning. -O1 -g1 (line tables: reports still give
# file:line), as the sanitizers' docs advise: the build takes half the time of -O2 -g and the
# tests run no slower (docs/design.md 28).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEISP_SANITIZE=ON -DEISP_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-Wno-restrict" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
targets=(eisp_cli test_model test_planners test_mission test_policies test_io test_bnb test_child_process test_errors test_safety)
cmake --build build-asan --target "${targets[@]}" -j"$(nproc)"
# Any report fails its test: halt at the first error, leaks included.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Tests of targets not built here are registered as *_NOT_BUILT placeholders: skip those. The
# time-limit property tests (a step's own clock against its slack), the late-gap test (which
# needs steps that reach their last quarter unproven and are proven within the gap there) and the
# wide-beam test (which needs the descent to outlast the beam beside it) run in the Release suite
# only: the sanitizers slow every node, not the clock.
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E "_NOT_BUILT|replay_browser|slurm_cluster|TimeLimitHolds|LateGap|LateDescent|WideBeamBeside"
