#!/usr/bin/env bash
# The main job: set up, build, and run the Mars case study (paper Sec. V-A), writing its trace.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh -DEISP_BUILD_TESTS=OFF -DEISP_BUILD_BENCHMARKS=OFF
bash scripts/python_install.sh  # `import eisp` from any folder (docs/python.md)
./build/eisp run scenarios/mars.json --trace mars-trace.json
