"""`umbra serve` against hostile requests (issue 26): each case on its own server on 127.0.0.1:0,
which must answer it with a problem document, keep serving, and keep its memory (VmRSS from
/proc) under a bound.

Run by ctest (`serve`) with UMBRA_BIN set to the build's umbra; by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve/test_hostile.py
"""

import json
import os
import subprocess

import pytest

from serve_support import UMBRA, Server, http_response

# Every limit of one JSON document (core/model/include/umbra/model/limits.hpp, kMaxJsonDepth).
MAX_JSON_DEPTH = 64
# A server at rest with the default scenario cached is ~60 MB; a request that is refused must not
# have allocated anything like its size. Under AddressSanitizer RSS holds the quarantine and the
# shadow memory, so the bound is the sanitizer's, not ours.
RSS_BOUND_KIB = (1024 if "ASAN_OPTIONS" in os.environ else 300) * 1024


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    # One server for the module: every case also checks that it still answers afterwards.
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2", "--max-body-mb", "16")
    yield s
    assert s.stop() == 0


def problem(server, method, path, body=None, headers=None):
    status, hdrs, data = server.request(method, path, body, headers)
    assert hdrs.get("content-type") == "application/problem+json", (status, data[:300])
    p = json.loads(data)
    assert p["status"] == status and p["title"] and p["type"] and p["detail"]
    return status, p


def assert_alive_and_bounded(server):
    assert server.proc.poll() is None, "the server died"
    assert server.json("POST", "/processes/snapshot/execution", {"inputs": {"at": "60"}})["panels"]
    assert server.rss_kib() < RSS_BOUND_KIB, server.rss_kib()


def nested(depth):
    return "[" * depth + "]" * depth


# --- 1. nesting depth ----------------------------------------------------------------------------

@pytest.mark.parametrize("depth", [MAX_JSON_DEPTH + 1, 100000])
def test_deep_nesting_is_a_400_naming_the_limit_and_the_server_lives(server, depth):
    # At 43b5760 the 100 000-level body (~200 KB) killed the server with SIGSEGV (a recursive copy).
    body = '{"inputs": {"at": ' + nested(depth) + "}}"
    status, p = problem(server, "POST", "/processes/snapshot/execution", body)
    assert status == 400
    assert "nested deeper than %d levels" % MAX_JSON_DEPTH in p["detail"], p["detail"]
    status, p = problem(server, "POST", "/processes/run/execution", '{"inputs": {"scenario": {"name": '
                        + nested(depth) + "}}}", {"Prefer": "respond-async"})
    assert status == 400 and str(MAX_JSON_DEPTH) in p["detail"], p["detail"]
    assert_alive_and_bounded(server)


def test_nesting_at_the_limit_is_parsed_and_judged_on_its_content(server):
    # 2 levels are the envelope ({"inputs": {...}}): the value may nest the rest.
    status, p = problem(server, "POST", "/processes/snapshot/execution",
                        '{"inputs": {"at": ' + nested(MAX_JSON_DEPTH - 2) + "}}")
    assert status == 400 and p["detail"].startswith("request: inputs.at: "), p["detail"]


def test_the_same_nesting_in_a_scenario_file_is_exit_2_naming_the_limit(tmp_path):
    path = tmp_path / "nest.json"
    path.write_text('{"name": ' + nested(100000) + "}")
    r = subprocess.run([UMBRA, "snapshot", str(path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r
    assert "nested deeper than %d levels" % MAX_JSON_DEPTH in r.stderr and str(path) in r.stderr, r.stderr


# --- 2. invalid UTF-8 ----------------------------------------------------------------------------

def raw_request(server, request_bytes):
    """Sends bytes as they are (http.client would refuse a non-ASCII path); (status, body)."""
    import socket
    with socket.create_connection(("127.0.0.1", server.port), timeout=30) as sock:
        sock.sendall(request_bytes)
        status, headers, body = http_response(sock)
    assert headers.get("content-type", "").lower() == "application/problem+json", headers
    return status, json.loads(body)


@pytest.mark.parametrize("body", [b"\xff", b'{"inputs": {"at": "\xff"}}', b'{"inputs": {"\xc0\xaf": 1}}',
                                  b'{"inputs": {"scenario": {"name": "\xed\xa0\x80"}}}'])
def test_invalid_utf8_in_a_body_is_a_400(server, body):
    # At 43b5760: 500 ([json.exception.type_error.316]) from writing the problem itself.
    status, p = problem(server, "POST", "/processes/snapshot/execution", body)
    assert status == 400 and "UTF-8" in p["detail"], p["detail"]
    assert_alive_and_bounded(server)


@pytest.mark.parametrize("path", [b"/jobs/\xff", b"/processes/%ff", b"/processes/snap%c3", b"/files/%zz"])
def test_invalid_utf8_or_escapes_in_a_path_are_a_400(server, path):
    status, p = raw_request(server, b"GET " + path + b" HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    assert status == 400 and "UTF-8" in p["detail"], p
    assert_alive_and_bounded(server)


@pytest.mark.parametrize("name", ["%ff.glb", "bus%0a.glb", "%c3%28.obj"])
def test_an_upload_name_that_is_not_utf8_text_is_a_400_and_leaves_no_file(server, name):
    status, p = problem(server, "POST", "/files?name=" + name, b"solid x\nendsolid x\n")
    assert status == 400 and "name: " in p["detail"], p["detail"]
    assert os.listdir(os.path.join(server.data_dir, "files")) == []
    files_before = sorted(os.listdir(os.path.join(server.data_dir, "files")))
    status, p = raw_request(server, b"POST /files?name=\xff.stl HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n"
                                    b"Connection: close\r\n\r\nabc")
    assert status == 400
    assert sorted(os.listdir(os.path.join(server.data_dir, "files"))) == files_before == []
    assert_alive_and_bounded(server)


# --- 6. what an error quotes ---------------------------------------------------------------------

LARGE = 6 << 20
LARGE_BAD_BODIES = {
    "quoted-value": lambda: '{"inputs": {"at": "' + "x" * LARGE + '"}}',        # a value the library quotes
    "endless-string": lambda: '{"inputs": {"at": "' + "x" * LARGE,              # a string that never ends
    "scenario-value": lambda: '{"inputs": {"scenario": {"name": "n", "sun": "' + "y" * LARGE + '"}}}',
}


@pytest.mark.parametrize("kind", sorted(LARGE_BAD_BODIES))
def test_a_large_bad_input_is_not_echoed_back(server, kind):
    # At 43b5760 the detail held the whole input (a 60 MB body came back in the problem).
    status, hdrs, data = server.request("POST", "/processes/snapshot/execution", LARGE_BAD_BODIES[kind]())
    assert status == 400 and len(data) < 2000, (status, len(data), data[:300])
    detail = json.loads(data)["detail"]
    # Where the error is stays: the key path at the start, the end of what was quoted.
    assert detail.startswith(("request: ", "inputs.at: ", "scenario: ")), detail
    assert_alive_and_bounded(server)
