"""What the tests that drive a real screener-server share: a check counter,
the server process on a loopback port, one HTTP call, and a tiny bundle.

A test sets SERVER (the screener-server binary) and BUNDLE (the bundle
directory its servers load) before starting a Server; finish() prints the
summary and exits 1 on any failed check.
"""
import http.client
import json
import re
import signal
import ssl
import subprocess
import sys
import time

SERVER = None  # path of screener-server
BUNDLE = None  # bundle directory every Server loads
LOG_DIR = None  # where the servers' logs go
passed, failed = 0, 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL: {name} {detail}", flush=True)


def finish():
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


def run(*args, **kw):
    return subprocess.run(list(args), capture_output=True, text=True, **kw)


def train_tiny_bundle(lab, tmp):
    """A 10-participant synthetic corpus and a quick bundle in tmp/bundle."""
    r = run(lab, "synth", "--participants", "10", "--mci-fraction", "0.4", "--seed", "3",
            "--out", f"{tmp}/raw")
    assert r.returncode == 0, r.stderr
    r = run(lab, "import", f"{tmp}/raw/transcripts.jsonl", "--labels", f"{tmp}/raw/labels.csv",
            "--out", f"{tmp}/c")
    assert r.returncode == 0, r.stderr
    r = run(lab, "train", "--corpus", f"{tmp}/c", "--out", f"{tmp}/bundle", "--profile", "quick",
            "--episodes", "2", "--simulator-hidden", "16", "--dqn-hidden", "16", "--quiet")
    assert r.returncode == 0, r.stderr
    return f"{tmp}/bundle"


class Server:
    def __init__(self, db, *extra, tls=None):
        self.db, self.extra, self.tls = db, extra, tls
        cmd = [SERVER, "--bundle", BUNDLE, "--db", db, "--listen", "127.0.0.1:0",
               "--threads", "2", *extra]
        if tls:
            cmd += ["--tls-cert", tls[0], "--tls-key", tls[1]]
        self.log = open(f"{LOG_DIR}/server-{time.time_ns()}.log", "w+")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = self.proc.stdout.readline()
        m = re.match(r"listening on 127\.0\.0\.1:(\d+)", line)
        if not m:
            raise RuntimeError("server did not start: " + line + open(self.log.name).read())
        self.port = int(m.group(1))

    def conn(self):
        if self.tls:
            ctx = ssl.create_default_context(cafile=self.tls[0])
            ctx.check_hostname = False
            return http.client.HTTPSConnection("127.0.0.1", self.port, context=ctx, timeout=10)
        return http.client.HTTPConnection("127.0.0.1", self.port, timeout=10)

    def stop(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)
        code = self.proc.wait(timeout=20)
        self.log.flush()
        return code

    def logtext(self):
        self.log.flush()
        return open(self.log.name).read()


def call(server, method, path, token=None, body=None, raw=None, headers=None, conn=None):
    c = conn or server.conn()
    h = dict(headers or {})
    if token:
        h["Authorization"] = "Bearer " + token
    data = raw if raw is not None else (json.dumps(body) if body is not None else None)
    if data is not None and "Content-Type" not in h:
        h["Content-Type"] = "application/json"
    c.request(method, path, body=data, headers=h)
    r = c.getresponse()
    text = r.read().decode()
    try:
        parsed = json.loads(text) if text and r.getheader("Content-Type", "").find("json") >= 0 else text
    except ValueError:
        parsed = text
    if conn is None:
        c.close()
    return r.status, parsed, r
