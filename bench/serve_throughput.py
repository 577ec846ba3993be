#!/usr/bin/env python3
"""Snapshot requests per second of the default scenario through `umbra serve` (cache warm, keep-alive
connections) against one `umbra snapshot` process per request, what a user scripts without the
service. Both answer the same question with the same bytes (checked).

    /usr/bin/python3 bench/serve_throughput.py [--umbra build/tools/umbra] [--requests 4000]
        [--connections 16] [--processes 40] [--workers N]

The server listens on 127.0.0.1:0 only and is stopped at the end. Prints one markdown table.
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import signal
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


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--umbra", default=str(ROOT / "build" / "tools" / "umbra"))
    ap.add_argument("--requests", type=int, default=4000)
    ap.add_argument("--connections", type=int, default=16)
    ap.add_argument("--processes", type=int, default=40)
    ap.add_argument("--workers", type=int, default=0)
    args = ap.parse_args()

    expected = subprocess.run([args.umbra, "snapshot", "--at", "600"], capture_output=True, check=True).stdout
    with tempfile.TemporaryDirectory() as data:
        cmd = [args.umbra, "serve", "--listen", "127.0.0.1:0", "--data", data]
        if args.workers:
            cmd += ["--workers", str(args.workers)]
        log = open(os.path.join(data, "server.log"), "w")
        server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=log, text=True)
        try:
            port = int(server.stdout.readline().strip().rsplit(":", 1)[1])
            body = json.dumps({"inputs": {"at": "600"}}).encode()

            def one(conn):
                conn.request("POST", "/processes/snapshot/execution", body=body)
                resp = conn.getresponse()
                data = resp.read()
                if resp.status != 200 or data != expected:
                    raise SystemExit(f"wrong answer: {resp.status} {data[:200]!r}")

            warm = http.client.HTTPConnection("127.0.0.1", port)
            for _ in range(100):
                one(warm)
            warm.close()
            rss_before = rss_mb(server.pid)
            per = args.requests // args.connections
            latencies: list[float] = []
            lock = threading.Lock()

            def client():
                conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
                mine = []
                for _ in range(per):
                    t0 = time.perf_counter()
                    one(conn)
                    mine.append(time.perf_counter() - t0)
                conn.close()
                with lock:
                    latencies.extend(mine)

            threads = [threading.Thread(target=client) for _ in range(args.connections)]
            t0 = time.perf_counter()
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            served = time.perf_counter() - t0
            rss_after = rss_mb(server.pid)
        finally:
            server.send_signal(signal.SIGTERM)
            server.wait(timeout=30)
            log.close()

    t0 = time.perf_counter()
    for _ in range(args.processes):
        out = subprocess.run([args.umbra, "snapshot", "--at", "600"], capture_output=True, check=True).stdout
        assert out == expected
    spawned = time.perf_counter() - t0

    latencies.sort()
    n = len(latencies)
    server_rps = n / served
    process_rps = args.processes / spawned
    print("| path | requests | requests/s | p50 ms | p99 ms | server RSS before -> after |")
    print("|---|---|---|---|---|---|")
    print(f"| `umbra serve`, {args.connections} keep-alive connections | {n} | {server_rps:.0f} | "
          f"{latencies[n // 2] * 1e3:.2f} | {latencies[int(n * 0.99)] * 1e3:.2f} | "
          f"{rss_before:.1f} -> {rss_after:.1f} MB |")
    print(f"| one `umbra snapshot` process per request | {args.processes} | {process_rps:.1f} | "
          f"{spawned / args.processes * 1e3:.1f} | | |")
    print(f"\nratio (server / process per request): {server_rps / process_rps:.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
