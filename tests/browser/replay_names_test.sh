#!/usr/bin/env bash
# Names from someone else's scenario must never run in the replay page: runs every scenario of
# SCENARIO_DIR (names holding <img onerror>, <script>, </script>, "'><svg onload>, &amp;, an
# HTML comment opener, quotes and an emoji) with `eisp run --trace`, and puts each trace
# through replay_browser_test.sh (self-test, a hovered cell at a later step, every name shown as
# written, no injected element, no console message). Then the policy on its own: markup
# slipped into a written page must be refused by its Content-Security-Policy.
# Usage: replay_names_test.sh EISP_BINARY SCENARIO_DIR OUT_DIR
set -euo pipefail
eisp=$1 scenarios=$2 out=$3
test_name="replay names test"
here=$(cd "$(dirname "$0")" && pwd)
source "$here/browser_lib.sh"
mkdir -p "$out"

traces=()
for scenario in "$scenarios"/*.json; do
  name=$(basename "$scenario" .json)
  trace="$out/$name.trace.json"
  "$eisp" run "$scenario" --quiet --trace "$trace" >/dev/null || fail "eisp run $scenario exited $?"
  read -r cells steps < <(python3 -c 'import json, sys; t = json.load(open(sys.argv[1]))
print(len(t["environment"]) * len(t["environment"][0]), len(t["steps"]))' "$trace")
  bash "$here/replay_browser_test.sh" "$eisp" "$trace" "$out/$name" "$cells" "$steps"
  traces+=("$trace")
done
# The scenarios hold every kind of name the page must survive.
python3 - "${traces[@]}" <<'PY' || fail "the scenarios lack a kind of name they must hold"
import json, sys
text = "".join(open(p, encoding="utf-8").read() for p in sys.argv[1:])
names = set()
for p in sys.argv[1:]:
    t = json.load(open(p, encoding="utf-8"))
    for row in t["environment"]:
        for chain in row:
            names.update(chain or [])
missing = [s for s in ["<img src=x onerror=", "<script>", "</script>", "\"'><svg onload=", "&amp;", "<!--"]
           if not any(s in n for n in names)]
if not any(ord(ch) > 0xFFFF for n in names for ch in n):
    missing.append("an emoji (a character beyond U+FFFF)")
for m in missing:
    print("replay names test: no name holds %r" % m, file=sys.stderr)
sys.exit(1 if missing else 0)
PY

# The second line of defence: markup injected into a written page (as a missed text write would)
# is refused by the page's policy, and Chromium says so on the console.
first=$(basename "${traces[0]}" .trace.json)
injected="$out/injected.html"
sed 's|<body>|<body><img src=x onerror="document.body.dataset.pwned=1"><script>document.body.dataset.pwned=2</script>|' \
  "$out/$first/mission.html" >"$injected"
grep -q 'dataset.pwned=2</script>' "$injected" || fail "could not inject markup into the page"
dump_dom "$(file_url "$injected")#selftest" "$out/injected_dom.html" "$out/chromium_injected.log"
grep -q 'data-pwned' "$out/injected_dom.html" && fail "injected markup ran despite the page's policy"
# Chromium's wording: "Executing inline event handler violates the following Content Security
# Policy directive" (older versions: "Refused to execute inline event handler because it violates").
grep -E 'inline event handler (violates|because it violates) the following Content Security Policy' \
  "$out/chromium_injected.log" >/dev/null \
  || fail "no refusal of the injected event handler on the console (see $out/chromium_injected.log)"
grep -E 'inline script (violates|because it violates) the following Content Security Policy' \
  "$out/chromium_injected.log" >/dev/null \
  || fail "no refusal of the injected script on the console (see $out/chromium_injected.log)"
grep -q 'SELFTEST PASS' "$out/injected_dom.html" || fail "the page's own script did not run beside the refused markup"
echo "$test_name: PASS (${#traces[@]} scenarios; injected markup refused by the policy)"
