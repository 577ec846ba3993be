"""What OGC API - Processes 1.0 clients rely on (issue 26, items 7-12): "response" raw and document,
outputs as declared and selected, transmissionMode reference, GET /jobs's filters and paging, HEAD
and OPTIONS, the bearer scheme in any case, percent-decoded paths, qualified and by-reference
inputs. One server on 127.0.0.1:0 for the module.

Run by ctest (`serve`); by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve/test_ogc.py
"""

import base64
import json
import os
import time

import pytest

from serve_support import ROOT, Server, default_scenario, example, umbra, wait_until

PREFER_ASYNC = {"Prefer": "respond-async"}


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2", curves=True)
    yield s
    assert s.stop() == 0


def execute(server, process, request, headers=None, expect=200):
    status, hdrs, body = server.request("POST", "/processes/%s/execution" % process, request, headers or {})
    assert status == expect, (status, body[:1000])
    return hdrs, body


def problem(server, method, path, body=None, headers=None):
    status, hdrs, data = server.request(method, path, body, headers)
    assert hdrs.get("content-type") == "application/problem+json", (status, data[:300])
    return status, json.loads(data)


def declared_outputs(server, process):
    return set(server.json("GET", "/processes/" + process)["outputs"])


def base(server):
    return "http://127.0.0.1:%d" % server.port


# --- 7. response: raw and document --------------------------------------------------------------

def test_raw_is_the_default_and_is_the_clis_bytes(server):
    _, body = execute(server, "snapshot", {"inputs": {"at": "600"}})
    assert body == umbra("snapshot", "--at", "600")
    _, body = execute(server, "snapshot", {"inputs": {"at": "600"}, "response": "raw"})
    assert body == umbra("snapshot", "--at", "600")


def test_a_document_is_keyed_by_the_declared_outputs(server, tmp_path):
    hdrs, body = execute(server, "snapshot", {"inputs": {"at": "600"}, "response": "document"})
    doc = json.loads(body)
    assert hdrs["content-type"] == "application/json" and set(doc) == declared_outputs(server, "snapshot")
    assert doc["result"] == {"value": json.loads(umbra("snapshot", "--at", "600")), "mediaType": "application/json"}
    # A PNG by value: base64, as the 1.0 binary value says.
    hdrs, body = execute(server, "render", {"inputs": {"at": "600", "size": "80x60", "samples": 1},
                                            "response": "document"})
    doc = json.loads(body)
    assert set(doc) == declared_outputs(server, "render") == {"image"}
    assert doc["image"]["mediaType"] == "image/png" and doc["image"]["encoding"] == "base64"
    out = tmp_path / "view.png"
    umbra("render", "--at", "600", "--size", "80x60", "--samples", "1", "--out", str(out))
    assert base64.b64decode(doc["image"]["value"]) == out.read_bytes()


def test_outputs_are_selected_and_unknown_ones_refused(server):
    _, body = execute(server, "compare", {"inputs": {"at": "60", "samples": 1}, "response": "document",
                                          "outputs": {"result": {"transmissionMode": "value"}}})
    assert set(json.loads(body)) == {"result"}
    status, p = problem(server, "POST", "/processes/snapshot/execution",
                        {"inputs": {}, "outputs": {"result.json": {}}})
    assert status == 400 and p["detail"].startswith("request: outputs.result.json: unknown output"), p["detail"]
    status, p = problem(server, "POST", "/processes/snapshot/execution",
                        {"inputs": {}, "outputs": {"result": {"transmissionMode": "carrier-pigeon"}}})
    assert status == 400 and "transmissionMode" in p["detail"]
    status, p = problem(server, "POST", "/processes/render/execution",
                        {"inputs": {}, "outputs": {"image": {"format": {"mediaType": "image/jpeg"}}}})
    assert status == 400 and "image/png" in p["detail"]
    status, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {}, "response": "json"})
    assert status == 400 and p["detail"].startswith("request: response: ")


# --- 9. transmissionMode reference ----------------------------------------------------------------

def test_by_reference_a_sync_answer_links_to_the_output(server):
    request = {"inputs": {"at": "600"}, "outputs": {"result": {"transmissionMode": "reference"}}}
    hdrs, body = execute(server, "snapshot", dict(request, response="document"))
    link = json.loads(body)["result"]
    assert link["href"].startswith(base(server) + "/jobs/") and link["href"].endswith("/results/result")
    assert link["type"] == "application/json"
    assert server.request("GET", link["href"])[2] == umbra("snapshot", "--at", "600")
    # Raw by reference: no body, the output in a Link header.
    hdrs, body = execute(server, "snapshot", request, expect=204)
    assert body == b"" and hdrs["link"].startswith("<" + base(server) + "/jobs/")
    href = hdrs["link"][1:hdrs["link"].index(">")]
    assert server.request("GET", href)[2] == umbra("snapshot", "--at", "600")


# --- 8. a run's outputs as declared ---------------------------------------------------------------

def test_a_run_returns_exactly_its_declared_outputs_by_reference(server):
    scenario = default_scenario()
    scenario["duration_s"] = 1200
    # strings.csv needs strings of cells to write (a run without any refuses --strings).
    scenario["panels"][0]["electrical"] = {"strings": {"layout": "rows", "cells_per_string": 8}}
    _, body = execute(server, "run", {"inputs": {"scenario": scenario, "strings": True, "method": "projection"},
                                      "response": "document"}, PREFER_ASYNC, expect=201)
    job = json.loads(body)["jobID"]
    assert server.wait_job(job)["status"] == "successful"
    doc = server.json("GET", "/jobs/%s/results" % job)
    # strings asked for; no srp block, no report: exactly these, each a link.
    assert set(doc) == {"timeseries", "faces", "summary", "strings", "files"}
    assert set(doc) <= declared_outputs(server, "run")
    for oid, link in doc.items():
        status, hdrs, data = server.request("GET", link["href"])
        assert status == 200 and hdrs["content-type"].startswith(link["type"]), (oid, hdrs)
    files = {f["title"] for f in server.json("GET", doc["files"]["href"])}
    assert {"timeseries.csv", "faces.csv", "summary.json", "strings.csv", "masks/step.json",
            "curves/lit_area.png"} <= files
    status, p = problem(server, "POST", "/processes/run/execution",
                        {"inputs": {}, "outputs": {"timeseries": {"transmissionMode": "value"}}}, PREFER_ASYNC)
    assert status == 400 and "by reference only" in p["detail"]
    status, p = problem(server, "POST", "/processes/run/execution", {"inputs": {}, "outputs": {"report": {}}},
                        PREFER_ASYNC)
    assert status == 400 and "inputs.report is true" in p["detail"], p["detail"]


# --- 10. GET /jobs ------------------------------------------------------------------------------

def jobs(server, query=""):
    return server.json("GET", "/jobs" + query)


def test_the_job_list_filters_and_pages(server):
    t0 = time.time()
    made = []
    for at in ("60", "120", "180"):
        _, body = execute(server, "snapshot", {"inputs": {"at": at}}, PREFER_ASYNC, expect=201)
        made.append(json.loads(body)["jobID"])
    _, body = execute(server, "compare", {"inputs": {"samples": 1}}, PREFER_ASYNC, expect=201)
    made.append(json.loads(body)["jobID"])
    _, body = execute(server, "snapshot", {"inputs": {"spacecraft": "nobody"}}, PREFER_ASYNC, expect=400)
    for job in made:
        server.wait_job(job)
    everything = jobs(server, "?limit=1000")["jobs"]
    assert len(jobs(server)["jobs"]) == min(10, len(everything))  # the default limit
    # Paging: the next links walk every job once, in order.
    seen, url = [], "/jobs?limit=2"
    while url:
        page = server.json("GET", url)
        assert len(page["jobs"]) <= 2
        seen += [j["jobID"] for j in page["jobs"]]
        nxt = [link["href"] for link in page["links"] if link["rel"] == "next"]
        url = nxt[0][len(base(server)):] if nxt else None
    assert seen == [j["jobID"] for j in everything]
    assert [j["jobID"] for j in jobs(server, "?processID=compare&limit=1000")["jobs"]] == \
        [j["jobID"] for j in everything if j["processID"] == "compare"]
    assert all(j["status"] == "successful" for j in jobs(server, "?status=successful&limit=1000")["jobs"])
    assert jobs(server, "?type=process&limit=1000")["jobs"] == everything
    assert jobs(server, "?type=workflow")["jobs"] == []
    start = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t0 - 1))
    recent = {j["jobID"] for j in jobs(server, "?limit=1000&datetime=%s/.." % start)["jobs"]}
    assert set(made) <= recent
    assert jobs(server, "?datetime=../2000-01-01T00:00:00Z")["jobs"] == []
    assert set(made) <= {j["jobID"] for j in jobs(server, "?limit=1000&maxDuration=3600")["jobs"]}
    assert jobs(server, "?minDuration=3600")["jobs"] == []
    for bad in ("limit=0", "limit=ten", "status=done", "datetime=yesterday", "minDuration=-1", "offset=-3"):
        status, p = problem(server, "GET", "/jobs?" + bad)
        assert status == 400 and p["detail"].startswith("request: query parameter " + bad.split("=")[0]), p
    assert len(jobs(server, "?limit=5000")["jobs"]) == min(1000, len(everything))


# --- 12. small HTTP points ------------------------------------------------------------------------

def test_head_gives_the_gets_headers_without_a_body(server):
    job = json.loads(execute(server, "snapshot", {"inputs": {}}, PREFER_ASYNC, expect=201)[1])["jobID"]
    server.wait_job(job)
    for path in ("/", "/conformance", "/api", "/processes", "/processes/run", "/jobs", "/jobs/" + job,
                 "/jobs/%s/results" % job, "/jobs/%s/results/result" % job, "/jobs/" + "0" * 32):
        get_status, get_hdrs, get_body = server.request("GET", path)
        status, hdrs, body = server.request("HEAD", path)
        assert status == get_status and body == b"", path
        assert hdrs["content-type"] == get_hdrs["content-type"], path
        if path not in ("/jobs", "/jobs/" + job):  # these carry the time of the request
            assert int(hdrs["content-length"]) == len(get_body), path


def test_options_lists_the_methods(server):
    for path, allow in (("/", "GET, HEAD, OPTIONS"), ("/jobs/" + "0" * 32, "GET, HEAD, DELETE, OPTIONS"),
                        ("/processes/snapshot/execution", "POST, OPTIONS"),
                        ("/files/" + "0" * 32, "GET, HEAD, DELETE, OPTIONS")):
        status, hdrs, body = server.request("OPTIONS", path)
        assert status == 204 and hdrs["allow"] == allow and body == b"", (path, hdrs)
    status, hdrs, _ = server.request("PUT", "/jobs")
    assert status == 405 and hdrs["allow"] == "GET, HEAD, OPTIONS"


def test_bearer_is_case_insensitive(tmp_path):
    token = tmp_path / "token"
    token.write_text("s3cret-token-0123456789\n")
    s = Server(tmp_path / "d", "--token-file", str(token))
    try:
        for auth in ("Bearer s3cret-token-0123456789", "bearer s3cret-token-0123456789",
                     "BEARER   s3cret-token-0123456789"):
            assert s.request("GET", "/", headers={"Authorization": auth})[0] == 200, auth
        for auth in ("Basic s3cret-token-0123456789", "Bearer", "Bearers3cret-token-0123456789", "bearer wrong"):
            assert s.request("GET", "/", headers={"Authorization": auth})[0] == 401, auth
        # The document says so: a security scheme, and 401 on every operation.
        api = json.loads(s.request("GET", "/api", headers={"Authorization": "bearer s3cret-token-0123456789"})[2])
        assert api["components"]["securitySchemes"]["bearer"] == {"type": "http", "scheme": "bearer"}
        assert all("401" in op["responses"] for item in api["paths"].values() for op in item.values())
    finally:
        assert s.stop() == 0


def test_paths_are_percent_decoded_once_and_cannot_escape(server):
    assert server.json("GET", "/processes/snap%73hot")["id"] == "snapshot"
    job = json.loads(execute(server, "snapshot", {"inputs": {}}, PREFER_ASYNC, expect=201)[1])["jobID"]
    server.wait_job(job)
    assert server.request("GET", "/jobs/%s/results/result%%2Ejson" % job)[0] == 200  # result.json, the file
    for path in ("/jobs/%2e%2e/%2e%2e/etc/passwd", "/jobs/%s/results/%%2e%%2e/request.json" % job,
                 "/jobs/%s/results/..%%2Frequest.json" % job, "/jobs/%s/results/%%252e%%252e/request.json" % job,
                 "/files/%2e%2e%2fjobs"):
        status, _, body = server.request("GET", path)
        assert status == 404, (path, status, body[:200])


# --- 12. qualified and by-reference inputs ---------------------------------------------------------

def test_qualified_inputs_equal_plain_ones(server):
    scenario = default_scenario()
    plain = execute(server, "snapshot", {"inputs": {"scenario": scenario, "at": "600"}})[1]
    qualified = execute(server, "snapshot", {"inputs": {
        "scenario": {"value": scenario, "mediaType": "application/json"},
        "at": {"value": "600"}}})[1]
    as_text = execute(server, "snapshot", {"inputs": {
        "scenario": {"value": json.dumps(scenario), "mediaType": "application/json"}, "at": "600"}})[1]
    assert plain == qualified == as_text == umbra("snapshot", "--at", "600")
    status, p = problem(server, "POST", "/processes/snapshot/execution",
                        {"inputs": {"scenario": {"value": scenario, "mediaType": "text/plain"}}})
    assert status == 400 and "inputs.scenario.mediaType" in p["detail"]


def test_a_scenario_and_its_files_by_reference_to_uploads(server):
    scenario = default_scenario()
    up = server.json("POST", "/files?name=scenario.json", json.dumps(scenario).encode(), expect=201)
    assert up["href"] == base(server) + "/files/" + up["id"]
    expected = umbra("snapshot", "--at", "600")
    for href in ("/files/" + up["id"], up["href"]):
        assert execute(server, "snapshot", {"inputs": {"scenario": {"href": href}, "at": "600"}})[1] == expected
    for href in ("http://example.com/files/" + up["id"], "/etc/passwd", "file:///etc/passwd", "/files/" + "0" * 32):
        status, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {"scenario": {"href": href}}})
        assert status == 400 and p["detail"].startswith("request: inputs.scenario.href: "), (href, p["detail"])
    # A file of the scenario by its URL, as by upload:ID.
    s = example("gltf_spacecraft.json")
    with open(os.path.join(ROOT, "examples", "data", "gltf_spacecraft.gltf"), "rb") as f:
        mesh = server.json("POST", "/files?name=craft.gltf", f.read(), expect=201)
    with open(os.path.join(ROOT, "examples", "data", "leo_sso.oem"), "rb") as f:
        oem = server.json("POST", "/files?name=orbit.oem", f.read(), expect=201)
    s["body"][0]["file"] = "/files/" + mesh["id"]
    s["orbit"] = {"type": "oem", "file": oem["href"]}
    got = json.loads(execute(server, "snapshot", {"inputs": {"scenario": s, "at": "300"}})[1])
    assert got == json.loads(umbra("snapshot", os.path.join(ROOT, "examples", "gltf_spacecraft.json"), "--at", "300"))
