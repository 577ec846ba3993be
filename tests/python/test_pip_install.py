"""`pip install .` into a fresh venv, offline (--no-build-isolation, --no-index), then import it.

Slow from scratch (a Release build of the libraries). UMBRA_PIP_CMAKE_BUILD_DIR, when set (ctest
sets it to its own build folder), is handed to the build as UMBRA_CMAKE_BUILD_DIR so that an
already-built tree is reused; unset, the build reuses build/ when it is configured with the module
for this interpreter, else configures its own (build/pip-cmake).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT

pytestmark = pytest.mark.pip


def test_pip_install_into_a_fresh_venv(tmp_path):
    try:
        import ensurepip  # noqa: F401
        import venv  # noqa: F401
    except ImportError:
        pytest.skip("python3-venv is not installed")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "UMBRA_CMAKE_BUILD_DIR")}
    if os.environ.get("UMBRA_PIP_CMAKE_BUILD_DIR"):
        env["UMBRA_CMAKE_BUILD_DIR"] = os.environ["UMBRA_PIP_CMAKE_BUILD_DIR"]
    venv_dir = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv_dir], check=True, env=env, timeout=300)
    pip = subprocess.run(
        [venv_dir / "bin" / "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir", ROOT],
        env=env, capture_output=True, text=True, timeout=3000,
    )
    assert pip.returncode == 0, pip.stdout[-4000:] + pip.stderr[-4000:]
    # The one version, project(umbra VERSION ...) in CMakeLists.txt: the package's and the module's.
    version = re.search(r"^project\(umbra\s+VERSION\s+([0-9.]+)", (ROOT / "CMakeLists.txt").read_text(), re.MULTILINE)[1]
    assert f"Successfully installed umbra-{version}" in pip.stdout
    code = (
        "import umbra, numpy as np\n"
        "snap = umbra.Scenario.default().snapshot(at=60)\n"
        "assert isinstance(snap.panels[0].cells, np.ndarray)\n"
        "print(umbra.__file__)\n"
        "print(umbra.__version__)\n"
        "print(snap.panels[0].lit_fraction)\n"
    )
    out = subprocess.run([venv_dir / "bin" / "python", "-c", code], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    installed, module_version, lit = out.stdout.split()
    assert installed.startswith(str(venv_dir)), installed
    assert module_version == version
    assert 0 < float(lit) < 1
    assert (venv_dir / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages" / "umbra" / "__init__.pyi").exists()


def test_pip_install_without_wheel_or_numpy_says_what_is_missing(tmp_path):
    # Issue 28 item 9: a venv that does not see Debian's packages has no wheel and no numpy; pip
    # stopped with setuptools' "TypeError: 'NoneType' object is not callable". It now names what is
    # missing and the interpreter to use, before anything is compiled.
    try:
        import ensurepip  # noqa: F401
        import venv  # noqa: F401
    except ImportError:
        pytest.skip("python3-venv is not installed")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "UMBRA_CMAKE_BUILD_DIR")}
    venv_dir = tmp_path / "bare"
    subprocess.run([sys.executable, "-m", "venv", venv_dir], check=True, env=env, timeout=300)
    if subprocess.run([venv_dir / "bin" / "python", "-c", "import wheel"], env=env).returncode == 0:
        pytest.skip("this venv has the wheel package")
    pip = subprocess.run(
        [venv_dir / "bin" / "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir", ROOT],
        env=env, capture_output=True, text=True, timeout=600,
    )
    text = pip.stdout + pip.stderr
    assert pip.returncode != 0, text[-4000:]
    assert "NoneType" not in text, text[-4000:]
    assert "it has no wheel and no numpy" in text and str(venv_dir / "bin" / "python") in text, text[-4000:]
    assert "/usr/bin/python3 -m venv --system-site-packages" in text, text[-4000:]
