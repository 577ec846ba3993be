"""Every kind of bad input raises umbra.InputError (a ValueError) with the CLI's message and key path."""

from __future__ import annotations

import json

import numpy as np
import pytest

import umbra
from conftest import fixed_sun_dict, run_cli


def check_like_cli(exe, path) -> umbra.InputError:
    """Loads `path` with Python and with `umbra scenario --check`: the same error text."""
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_file(path)
    proc = run_cli(exe, "scenario", "--check", path, check=False)
    assert proc.returncode == 2
    assert str(info.value) == proc.stderr.strip()
    return info.value


def write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(path)


def test_input_error_is_a_value_error():
    assert issubclass(umbra.InputError, ValueError)
    assert issubclass(umbra.OutputError, OSError)
    assert issubclass(umbra.InternalError, RuntimeError)
    e = umbra.InputError("raised from Python")
    assert (e.file, e.key_path, e.message) == ("", "", "")


def test_bad_json_syntax(umbra_exe, tmp_path):
    e = check_like_cli(umbra_exe, write(tmp_path, "bad.json", '{"name": 1,,}'))
    assert e.key_path == "line 1, column 12"
    assert e.file.endswith("bad.json") and "syntax error" in e.message
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json('{"name": 1,,}')
    assert info.value.file == "<json>" and info.value.key_path == "line 1, column 12"
    assert str(info.value).startswith("<json>: line 1, column 12: invalid JSON")


def test_bad_key(umbra_exe, tmp_path):
    d = fixed_sun_dict()
    d["panels"][0]["cels"] = d["panels"][0].pop("cells")
    e = check_like_cli(umbra_exe, write(tmp_path, "key.json", d))
    assert e.key_path == "panels[0].cels" and "did you mean 'cells'" in e.message
    with pytest.raises(ValueError) as info:  # the same from a dict
        umbra.Scenario.from_json(d)
    assert info.value.key_path == "panels[0].cels" and info.value.file == "<dict>"


def test_bad_value(umbra_exe, tmp_path):
    d = fixed_sun_dict()
    d["panels"][1]["cells"] = [0, 3]
    e = check_like_cli(umbra_exe, write(tmp_path, "value.json", d))
    assert e.key_path == "panels[1].cells[0]" and e.message == "must be a positive integer"


def test_missing_files(umbra_exe, tmp_path):
    e = check_like_cli(umbra_exe, str(tmp_path / "nope.json"))
    assert e.message == "no such scenario file" and e.key_path == ""
    d = fixed_sun_dict()
    d["body"][0] = {"type": "mesh", "file": "missing.glb"}
    e = check_like_cli(umbra_exe, write(tmp_path, "mesh.json", d))
    assert e.key_path == "body[0].file" and "not found" in e.message
    # A dict's relative files resolve against base_dir.
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json(d, base_dir=tmp_path)
    assert info.value.key_path == "body[0].file" and str(tmp_path / "missing.glb") in info.value.message


def test_bad_arguments():
    scn = umbra.Scenario.default()
    cases = [
        (lambda: scn.snapshot(method="rays"), "snapshot()", "method"),
        (lambda: scn.snapshot(at="yesterday"), "snapshot()", "at"),
        (lambda: scn.snapshot(threads=0), "snapshot()", "threads"),
        (lambda: scn.snapshot(step=96), "<default scenario>", "step"),
        (lambda: scn.snapshot(step=1, at=60), "snapshot()", "step"),
        (lambda: scn.snapshot(spacecraft=3), "snapshot()", "spacecraft"),
        (lambda: scn.snapshot(spacecraft="nope"), "<default scenario>", None),
        (lambda: scn.compare(at="2026-02-30T00:00:00Z"), "compare()", "at"),
        (lambda: scn.compare(samples=100), "<default scenario>", None),  # the library's limit
        (lambda: scn.run(method="x", progress=False), "run()", "method"),
        (lambda: scn.steps(threads=-1), "steps()", "threads"),
        (lambda: scn.steps(batch_steps=0), "steps()", "batch_steps"),
    ]
    for call, file, key in cases:
        with pytest.raises(umbra.InputError) as info:
            call()
        assert info.value.file == file, str(info.value)
        if key is not None:
            assert info.value.key_path == key, str(info.value)
            assert str(info.value).startswith(f"{file}: {key}: ")
    with pytest.raises(TypeError):
        scn.snapshot(spacecraft=1.5)
    with pytest.raises(TypeError):
        umbra.Scenario.from_json(42)
    with pytest.raises(TypeError):
        umbra.Scenario(None)


def test_bad_python_values():
    d = fixed_sun_dict()
    d["body"][0] = {"type": "triangles", "vertices_m": np.array([[0, 0, 0], [1, 0, 0], [0, 1, np.nan]]), "faces": [[0, 1, 2]]}
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json(d)
    assert info.value.key_path == "body[0].vertices_m[2][2]" and "finite" in info.value.message
    d["body"][0]["vertices_m"] = np.zeros((3, 3), dtype=complex)
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json(d)
    assert info.value.key_path == "body[0].vertices_m" and "complex" in info.value.message
    d["body"][0]["vertices_m"] = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    d["body"][0]["faces"] = np.array([[0, 1, 3]])
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json(d)
    assert info.value.key_path == "body[0].faces[0][2]" and "out of range" in info.value.message
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json({**fixed_sun_dict(), 1: "x"})
    assert "keys must be strings" in info.value.message
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json({**fixed_sun_dict(), "name": object()})
    assert info.value.key_path == "name"
    with pytest.raises(umbra.InputError) as info:
        umbra.Scenario.from_json({**fixed_sun_dict(), "name": 2**70})
    assert info.value.key_path == "name" and "64 bits" in info.value.message


def test_unwritable_output(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(umbra.OutputError):
        umbra.Scenario.default().run(progress=False, out_dir=blocker / "out")
