"""`import eisp` works from any folder (SPEC §8) for the `python3` on PATH and for Debian's
/usr/bin/python3, once scripts/python_install.sh has run (scripts/mars.sh and scripts/test.sh run
it after the build): both load this build's module, with NumPy, and run Mars."""

import os
import shutil
import subprocess

import pytest

INTERPRETERS = sorted({p for p in (shutil.which("python3"), "/usr/bin/python3") if p and os.access(p, os.X_OK)})

PROGRAM = """
import eisp, numpy
sc = eisp.load_scenario({mars!r})
print(eisp.__file__)
print(eisp.run(sc)["result"]["service_reward"], eisp.Mission(sc).rewards().shape)
"""


@pytest.mark.parametrize("python", INTERPRETERS)
def test_import_from_an_empty_folder(python, tmp_path):
    folder = os.environ["EISP_PYTHON_DIR"]
    mars = os.path.join(os.environ["EISP_SCENARIOS"], "mars.json")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONNOUSERSITE")}
    done = subprocess.run([python, "-c", PROGRAM.format(mars=mars)], cwd=tmp_path, env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, f"{python}: {done.stderr}\n(run scripts/python_install.sh after building)"
    where, result = done.stdout.splitlines()
    assert where == os.path.join(folder, "eisp", "__init__.py"), f"{python} imports another build's eisp: {where}"
    assert result == "8.0 (8, 8)"
