#!/usr/bin/env bash
# Browser test of `eisp replay`: writes the page for a trace, opens it in headless Chromium in
# self-test mode (the page steps through every step and checks what it shows), and fails on any
# console message, a wrong cell or step count, or a missing Chromium. Saves a screenshot.
# Usage: replay_browser_test.sh EISP_BINARY TRACE OUT_DIR EXPECTED_CELLS EXPECTED_STEPS
set -euo pipefail
eisp=$1 trace=$2 out=$3 want_cells=$4 want_steps=$5

fail() { echo "replay browser test: FAIL: $*" >&2; exit 1; }

chromium=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
[ -n "$chromium" ] && [ -x "$chromium" ] || fail "chromium not found (install Debian's package 'chromium': scripts/setup.sh)"

mkdir -p "$out"
page="$out/mission.html"
"$eisp" replay "$trace" -o "$page" >/dev/null || fail "eisp replay exited $?"
[ -s "$page" ] || fail "eisp replay wrote no page"

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# The network is closed here and in CI: no first-run, sync, component or background fetches.
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
       --disable-background-networking --disable-component-update --disable-sync
       --user-data-dir="$profile" --enable-logging=stderr --v=0)
url="file://$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"

timeout 120 "$chromium" "${flags[@]}" --virtual-time-budget=5000 --dump-dom "$url#selftest" \
  >"$out/dom.html" 2>"$out/chromium_dom.log" || fail "chromium --dump-dom failed (see $out/chromium_dom.log)"

# Chromium logs every console message (log, warning, error, uncaught exception) as INFO:CONSOLE;
# the page writes none when it works.
if grep -q ':CONSOLE' "$out/chromium_dom.log"; then
  grep ':CONSOLE' "$out/chromium_dom.log" >&2
  fail "the page wrote to the console"
fi
result=$(grep -o '<pre id="selftest-result"[^>]*>[^<]*' "$out/dom.html" | sed 's/.*>//' || true)
[ -n "$result" ] || fail "no self-test verdict in the page (script did not run?)"
[ "$result" = "SELFTEST PASS cells=$want_cells steps=$want_steps" ] || fail "$result (want cells=$want_cells steps=$want_steps)"
cells=$(grep -o '<rect class="cell[ "]' "$out/dom.html" | wc -l)
[ "$cells" -eq "$want_cells" ] || fail "page shows $cells cells, want $want_cells"
grep -q "<span id=\"step-count\">$want_steps</span>" "$out/dom.html" || fail "page does not show $want_steps steps"

# A screenshot of the last step, for people (and CI artefacts).
last=$((want_steps - 1))
timeout 120 "$chromium" "${flags[@]}" --window-size=1200,900 --virtual-time-budget=3000 \
  --screenshot="$out/mission.png" "$url#step=$last" 2>"$out/chromium_shot.log" >/dev/null \
  || fail "chromium --screenshot failed (see $out/chromium_shot.log)"
if grep -q ':CONSOLE' "$out/chromium_shot.log"; then
  grep ':CONSOLE' "$out/chromium_shot.log" >&2
  fail "the page wrote to the console (step $last)"
fi
[ -s "$out/mission.png" ] || fail "no screenshot written"
echo "replay browser test: PASS ($result; screenshot $out/mission.png)"
