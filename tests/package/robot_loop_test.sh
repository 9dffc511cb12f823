#!/usr/bin/env bash
# The installed C++ package (SPEC §8): installs the build into a temporary prefix, builds
# examples/robot_loop against it with find_package(eisp CONFIG), and checks that the robot's loop
# with external observations gives the mission of `eisp run` on Mars and a generated scenario.
# Usage: robot_loop_test.sh BUILD_DIR SOURCE_DIR EISP_BINARY WORK_DIR
set -euo pipefail
build="$1" source="$2" eisp="$3" work="$4"
fail() { echo "robot_loop_test: FAILED: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in lib/libeisp.a lib/cmake/eisp/eispConfig.cmake lib/cmake/eisp/eispConfigVersion.cmake \
  lib/cmake/eisp/eispTargets.cmake include/eisp/world/mission.h include/eisp/model/observation.h bin/eisp; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done
[ ! -e "$prefix/include/eisp/render" ] || fail "render's headers are installed without their library"
# CBC is private: no installed header may include it.
if grep -rlE '#include *<(Cbc|Coin|Osi|Clp)' "$prefix/include"; then fail "an installed header includes CBC"; fi

# Configure and build the example against the prefix only (no package registry, no source tree).
cmake -S "$source/examples/robot_loop" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log" ||
  { cat "$work/configure.log"; fail "configuring the example"; }
grep -q "^eisp_DIR:PATH=$prefix/lib/cmake/eisp$" "$work/build/CMakeCache.txt" || fail "eisp was not found in the prefix"
cmake --build "$work/build" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "building the example"; }
if grep -rq "$source/include" "$work/build/CMakeFiles"; then fail "the example was compiled with the source tree's headers"; fi

"$eisp" generate --rows 6 --cols 7 --energy 24 --targets 4 --seed 9 --out "$work/generated.json"
for scenario in "$source/scenarios/mars.json" "$work/generated.json"; do
  "$work/build/robot_loop" "$scenario" >"$work/robot.txt"
  "$eisp" run "$scenario" --quiet --trace "$work/trace.json" >/dev/null
  # The lines the robot's loop prints, from the simulated mission's trace.
  python3 - "$work/trace.json" >"$work/expected.txt" <<'PY'
import json, sys
trace = json.load(open(sys.argv[1]))
D = trace["D"]
env = trace["environment"]
for step in trace["steps"]:
    r0, c0 = step["cell"]
    seen = sum(1 for r, row in enumerate(env) for c, chain in enumerate(row)
               if chain is not None and abs(r - r0) + abs(c - c0) <= D)
    served = step["serviced"]["symbol"] if step["serviced"] else "-"
    print(f"t {step['t']} at [{r0},{c0}]: energy left {step['energy_left']}, saw {seen} cells, serviced {served}")
res = trace["result"]
print(f"reached the goal after {res['moves']} moves: {res['targets_serviced']} targets serviced, "
      f"service reward {res['service_reward']:g}, energy used {res['motion_energy_used'] + res['service_energy_used']}")
PY
  diff "$work/expected.txt" "$work/robot.txt" || fail "robot_loop on $scenario differs from eisp run"
  echo "robot_loop_test: $(basename "$scenario"): $(tail -1 "$work/robot.txt")"
done
echo "robot_loop_test: passed"
