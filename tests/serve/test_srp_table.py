"""The srp-table process (issue 29): a job whose files equal `umbra srp-table`'s, refused inputs
as 400 problems before any job exists.

Run by ctest (`serve`) with UMBRA_BIN set to the build's umbra.
"""

import json

import pytest

from serve_support import Server, default_scenario, umbra


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2")
    yield s
    assert s.stop() == 0


def post(server, inputs, headers=None):
    return server.request("POST", "/processes/srp-table/execution", {"inputs": inputs}, headers or {})


def optical_default():
    """The default scenario with optical properties on every surface and an srp block."""
    scenario = default_scenario()
    for part in scenario["body"]:
        part["optical"] = {"specular": 0.1, "diffuse": 0.2}
    for panel in scenario["panels"]:
        panel["optical"] = {"specular": 0.05, "diffuse": 0.1}
        panel["optical_back"] = {"specular": 0.1, "diffuse": 0.4}
    scenario["srp"] = {"center_of_mass_m": [0.02, 0, 0], "bounces": 2}
    return scenario


def test_srp_table_job_equals_the_cli(server, tmp_path):
    scenario = optical_default()
    status, _, body = post(server, {"scenario": scenario, "step_deg": 30, "format": "spad", "method": "projection"},
                           {"Prefer": "respond-async"})
    assert status == 201, body[:2000]
    job = json.loads(body)["jobID"]
    done = server.wait_job(job)
    assert done["status"] == "successful" and done["progress"] == 100, done
    # Its outputs (table, spad) as a results document of links, and the files by their names.
    status, hdrs, body = server.request("POST", "/processes/srp-table/execution", {
        "inputs": {"scenario": scenario, "step_deg": 30, "format": "spad", "method": "projection"},
        "response": "document"}, {"Prefer": "respond-async"})
    assert status == 201, body[:2000]
    second = json.loads(body)["jobID"]
    assert server.wait_job(second)["status"] == "successful"
    document = server.json("GET", "/jobs/%s/results" % second)
    assert set(document) == {"table", "spad"}, document
    assert server.request("GET", document["table"]["href"])[2] == \
        server.request("GET", "/jobs/%s/results/srp_table.csv" % job)[2]
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(scenario))
    out = tmp_path / "cli"
    umbra("srp-table", str(path), "--step-deg", "30", "--format", "spad", "--method", "projection", "--out", str(out),
          "--quiet")
    for name in ("srp_table.csv", "srp_table.spad"):
        status, hdrs, data = server.request("GET", "/jobs/%s/results/%s" % (job, name))
        assert status == 200
        assert data == (out / name).read_bytes(), name
    assert server.request("GET", "/jobs/%s/results/table" % job)[1]["content-type"] == "text/csv"


def test_srp_table_is_a_job_and_refuses_bad_inputs_before_one(server):
    # Without an srp block: a 400 naming it, and no job.
    status, _, body = post(server, {"scenario": default_scenario(), "step_deg": 10})
    assert status == 400, body
    assert b"srp" in body
    scenario = optical_default()
    for inputs, words in (({"step_deg": 7}, b"step_deg"), ({"step_deg": 22.5, "format": "spad"}, b"whole-degree"),
                          ({"format": "xml"}, b"csv or spad"), ({"step_deg": "5"}, b"number"),
                          ({"at": "600"}, b"unknown input")):
        status, _, body = post(server, dict(inputs, scenario=scenario))
        assert status == 400, (inputs, body)
        assert words in body, (inputs, body)
    # Without Prefer: respond-async it is a job all the same.
    status, _, body = post(server, {"scenario": scenario, "step_deg": 45})
    assert status == 201, body
    s = server.wait_job(json.loads(body)["jobID"])
    assert s["status"] == "successful"
    description = server.json("GET", "/processes/srp-table")
    assert description["jobControlOptions"] == ["async-execute", "dismiss"]
    assert set(description["outputs"]) == {"table", "spad"}
    assert set(description["inputs"]) == {"scenario", "spacecraft", "method", "step_deg", "format"}
