"""`umbra serve`'s own policy (issue 26, items 3-6): memory and job output bounded before solving, a 413 the client reads, the connection cap,
descriptors running out, a client that stops reading, the data quota, retention, deleting uploads
and dismissing jobs. Each case on its own server on 127.0.0.1:0, bounded in count and time.

Run by ctest (`serve`); by hand:
    UMBRA_BIN=build/tools/umbra /usr/bin/python3 -m pytest -q tests/serve/test_limits.py
"""

import http.client
import json
import os
import re
import resource
import socket
import time

import pytest

from serve_support import SANITIZED, Server, default_scenario, example, http_response, wait_until

PREFER_ASYNC = {"Prefer": "respond-async"}


def problem(server, method, path, body=None, headers=None):
    status, hdrs, data = server.request(method, path, body, headers)
    assert hdrs.get("content-type") == "application/problem+json", (status, data[:300])
    p = json.loads(data)
    assert p["status"] == status and p["title"] and p["type"] and p["detail"]
    return status, hdrs, p


def submit(server, process, inputs):
    status, hdrs, body = server.request("POST", "/processes/%s/execution" % process, {"inputs": inputs},
                                        PREFER_ASYNC)
    assert status == 201, (status, body[:500])
    return json.loads(body)["jobID"]


def year_run():
    s = example("paper_single_axis_day.json")
    s["duration_s"] = 365 * 86400
    return s


# --- 3. memory and output bounded before solving ----------------------------------------------

def panels_of(n, side):
    """The default scenario with n fixed panels of side x side cells."""
    s = default_scenario()
    first = s["panels"][0]
    s["panels"] = []
    for i in range(n):
        p = {k: v for k, v in first.items() if k != "steering"}
        p.update(name="p%d" % i, cells=[side, side], origin_m=[0.0, 0.55 + 2.1 * i, -0.5])
        s["panels"].append(p)
    return s


def test_a_request_over_max_request_mb_is_a_413_naming_the_figure_before_anything_is_solved(tmp_path):
    # At 43b5760 16 panels of 4096^2 cells with "cells" passed 6 GB of RSS before being killed.
    # Now the library's estimate (umbra/scenario/cost.hpp) of the solve and its answer is
    # refused against --max-request-mb (default 512) before the solve.
    s = Server(tmp_path / "d")
    try:
        for inputs in ({"scenario": panels_of(16, 4096), "cells": True},
                       {"scenario": panels_of(1, 4096), "cells": True}):
            status, _, p = problem(s, "POST", "/processes/snapshot/execution", {"inputs": inputs})
            assert status == 413 and "--max-request-mb" in p["detail"] and "iB of memory" in p["detail"], p
            # Also as a job: nothing is accepted that cannot be held.
            status, _, p = problem(s, "POST", "/processes/snapshot/execution", {"inputs": inputs}, PREFER_ASYNC)
            assert status == 413 and "--max-request-mb" in p["detail"], p
        assert s.json("GET", "/jobs")["jobs"] == []
        # Without "cells" a panel's answer is small: the same 4096^2 panel is solved.
        assert s.json("POST", "/processes/snapshot/execution",
                      {"inputs": {"scenario": panels_of(1, 4096)}})["panels"][0]["lit_fraction"] >= 0
        bound = (1024 if "ASAN_OPTIONS" in os.environ else 300) * 1024
        assert s.rss_kib() < bound, s.rss_kib()
    finally:
        assert s.stop() == 0


def test_under_a_larger_max_request_mb_the_librarys_own_limits_still_refuse(tmp_path):
    s = Server(tmp_path / "d", "--max-request-mb", "100000")
    try:
        # 2^28 cells: past Limits::kMaxCellsPerSolve, refused by the library's check, not the server's.
        status, _, p = problem(s, "POST", "/processes/snapshot/execution",
                               {"inputs": {"scenario": panels_of(16, 4096), "cells": True}})
        assert status == 400 and "kMaxCellsPerSolve" in p["detail"], p
    finally:
        assert s.stop() == 0


def test_every_process_is_bounded_by_the_estimate(tmp_path):
    s = Server(tmp_path / "d", "--max-request-mb", "0.01")  # 10 KiB: less than any solver
    try:
        for process, inputs in (("snapshot", {}), ("compare", {}), ("render", {"size": "64x64"}),
                                ("run", {"scenario": year_run()})):
            status, _, p = problem(s, "POST", "/processes/%s/execution" % process, {"inputs": inputs}, PREFER_ASYNC)
            assert status == 413 and "--max-request-mb" in p["detail"] and " 0.0 " not in p["detail"], (process, p)
    finally:
        assert s.stop() == 0


def test_a_job_over_max_job_output_gb_or_the_data_quota_is_refused_before_it_starts(tmp_path):
    # A year at 60 s: the library estimates 692 MiB of CSV; over 1 MiB of --max-job-output-gb it is a 413
    # naming the estimate and the option; over what --max-data-gb leaves, a 507.
    s = Server(tmp_path / "d", "--max-job-output-gb", "%.12f" % (1 / 1024))
    try:
        status, _, p = problem(s, "POST", "/processes/run/execution", {"inputs": {"scenario": year_run()}}, PREFER_ASYNC)
        assert status == 413 and "--max-job-output-gb" in p["detail"] and re.search(r"writes an estimated [0-9.]+ MiB", p["detail"]), p
        assert s.json("GET", "/jobs")["jobs"] == []
        assert submit(s, "snapshot", {"at": "60"})
    finally:
        assert s.stop() == 0
    s = Server(tmp_path / "e", "--max-data-gb", "%.12f" % (1 / 1024))
    try:
        status, _, p = problem(s, "POST", "/processes/run/execution", {"inputs": {"scenario": year_run()}}, PREFER_ASYNC)
        assert status == 507 and "--max-data-gb" in p["detail"], p
    finally:
        assert s.stop() == 0


# --- 4. the 413 is read, not reset ---------------------------------------------------------------

def test_an_oversized_body_gets_a_413_the_client_reads(tmp_path):
    # At 43b5760 about two times in three the client got BrokenPipeError or a reset: the server
    # closed with the body unread. Now it reads and drops the rest (bounded) before closing.
    s = Server(tmp_path / "d", "--max-body-mb", "1")
    try:
        body = b"x" * (2 << 20)
        for _ in range(20):
            conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=30)
            conn.request("POST", "/processes/snapshot/execution", body=body)
            resp = conn.getresponse()
            data = resp.read()
            conn.close()
            assert resp.status == 413 and b"--max-body-mb" in data, (resp.status, data[:200])
        assert s.json("GET", "/")["links"]
        # What was dropped was never held: 40 MB went by.
        bound = (1024 if "ASAN_OPTIONS" in os.environ else 300) * 1024
        assert s.rss_kib() < bound, s.rss_kib()
    finally:
        assert s.stop() == 0


# --- 6. the loop -----------------------------------------------------------------------------------

def test_past_max_connections_a_connection_gets_503_and_the_server_recovers(tmp_path):
    s = Server(tmp_path / "d", "--max-connections", "3", "--request-timeout-s", "30")
    idle = []
    try:
        for _ in range(3):
            sock = socket.create_connection(("127.0.0.1", s.port), timeout=30)
            sock.sendall(b"GET / HTTP/1.1\r\n")  # half a request: the connection stays open
            idle.append(sock)

        def refused():
            with socket.create_connection(("127.0.0.1", s.port), timeout=30) as sock:
                sock.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n")
                return http_response(sock)

        status, headers, body = wait_until(lambda: (lambda r: r if r[0] == 503 else None)(refused()),
                                           timeout=30, what="a 503")
        assert int(headers["retry-after"]) > 0 and b"--max-connections" in body
        idle.pop().close()
        wait_until(lambda: s.request("GET", "/")[0] == 200 or None, timeout=30, what="a free connection")
    finally:
        for sock in idle:
            sock.close()
        assert s.stop() == 0


@pytest.mark.skipif(SANITIZED,
                    reason="UBSan's vptr check probes memory through a pipe, which a process out of "
                           "descriptors cannot open: every virtual call is then reported as an invalid "
                           "vptr and the server halts (the Release suite runs this test)")
def test_out_of_descriptors_the_accept_loop_backs_off_and_recovers(tmp_path):
    # At 43b5760 accept failed with EMFILE and was retried at once, for ever: a core at 100%.
    def few_descriptors():
        resource.setrlimit(resource.RLIMIT_NOFILE, (64, 64))

    s = Server(tmp_path / "d", "--workers", "1", preexec_fn=few_descriptors)
    clients = []
    try:
        for _ in range(80):  # more than the server has descriptors; the rest wait in the backlog
            sock = socket.create_connection(("127.0.0.1", s.port), timeout=30)
            clients.append(sock)
        wait_until(lambda: "backing off" in open(s.log_path, errors="replace").read(), timeout=30,
                   what="the server running out of descriptors")
        cpu0, t0 = s.cpu_seconds(), time.monotonic()
        time.sleep(2)  # a window to measure the CPU the accept loop takes, not a wait for an event
        busy = (s.cpu_seconds() - cpu0) / (time.monotonic() - t0)
        assert busy < 0.25, "the server used %.0f%% of a core while out of descriptors" % (busy * 100)
        for sock in clients:
            sock.close()
        clients = []

        def answered():
            # A try may wait in the backlog behind the closed connections, or meet the server in a
            # back-off: a timeout is another try, and the server has 60 s in all.
            try:
                return s.request("GET", "/", timeout=10)[0] == 200
            except OSError:
                return False

        try:
            wait_until(answered, timeout=60, what="an answer")
        except AssertionError:
            raise AssertionError("no answer 60 s after the clients closed; the server's log ends:\n" +
                                 open(s.log_path, errors="replace").read()[-3000:])
    finally:
        for sock in clients:
            sock.close()
        assert s.stop() == 0


def test_a_client_that_stops_reading_is_cut_off_after_the_write_timeout(tmp_path):
    s = Server(tmp_path / "d", "--write-timeout-s", "1")
    try:
        scenario = default_scenario()
        scenario["panels"][0]["cells"] = [1500, 1500]  # ~25 MB of cell values
        body = json.dumps({"inputs": {"scenario": scenario, "cells": True}}).encode()
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        sock.connect(("127.0.0.1", s.port))
        sock.sendall(b"POST /processes/snapshot/execution HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n"
                     % len(body) + body)
        # Not reading: the server's writes stall; after 1 s without progress it closes.
        wait_until(lambda: " 200 " in open(s.log_path, errors="replace").read().split("snapshot/execution")[-1],
                   timeout=120, what="the answer given up")
        received = 0
        sock.settimeout(30)
        while True:
            chunk = sock.recv(1 << 20)
            if not chunk:
                break
            received += len(chunk)
        sock.close()
        assert 0 < received < 20 << 20, received
        assert s.json("GET", "/")["links"]
    finally:
        assert s.stop() == 0


def test_uploads_wait_in_the_queue_like_jobs(tmp_path):
    s = Server(tmp_path / "d", "--max-queue", "1", "--workers", "1")
    try:
        job = submit(s, "run", {"scenario": year_run()})
        status, hdrs, p = problem(s, "POST", "/files?name=a.stl", b"solid a\nendsolid a\n")
        assert status == 503 and int(hdrs["retry-after"]) > 0
        s.json("DELETE", "/jobs/" + job)
    finally:
        assert s.stop() == 0


def test_dismissing_a_running_job_cancels_it_then_deletes_its_files(tmp_path):
    s = Server(tmp_path / "d", "--workers", "1")
    try:
        job = submit(s, "run", {"scenario": year_run()})
        s.wait_job(job, until=("running",))
        out = os.path.join(s.data_dir, "jobs", job, "out")
        wait_until(lambda: os.path.exists(os.path.join(out, "timeseries.csv.partial")), what="a partial file")
        assert s.json("DELETE", "/jobs/" + job)["status"] == "dismissed"
        # The job stops at its next batch and only then are its files deleted (at 43b5760 they were
        # deleted while the job still wrote them).
        final = wait_until(lambda: (lambda j: j if "files deleted" in j["message"] else None)(
            s.json("GET", "/jobs/" + job)), what="the files deleted")
        assert final["status"] == "dismissed" and not os.path.exists(out), final
        assert json.load(open(os.path.join(s.data_dir, "jobs", job, "status.json")))["status"] == "dismissed"
    finally:
        assert s.stop() == 0


# --- 5. uploads and jobs are cleaned up ------------------------------------------------------------

def test_delete_an_upload(tmp_path):
    s = Server(tmp_path / "d")
    try:
        up = s.json("POST", "/files?name=a.stl", b"solid a\nendsolid a\n", expect=201)
        assert sorted(os.listdir(os.path.join(s.data_dir, "files"))) == sorted([up["id"], up["id"] + ".json"])
        status, hdrs, data = s.request("DELETE", "/files/" + up["id"])
        assert status == 204 and data == b""
        assert os.listdir(os.path.join(s.data_dir, "files")) == []
        assert problem(s, "GET", "/files/" + up["id"])[0] == 404
        assert problem(s, "DELETE", "/files/" + up["id"])[0] == 404
    finally:
        assert s.stop() == 0


def test_the_data_quota_refuses_uploads_and_jobs_with_507(tmp_path):
    s = Server(tmp_path / "d", "--max-data-gb", "%.12f" % (4000 / 2**30))  # 4000 bytes
    try:
        first = s.json("POST", "/files?name=a.bin", b"a" * 2500, expect=201)
        status, _, p = problem(s, "POST", "/files?name=b.bin", b"b" * 2000)
        assert status == 507 and "--max-data-gb" in p["detail"], p
        assert s.request("DELETE", "/files/" + first["id"])[0] == 204
        s.json("POST", "/files?name=b.bin", b"b" * 1200, expect=201)
        # A job needs room for its estimated output (a snapshot's: ~2.6 KB) when it is accepted,
        # and its files count once it has ended (result, status and request ~1.4 KB).
        job = submit(s, "snapshot", {"at": "60"})
        assert s.wait_job(job)["status"] == "successful"
        status, _, p = problem(s, "POST", "/processes/snapshot/execution", {"inputs": {}}, PREFER_ASYNC)
        assert status == 507 and "--max-data-gb" in p["detail"], p
        # Synchronous requests keep nothing and are not refused.
        assert s.json("POST", "/processes/snapshot/execution", {"inputs": {}})["panels"]
    finally:
        assert s.stop() == 0


def test_finished_jobs_files_are_deleted_after_the_retention(tmp_path):
    s = Server(tmp_path / "d", "--job-retention-h", "0.0003")  # about a second
    try:
        job = submit(s, "snapshot", {"at": "60"})
        assert s.wait_job(job)["status"] == "successful"
        gone = wait_until(lambda: (lambda j: j if j["status"] == "dismissed" else None)(
            s.json("GET", "/jobs/" + job)), timeout=60, what="the retention")
        assert "--job-retention-h" in gone["message"] and "successful" in gone["message"], gone
        wait_until(lambda: not os.path.exists(os.path.join(s.data_dir, "jobs", job, "out")), what="the files gone")
        assert problem(s, "GET", "/jobs/%s/results" % job)[0] == 404
        assert job in [j["jobID"] for j in s.json("GET", "/jobs")["jobs"]]
    finally:
        assert s.stop() == 0
