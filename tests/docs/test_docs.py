"""Runs every command and checks every JSON snippet of README.md and docs/*.md.

The pages cannot drift from the program: each command line in a fenced or indented code block
(one that starts with a known program: the build's umbra, python3, curl, ...) is run in a scratch
folder with the build's umbra and must exit 0, or the status a trailing `# exit N` names. A usage
synopsis (`[--at TIME]`, `FILE`, `a|b`) is checked against `umbra SUB --help`: the subcommand
exists and knows every option the synopsis names. Every ```json block must parse; a snapshot's
output must match what `umbra snapshot` prints to the digits shown, and any other snippet is a
scenario (or a fragment of one, merged into `umbra scenario --print-default`) that must pass
`umbra scenario --check`. The service's curl lines go to an `umbra serve` this test starts on
127.0.0.1:0, with localhost:8080 replaced by its port and JOB by a real job id; no other host is
ever contacted. ```python blocks run against the built module. Every relative link must name a
file that exists and, with an anchor, one of its headings. Lines that cannot run here are in
SKIPPED below, with the reason, and pytest reports each of them (-rs).

Environment: UMBRA_BIN (the umbra program), UMBRA_BUILD_DIR (for build/python, optional).
"""

import glob
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
import urllib.request

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
UMBRA = os.path.abspath(os.environ.get("UMBRA_BIN", os.path.join(ROOT, "build", "tools", "umbra")))
BUILD = os.path.abspath(os.environ.get("UMBRA_BUILD_DIR", os.path.dirname(os.path.dirname(UMBRA))))
# The Python module, when this build made it (-DUMBRA_BUILD_PYTHON=ON and its packages installed).
HAVE_MODULE = bool(glob.glob(os.path.join(BUILD, "python", "umbra", "_umbra*.so")))
PAGES = ["README.md"] + sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))

# A line is a command when its first word (after VAR=value assignments) is one of these.
PROGRAMS = re.compile(r"^(build/tools/umbra|umbra|python3|/usr/bin/python3|curl|ctest|cmake|tools/\S+|bench/\S+|"
                      r"\.ci/\S+|mpirun|mpiexec|srun|sbatch|apt|apt-get|sudo|pip3?|~/\S+|/usr/bin/time|ffmpeg)$")

# Commands that cannot run inside this test, each with the reason. pytest prints every one.
SKIPPED = [
    (r"^tools/setup\.sh\b", "installs Debian packages and rebuilds: it is what runs this test (CI's .ci/run)"),
    (r"^\.ci/", "the whole CI pipeline, which runs this test"),
    (r"^(sudo|apt|apt-get)\b", "installs system packages (root)"),
    (r"^(mpirun|mpiexec)\b", "a run under MPI: ctest's mpi_run runs these scenarios (the Walker day, the power "
     "budget example) under mpirun on 1 to 3 ranks and compares the bytes with one process"),
    (r"^(srun|sbatch)\b", "needs a Slurm cluster"),
    (r"^ctest\b", "runs the test suite this test is part of"),
    (r"^cmake\b", "configures or builds a tree (tools/setup.sh and CI do)"),
    (r"^bench/run_benchmarks\.sh\b", "a ~3 min benchmark sweep; BENCHMARKS.md records its output"),
    (r"^tools/sun_disk_effect\.sh\b", "runs every example twice, once with a 64-direction solar disk (64 solves a step); the table below it is its output"),
    (r"^tools/fuzz\.sh\b", "fuzzes for minutes (CI's robustness stage runs it)"),
    (r"^tools/make_doc_pictures\.sh\b", "rewrites docs/*.png: test_doc_pictures_are_current runs it into a scratch "
     "folder and compares what it makes with docs/*.png"),
    (r"python3 -m venv|~/umbra-venv/", "a pip install into a fresh venv: ctest's python_pip_install does it"),
    (r"python3 -m pytest tests/python\b", "the Python suite: ctest's `python` runs it"),
]


# ---------------------------------------------------------------------------------------------
# Extraction


def code_blocks(page):
    """[(lang, first line number, [lines])] of the fenced and indented code blocks of a page."""
    lines = open(os.path.join(ROOT, page), encoding="utf-8").read().split("\n")
    blocks, i, prev_blank = [], 0, True
    while i < len(lines):
        m = re.match(r"^\s*```(\w*)", lines[i])
        if m:
            start, lang, body = i + 1, m.group(1), []
            i += 1
            while i < len(lines) and not re.match(r"^\s*```", lines[i]):
                body.append(lines[i])
                i += 1
            blocks.append((lang, start + 1, body))
            i += 1
            prev_blank = False
            continue
        if prev_blank and lines[i].startswith("    ") and lines[i].strip():
            start, body = i + 1, []
            while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
                body.append(lines[i][4:])
                i += 1
            while body and not body[-1].strip():
                body.pop()
            blocks.append(("indented", start, body))
            prev_blank = True
            continue
        prev_blank = not lines[i].strip()
        i += 1
    return blocks


def strip_comment(line):
    """(command, comment): the text before the first ` #` outside quotes, and after it."""
    quote = None
    for k, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (k == 0 or line[k - 1].isspace()):
            return line[:k].rstrip(), line[k + 1:].strip()
    return line.rstrip(), ""


def program_of(command):
    words = command.split()
    while words and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=\S*$", words[0]):
        words = words[1:]
    return words[0] if words else ""


def commands():
    """Every command line of every page: (page, line number, command, comment)."""
    found = []
    for page in PAGES:
        for lang, start, body in code_blocks(page):
            if lang not in ("", "indented", "sh", "bash", "shell", "console"):
                continue
            current = None
            for k, raw in enumerate(body):
                # A line indented inside the block continues the synopsis above it.
                if raw[:1].isspace() and current is not None:
                    cmd, comment = strip_comment(raw)
                    current[2] += " " + cmd.strip()
                    current[3] = (current[3] + " " + comment).strip()
                    continue
                current = None
                cmd, comment = strip_comment(raw)
                if PROGRAMS.match(program_of(cmd)):
                    current = [page, start + k, cmd, comment]
                    found.append(current)
    return [tuple(c) for c in found]


def json_snippets():
    return [(page, start, "\n".join(body)) for page in PAGES for lang, start, body in code_blocks(page)
            if lang == "json"]


# ---------------------------------------------------------------------------------------------
# The scratch folder, the server


@pytest.fixture(scope="session")
def scratch(tmp_path_factory):
    """A folder laid out like a checkout: examples/, tests/, tools/ of the repo, build/tools/umbra."""
    d = tmp_path_factory.mktemp("docs")
    for name in ("examples", "tests", "tools", "bench"):
        os.symlink(os.path.join(ROOT, name), d / name)
    # `python3` in the pages is the interpreter running this test (Debian's, which the module is built for).
    os.makedirs(d / "bin")
    os.symlink(sys.executable, d / "bin" / "python3")
    os.makedirs(d / "build" / "tools")
    os.symlink(UMBRA, d / "build" / "tools" / "umbra")
    if HAVE_MODULE:
        os.symlink(os.path.join(BUILD, "python"), d / "build" / "python")
    # The files the snippets name are the repository's own (examples/data/bus.obj, ...): nothing
    # is made up here that a reader could not find.
    return d


class Server:
    def __init__(self, data_dir):
        self.log = open(str(data_dir) + ".log", "w")
        self.proc = subprocess.Popen([UMBRA, "serve", "--listen", "127.0.0.1:0", "--data", str(data_dir)],
                                     stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = self.proc.stdout.readline().strip()
        assert line.startswith("listening on http://127.0.0.1:"), line
        self.port = int(line.rsplit(":", 1)[1])

    def post_json(self, path, doc, headers):
        req = urllib.request.Request("http://127.0.0.1:%d%s" % (self.port, path), data=json.dumps(doc).encode(),
                                     headers=headers, method="POST")
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.loads(r.read())

    def get_json(self, path):
        with urllib.request.urlopen("http://127.0.0.1:%d%s" % (self.port, path), timeout=60) as r:
            return json.loads(r.read())

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        code = self.proc.wait(timeout=60)
        self.proc.stdout.close()
        self.log.close()
        return code


@pytest.fixture(scope="session")
def server(scratch):
    """A server on a free loopback port and a finished job (the default scenario) to stand for JOB."""
    s = Server(scratch / "serve-data")
    job = s.post_json("/processes/run/execution", {"inputs": {"method": "projection"}},
                      {"Prefer": "respond-async", "Content-Type": "application/json"})["jobID"]
    deadline = time.monotonic() + 120
    while s.get_json("/jobs/" + job)["status"] not in ("successful", "failed", "dismissed"):
        assert time.monotonic() < deadline, "the job for JOB did not finish"
        time.sleep(0.1)
    assert s.get_json("/jobs/" + job)["status"] == "successful"
    s.job = job
    yield s
    assert s.stop() == 0


# ---------------------------------------------------------------------------------------------
# Commands

ALL_COMMANDS = commands()


def test_pages_have_commands():
    # The extraction itself must keep working: the README's tour alone has eight commands.
    assert sum(1 for c in ALL_COMMANDS if c[0] == "README.md") >= 8
    assert any(c[2].startswith("curl ") for c in ALL_COMMANDS)


def is_synopsis(cmd):
    words = shlex.split(cmd.replace("|", " | "))
    return any(w.startswith("[") or w == "|" or "..." in w or re.fullmatch(r"[A-Z][A-Z_]*", w) for w in words)


def check_synopsis(cmd):
    words = cmd.split()
    assert words[0] in ("build/tools/umbra", "umbra"), "a synopsis of a program other than umbra: " + cmd
    sub = words[1]
    r = subprocess.run([UMBRA, sub, "--help"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, "umbra %s --help: %s" % (sub, r.stderr)
    for option in sorted(set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", cmd))):
        assert re.search(r"(?<![\w-])%s\b" % re.escape(option), r.stdout), \
            "umbra %s --help does not know %s" % (sub, option)


def local_only(cmd):
    """Refuses any host but 127.0.0.1 (run after localhost:8080 was replaced by the test's server)."""
    hosts = re.findall(r"https?://([^/:\s'\"]+)", cmd)
    hosts += re.findall(r"(?<![\w.-])(localhost|[A-Za-z0-9-]+(?:\.[A-Za-z0-9-]+)+):\d+", cmd)
    if program_of(cmd) == "curl":
        words, with_argument = shlex.split(cmd)[1:], {"-X", "-d", "-o", "-H", "-T", "--data", "--data-binary"}
        urls = [w for k, w in enumerate(words)
                if not w.startswith("-") and not (k > 0 and words[k - 1] in with_argument)]
        assert urls, cmd
        hosts += [re.sub(r"^https?://", "", u).split("/")[0].split(":")[0] for u in urls]
    for host in hosts:
        assert host == "127.0.0.1", "the doc test contacts only 127.0.0.1, not %s: %s" % (host, cmd)


def run_shell(cmd, cwd, expect, timeout=120):
    path = os.pathsep.join([str(cwd / "bin"), os.path.dirname(UMBRA), os.environ.get("PATH", "")])
    env = dict(os.environ, PATH=path, PYTHONDONTWRITEBYTECODE="1")
    r = subprocess.run(["/bin/bash", "-c", cmd], cwd=str(cwd), capture_output=True, text=True, timeout=timeout,
                       env=env)
    assert r.returncode == expect, "%s\nexit %d, expected %d\nstdout: %s\nstderr: %s" % (
        cmd, r.returncode, expect, r.stdout[-2000:], r.stderr[-2000:])
    return r


def run_serve_line(cmd, scratch):
    """A documented `umbra serve` line: started on a free loopback port, then stopped with SIGTERM."""
    args = shlex.split(cmd)[1:]
    args = [("127.0.0.1:0" if k > 0 and args[k - 1] == "--listen" else a) for k, a in enumerate(args)]
    if "--listen" not in args:
        args += ["--listen", "127.0.0.1:0"]
    if "--data" not in args:
        args += ["--data", str(scratch / "serve-line-data")]
    proc = subprocess.Popen([UMBRA] + args, cwd=str(scratch), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True)
    try:
        line = proc.stdout.readline().strip()
        assert line.startswith("listening on http://127.0.0.1:"), (cmd, line)
        # The server prints that line before it handles signals; once it answers, it does.
        with urllib.request.urlopen("http://127.0.0.1:%s/" % line.rsplit(":", 1)[1], timeout=60) as r:
            assert r.status == 200
    finally:
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=60)
        proc.stdout.close()
    assert code == 0, (cmd, code)


@pytest.mark.parametrize("page,line,cmd,comment", ALL_COMMANDS,
                         ids=["%s:%d" % (c[0], c[1]) for c in ALL_COMMANDS])
def test_command(page, line, cmd, comment, request):
    for pattern, reason in SKIPPED:
        if re.search(pattern, cmd):
            pytest.skip("%s:%d `%s`: %s" % (page, line, cmd, reason))
    if is_synopsis(cmd) and program_of(cmd) in ("build/tools/umbra", "umbra"):
        check_synopsis(cmd)
        return
    scratch = request.getfixturevalue("scratch")
    m = re.search(r"\bexit (\d+)\b", comment)
    expect = int(m.group(1)) if m else 0
    if "build/python" in cmd and not HAVE_MODULE:
        pytest.skip("%s:%d `%s`: the Python module is not built (-DUMBRA_BUILD_PYTHON=OFF)" % (page, line, cmd))
    words = shlex.split(cmd)
    if program_of(cmd) in ("build/tools/umbra", "umbra") and words[1:2] == ["serve"]:
        run_serve_line(cmd, scratch)
        return
    if ":8080" in cmd:
        server = request.getfixturevalue("server")
        cmd = re.sub(r"(?:localhost|127\.0\.0\.1):8080", "127.0.0.1:%d" % server.port, cmd)
        cmd = re.sub(r"\bJOB\b", server.job, cmd)
    local_only(cmd)
    if program_of(cmd) == "curl":
        cmd = cmd.replace("curl ", "curl --fail --max-time 60 ", 1)
    run_shell(cmd, scratch, expect)


# ---------------------------------------------------------------------------------------------
# JSON snippets

ALL_SNIPPETS = json_snippets()


class Num(float):
    """A float that remembers how many decimals the page printed, so a comparison can use them."""

    def __new__(cls, text):
        n = float.__new__(cls, float(text))
        n.decimals = len(text.split(".")[1].split("e")[0].split("E")[0]) if "." in text else 0
        return n


def same_shape(doc, real, path="$"):
    """The page's snapshot against the program's: the same keys, lists and values to the digits shown."""
    if isinstance(doc, dict):
        assert isinstance(real, dict) and sorted(doc) == sorted(real), (path, sorted(doc), sorted(real))
        for k in doc:
            same_shape(doc[k], real[k], path + "." + k)
    elif isinstance(doc, list):
        assert isinstance(real, list) and len(doc) == len(real), (path, doc, real)
        for k, (a, b) in enumerate(zip(doc, real)):
            same_shape(a, b, "%s[%d]" % (path, k))
    elif isinstance(doc, Num):
        assert isinstance(real, (int, float)) and abs(real - doc) <= 0.5 * 10.0 ** -doc.decimals + 1e-12, \
            (path, doc, real)
    else:
        assert doc == real, (path, doc, real)


def merged(base, fragment):
    """The fragment's keys over the default's; an object of another "type" (a sun-synchronous orbit
    over the default's Keplerian one, a mode schedule over its nadir attitude) replaces the default's
    instead of adding keys to it."""
    out = dict(base)
    for k, v in fragment.items():
        same_kind = isinstance(base.get(k), dict) and base[k].get("type") == (v.get("type") if isinstance(v, dict) else None)
        out[k] = merged(base[k], v) if isinstance(v, dict) and same_kind else v
    return out


def test_pages_have_json():
    assert len(ALL_SNIPPETS) >= 2


@pytest.mark.parametrize("page,line,text", ALL_SNIPPETS, ids=["%s:%d" % (s[0], s[1]) for s in ALL_SNIPPETS])
def test_json_snippet(page, line, text, scratch):
    doc = json.loads(text, parse_float=Num)
    if isinstance(doc, dict) and {"method", "panels", "sunlit_fraction"} <= set(doc):
        # The output of `umbra snapshot` of the default scenario at its epoch.
        real = json.loads(run_shell("build/tools/umbra snapshot", scratch, 0).stdout)
        same_shape(doc, real)
        return
    assert isinstance(doc, dict), "%s:%d: a JSON snippet that is neither a snapshot nor a scenario" % (page, line)
    default = json.loads(run_shell("build/tools/umbra scenario --print-default", scratch, 0).stdout)
    path = scratch / ("snippet_%s_%d.json" % (re.sub(r"\W", "_", page), line))
    path.write_text(json.dumps(merged(default, doc), indent=1))
    run_shell("build/tools/umbra scenario --check " + shlex.quote(str(path)), scratch, 0)



# ---------------------------------------------------------------------------------------------
# Python snippets

ALL_PYTHON = [(page, start, "\n".join(body)) for page in PAGES for lang, start, body in code_blocks(page)
              if lang == "python"]


@pytest.mark.parametrize("page,line,code", ALL_PYTHON, ids=["%s:%d" % (s[0], s[1]) for s in ALL_PYTHON])
def test_python_snippet(page, line, code, scratch):
    if not HAVE_MODULE:
        pytest.skip("%s:%d: the Python module is not built (-DUMBRA_BUILD_PYTHON=OFF)" % (page, line))
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "python"), PYTHONDONTWRITEBYTECODE="1")
    r = subprocess.run([sys.executable, "-c", code], cwd=str(scratch), capture_output=True, text=True, timeout=120,
                       env=env)
    assert r.returncode == 0, "%s:%d\n%s" % (page, line, r.stderr[-3000:])


# ---------------------------------------------------------------------------------------------
# Pictures

# How far a picture made again may be from the committed one: renders are bit-identical for any
# thread count on one build, but another CPU (Embree's SSE or AVX paths) or FreeType build may
# turn some anti-aliased edge pixels. Such differences touch a few edge pixels (rendering with one
# sample per pixel instead of two changes 0.26 % of the render by more than 24 levels, 0.17 levels
# on average); a stale picture changes far more (the render of a step 30 s later: 1.8 %, 2.4
# levels; 43b5760's render against today's, whose bus and cells differ in colour: 9.5 %, 6.7
# levels; the README's picture of that commit, older still, against 43b5760's render: 7.5 %, 11.3).
PICTURE_PIXELS_OFF = 0.005  # the fraction of pixels allowed to differ by more than ...
PICTURE_LEVELS_OFF = 24  # ... this many levels (of 255) in some channel
PICTURE_MEAN_OFF = 0.5  # and the mean difference allowed [levels]


def test_doc_pictures_are_current(tmp_path):
    # Every docs/*.png is what tools/make_doc_pictures.sh makes from this build, to the tolerance
    # above: a change to the renderer or the curves must come with the pictures made again.
    try:
        import numpy as np
        from PIL import Image
    except ImportError:
        pytest.skip("needs python3-numpy and python3-pil to compare pictures")
    made = tmp_path / "pictures"
    r = subprocess.run([os.path.join(ROOT, "tools", "make_doc_pictures.sh"), UMBRA, str(made)], capture_output=True,
                       text=True, timeout=300)
    # 77: the app's picture could not be drawn here (no Chromium or no npm packages); the others are
    # still checked, and CI, which has both, checks all of them.
    assert r.returncode in (0, 77), r.stderr
    committed = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "docs", "*.png")))
    if r.returncode == 77:
        committed.remove("app.png")
    assert sorted(os.listdir(made)) == committed, "tools/make_doc_pictures.sh must make every docs/*.png"
    stale = []
    for name in committed:
        a = np.asarray(Image.open(os.path.join(ROOT, "docs", name)).convert("RGB"), dtype=np.int16)
        b = np.asarray(Image.open(made / name).convert("RGB"), dtype=np.int16)
        if a.shape != b.shape:
            stale.append("%s: %s, made %s" % (name, a.shape[1::-1], b.shape[1::-1]))
            continue
        off = np.abs(a - b).max(axis=2)
        pixels, mean = float((off > PICTURE_LEVELS_OFF).mean()), float(off.mean())
        if pixels > PICTURE_PIXELS_OFF or mean > PICTURE_MEAN_OFF:
            stale.append("%s: %.2f %% of the pixels off by more than %d levels, %.2f on average"
                         % (name, 100 * pixels, PICTURE_LEVELS_OFF, mean))
    assert not stale, "docs/*.png are stale (make them with tools/make_doc_pictures.sh build/tools/umbra docs): " + \
        "; ".join(stale)


# ---------------------------------------------------------------------------------------------
# Links


def anchors(page):
    """GitHub's anchors for a page's headings: lower case, punctuation dropped, spaces as dashes."""
    text = open(os.path.join(ROOT, page), encoding="utf-8").read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    return {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-") for h in re.findall(r"^#+ (.*)$", text, re.M)}


@pytest.mark.parametrize("page", PAGES)
def test_links_resolve(page):
    # A page moved into docs/ keeps working links: every relative link names a file that exists,
    # and an anchor one of that page's headings.
    text = open(os.path.join(ROOT, page), encoding="utf-8").read()
    for target in re.findall(r"\]\(([^)\s]+)\)", re.sub(r"```.*?```", "", text, flags=re.S)):
        if re.match(r"^[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
        assert os.path.exists(os.path.join(ROOT, resolved)), "%s: %s does not exist" % (page, target)
        if anchor:
            assert anchor in anchors(resolved), "%s: %s has no heading for #%s" % (page, resolved, anchor)

if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-rs", "-q"]))
