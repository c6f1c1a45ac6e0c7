"""The install paths (README): `cmake --install` into a temporary prefix and
`pip install --no-build-isolation .` into a temporary venv, each imported
from outside the source tree, with one version everywhere.  Run by ctest
with CONCUR_BUILD_DIR (the configured build) and CONCUR_CLI set; pip reuses
that build's compiled module (CONCUR_CMAKE_BUILD_DIR) rather than
compiling the library again."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = os.environ.get("CONCUR_BUILD_DIR")
needs_build = pytest.mark.skipif(not BUILD, reason="CONCUR_BUILD_DIR not set (run through ctest)")

PROBE = ("import concur, json; print(concur.__file__); print(concur.__version__); "
         "print(json.dumps(concur.judge({'id': 1, 'mu': 0.5, 'contacts': ["
         "{'position': [0, 0, 0], 'normal': [1, 1, 0]}, {'position': [4, 0, 0], 'normal': [-1, 1, 0]}, "
         "{'position': [2, 3, 0], 'normal': [0, -1, 0]}]})['force_closure']))")


def cmake_version():
    return re.search(r"project\(concur VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


def probe(python, cwd, env=None):
    r = subprocess.run([python, "-c", PROBE], cwd=cwd, capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout.split()


@needs_build
def test_cmake_install_into_a_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    r = subprocess.run(["cmake", "--install", BUILD, "--component", "python", "--prefix", str(prefix)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    cache = (Path(BUILD) / "CMakeCache.txt").read_text()
    rel = re.search(r"^CONCUR_PYTHON_INSTALL_DIR:STRING=(.*)$", cache, re.M).group(1)
    site = prefix / rel
    assert (site / "concur" / "__init__.pyi").exists() and (site / "concur" / "py.typed").exists()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    where, version, fc = probe(sys.executable, tmp_path, env)
    assert Path(where).resolve().is_relative_to(prefix.resolve())
    assert version == cmake_version() and fc == "true"


@needs_build
def test_pip_install_into_a_venv(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = dict(os.environ, CONCUR_CMAKE_BUILD_DIR=BUILD)
    env.pop("PYTHONPATH", None)
    r = subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index", str(ROOT)],
                       capture_output=True, text=True, env=env, timeout=900, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "concur-grasp" in r.stdout
    where, version, fc = probe(str(python), tmp_path, {k: v for k, v in env.items()})
    assert Path(where).resolve().is_relative_to(venv.resolve())
    assert version == cmake_version() and fc == "true"
    # One version source: the CLI says the same.
    cli = subprocess.run([os.environ["CONCUR_CLI"], "--version"], capture_output=True, text=True).stdout
    assert version in cli
    r = subprocess.run([str(python), "-m", "pip", "show", "concur-grasp"], capture_output=True, text=True, env=env)
    assert f"Version: {version}" in r.stdout
