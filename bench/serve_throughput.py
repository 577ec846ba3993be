#!/usr/bin/env python3
"""Snapshot requests per second of the default scenario through `umbra serve` (cache warm, keep-alive
connections) against one `umbra snapshot` process per request, what a user scripts without the
service; with --baseline, also through another build's server in the same run, the two servers
measured in alternating rounds so that a busy machine weighs on both alike. Every answer is the
same bytes (checked).

    /usr/bin/python3 bench/serve_throughput.py [--umbra build/tools/umbra] [--baseline OTHER/tools/umbra]
        [--requests 4000] [--connections 16] [--rounds 3] [--processes 40] [--workers N]

Each server listens on 127.0.0.1:0 only and is stopped at the end. Prints one markdown table.
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


class Server:
    """One `umbra serve` on 127.0.0.1:0 with a scratch data folder."""

    def __init__(self, umbra: str, workers: int):
        self.data = tempfile.TemporaryDirectory()
        cmd = [umbra, "serve", "--listen", "127.0.0.1:0", "--data", self.data.name]
        if workers:
            cmd += ["--workers", str(workers)]
        self.log = open(os.path.join(self.data.name, "server.log"), "w")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=self.log, text=True)
        self.port = int(self.proc.stdout.readline().strip().rsplit(":", 1)[1])

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=30)
        self.proc.stdout.close()
        self.log.close()
        self.data.cleanup()


def measure(server: Server, expected: bytes, requests: int, connections: int) -> tuple[float, list[float]]:
    """(requests/s, latencies in s) of `requests` snapshots over `connections` keep-alive connections."""
    body = json.dumps({"inputs": {"at": "600"}}).encode()

    def one(conn):
        conn.request("POST", "/processes/snapshot/execution", body=body)
        resp = conn.getresponse()
        data = resp.read()
        if resp.status != 200 or data != expected:
            raise SystemExit(f"wrong answer: {resp.status} {data[:200]!r}")

    per = requests // connections
    latencies: list[float] = []
    lock = threading.Lock()

    def client():
        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=120)
        mine = []
        for _ in range(per):
            t0 = time.perf_counter()
            one(conn)
            mine.append(time.perf_counter() - t0)
        conn.close()
        with lock:
            latencies.extend(mine)

    warm = http.client.HTTPConnection("127.0.0.1", server.port)
    for _ in range(100):
        one(warm)
    warm.close()
    threads = [threading.Thread(target=client) for _ in range(connections)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return len(latencies) / (time.perf_counter() - t0), latencies


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--umbra", default=str(ROOT / "build" / "tools" / "umbra"))
    ap.add_argument("--baseline", help="another build's umbra, measured in the same run")
    ap.add_argument("--requests", type=int, default=4000)
    ap.add_argument("--connections", type=int, default=16)
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds per server (the median is reported)")
    ap.add_argument("--processes", type=int, default=40)
    ap.add_argument("--workers", type=int, default=0)
    args = ap.parse_args()

    expected = subprocess.run([args.umbra, "snapshot", "--at", "600"], capture_output=True, check=True).stdout
    builds = [("`umbra serve`", args.umbra)]
    if args.baseline:
        base = subprocess.run([args.baseline, "snapshot", "--at", "600"], capture_output=True, check=True).stdout
        if base != expected:
            raise SystemExit("the baseline's snapshot differs from this build's")
        builds.append(("`umbra serve` (baseline)", args.baseline))
    servers = [Server(umbra, args.workers) for _, umbra in builds]
    results: list[dict] = [{"rps": [], "lat": [], "rss": []} for _ in builds]
    try:
        for _ in range(args.rounds):
            for server, r in zip(servers, results):
                rps, lat = measure(server, expected, args.requests, args.connections)
                r["rps"].append(rps)
                r["lat"] += lat
                r["rss"].append(rss_mb(server.proc.pid))
    finally:
        for server in servers:
            server.stop()

    t0 = time.perf_counter()
    for _ in range(args.processes):
        out = subprocess.run([args.umbra, "snapshot", "--at", "600"], capture_output=True, check=True).stdout
        assert out == expected
    spawned = time.perf_counter() - t0
    process_rps = args.processes / spawned

    print(f"| path | requests | requests/s (median of {args.rounds}; each round) | p50 ms | p99 ms | server RSS |")
    print("|---|---|---|---|---|---|")
    for (name, _), r in zip(builds, results):
        lat = sorted(r["lat"])
        n = len(lat)
        rounds = ", ".join(f"{x:.0f}" for x in r["rps"])
        print(f"| {name}, {args.connections} keep-alive connections | {n} | {statistics.median(r['rps']):.0f} "
              f"({rounds}) | {lat[n // 2] * 1e3:.2f} | {lat[int(n * 0.99)] * 1e3:.2f} | {max(r['rss']):.1f} MB |")
    print(f"| one `umbra snapshot` process per request | {args.processes} | {process_rps:.1f} | "
          f"{spawned / args.processes * 1e3:.1f} | | |")
    server_rps = statistics.median(results[0]["rps"])
    print(f"\nratio (server / process per request): {server_rps / process_rps:.0f}x")
    if args.baseline:
        print(f"this build / baseline: {server_rps / statistics.median(results[1]['rps']):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
