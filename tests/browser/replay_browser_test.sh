#!/usr/bin/env bash
# Browser test of `eisp replay`: writes the page for a trace, opens it in headless Chromium in
# self-test mode (the page steps through every step and checks what it shows), then at a step
# after the first with a cell hovered, and checks the dumped DOM against the trace
# (check_replay_dom.py): the energies and every name as the trace has them, the
# Content-Security-Policy naming the page's script and style by their SHA-256, no injected
# element or handler. Fails on any console message, a wrong cell or step count, or a missing
# Chromium. Saves a screenshot.
# Usage: replay_browser_test.sh EISP_BINARY TRACE OUT_DIR EXPECTED_CELLS EXPECTED_STEPS
set -euo pipefail
eisp=$1 trace=$2 out=$3 want_cells=$4 want_steps=$5
test_name="replay browser test ($(basename "$trace"))"
source "$(dirname "$0")/browser_lib.sh"

mkdir -p "$out"
page="$out/mission.html"
"$eisp" replay "$trace" -o "$page" >/dev/null || fail "eisp replay exited $?"
[ -s "$page" ] || fail "eisp replay wrote no page"
url=$(file_url "$page")

dump_dom "$url#selftest" "$out/dom.html" "$out/chromium_dom.log"
expect_silent_console "$out/chromium_dom.log" "self-test"
result=$(grep -o '<pre id="selftest-result"[^>]*>[^<]*' "$out/dom.html" | sed 's/.*>//' || true)
[ -n "$result" ] || fail "no self-test verdict in the page (script did not run?)"
[ "$result" = "SELFTEST PASS cells=$want_cells steps=$want_steps" ] || fail "$result (want cells=$want_cells steps=$want_steps)"
cells=$(grep -o '<rect class="cell[ "]' "$out/dom.html" | wc -l)
[ "$cells" -eq "$want_cells" ] || fail "page shows $cells cells, want $want_cells"
grep -q "<span id=\"step-count\">$want_steps</span>" "$out/dom.html" || fail "page does not show $want_steps steps"
python3 "$check_dom" safe "$out/dom.html" || fail "the self-test page is not as safe as it must be"

# A step after the first (the first service, if any) with a cell hovered as a mouse would.
read -r k r c < <(python3 "$check_dom" pick "$trace")
dump_dom "$url#step=$k&hover=$r,$c" "$out/dom_step.html" "$out/chromium_step.log"
expect_silent_console "$out/chromium_step.log" "step $k, hover [$r, $c]"
python3 "$check_dom" step "$out/dom_step.html" "$trace" "$k" "$r" "$c" \
  || fail "step $k with [$r, $c] hovered does not show the trace's energies and names"

# A screenshot of the last step, for people (and CI artefacts).
last=$((want_steps - 1))
timeout 120 "$chromium" "${chromium_flags[@]}" --window-size=1200,900 --virtual-time-budget=3000 \
  --screenshot="$out/mission.png" "$url#step=$last" 2>"$out/chromium_shot.log" >/dev/null \
  || fail "chromium --screenshot failed (see $out/chromium_shot.log)"
expect_silent_console "$out/chromium_shot.log" "step $last"
[ -s "$out/mission.png" ] || fail "no screenshot written"
echo "$test_name: PASS ($result; step $k hover [$r, $c] checked; screenshot $out/mission.png)"
