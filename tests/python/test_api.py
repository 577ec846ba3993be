"""Docstrings on every public class, function and property; the hand-written stub matches."""

from __future__ import annotations

import ast
import inspect
import pydoc
from pathlib import Path

import umbra

STUB = Path(umbra.__file__).with_name("__init__.pyi")
CLASSES = [
    umbra.Scenario,
    umbra.Run,
    umbra.Snapshot,
    umbra.Panel,
    umbra.Comparison,
    umbra.PanelComparison,
    umbra.StepIterator,
    umbra.InputError,
    umbra.OutputError,
    umbra.InternalError,
    umbra.UmbraWarning,
]


def public_members(cls):
    for name, value in vars(cls).items():
        if name.startswith("_") or name == "FILES":
            continue
        yield name, value


def test_everything_public_has_a_docstring():
    assert umbra.__doc__ and "import umbra" in umbra.__doc__
    for name in umbra.__all__:
        assert getattr(umbra, name).__doc__, name
    missing = []
    for cls in CLASSES:
        assert cls.__doc__, cls.__name__
        for name, value in public_members(cls):
            doc = inspect.getdoc(value) if not isinstance(value, property) else value.__doc__
            if isinstance(value, (classmethod, staticmethod)):
                doc = value.__func__.__doc__
            if not doc or not doc.strip():
                missing.append(f"{cls.__name__}.{name}")
    assert not missing, f"no docstring: {missing}"


def test_help_tells_arguments_units_and_frames():
    text = pydoc.render_doc(umbra.Scenario.run, renderer=pydoc.plaintext)
    for word in ("method", "threads", "progress", "callable(fraction)", "[0, 1]", "KeyboardInterrupt", "GIL"):
        assert word in text, word
    text = pydoc.render_doc(umbra.Scenario.snapshot, renderer=pydoc.plaintext)
    for word in ("ISO-8601 UTC", "seconds", "(N, M)", "threads"):
        assert word in text, word
    text = pydoc.render_doc(umbra.Snapshot, renderer=pydoc.plaintext)
    for word in ("body frame", "GCRF", "[m]"):
        assert word in text, word
    text = pydoc.render_doc(umbra.Panel, renderer=pydoc.plaintext)
    for word in ("[m^2]", "[deg]", "cells[j, i]", "j*M + i", "no copy"):
        assert word in text, word


def test_stub_matches_the_module():
    tree = ast.parse(STUB.read_text())
    stub_classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    stub_functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in umbra.__all__:
        assert name in stub_classes or name in stub_functions, f"{name} not in the stub"
    for cls in CLASSES:
        node = stub_classes[cls.__name__]
        in_stub = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign)) and not isinstance(n, ast.AnnAssign)}
        in_stub |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        runtime = {name for name, _ in public_members(cls)}
        if cls is umbra.Run:
            runtime |= {"scenario", "directory", "method", "steps", "solve_seconds", "worst", "FILES"}
        if issubclass(cls, BaseException):
            runtime |= {"file", "key_path", "message"} if cls is umbra.InputError else set()
            runtime -= {"args", "with_traceback", "add_note"}
        missing = runtime - in_stub - {"errno", "strerror", "filename", "filename2", "characters_written"}
        assert not missing, f"{cls.__name__}: not in the stub: {sorted(missing)}"
        extra = {n for n in in_stub if not n.startswith("_")} - runtime
        assert not extra, f"{cls.__name__}: in the stub only: {sorted(extra)}"


def test_the_package_ships_its_stub():
    assert STUB.exists() and STUB.with_name("py.typed").exists()
