#!/usr/bin/env bash
# Makes `import eisp` work from any folder (SPEC §8): for each distinct interpreter among the
# `python3` on PATH and Debian's /usr/bin/python3, writes eisp.pth into its site-packages,
# naming the absolute build/python folder; for an interpreter without NumPy whose ABI matches
# Debian's NumPy, the .pth also names /usr/lib/python3/dist-packages (docs/python.md).
# Usage: scripts/python_install.sh [--uninstall] [BUILD_DIR]   (BUILD_DIR default: build)
# --uninstall removes the eisp.pth files that name BUILD_DIR/python.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=install
if [ "${1:-}" = "--uninstall" ]; then mode=uninstall; shift; fi
build="${1:-build}"
if [ ! -d "$build/python/eisp" ]; then
  echo "python_install: $build/python/eisp does not exist; build first (scripts/build.sh)" >&2
  exit 1
fi
dir="$(cd "$build/python" && pwd)"
modules=("$dir"/eisp/_eisp*.so)
if [ ! -e "${modules[0]}" ]; then
  echo "python_install: no compiled module in $dir/eisp; build the target eisp_python first" >&2
  exit 1
fi

# One interpreter: print what was done, or fail naming the problem.
configure() {
  "$1" - "$mode" "$dir" "${modules[0]}" <<'PY'
import glob, importlib.util, os, site, sys, sysconfig

mode, folder, module = sys.argv[1:4]
pth_name = "eisp.pth"
debian = "/usr/lib/python3/dist-packages"
suffix = sysconfig.get_config_var("EXT_SUFFIX")
who = f"{sys.executable} (Python {sys.version.split()[0]})"
candidates = list(site.getsitepackages())
if site.ENABLE_USER_SITE:
    candidates.append(site.getusersitepackages())

if mode == "uninstall":
    for d in candidates:
        path = os.path.join(d, pth_name)
        if os.path.isfile(path) and folder in open(path).read().split("\n"):
            os.remove(path)
            print(f"python_install: removed {path} ({who})")
    sys.exit(0)

if not module.endswith(suffix):
    sys.exit(f"python_install: {who} loads extension modules *{suffix}, but the module is {os.path.basename(module)}")
lines = [folder]
# NumPy of the interpreter's own, not one reached through Debian's folder (an earlier eisp.pth).
sys.path = [p for p in sys.path if os.path.realpath(p) != debian]
if importlib.util.find_spec("numpy") is None:
    # Debian's NumPy (python3-numpy) fits an interpreter of the same ABI.
    if glob.glob(os.path.join(debian, "numpy", "core", "_multiarray_umath" + suffix)):
        lines.append(debian)
    else:
        print(f"python_install: warning: {who} has no NumPy; eisp.Mission.rewards() needs it", file=sys.stderr)


def writable(d):
    probe = d
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    return os.access(probe, os.W_OK)


target = next((d for d in candidates if writable(d)), None)
if target is None:
    sys.exit(f"python_install: no writable site-packages for {who}: {candidates}")
os.makedirs(target, exist_ok=True)
path = os.path.join(target, pth_name)
tmp = path + ".tmp"
with open(tmp, "w") as out:
    out.write("\n".join(lines) + "\n")
os.replace(tmp, path)
print(f"python_install: {path} -> {', '.join(lines)} ({who})")
PY
}

seen=()
for py in "$(command -v python3 || true)" /usr/bin/python3; do
  [ -n "$py" ] && [ -x "$py" ] || continue
  real="$(readlink -f "$py")"
  [[ " ${seen[*]} " == *" $real "* ]] && continue
  seen+=("$real")
  configure "$py"
done
if ((${#seen[@]} == 0)); then
  echo "python_install: no python3 found" >&2
  exit 1
fi
