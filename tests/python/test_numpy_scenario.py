"""Scenarios built in Python: dicts, and body parts from numpy arrays (no .tolist() round trip)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import umbra
from conftest import default_dict, fixed_sun_dict


def box_triangles(size, dtype_v=np.float64, dtype_f=np.int64):
    """A closed box centred at the origin, outward-wound, as (8, 3) vertices and (12, 3) faces."""
    sx, sy, sz = (s / 2 for s in size)
    v = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)], dtype=dtype_v)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    f = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], dtype=dtype_f)
    return v, f


def with_triangle_bus(vertices, faces):
    d = fixed_sun_dict(cells=(80, 40))
    d["body"] = [{"type": "triangles", "name": "bus", "vertices_m": vertices, "faces": faces}]
    return d


def test_numpy_arrays_equal_lists():
    v, f = box_triangles((1.0, 1.0, 1.5))
    from_numpy = umbra.Scenario.from_json(with_triangle_bus(v, f))
    from_lists = umbra.Scenario.from_json(with_triangle_bus(v.tolist(), f.tolist()))
    assert from_numpy.to_dict() == from_lists.to_dict()
    for method in ("raytrace", "projection"):
        a = from_numpy.snapshot(method=method)
        b = from_lists.snapshot(method=method)
        for p, q in zip(a.panels, b.panels):
            assert p.lit_fraction == q.lit_fraction
            assert np.array_equal(p.cells, q.cells)


def test_triangles_match_the_box_part():
    v, f = box_triangles((1.0, 1.0, 1.5))
    tri = umbra.Scenario.from_json(with_triangle_bus(v, f)).snapshot(method="projection")
    box = umbra.Scenario.from_json(fixed_sun_dict(cells=(80, 40))).snapshot(method="projection")
    assert 0 < box.panels[0].lit_fraction < 1
    for p, q in zip(tri.panels, box.panels):
        assert p.lit_fraction == pytest.approx(q.lit_fraction, abs=1e-12)


@pytest.mark.parametrize("dtype_v,dtype_f", [(np.float32, np.int32), (np.float64, np.uint16), (np.int64, np.int64)])
def test_other_dtypes_and_layouts(dtype_v, dtype_f):
    v, f = box_triangles((2.0, 2.0, 2.0), dtype_v, dtype_f)
    v_f = np.asfortranarray(v)  # any memory layout
    f_t = np.ascontiguousarray(f.T).T  # a transposed view
    scn = umbra.Scenario.from_json(with_triangle_bus(v_f, f_t))
    vertices = scn.to_dict()["body"][0]["vertices_m"]
    assert vertices == [[float(x) for x in row] for row in v.astype(np.float64)]
    assert scn.to_dict()["body"][0]["faces"] == f.astype(np.int64).tolist()


def test_numpy_scalars_and_vectors_anywhere():
    d = default_dict()
    d["duration_s"] = np.int64(600)
    d["step_s"] = np.float32(60.0)
    d["panels"][0]["cells"] = np.array([20, 10], dtype=np.int32)
    d["panels"][0]["origin_m"] = np.array([0.0, 0.55, -0.5])
    d["eclipse"]["model"] = np.str_("conical")
    scn = umbra.Scenario.from_json(d)
    assert scn.step_count == 11 and scn.step_s == 60.0
    assert scn.panels()[0]["cells_u"] == 20
    assert scn.to_dict()["panels"][0]["cells"] == [20, 10]


def test_dict_of_the_default_is_the_default():
    a = umbra.Scenario.from_json(json.loads(umbra.default_scenario_json()))
    b = umbra.Scenario.default()
    assert a.source == "<dict>" and b.source == "<default scenario>"
    x, y = a.snapshot(at=60), b.snapshot(at=60)
    assert [p.lit_fraction for p in x.panels] == [p.lit_fraction for p in y.panels]
    assert np.array_equal(x.panels[0].cells, y.panels[0].cells)
    assert umbra.Scenario.from_json(umbra.default_scenario_json().encode()).name == b.name


def test_scenario_properties():
    scn = umbra.Scenario.default()
    assert scn.name == "default-smallsat" and scn.epoch == "2026-03-20T00:00:00.000Z"
    assert scn.duration_s == 5700 and scn.step_s == 60 and scn.step_count == 96
    assert scn.method == "raytrace" and scn.sun_model == "precise"
    assert scn.spacecraft == ["default-smallsat"] and scn.warnings == []
    assert [p["name"] for p in scn.panels()] == ["wing_py", "wing_my"]
    assert scn.panels("default-smallsat")[0]["area_m2"] == 2.0
    assert scn.text == umbra.default_scenario_json()
    assert "default-smallsat" in repr(scn)


def test_warnings_are_issued():
    v, f = box_triangles((1.0, 1.0, 1.5))
    f = np.vstack([f, [[0, 0, 1]]])  # a degenerate triangle, dropped with a warning
    with pytest.warns(umbra.UmbraWarning):
        scn = umbra.Scenario.from_json(with_triangle_bus(v, f))
    assert scn.warnings
