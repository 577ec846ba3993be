"""setuptools commands that build the `umbra` extension with CMake (see pyproject.toml).

build_py copies the package's Python files as usual, then configures the repository with CMake
(Release; no tests, benchmarks or CLI), builds the target umbra_python for the interpreter running
the build, and copies the extension `_umbra*.so` into the package. bdist_wheel marks the wheel as
platform-specific. Nothing is downloaded: every dependency is a Debian package.

Which build tree (build_tree below):
  UMBRA_CMAKE_BUILD_DIR  when set, that CMake build folder. If it is already configured it is only
                         built, not reconfigured, so an existing tree can be reused.
  otherwise build/       the tree tools/setup.sh makes, when it is configured with the Python module
                         for this very interpreter: only umbra_python is built there (seconds when
                         it is up to date).
  otherwise              build/pip-cmake, configured here: the whole engine is compiled, which takes
                         minutes (about 10 on 2 cores); the build says so before it starts.
  UMBRA_JOBS             parallel build jobs (default: all cores).

The module is built for the interpreter running pip, which needs numpy (and pybind11's headers and
Python's for CMake): Debian's /usr/bin/python3 with python3-numpy, python3-pybind11 and python3-dev,
as docs/python.md says. pip install --no-build-isolation also needs setuptools and wheel in that
interpreter. What is missing is named before anything is compiled (check_interpreter).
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
except ImportError:  # without the wheel package: BdistWheel below says so
    _bdist_wheel = None

ROOT = Path(__file__).resolve().parents[2]

# Debian's interpreter, the one python3-numpy, python3-pandas and python3-pybind11 are for.
DEBIAN_PYTHON = "/usr/bin/python3"


def _venv_hint() -> str:
    return (f"Use Debian's {DEBIAN_PYTHON} (apt install python3-venv python3-wheel python3-numpy python3-pandas "
            f"python3-pybind11 python3-dev, as tools/setup.sh does) and a venv that sees its packages: "
            f"{DEBIAN_PYTHON} -m venv --system-site-packages ~/umbra-venv; "
            f"~/umbra-venv/bin/pip install --no-build-isolation . (docs/python.md)")


def missing_for_build(find_spec=None) -> list[str]:
    """The Python packages the build needs that the running interpreter cannot import."""
    import importlib.util

    find = find_spec or importlib.util.find_spec
    return [name for name in ("wheel", "numpy") if find(name) is None]


def check_interpreter(find_spec=None) -> None:
    """Stops with a message naming what is missing and which interpreter is needed, before any
    compiling (a missing `wheel` otherwise ends in setuptools' "'NoneType' object is not callable",
    a missing numpy in a CMake error minutes later)."""
    missing = missing_for_build(find_spec)
    if missing:
        raise SystemExit(
            f"umbra: cannot build the Python module for {sys.executable} (Python {sys.version.split()[0]}): "
            f"it has no {' and no '.join(missing)}. " + _venv_hint()
        )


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


def _cache_value(cache: Path, key: str):
    """A CMakeCache.txt entry's value (KEY:TYPE=value), or None."""
    try:
        text = cache.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None
    m = re.search(r"^" + re.escape(key) + r":[A-Z]+=(.*)$", text, re.MULTILINE)
    return m.group(1).strip() if m else None


def build_tree(environ=None, root: Path = ROOT, python: str = None) -> tuple[Path, bool, str]:
    """(the build folder, whether it is already configured to be reused as it is, why it was chosen)."""
    environ = os.environ if environ is None else environ
    python = python or sys.executable
    given = environ.get("UMBRA_CMAKE_BUILD_DIR")
    if given:
        d = Path(given).resolve()
        return d, (d / "CMakeCache.txt").exists(), "UMBRA_CMAKE_BUILD_DIR"
    default = root / "build"
    cache = default / "CMakeCache.txt"
    built_for = _cache_value(cache, "UMBRA_PYTHON")
    if (_cache_value(cache, "UMBRA_BUILD_PYTHON") in ("ON", "TRUE", "1") and built_for
            and os.path.realpath(built_for) == os.path.realpath(python)):
        return default, True, f"the build tree {default} (configured with the Python module for {built_for})"
    return root / "build" / "pip-cmake", False, "no build tree for this interpreter"


def build_extension() -> Path:
    """Configures (if needed) and builds umbra_python; returns the extension's path."""
    check_interpreter()
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("cmake not found: install cmake (tools/setup.sh does)")
    build_dir, reuse, why = build_tree()
    if reuse:
        print(f"umbra: reusing {why}: building only the target umbra_python in {build_dir}", flush=True)
    else:
        print(f"umbra: {why}: configuring {build_dir} and compiling the engine (Release); from scratch this "
              f"takes minutes (about 10 on 2 cores). To reuse a tree tools/setup.sh built, set "
              f"UMBRA_CMAKE_BUILD_DIR=build (pip install -v shows this build's progress).", flush=True)
    if not reuse:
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

else:
    from setuptools import Command

    class BdistWheel(Command):
        """Stands in for wheel's bdist_wheel when the wheel package is missing: pip then stops with
        what is missing and which interpreter to use, not setuptools' TypeError."""

        description = "build a wheel (needs the wheel package)"
        user_options = [("dist-dir=", "d", "where the wheel would go")]

        def initialize_options(self):
            self.dist_dir = None

        def finalize_options(self):
            check_interpreter()
            raise SystemExit("umbra: the wheel package is missing for " + sys.executable + ". " + _venv_hint())

        def run(self):  # pragma: no cover - finalize_options has stopped
            pass
