"""setuptools driving CMake for `pip install --no-build-isolation .`
(pyproject.toml holds the metadata).

The extension concur._concur is built by CMake (only the library and the
module: no program, test, example or benchmark) for the interpreter running
pip (-DPython3_EXECUTABLE), in a build directory of its own under build/,
and copied into the wheel.  Environment:

    CONCUR_CMAKE_ARGS       extra CMake arguments (space-separated)
    CONCUR_CMAKE_BUILD_DIR  an existing, configured concur build directory
                            to build the module in instead (not
                            reconfigured; it must have been configured for
                            this interpreter's ABI)
    CMAKE_BUILD_PARALLEL_LEVEL  as for CMake (default 2)
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(concur VERSION ([0-9.]+)", text).group(1)


class cmake_build_ext(build_ext):
    def build_extension(self, ext):
        reuse = os.environ.get("CONCUR_CMAKE_BUILD_DIR")
        if reuse:
            build = Path(reuse).resolve()
        else:
            tag = sys.implementation.cache_tag
            build = ROOT / "build" / f"pip-{tag}"
            args = [
                "cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                f"-DPython3_EXECUTABLE={sys.executable}", "-DCONCUR_BUILD_PYTHON=ON",
                "-DCONCUR_BUILD_TOOLS=OFF", "-DCONCUR_BUILD_TESTS=OFF", "-DCONCUR_BUILD_EXAMPLES=OFF",
                "-DCONCUR_BUILD_BENCHMARKS=OFF", "-DCONCUR_PACKAGE_TEST=OFF",
            ] + os.environ.get("CONCUR_CMAKE_ARGS", "").split()
            subprocess.run(args, check=True)
        env = dict(os.environ)
        env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", str(build), "--target", "_concur"], check=True, env=env)
        built = sorted((build / "python" / "concur").glob("_concur*" + (".pyd" if os.name == "nt" else ".so")))
        if not built:
            raise RuntimeError(f"CMake built no _concur module under {build}/python/concur")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[-1], target)


setup(
    version=version(),
    ext_modules=[Extension("concur._concur", sources=[])],
    cmdclass={"build_ext": cmake_build_ext},
    options={"build": {"build_base": "build/setuptools"}},  # beside CMake's build/, not in it
)
