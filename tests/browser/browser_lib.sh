# Shared by the browser tests (sourced): finds Debian's Chromium and opens pages headless with
# the network closed. A missing Chromium or python3 is a failure, never a skip.
fail() { echo "${test_name:-browser test}: FAIL: $*" >&2; exit 1; }

chromium=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
[ -n "$chromium" ] && [ -x "$chromium" ] || fail "chromium not found (install Debian's package 'chromium': scripts/setup.sh)"
command -v python3 >/dev/null || fail "python3 not found (install Debian's package 'python3': scripts/setup.sh)"
check_dom="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/check_replay_dom.py"

profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
# No first-run, sync, component or background fetches.
chromium_flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
                --disable-background-networking --disable-component-update --disable-sync
                --user-data-dir="$profile" --enable-logging=stderr --v=0)

file_url() { echo "file://$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }

# dump_dom URL OUT_HTML LOG: the DOM after the page's script ran.
dump_dom() {
  timeout 120 "$chromium" "${chromium_flags[@]}" --virtual-time-budget=5000 --dump-dom "$1" >"$2" 2>"$3" \
    || fail "chromium --dump-dom failed (see $3)"
}

# Chromium logs every console message (log, warning, error, uncaught exception, a refusal by the
# page's Content-Security-Policy) as INFO:CONSOLE; a working page writes none.
expect_silent_console() {
  if grep -q ':CONSOLE' "$1"; then
    grep ':CONSOLE' "$1" >&2
    fail "the page wrote to the console ($2)"
  fi
}
