"""setuptools commands that build the `umbra` extension with CMake (see pyproject.toml).

build_py copies the package's Python files as usual, then configures the repository with CMake
(Release; no tests, benchmarks or CLI), builds the target umbra_python for the interpreter running
the build, and copies the extension `_umbra*.so` into the package. bdist_wheel marks the wheel as
platform-specific. Nothing is downloaded: every dependency is a Debian package.

Environment:
  UMBRA_CMAKE_BUILD_DIR  CMake build folder (default: build/pip-cmake in the source tree). If it is
                         already configured it is only built, not reconfigured, so an existing
                         build tree (e.g. the one tools/setup.sh made) can be reused.
  UMBRA_JOBS             parallel build jobs (default: all cores).
"""

from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools.command.build_py import build_py as _build_py
from setuptools.command.egg_info import egg_info as _egg_info

try:
    from wheel.bdist_wheel import bdist_wheel as _bdist_wheel
except ImportError:  # pragma: no cover - without python3-wheel pip builds no wheel anyway
    _bdist_wheel = None

ROOT = Path(__file__).resolve().parents[2]


def _project_version() -> str:
    """The version in `project(umbra VERSION x.y.z ...)` of CMakeLists.txt, the one place it is written."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"^project\(umbra\s+VERSION\s+([0-9.]+)", text, re.MULTILINE)
    if m is None:
        raise RuntimeError("CMakeLists.txt has no `project(umbra VERSION ...)` line")
    return m.group(1)


VERSION = _project_version()  # pyproject.toml's [tool.setuptools.dynamic] version


def _run(cmd):
    print("+ " + " ".join(str(c) for c in cmd), flush=True)
    subprocess.check_call([str(c) for c in cmd])


def build_extension() -> Path:
    """Configures (if needed) and builds umbra_python; returns the extension's path."""
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("cmake not found: install cmake (tools/setup.sh does)")
    given = os.environ.get("UMBRA_CMAKE_BUILD_DIR")
    build_dir = Path(given).resolve() if given else ROOT / "build" / "pip-cmake"
    if not (given and (build_dir / "CMakeCache.txt").exists()):
        _run([
            cmake, "-S", ROOT, "-B", build_dir,
            "-DCMAKE_BUILD_TYPE=Release",
            "-DUMBRA_BUILD_TESTS=OFF",
            "-DUMBRA_BUILD_BENCH=OFF",
            "-DUMBRA_BUILD_PYTHON=ON",
            f"-DUMBRA_PYTHON={sys.executable}",
        ])
    jobs = os.environ.get("UMBRA_JOBS") or str(os.cpu_count() or 1)
    _run([cmake, "--build", build_dir, "--target", "umbra_python", "-j", jobs])
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    built = build_dir / "python" / "umbra" / f"_umbra{suffix}"
    if not built.exists():
        found = glob.glob(str(build_dir / "python" / "umbra" / "_umbra*.so"))
        raise RuntimeError(
            f"{built.name} was not built (found: {', '.join(found) or 'nothing'}); the CMake build in "
            f"{build_dir} is for another interpreter than {sys.executable}"
        )
    return built


class BuildPy(_build_py):
    """build_py, plus the CMake-built extension."""

    def run(self):
        super().run()
        ext = build_extension()
        target = Path(self.build_lib) / "umbra"
        target.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ext, target / ext.name)

    def get_outputs(self, include_bytecode=1):
        outputs = super().get_outputs(include_bytecode)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        outputs.append(str(Path(self.build_lib) / "umbra" / f"_umbra{suffix}"))
        return outputs


class EggInfo(_egg_info):
    """egg_info writing its umbra.egg-info under build/ instead of the repository's root."""

    def finalize_options(self):
        if self.egg_base is None:
            base = ROOT / "build" / "setuptools"
            base.mkdir(parents=True, exist_ok=True)
            self.egg_base = os.path.relpath(base, os.getcwd())
        super().finalize_options()


if _bdist_wheel is not None:

    class BdistWheel(_bdist_wheel):
        """bdist_wheel for a wheel that holds a compiled extension (tagged cp311-cp311-linux_*)."""

        def finalize_options(self):
            super().finalize_options()
            self.root_is_pure = False

else:  # pragma: no cover
    BdistWheel = None
