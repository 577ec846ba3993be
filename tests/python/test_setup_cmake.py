"""tools/python/setup_cmake.py, the build step of `pip install .`: which build tree it uses and what
it says is missing (issue 28 item 9), without building anything."""

from __future__ import annotations

import importlib.util
import sys

import pytest

from conftest import ROOT


def load_setup_cmake():
    spec = importlib.util.spec_from_file_location("umbra_setup_cmake", ROOT / "tools" / "python" / "setup_cmake.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def fake_root(tmp_path, cache=None):
    (tmp_path / "build").mkdir()
    if cache is not None:
        (tmp_path / "build" / "CMakeCache.txt").write_text(cache)
    return tmp_path


@pytest.mark.parametrize("cache,reused", [
    ("UMBRA_BUILD_PYTHON:BOOL=ON\nUMBRA_PYTHON:FILEPATH={python}\n", True),
    ("UMBRA_BUILD_PYTHON:BOOL=OFF\nUMBRA_PYTHON:FILEPATH={python}\n", False),  # built without the module
    ("UMBRA_BUILD_PYTHON:BOOL=ON\nUMBRA_PYTHON:FILEPATH=/no/such/python3\n", False),  # for another interpreter
    (None, False),  # no build/ tree at all
])
def test_the_default_build_tree_is_reused_only_when_it_is_for_this_interpreter(tmp_path, cache, reused):
    sc = load_setup_cmake()
    root = fake_root(tmp_path, cache.format(python=sys.executable) if cache else None)
    build, reuse, why = sc.build_tree(environ={}, root=root, python=sys.executable)
    if reused:
        assert (build, reuse) == (root / "build", True) and str(root / "build") in why
    else:
        assert (build, reuse) == (root / "build" / "pip-cmake", False)


def test_the_environment_variable_names_the_tree(tmp_path):
    sc = load_setup_cmake()
    root = fake_root(tmp_path)
    given = tmp_path / "mine"
    build, reuse, why = sc.build_tree(environ={"UMBRA_CMAKE_BUILD_DIR": str(given)}, root=root)
    assert (build, reuse, why) == (given.resolve(), False, "UMBRA_CMAKE_BUILD_DIR")
    given.mkdir()
    (given / "CMakeCache.txt").write_text("")
    assert sc.build_tree(environ={"UMBRA_CMAKE_BUILD_DIR": str(given)}, root=root)[1] is True


def test_a_missing_package_is_named_with_the_interpreter_to_use():
    sc = load_setup_cmake()
    assert sc.missing_for_build(lambda name: None) == ["wheel", "numpy"]
    assert sc.missing_for_build(lambda name: object()) == []
    with pytest.raises(SystemExit) as e:
        sc.check_interpreter(lambda name: None if name == "wheel" else object())
    text = str(e.value)
    assert "it has no wheel." in text and sys.executable in text
    assert "/usr/bin/python3 -m venv --system-site-packages" in text and "docs/python.md" in text
