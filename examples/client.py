#!/usr/bin/env python3
"""A client of `umbra serve` with nothing but Python's standard library: submits a run of a
scenario, follows its progress (Server-Sent Events), and downloads timeseries.csv and
summary.json.

    umbra serve &                                   # listening on http://127.0.0.1:8080
    python3 examples/client.py [SCENARIO.json] [--url http://127.0.0.1:8080] [--out DIR]
        [--token-file FILE]

The files go to the folder DIR (made if missing; default umbra-client-out/JOB, JOB being the job's
id, so that runs never overwrite each other or litter the current folder); the last line printed
names where they are.

Without a scenario file the server's embedded default scenario runs. A scenario that names files
(meshes, TLE, OEM, AEM) has them uploaded first (POST /files) and its "file" keys rewritten to the
upload references, since the server reads no files of its own.
"""

import argparse
import json
import os
import sys
import urllib.error
import urllib.parse
import urllib.request


class Client:
    def __init__(self, url, token=None):
        self.url = url.rstrip("/")
        self.headers = {"Authorization": "Bearer " + token} if token else {}

    def call(self, method, path, body=None, headers=None, raw=False):
        data = json.dumps(body).encode() if isinstance(body, (dict, list)) else body
        # The server's links are absolute; the routes here are written as paths.
        url = path if path.startswith(("http://", "https://")) else self.url + path
        req = urllib.request.Request(url, data=data, method=method,
                                     headers={**self.headers, **(headers or {})})
        try:
            with urllib.request.urlopen(req) as resp:
                payload = resp.read()
                return payload if raw else json.loads(payload)
        except urllib.error.HTTPError as e:
            problem = e.read().decode(errors="replace")
            try:
                problem = json.loads(problem)["detail"]
            except (ValueError, KeyError):
                pass
            sys.exit("umbra serve: %d %s: %s" % (e.code, e.reason, problem))

    def upload(self, path):
        with open(path, "rb") as f:
            name = urllib.parse.quote(os.path.basename(path))
            return self.call("POST", "/files?name=" + name, f.read(),
                             {"Content-Type": "application/octet-stream"})["reference"]

    def events(self, job_id):
        """Yields the job's status documents until it ends."""
        req = urllib.request.Request(self.url + "/jobs/%s/events" % job_id, headers=self.headers)
        with urllib.request.urlopen(req) as resp:
            for raw in resp:
                line = raw.decode().strip()
                if line.startswith("data: "):
                    yield json.loads(line[len("data: "):])


def upload_files(client, node, base):
    """Replaces every "file" key of the scenario by the reference of its upload."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "file" and isinstance(value, str) and not value.startswith("upload:"):
                node[key] = client.upload(os.path.join(base, value))
            else:
                upload_files(client, value, base)
    elif isinstance(node, list):
        for item in node:
            upload_files(client, item, base)


def main():
    ap = argparse.ArgumentParser(description="Submit a run to umbra serve and download its time series.")
    ap.add_argument("scenario", nargs="?", help="scenario JSON file (default: the server's default scenario)")
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--out", metavar="DIR",
                    help="folder for timeseries.csv and summary.json (default: umbra-client-out/JOB)")
    ap.add_argument("--token-file")
    args = ap.parse_args()

    token = open(args.token_file).read().strip() if args.token_file else None
    client = Client(args.url, token)
    inputs = {}
    if args.scenario:
        with open(args.scenario) as f:
            scenario = json.load(f)
        upload_files(client, scenario, os.path.dirname(os.path.abspath(args.scenario)))
        inputs["scenario"] = scenario
    # "document": the results as a document of links to the outputs (OGC API - Processes 1.0).
    job = client.call("POST", "/processes/run/execution", {"inputs": inputs, "response": "document"},
                      {"Content-Type": "application/json", "Prefer": "respond-async"})
    job_id = job["jobID"]
    print("job", job_id, "accepted")
    status = job
    for status in client.events(job_id):
        print("\r%-10s %3d%%  %-40s" % (status["status"], status["progress"], status.get("message", "")), end="",
              flush=True)
    print()
    if status["status"] != "successful":
        sys.exit("job %s ended %s: %s" % (job_id, status["status"], status.get("message", "")))
    results = client.call("GET", "/jobs/%s/results" % job_id)
    out = os.path.abspath(args.out or os.path.join("umbra-client-out", job_id))
    os.makedirs(out, exist_ok=True)
    wrote = []
    for output, name in (("timeseries", "timeseries.csv"), ("summary", "summary.json")):
        if output not in results:
            continue
        with open(os.path.join(out, name), "wb") as f:
            f.write(client.call("GET", results[output]["href"], raw=True))
        wrote.append(name)
    others = sorted(set(results) - {"timeseries", "summary"})
    print("wrote %s into %s; the other outputs (GET /jobs/%s/results): %s" % (", ".join(wrote), out, job_id,
                                                                          ", ".join(others)))


if __name__ == "__main__":
    main()
