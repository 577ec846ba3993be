"""Starting `umbra serve` on 127.0.0.1:0 for a test and talking to it with the standard library.

Every server a test starts listens on the loopback address only, on a port the system picks
(read back from the first line the server prints), and is stopped when the test ends.
"""

import http.client
import json
import os
import signal
import subprocess
import time

UMBRA = os.environ.get("UMBRA_BIN", "umbra")
# The server is a sanitizer build (tests/CMakeLists.txt passes UMBRA_SANITIZE): it solves about ten
# times slower, so the long runs that tests interrupt mid-way are shorter there, as in
# tests/support/sanitizer.hpp; the Release suite runs them whole.
SANITIZED = os.environ.get("UMBRA_SANITIZE", "none") != "none"
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# A run without its curves (see skip_curves.py): for servers and CLI runs whose curves no test reads.
NO_CURVES = dict(os.environ, UMBRA_PLOT_SCRIPT=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                            "skip_curves.py"))


class Server:
    def __init__(self, data_dir, *args, env=None, preexec_fn=None, curves=False):
        """`curves`: runs draw their curves (python3-matplotlib), which costs seconds a run."""
        if env is None and not curves:
            env = NO_CURVES
        self.data_dir = str(data_dir)
        self.args = list(args)
        # The request log goes to a file: a pipe nobody reads would fill and stall the server.
        os.makedirs(self.data_dir, exist_ok=True)
        self.log_path = os.path.join(os.path.dirname(self.data_dir.rstrip("/")) or ".",
                                     os.path.basename(self.data_dir.rstrip("/")) + ".log")
        self.log = open(self.log_path, "a")
        self.proc = subprocess.Popen(
            [UMBRA, "serve", "--listen", "127.0.0.1:0", "--data", self.data_dir, *self.args],
            stdout=subprocess.PIPE, stderr=self.log, text=True, env=env, preexec_fn=preexec_fn)
        line = self.proc.stdout.readline().strip()
        if not line.startswith("listening on http://127.0.0.1:"):
            self.proc.kill()
            self.proc.wait()
            raise RuntimeError("umbra serve did not start: %r %s" % (line, open(self.log_path).read()))
        self.port = int(line.rsplit(":", 1)[1])

    def request(self, method, path, body=None, headers=None, timeout=120):
        """(status, headers as a dict with lower-case names, body bytes)."""
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            if isinstance(body, (dict, list)):
                body = json.dumps(body).encode()
            elif isinstance(body, str):
                body = body.encode()
            conn.request(method, path, body=body, headers=headers or {})
            resp = conn.getresponse()
            data = resp.read()
            return resp.status, {k.lower(): v for k, v in resp.getheaders()}, data
        finally:
            conn.close()

    def json(self, method, path, body=None, headers=None, expect=200):
        status, hdrs, data = self.request(method, path, body, headers)
        assert status == expect, (status, data[:2000])
        return json.loads(data)

    def wait_job(self, job_id, until=("successful", "failed", "dismissed"), timeout=600, progress=None):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            s = self.json("GET", "/jobs/" + job_id)
            if s["status"] in until or (progress is not None and s["progress"] >= progress):
                return s
            time.sleep(0.05)
        raise AssertionError("job %s did not reach %s in %s s" % (job_id, until, timeout))

    def cpu_seconds(self):
        """User + system CPU time the server has used so far (/proc/PID/stat)."""
        with open("/proc/%d/stat" % self.proc.pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def rss_kib(self):
        with open("/proc/%d/status" % self.proc.pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return 0

    def stop(self, sig=signal.SIGTERM, timeout=30):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                raise
        self.proc.stdout.close()
        self.log.close()
        with open(self.log_path, errors="replace") as f:
            self.stderr = f.read()
        return self.proc.returncode


def http_response(sock):
    """Reads one response off a raw socket until the server closes it: (status, headers, body)."""
    data = b""
    while True:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    headers = {k.lower(): v.strip() for k, v in (line.split(":", 1) for line in lines[1:])}
    return int(lines[0].split()[1]), headers, body


def wait_until(condition, timeout=60, what="the condition"):
    """Polls `condition` until it returns something true (which is returned); a test waits on
    what it needs, never for a fixed time."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError("%s did not hold within %s s" % (what, timeout))
        time.sleep(0.02)


def umbra(*args, check=True, curves=False):
    """Runs the CLI; returns stdout bytes. A run draws its curves only with `curves`."""
    r = subprocess.run([UMBRA, *args], capture_output=True, env=None if curves else NO_CURVES)
    if check and r.returncode != 0:
        raise AssertionError("umbra %s failed (%d): %s" % (" ".join(args), r.returncode, r.stderr.decode()))
    return r.stdout


def default_scenario():
    return json.loads(umbra("scenario", "--print-default"))


def example(name):
    with open(os.path.join(ROOT, "examples", name)) as f:
        return json.load(f)
