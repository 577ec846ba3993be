"""`umbra serve` end to end: every route, results against the CLI's, every error class, files,
limits, authentication, a bounded load test, and a kill -9 in the middle of a run.

Run by ctest (`serve`) with UMBRA_BIN set to the build's umbra; by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve
"""

import base64
import copy
import json
import os
import signal
import socket
import statistics
import subprocess
import threading
import time
import http.client

import pytest

from serve_support import ROOT, SANITIZED, Server, default_scenario, example, umbra, wait_until

PREFER_ASYNC = {"Prefer": "respond-async"}


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("data"), "--workers", "2")
    yield s
    assert s.stop() == 0


def execute(server, process, inputs, headers=None, expect=200):
    status, hdrs, body = server.request("POST", "/processes/%s/execution" % process, {"inputs": inputs},
                                        headers or {})
    assert status == expect, (status, body[:2000])
    return hdrs, body


def submit(server, process, inputs):
    hdrs, body = execute(server, process, inputs, PREFER_ASYNC, expect=201)
    status = json.loads(body)
    assert hdrs["location"] == "http://127.0.0.1:%d/jobs/%s" % (server.port, status["jobID"])
    assert status["status"] in ("accepted", "running")
    return status["jobID"]


def problem(server, method, path, body=None, headers=None):
    status, hdrs, data = server.request(method, path, body, headers)
    assert hdrs["content-type"] == "application/problem+json", (status, data)
    p = json.loads(data)
    assert p["status"] == status and p["title"] and p["type"] and p["detail"]
    return status, hdrs, p


# --- the documents ---------------------------------------------------------------------------

def test_landing_conformance_and_processes(server):
    landing = server.json("GET", "/")
    rels = {link["rel"] for link in landing["links"]}
    assert {"self", "service-desc", "http://www.opengis.net/def/rel/ogc/1.0/processes"} <= rels
    conf = server.json("GET", "/conformance")
    assert "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/core" in conf["conformsTo"]
    ids = [p["id"] for p in server.json("GET", "/processes")["processes"]]
    assert ids == ["snapshot", "compare", "render", "run", "srp-table"]
    for pid in ids:
        d = server.json("GET", "/processes/" + pid)
        assert d["id"] == pid and d["inputs"] and d["outputs"] and d["jobControlOptions"]
        assert "scenario" in d["inputs"]
    assert server.json("GET", "/processes/run")["jobControlOptions"] == ["async-execute", "dismiss"]


def test_every_route_in_the_openapi_document_answers(server):
    status, hdrs, data = server.request("GET", "/api")
    assert status == 200 and hdrs["content-type"].startswith("application/vnd.oai.openapi+json")
    api = json.loads(data)
    assert api["openapi"].startswith("3.0")
    assert len(api["paths"]) >= 13
    for path, item in api["paths"].items():
        concrete = (path.replace("{processID}", "snapshot").replace("{jobID}", "0" * 32)
                    .replace("{fileID}", "0" * 32).replace("{path}", "x.csv"))
        for method in item:
            status, _, _ = server.request(method.upper(), concrete, {"inputs": {}} if method == "post" else None)
            # A listed route exists: never "no route" (404 from the router) nor 405. Ids that do
            # not exist are 404 with their own problem type.
            assert status != 405, (method, path)
            if status == 404 and method not in ("head", "options"):
                _, _, p = problem(server, method.upper(), concrete, {"inputs": {}} if method == "post" else None)
                assert "no route" not in p["detail"], (method, path, p)


# --- results equal to the CLI's --------------------------------------------------------------

def test_snapshot_equals_the_cli_byte_for_byte(server):
    _, body = execute(server, "snapshot", {"at": "600"})
    assert body == umbra("snapshot", "--at", "600")
    scenario = example("paper_single_axis_day.json")
    _, body = execute(server, "snapshot", {"scenario": scenario, "at": "2026-03-20T06:00:00Z", "cells": True,
                                           "method": "projection"})
    cli = umbra("snapshot", os.path.join(ROOT, "examples", "paper_single_axis_day.json"), "--at",
                "2026-03-20T06:00:00Z", "--cells", "--method", "projection")
    assert body == cli


def test_snapshot_with_faces_gives_every_receiver_and_the_srp_as_the_cli(server):
    with open(os.path.join(ROOT, "examples", "dish_srp.json")) as f:
        s = json.load(f)
    with open(os.path.join(ROOT, "examples", "data", "reflector.obj"), "rb") as f:
        mesh = f.read()
    dish = next(p for p in s["body"] if p.get("name") == "dish")
    dish.pop("file")
    dish.update({"data_base64": base64.b64encode(mesh).decode(), "format": "obj"})
    _, body = execute(server, "snapshot", {"scenario": s, "at": "780", "faces": True, "method": "projection"})
    cli = json.loads(umbra("snapshot", os.path.join(ROOT, "examples", "dish_srp.json"), "--at", "780", "--faces",
                           "--method", "projection"))
    got = json.loads(body)
    assert got == cli
    assert len(got["faces"]) == 66 and got["srp"]["torque_body_Nm"] != [0, 0, 0]
    assert "faces" not in json.loads(execute(server, "snapshot", {"scenario": s, "at": "780"})[1])


def test_snapshot_gives_the_panels_irradiance_and_power_as_the_cli(server):
    # Issue 28 item 10: the power of the panels with an electrical layout, a thermal panel's
    # temperature and the rule that chose it, and with faces the receivers and the SRP.
    for name, at in (("paper_single_axis_power.json", "600"), ("leo_power_budget.json", "1200")):
        _, body = execute(server, "snapshot", {"scenario": example(name), "at": at, "faces": True})
        cli = umbra("snapshot", os.path.join(ROOT, "examples", name), "--at", at, "--faces")
        assert body == cli
        got = json.loads(body)
        for p in got["panels"]:
            assert p["irradiance_w_m2"] >= 0 and isinstance(p["power_w"], float), p
            assert p["power_w"] <= p["power_ideal_w"] + 1e-9
        assert got["faces"]
    lit = json.loads(execute(server, "snapshot", {"scenario": example("paper_single_axis_power.json"),
                                                  "at": "600"})[1])
    assert all(p["power_w"] > 1 for p in lit["panels"]) and "temperature_c" not in lit["panels"][0]
    thermal = json.loads(execute(server, "snapshot", {"scenario": example("leo_power_budget.json"),
                                                      "at": "1200"})[1])
    assert {p["temperature_basis"] for p in thermal["panels"]} == {"equilibrium"}


def test_sync_requests_for_one_scenario_reuse_it_and_agree(server):
    scenario = default_scenario()
    bodies = [execute(server, "snapshot", {"scenario": scenario, "at": str(t)})[1] for t in (0, 60, 0)]
    assert bodies[0] == bodies[2] and bodies[0] != bodies[1]


def test_compare_equals_the_cli(server):
    _, body = execute(server, "compare", {"at": "1200", "samples": 2})
    cli = json.loads(umbra("compare", "--at", "1200", "--samples", "2", "--json"))
    mine = json.loads(body)
    for j in (cli, mine):
        for key in ("raytrace_ms", "projection_ms", "raytrace_setup_ms", "projection_setup_ms"):
            j.pop(key)
    assert mine == cli


def test_render_equals_the_cli(server, tmp_path):
    hdrs, body = execute(server, "render", {"at": "600", "size": "160x120", "view": "sun", "samples": 1})
    assert hdrs["content-type"] == "image/png" and body[:8] == b"\x89PNG\r\n\x1a\n"
    out = tmp_path / "view.png"
    umbra("render", "--at", "600", "--size", "160x120", "--view", "sun", "--samples", "1", "--out", str(out))
    assert body == out.read_bytes()


def read_events(server, job_id, timeout=600):
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=timeout)
    conn.request("GET", "/jobs/%s/events" % job_id)
    resp = conn.getresponse()
    assert resp.status == 200 and resp.getheader("Content-Type") == "text/event-stream"
    events = []
    for raw in resp:
        line = raw.decode().strip()
        if line.startswith("data: "):
            events.append(json.loads(line[6:]))
    conn.close()
    return events


def run_cli_files(tmp_path, scenario, *flags, curves=False):
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(scenario))
    out = tmp_path / "cli-out"
    umbra("run", str(path), "--out", str(out), "--quiet", *flags, curves=curves)
    return out


def job_files(server, job_id):
    """The run's files by path, from its `files` output: {path: href}."""
    return {link["title"]: link["href"] for link in server.json("GET", "/jobs/%s/results/files" % job_id)}


def assert_run_files_equal(server, job_id, cli_out, names):
    listing = job_files(server, job_id)
    for name in names:
        assert name in listing, (name, sorted(listing))
        status, hdrs, data = server.request("GET", listing[name])
        assert status == 200 and int(hdrs["content-length"]) == len(data)
        assert data == (cli_out / name).read_bytes(), name
    mine = json.loads(server.request("GET", listing["summary.json"])[2])
    cli = json.loads((cli_out / "summary.json").read_text())
    for j in (mine, cli):
        j.pop("run_seconds")
        j.pop("source")
    assert mine == cli


def test_run_job_with_events_equals_umbra_run(server, tmp_path):
    scenario = default_scenario()
    # strings.csv needs strings of cells to write (a run without any refuses --strings).
    scenario["panels"][0]["electrical"] = {"strings": {"layout": "rows", "cells_per_string": 8}}
    job = submit(server, "run", {"scenario": scenario, "strings": True, "method": "projection"})
    events = read_events(server, job)
    assert events[-1]["status"] == "successful" and events[-1]["progress"] == 100
    progress = [e["progress"] for e in events]
    assert progress == sorted(progress)
    cli_out = run_cli_files(tmp_path, scenario, "--strings", "--method", "projection")
    assert_run_files_equal(server, job, cli_out, ["timeseries.csv", "faces.csv", "masks/step.json"])
    status, hdrs, data = server.request("GET", "/jobs/%s/results/timeseries.csv" % job)
    assert hdrs["content-type"] == "text/csv"
    jobs = server.json("GET", "/jobs")["jobs"]
    assert job in [j["jobID"] for j in jobs]


def test_async_snapshot_is_a_job_with_the_sync_result(server):
    job = submit(server, "snapshot", {"at": "300"})
    assert server.wait_job(job)["status"] == "successful"
    # Raw (the default) with one output: its bytes; the output also by its id.
    status, hdrs, data = server.request("GET", "/jobs/%s/results" % job)
    assert status == 200 and hdrs["content-type"] == "application/json"
    assert data == umbra("snapshot", "--at", "300")
    assert server.request("GET", "/jobs/%s/results/result" % job)[2] == data


# --- errors -----------------------------------------------------------------------------------

def test_every_error_class_is_a_problem_with_its_status(server):
    bad = default_scenario()
    bad["panels"][0]["cells"][1] = 0
    status, _, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {"scenario": bad}})
    assert status == 400
    assert p["detail"] == "scenario: panels[0].cells[1]: must be a positive integer", p["detail"]
    status, _, p = problem(server, "POST", "/processes/snapshot/execution", "{\"inputs\": ")
    assert status == 400 and "malformed JSON" in p["detail"]
    status, _, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {"at": "2020-01-01T00:00:00Z"}})
    assert status == 400 and p["detail"].startswith("inputs.at: ") and "outside the run" in p["detail"]
    status, _, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {"colour": "red"}})
    assert status == 400 and "inputs.colour" in p["detail"]
    status, _, p = problem(server, "POST", "/processes/run/execution", {"inputs": {"method": "magic"}})
    assert status == 400 and "inputs.method" in p["detail"]
    status, _, p = problem(server, "POST", "/processes/frobnicate/execution", {"inputs": {}})
    assert status == 404 and p["type"].endswith("no-such-process")
    status, _, p = problem(server, "GET", "/nowhere")
    assert status == 404
    status, hdrs, p = problem(server, "DELETE", "/processes")
    assert status == 405 and hdrs["allow"] == "GET, HEAD, OPTIONS"
    status, _, p = problem(server, "GET", "/jobs/" + "f" * 32)
    assert status == 404 and p["type"].endswith("no-such-job")
    status, _, p = problem(server, "GET", "/jobs/../../etc/passwd")
    assert status == 404


def test_results_before_the_end_and_dismissal(server):
    scenario = example("paper_single_axis_day.json")
    scenario["duration_s"] = 365 * 86400
    job = submit(server, "run", {"scenario": scenario})
    server.wait_job(job, until=("running",))
    status, _, p = problem(server, "GET", "/jobs/%s/results" % job)
    assert status == 404 and p["type"].endswith("result-not-ready")
    status, _, p = problem(server, "GET", "/jobs/%s/results/timeseries.csv" % job)
    assert status == 404 and p["type"].endswith("result-not-ready")
    s = server.json("DELETE", "/jobs/" + job)
    assert s["status"] == "dismissed"
    wait_until(lambda: "files deleted" in server.json("GET", "/jobs/" + job)["message"], what="the job's files deleted")
    assert server.json("GET", "/jobs/" + job)["status"] == "dismissed"
    # Its results say it was dismissed, not that they are not ready yet (issue 28 item 19).
    for path in ("/jobs/%s/results" % job, "/jobs/%s/results/timeseries.csv" % job):
        status, _, p = problem(server, "GET", path)
        assert status == 404 and p["type"].endswith("job-dismissed") and p["title"] == "Job Dismissed", p
        assert "was dismissed" in p["detail"] and "Not Ready" not in p["title"], p


def test_a_run_drawing_its_curves_says_so_in_its_status(tmp_path):
    # Once the steps are solved the job sits at 99 % while its curves are drawn (seconds with
    # matplotlib): the status message names that phase (issue 28 item 19). A stand-in plot script
    # holds the drawing until the test has seen the status.
    gate = tmp_path / "gate"
    script = tmp_path / "held_curves.py"
    script.write_text("import os, time\nt = time.monotonic()\n"
                      "while not os.path.exists(%r) and time.monotonic() - t < 60:\n    time.sleep(0.02)\n" % str(gate))
    s = Server(tmp_path / "data", env=dict(os.environ, UMBRA_PLOT_SCRIPT=str(script)))
    try:
        scenario = example("paper_single_axis_day.json")
        scenario["duration_s"] = 600
        job = submit(s, "run", {"scenario": scenario})
        drawing = wait_until(lambda: (lambda j: j if "drawing the curves" in j["message"] else None)(
            s.json("GET", "/jobs/" + job)), what="the curves' phase in the status")
        assert drawing["status"] == "running" and drawing["progress"] == 99, drawing
        assert drawing["message"] == "steps solved; drawing the curves", drawing
        gate.write_text("")
        assert s.wait_job(job)["status"] == "successful"
    finally:
        gate.write_text("")
        assert s.stop() == 0


# --- files ------------------------------------------------------------------------------------

def gltf_scenario():
    s = example("gltf_spacecraft.json")
    s["duration_s"] = 600
    return s


def test_inline_files_equal_the_cli_reading_them(server):
    s = gltf_scenario()
    with open(os.path.join(ROOT, "examples", "data", "gltf_spacecraft.gltf"), "rb") as f:
        mesh = f.read()
    with open(os.path.join(ROOT, "examples", "data", "leo_sso.oem")) as f:
        oem = f.read()
    inline = copy.deepcopy(s)
    inline["body"][0].pop("file")
    inline["body"][0].update({"data_base64": base64.b64encode(mesh).decode(), "format": "gltf"})
    inline["orbit"] = {"type": "oem", "text": oem}
    _, body = execute(server, "snapshot", {"scenario": inline, "at": "300"})
    path = os.path.join(ROOT, "examples", "gltf_spacecraft.json")
    cli = json.loads(umbra("snapshot", path, "--at", "300"))
    assert json.loads(body) == cli


def test_uploaded_files_equal_inline_ones(server):
    s = gltf_scenario()
    with open(os.path.join(ROOT, "examples", "data", "gltf_spacecraft.gltf"), "rb") as f:
        mesh = f.read()
    with open(os.path.join(ROOT, "examples", "data", "leo_sso.oem"), "rb") as f:
        oem = f.read()
    up_mesh = server.json("POST", "/files?name=craft.gltf", mesh, expect=201)
    up_oem = server.json("POST", "/files?name=orbit.oem", oem, expect=201)
    assert up_mesh["bytes"] == len(mesh) and server.json("GET", "/files/" + up_mesh["id"])["name"] == "craft.gltf"
    s["body"][0]["file"] = up_mesh["reference"]
    s["orbit"] = {"type": "oem", "file": up_oem["reference"]}
    _, body = execute(server, "snapshot", {"scenario": s, "at": "300"})
    cli = json.loads(umbra("snapshot", os.path.join(ROOT, "examples", "gltf_spacecraft.json"), "--at", "300"))
    assert json.loads(body) == cli


@pytest.mark.parametrize("reference", ["/etc/passwd", "../../examples/data/gltf_spacecraft.gltf",
                                       "data/gltf_spacecraft.gltf", "upload:" + "0" * 32, "upload:../x"])
def test_no_scenario_makes_the_server_read_its_files(server, reference):
    s = gltf_scenario()
    s["body"][0]["file"] = reference
    status, _, p = problem(server, "POST", "/processes/snapshot/execution", {"inputs": {"scenario": s}})
    assert status == 400 and p["detail"].startswith("scenario: body[0].file: "), p["detail"]


def test_upload_names_are_not_paths(server):
    status, _, p = problem(server, "POST", "/files?name=../evil.glb", b"abc")
    assert status == 400


# --- limits, safety ---------------------------------------------------------------------------

def test_body_limit_queue_limit_and_slow_clients(tmp_path):
    s = Server(tmp_path / "d", "--max-body-mb", "0.01", "--max-queue", "1", "--workers", "1",
               "--request-timeout-s", "1")
    try:
        status, _, p = problem(s, "POST", "/processes/snapshot/execution", b"x" * 20000)
        assert status == 413
        long_run = example("paper_single_axis_day.json")
        long_run["duration_s"] = 365 * 86400
        job = submit(s, "run", {"scenario": long_run})
        status, hdrs, p = problem(s, "POST", "/processes/snapshot/execution", {"inputs": {}})
        assert status == 503 and int(hdrs["retry-after"]) > 0
        assert s.json("DELETE", "/jobs/" + job)["status"] == "dismissed"
        # A client that sends half a request and waits is cut off after --request-timeout-s.
        sock = socket.create_connection(("127.0.0.1", s.port), timeout=10)
        sock.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n")
        t0 = time.monotonic()
        assert sock.recv(100) == b""
        assert time.monotonic() - t0 < 5
        sock.close()
    finally:
        assert s.stop() == 0


def test_token_and_non_loopback(tmp_path):
    r = subprocess.run([os.environ.get("UMBRA_BIN", "umbra"), "serve", "--listen", "0.0.0.0:0", "--data",
                        str(tmp_path / "d")], capture_output=True, text=True, timeout=30)
    assert r.returncode == 2 and "--token-file" in r.stderr
    token = tmp_path / "token"
    token.write_text("s3cret-token-0123456789\n")
    s = Server(tmp_path / "d", "--token-file", str(token))
    try:
        status, hdrs, p = problem(s, "GET", "/")
        assert status == 401 and hdrs["www-authenticate"] == "Bearer"
        status, _, p = problem(s, "GET", "/", headers={"Authorization": "Bearer wrong"})
        assert status == 401
        assert s.json("GET", "/", headers={"Authorization": "Bearer s3cret-token-0123456789"})["links"]
    finally:
        assert s.stop() == 0


# --- load -------------------------------------------------------------------------------------

def test_bounded_load_all_answered_identical_and_rss_flat(server):
    n_connections, per_connection = 20, 100
    expected = umbra("snapshot", "--at", "600")
    body = json.dumps({"inputs": {"at": "600"}}).encode()
    for _ in range(50):  # warm the cache and the allocator
        execute(server, "snapshot", {"at": "600"})
    rss_before = server.rss_kib()
    latencies, failures = [], []
    lock = threading.Lock()

    def client():
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=120)
        mine = []
        for _ in range(per_connection):
            t0 = time.perf_counter()
            conn.request("POST", "/processes/snapshot/execution", body=body)
            resp = conn.getresponse()
            data = resp.read()
            mine.append(time.perf_counter() - t0)
            if resp.status != 200 or data != expected:
                with lock:
                    failures.append((resp.status, data[:200]))
        conn.close()
        with lock:
            latencies.extend(mine)

    threads = [threading.Thread(target=client) for _ in range(n_connections)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=600)
    wall = time.perf_counter() - t0
    rss_after = server.rss_kib()
    assert not failures, failures[:3]
    assert len(latencies) == n_connections * per_connection
    latencies.sort()
    p50 = latencies[len(latencies) // 2] * 1e3
    p99 = latencies[int(len(latencies) * 0.99)] * 1e3
    print("\nload: %d requests over %d connections in %.2f s: %.0f requests/s, p50 %.1f ms, p99 %.1f ms, "
          "RSS %.1f -> %.1f MB" % (len(latencies), n_connections, wall, len(latencies) / wall, p50, p99,
                                   rss_before / 1024, rss_after / 1024))
    # Bounded: another 2000 requests must not hold memory (allowing the allocator its slack).
    # Under AddressSanitizer freed memory is held in its quarantine (256 MB) on purpose, so RSS
    # says nothing there; LeakSanitizer checks the same at the server's exit instead.
    if "ASAN_OPTIONS" not in os.environ:
        assert rss_after < rss_before * 1.25 + 20 * 1024, (rss_before, rss_after)


# --- nothing lost -----------------------------------------------------------------------------

def multi_day_run():
    """Long enough (11 520 ray-traced steps, about 2 s in Release; 2 days in a sanitizer build, as
    long there) that a kill lands mid-solve."""
    s = example("paper_single_axis_day.json")
    s["duration_s"] = (2 if SANITIZED else 8) * 86400
    s["solver"]["method"] = "raytrace"
    return s


@pytest.fixture(scope="module")
def multi_day_reference(tmp_path_factory):
    """The uninterrupted run of multi_day_run() by the CLI, once for every test that resumes it."""
    return run_cli_files(tmp_path_factory.mktemp("reference"), multi_day_run())


# What a resumed run writes byte for byte as an uninterrupted one does: everything but the EXR
# masks (OpenImageIO writes the wall-clock time into their header, capDate), report.html (the
# solve time) and summary.json's run_seconds (compared apart from it).
def resumed_files(listing):
    return sorted(f for f in listing if not f.endswith(".exr") and f not in ("report.html", "summary.json"))


def assert_restart_resumes(data, job, reference, *args):
    """A new server on the same DATA resumes the job, which ends with an uninterrupted run's bytes."""
    restarted = Server(data, *args)
    try:
        final = restarted.wait_job(job)
        assert final["status"] == "successful", final
        listing = job_files(restarted, job)
        assert sorted(listing) == sorted(str(p.relative_to(reference)) for p in reference.rglob("*") if p.is_file())
        assert_run_files_equal(restarted, job, reference, resumed_files(listing))
    finally:
        assert restarted.stop() == 0
    assert "resuming" in restarted.stderr


def test_kill_9_during_a_run_loses_nothing(tmp_path, multi_day_reference):
    data = tmp_path / "d"
    s = Server(data, "--workers", "1")
    job = submit(s, "run", {"scenario": multi_day_run()})
    status = s.wait_job(job, progress=20)
    assert status["status"] == "running" and status["progress"] < 99, status
    s.proc.kill()  # kill -9: no checkpoint, no goodbye
    s.proc.wait()
    s.stop()
    assert_restart_resumes(data, job, multi_day_reference, "--workers", "2")


def test_sigterm_checkpoints_and_the_next_server_resumes(tmp_path, multi_day_reference):
    data = tmp_path / "d"
    s = Server(data, "--workers", "1")
    job = submit(s, "run", {"scenario": multi_day_run()})
    s.wait_job(job, progress=10)
    t0 = time.monotonic()
    assert s.stop(signal.SIGTERM) == 0
    assert time.monotonic() - t0 < 10
    on_disk = json.loads((data / "jobs" / job / "status.json").read_text())
    assert on_disk["status"] == "running"
    assert_restart_resumes(data, job, multi_day_reference)


def test_sigterm_right_after_the_first_line_is_a_clean_stop(tmp_path):
    # The first line is printed only once SIGTERM is handled: a client may stop the server at once.
    for _ in range(3):
        assert Server(tmp_path / "d").stop() == 0
