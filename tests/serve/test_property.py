"""Requests generated from the server's own /api document (issue 26, "Tests"), with hypothesis: every
path and method it lists (HEAD and OPTIONS too), path parameters of any text, the query parameters
it declares with values of any shape, and bodies of random JSON shapes and depths or random bytes.
Whatever comes, the server answers below 500 with a well-formed document, stays up, answers a
fresh request afterwards, and keeps its memory (VmRSS) under a bound.

Bounded in count and time: UMBRA_SERVE_PROPERTY_EXAMPLES examples (300; 60 under AddressSanitizer,
which is about five times slower), and the test stops generating after UMBRA_SERVE_PROPERTY_SECONDS
(60). Run by ctest (`serve`); by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve/test_property.py
"""

import json
import os
import re
import tempfile
import time
import urllib.parse

import pytest

# Nothing is kept between runs (database=None below); hypothesis's folder goes where no checkout is.
os.environ.setdefault("HYPOTHESIS_STORAGE_DIRECTORY", os.path.join(tempfile.gettempdir(), "umbra-serve-hypothesis"))
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

from serve_support import Server

ASAN = "ASAN_OPTIONS" in os.environ
EXAMPLES = int(os.environ.get("UMBRA_SERVE_PROPERTY_EXAMPLES", "60" if ASAN else "300"))
SECONDS = float(os.environ.get("UMBRA_SERVE_PROPERTY_SECONDS", "60"))
RSS_BOUND_KIB = (1024 if ASAN else 400) * 1024
MAX_JSON_DEPTH = 64


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2", "--max-queue", "100000", "--max-body-mb", "1")
    yield s
    assert s.stop() == 0


@pytest.fixture(scope="module")
def api(server):
    return json.loads(server.request("GET", "/api")[2])


def resolve(api, node):
    while isinstance(node, dict) and "$ref" in node:
        target = api
        for part in node["$ref"][2:].split("/"):
            target = target[part]
        node = target
    return node


# JSON of any shape, nested up to past the limit of a document's depth.
scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=False, allow_infinity=False),
                    st.text(max_size=20))
any_json = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                           st.dictionaries(st.text(max_size=8), inner, max_size=4)),
                        max_leaves=30)


@st.composite
def nested(draw):
    """An array or object nested deeper than the limit, or just under it."""
    depth = draw(st.sampled_from([MAX_JSON_DEPTH - 3, MAX_JSON_DEPTH + 1, 1000, 100000]))
    opener, closer = draw(st.sampled_from([("[", "]"), ('{"a":', "}")]))
    return '{"inputs": {"at": ' + opener * depth + "1" + closer * depth + "}}"


INPUT_NAMES = ["scenario", "at", "spacecraft", "method", "cells", "faces", "samples", "view", "size", "strings",
               "report"]


@st.composite
def execute_body(draw):
    """Near an execution request: the inputs' names with values of any shape, outputs, response."""
    inputs = draw(st.dictionaries(st.sampled_from(INPUT_NAMES), any_json, max_size=4))
    body = {"inputs": inputs}
    if draw(st.booleans()):
        body["response"] = draw(st.one_of(st.sampled_from(["raw", "document"]), any_json))
    if draw(st.booleans()):
        body["outputs"] = draw(st.dictionaries(st.sampled_from(["result", "image", "timeseries", "files", "x"]),
                                               st.one_of(st.just({"transmissionMode": "reference"}), any_json),
                                               max_size=2))
    return json.dumps(body).encode()


bodies = st.one_of(any_json.map(lambda j: json.dumps(j).encode()), execute_body(), execute_body(),
                   nested().map(str.encode), st.binary(max_size=200))


def segment(known):
    """A path parameter: mostly one the server has (a process, a job, an upload, an output), else
    any text, percent-encoded or as raw bytes."""
    random_text = st.one_of(
        st.text(max_size=40).map(lambda t: urllib.parse.quote(t, safe="")),
        st.sampled_from(["0" * 32, "..", "%2e%2e", "%ff", "%", "a%2Fb", "%c3%28"]),
        st.binary(min_size=1, max_size=10).map(lambda b: urllib.parse.quote_from_bytes(b, safe="")))
    return st.one_of(st.sampled_from(known), st.sampled_from(known), st.sampled_from(known), random_text)


@pytest.fixture(scope="module")
def known(server):
    """Values of the path parameters that name something: the processes, two finished jobs, an upload."""
    jobs = []
    for process, inputs in (("snapshot", {}), ("run", {})):
        status, _, body = server.request("POST", "/processes/%s/execution" % process, {"inputs": inputs},
                                         {"Prefer": "respond-async"})
        assert status == 201, body
        jobs.append(json.loads(body)["jobID"])
    for job in jobs:
        server.wait_job(job)
    upload = server.json("POST", "/files?name=a.stl", b"solid a\nendsolid a\n", expect=201)["id"]
    return {"processID": [p["id"] for p in server.json("GET", "/processes")["processes"]], "jobID": jobs,
            "fileID": [upload], "path": ["result", "files", "timeseries", "timeseries.csv", "masks/step.json"]}


def operations(api):
    """(path, method, share of the examples) of every operation the document lists, plus a method
    of each path that it does not list. Those taking a body get the most: the input parsing is there."""
    ops = []
    for template, item in sorted(api["paths"].items()):
        for method, op in sorted(item.items()):
            ops.append((template, method, 8 if "requestBody" in op else 1))
        ops.append((template, "put" if "put" not in item else "patch", 1))
    total = sum(w for _, _, w in ops)
    return [(t, m, max(2, EXAMPLES * w // total)) for t, m, w in ops]


@st.composite
def requests(draw, api, known, template, method):
    item = api["paths"][template]
    path = re.sub(r"\{([^}]+)\}", lambda m: draw(segment(known[m.group(1)])), template)
    op = item.get(method, {})
    query = []
    for p in (resolve(api, p) for p in op.get("parameters", [])):
        if p["in"] == "query" and draw(st.booleans()):
            value = draw(st.one_of(st.text(max_size=30), st.integers().map(str),
                                   st.sampled_from(["..", "2026-03-20T00:00:00Z/..", "running,failed", "process"])))
            query.append((p["name"], value))
    if query:
        path += "?" + urllib.parse.urlencode(query)
    headers = {}
    if draw(st.booleans()):
        headers["Prefer"] = draw(st.sampled_from(["respond-async", "wait=1", "", "respond-async, return=minimal"]))
    body = draw(bodies) if method in ("post", "put", "delete") or draw(st.booleans()) else None
    return method.upper(), path, headers, body


def test_generated_requests_get_no_5xx_and_the_server_stays_up(server, api, known):
    started = time.monotonic()
    answered = []

    def check(template, method, count):
        @settings(max_examples=count, deadline=None, database=None, suppress_health_check=list(HealthCheck))
        @given(st.data())
        def one(data):
            if time.monotonic() - started > SECONDS:
                return  # the time budget is spent: the remaining examples pass through
            method_, path, headers, body = data.draw(requests(api, known, template, method))
            status, hdrs, payload = server.request(method_, path, body, headers, timeout=60)
            assert status < 500, (method_, path, body[:200] if body else None, status, payload[:300])
            answered.append(status)
            ctype = hdrs.get("content-type", "")
            if status >= 400:
                assert ctype == "application/problem+json", (method_, path, status, ctype)
            if ctype.endswith("json") and method_ != "HEAD" and payload:
                json.loads(payload)  # a document, not something cut

        one()

    for template, method, count in operations(api):
        check(template, method, count)
    assert server.proc.poll() is None, "the server died"
    assert len(answered) >= min(EXAMPLES, 50), len(answered)
    assert server.json("POST", "/processes/snapshot/execution", {"inputs": {"at": "60"}})["panels"]
    assert server.rss_kib() < RSS_BOUND_KIB, server.rss_kib()
    print("\nproperty: %d generated requests in %.1f s, statuses %s, server RSS %.0f MB" % (
        len(answered), time.monotonic() - started,
        dict(sorted((s, answered.count(s)) for s in set(answered))), server.rss_kib() / 1024))
