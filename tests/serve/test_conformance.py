"""Every answer of `umbra serve` checked against OGC API - Processes 1.0 (issue 26, "Tests"): the JSON
Schemas in ogc_schemas.py, written from the standard, and the server's own /api document, whose
structure is checked against OpenAPI 3.0 (every operation: its responses with schemas for
application/json and application/problem+json, its parameters; every $ref resolves).

Run by ctest (`serve`); by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve/test_conformance.py
"""

import json
import re

import jsonschema
import pytest

from ogc_schemas import CONFORMANCE_CLASSES, SCHEMAS, is_rfc3339
from serve_support import Server, default_scenario

PREFER_ASYNC = {"Prefer": "respond-async"}
METHODS = ("get", "head", "post", "put", "delete", "options", "patch")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2")
    yield s
    assert s.stop() == 0


@pytest.fixture(scope="module")
def api(server):
    status, hdrs, body = server.request("GET", "/api")
    assert status == 200 and hdrs["content-type"] == "application/vnd.oai.openapi+json;version=3.0"
    return json.loads(body)


def template_of(api, path):
    """The /api path template that `path` (no query) is an instance of."""
    path = path.split("?")[0]
    for template in api["paths"]:
        pattern = "^" + re.sub(r"\\\{path\\\}", ".+", re.sub(r"\\\{(?!path)[^}]+\\\}", "[^/]+", re.escape(template))) + "$"
        if re.match(pattern, path):
            return template
    return None


class Exchange:
    def __init__(self, method, path, status, headers, body, kind):
        self.method, self.path, self.status, self.headers, self.body, self.kind = \
            method, path, status, headers, body, kind

    def __repr__(self):
        return "%s %s -> %d" % (self.method, self.path, self.status)


@pytest.fixture(scope="module")
def exchanges(server):
    """A client's walk over every route: documents, executions of every process (raw, document,
    by reference), jobs and their results, uploads, and errors of each kind. `kind` names the
    standard's schema the body must match (None: not a JSON document of the standard)."""
    log = []

    def call(method, path, body=None, headers=None, kind=None, expect=None):
        status, hdrs, data = server.request(method, path, body, headers)
        if expect is not None:
            assert status == expect, (method, path, status, data[:500])
        if status >= 400:
            kind = "exception"
        log.append(Exchange(method, path, status, hdrs, data, kind))
        return status, hdrs, data

    call("GET", "/", kind="landingPage", expect=200)
    call("GET", "/conformance", kind="confClasses", expect=200)
    call("GET", "/processes", kind="processList", expect=200)
    for pid in ("snapshot", "compare", "render", "run"):
        call("GET", "/processes/" + pid, kind="process", expect=200)
    call("GET", "/processes/nothing", expect=404)
    ex = "/processes/%s/execution"
    call("POST", ex % "snapshot", {"inputs": {"at": "60"}}, expect=200)
    call("POST", ex % "snapshot", {"inputs": {"at": "60"}, "response": "document"}, kind="results", expect=200)
    call("POST", ex % "compare", {"inputs": {"samples": 1}, "response": "document"}, kind="results", expect=200)
    call("POST", ex % "render", {"inputs": {"size": "40x30"}, "response": "document"}, kind="results", expect=200)
    call("POST", ex % "render", {"inputs": {"size": "40x30"}, "response": "document",
                                 "outputs": {"image": {"transmissionMode": "reference"}}}, kind="results", expect=200)
    call("POST", ex % "snapshot", {"inputs": {}, "outputs": {"result": {"transmissionMode": "reference"}}}, expect=204)
    call("POST", ex % "snapshot", {"inputs": {"colour": "red"}}, expect=400)
    call("POST", ex % "snapshot", "{\"inputs\": ", expect=400)
    call("POST", ex % "nothing", {"inputs": {}}, expect=404)
    _, _, data = call("POST", ex % "snapshot", {"inputs": {}, "response": "document"}, PREFER_ASYNC,
                      kind="statusInfo", expect=201)
    doc_job = json.loads(data)["jobID"]
    _, _, data = call("POST", ex % "snapshot", {"inputs": {}}, PREFER_ASYNC, kind="statusInfo", expect=201)
    raw_job = json.loads(data)["jobID"]
    scenario = default_scenario()
    scenario["duration_s"] = 600
    _, _, data = call("POST", ex % "run", {"inputs": {"scenario": scenario}, "response": "document"}, kind="statusInfo",
                      expect=201)
    run_job = json.loads(data)["jobID"]
    for job in (doc_job, raw_job, run_job):
        server.wait_job(job)
        call("GET", "/jobs/" + job, kind="statusInfo", expect=200)
    call("GET", "/jobs/%s/results" % doc_job, kind="results", expect=200)
    call("GET", "/jobs/%s/results" % raw_job, expect=200)
    call("GET", "/jobs/%s/results" % run_job, kind="results", expect=200)
    call("GET", "/jobs/%s/results/files" % run_job, expect=200)
    call("GET", "/jobs/%s/results/timeseries" % run_job, expect=200)
    call("GET", "/jobs/%s/results/nothing" % run_job, expect=404)
    call("GET", "/jobs", kind="jobList", expect=200)
    call("GET", "/jobs?limit=1&status=successful", kind="jobList", expect=200)
    call("GET", "/jobs?status=finished", expect=400)
    call("GET", "/jobs/" + "0" * 32, expect=404)
    call("GET", "/jobs/%s/results" % ("0" * 32), expect=404)
    call("DELETE", "/jobs/" + raw_job, kind="statusInfo", expect=200)
    call("GET", "/jobs/%s/results" % raw_job, expect=404)
    _, _, data = call("POST", "/files?name=a.stl", b"solid a\nendsolid a\n", expect=201)
    upload = json.loads(data)["id"]
    call("GET", "/files/" + upload, expect=200)
    call("DELETE", "/files/" + upload, expect=204)
    call("GET", "/files/" + upload, expect=404)
    call("POST", "/files", b"", expect=400)
    call("PUT", "/jobs", expect=405)
    call("GET", "/nowhere", expect=404)
    call("GET", "/jobs/%ff", expect=400)
    call("HEAD", "/processes", expect=200)
    call("OPTIONS", "/jobs", expect=204)
    return log


# --- the standard's schemas -------------------------------------------------------------------

def test_every_json_answer_matches_the_standards_schema(exchanges):
    checked = 0
    for x in exchanges:
        if x.kind is None:
            continue
        expected_type = "application/problem+json" if x.kind == "exception" else "application/json"
        assert x.headers["content-type"] == expected_type, x
        doc = json.loads(x.body)
        jsonschema.validate(doc, SCHEMAS[x.kind])
        checked += 1
        if x.kind == "exception":
            assert doc["status"] == x.status and doc["title"] and doc["detail"], x
    assert checked >= 30


def test_the_landing_page_links_what_the_standard_asks_and_they_resolve(server, exchanges):
    landing = json.loads(next(x for x in exchanges if x.path == "/").body)
    rels = {link["rel"]: link["href"] for link in landing["links"]}
    for rel in ("self", "service-desc", "http://www.opengis.net/def/rel/ogc/1.0/conformance",
                "http://www.opengis.net/def/rel/ogc/1.0/processes", "http://www.opengis.net/def/rel/ogc/1.0/job-list"):
        href = rels[rel]
        # Absolute: a client resolves it without knowing where the landing page came from.
        assert href.startswith("http://127.0.0.1:%d/" % server.port), (rel, href)
        assert server.request("GET", href)[0] == 200, href


def test_conformance_declares_classes_of_part_1(exchanges):
    conf = json.loads(next(x for x in exchanges if x.path == "/conformance").body)["conformsTo"]
    assert set(conf) <= CONFORMANCE_CLASSES
    assert {"core", "ogc-process-description", "json", "oas30", "job-list", "dismiss"} == \
        {c.rsplit("/", 1)[1] for c in conf}


def test_job_statuses_carry_their_times_and_links(exchanges):
    for x in exchanges:
        if x.kind != "statusInfo":
            continue
        s = json.loads(x.body)
        assert is_rfc3339(s["created"]) and is_rfc3339(s["updated"]), s
        if s["status"] in ("successful", "failed", "dismissed"):
            assert is_rfc3339(s["finished"]), s
        assert any(link["rel"] == "self" for link in s["links"])
        if s["status"] == "successful":
            assert any(link["rel"].endswith("/results") for link in s["links"]), s


# --- the /api document ------------------------------------------------------------------------

def resolve(api, node):
    while isinstance(node, dict) and "$ref" in node:
        assert node["$ref"].startswith("#/"), node
        target = api
        for part in node["$ref"][2:].split("/"):
            target = target[part]
        node = target
    return node


def every_ref(node):
    if isinstance(node, dict):
        if "$ref" in node:
            yield node["$ref"]
        for v in node.values():
            yield from every_ref(v)
    elif isinstance(node, list):
        for v in node:
            yield from every_ref(v)


def test_the_api_document_is_a_complete_openapi_30_document(api):
    assert api["openapi"].startswith("3.0.") and api["info"]["title"] and api["info"]["version"]
    for ref in every_ref(api):
        resolve(api, {"$ref": ref})  # every reference resolves
    operation_ids = []
    for template, item in api["paths"].items():
        assert template.startswith("/")
        assert "options" in item, template
        if "get" in item:
            assert "head" in item, template
        path_params = set(re.findall(r"\{([^}]+)\}", template))
        for method, op in item.items():
            assert method in METHODS, (template, method)
            operation_ids.append(op["operationId"])
            assert op["summary"], (template, method)
            params = [resolve(api, p) for p in op.get("parameters", [])]
            for p in params:
                assert p["name"] and p["in"] in ("path", "query", "header") and "schema" in p, (template, p)
            assert {p["name"] for p in params if p["in"] == "path"} == path_params, (template, method)
            assert all(p["required"] for p in params if p["in"] == "path")
            responses = op["responses"]
            assert any(code.startswith("2") for code in responses), (template, method)
            for code, r in responses.items():
                r = resolve(api, r)
                assert re.fullmatch(r"[1-5]\d\d", code) and r["description"], (template, method, code)
                for name, h in r.get("headers", {}).items():
                    assert "schema" in resolve(api, h), (template, method, code, name)
                if method == "head" or code == "204":
                    assert "content" not in r, (template, method, code)
                    continue
                assert "content" in r, (template, method, code)
                for media, m in r["content"].items():
                    assert "schema" in m, (template, method, code, media)
                if code[0] in "45":
                    assert list(r["content"]) == ["application/problem+json"], (template, method, code)
                    assert resolve(api, r["content"]["application/problem+json"]["schema"]) is \
                        api["components"]["schemas"]["exception"]
            if method == "post":
                assert op["requestBody"]["content"], template
                assert "413" in responses, template
    assert len(operation_ids) == len(set(operation_ids))
    jobs_params = {resolve(api, p)["name"] for p in api["paths"]["/jobs"]["get"]["parameters"]}
    assert {"limit", "type", "processID", "status", "datetime", "minDuration", "maxDuration"} <= jobs_params
    execute = api["paths"]["/processes/{processID}/execution"]["post"]
    assert "Prefer" in {resolve(api, p)["name"] for p in execute["parameters"]}
    assert {"200", "201", "400", "404", "503", "507"} <= set(execute["responses"])
    for name in ("statusInfo", "jobList", "process", "processList", "results", "exception"):
        assert name in api["components"]["schemas"], name


def test_every_answer_is_one_the_api_document_declares(api, exchanges):
    resolver = jsonschema.RefResolver.from_schema(api)
    for x in exchanges:
        template = template_of(api, x.path)
        if template is None:
            assert x.status in (400, 404), x  # a path no route has
            continue
        op = api["paths"][template].get(x.method.lower())
        if op is None:
            assert x.status == 405, x
            continue
        responses = op["responses"]
        assert str(x.status) in responses, (x, sorted(responses))
        r = resolve(api, responses[str(x.status)])
        for header in r.get("headers", {}):
            assert header.lower() in x.headers, (x, header)
        if "content" not in r:
            assert x.body == b"", x
            continue
        media = x.headers["content-type"].split(";")[0]
        declared = {m.split(";")[0]: v for m, v in r["content"].items()}
        assert media in declared, (x, media, sorted(declared))
        if media.endswith("json"):
            jsonschema.Draft4Validator(declared[media]["schema"], resolver=resolver).validate(json.loads(x.body))
