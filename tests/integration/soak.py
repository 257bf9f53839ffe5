"""The soak (docs/reliability.md, "Soak"): screener-server under SESSIONS
concurrent paced screenings (tests/bench/server_load turns) for SECONDS, with
misbehaving clients mixed in the whole time (slowloris, half-sent bodies,
pipelined requests, garbage bytes). Checks that the server stays up, its RSS
stays flat (end within 1.5x of the level after warm-up), its file descriptors
come back to where they were, and the p99 of the well-behaved turns stays
within 2x of the same clients' p99 on an idle server.

The pipelined and garbage clients reconnect every PAUSE seconds (0.1: 50
connections/s of each kind over the 5 clients of a kind); with --flood they
reconnect as fast as the server lets them (a connection flood, which on this
2-core machine takes most of a core of Python beside the server, so that the
p99 then measures the CPU the test harness takes as much as the server).

usage: soak.py BIN_DIR SOURCE_DIR [SECONDS] [SESSIONS] [--flood]
       (default 1800 s, 1,000 sessions)
"""
import json
import os
import random
import socket
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_lib as lib  # noqa: E402
from server_lib import Server, call, check, finish, run, train_tiny_bundle  # noqa: E402

FLOOD = "--flood" in sys.argv
ARGS = [a for a in sys.argv if a != "--flood"]
BIN = ARGS[1]
SECONDS = int(ARGS[3]) if len(ARGS) > 3 else 1800
SESSIONS = int(ARGS[4]) if len(ARGS) > 4 else 1000
PAUSE = 0.0 if FLOOD else 0.1
RATE = SESSIONS / 2  # turns/s over all sessions: one answer per session every 2 s
TMP = tempfile.mkdtemp(prefix="screener-soak-")
lib.SERVER, lib.LOG_DIR = os.path.join(BIN, "screener-server"), TMP
lib.BUNDLE = train_tiny_bundle(os.path.join(BIN, "screener-lab"), TMP)
LOAD = os.path.join(BIN, "server_load")
DB = f"{TMP}/screener.db"
TOKEN = run(lib.SERVER, "token", "create", "--db", DB, "--role", "clinician").stdout.split()[-1]


def proc_stats(pid):
    with open(f"/proc/{pid}/status") as f:
        rss_kb = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
    return rss_kb / 1024.0, len(os.listdir(f"/proc/{pid}/fd"))


def turns(port, sessions, seconds, rate):
    r = run(LOAD, "turns", "127.0.0.1", str(port), TOKEN, str(sessions), str(seconds), str(rate))
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def misbehave(port, stop, kind, rng):
    """One misbehaving client, reconnecting until stopped."""
    while not stop.is_set():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
                if kind == "slowloris":  # a header byte every second, never finished
                    for ch in b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-a: b":
                        if stop.is_set():
                            break
                        s.sendall(bytes([ch]))
                        time.sleep(1.0)
                elif kind == "half-body":  # promises 1,000 bytes, sends 10, waits
                    s.sendall(b"POST /v1/sessions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                              b"Content-Length: 1000\r\n\r\n{\"partici")
                    time.sleep(3.0)
                elif kind == "pipelined":  # three requests in one write
                    s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n" * 3)
                    s.recv(65536)
                    stop.wait(PAUSE)
                else:  # garbage bytes
                    s.sendall(rng.randbytes(rng.randint(1, 4096)))
                    s.recv(65536)
                    stop.wait(PAUSE)
        except OSError:
            time.sleep(0.1)


srv = Server(DB, "--max-connections", str(SESSIONS + 200), "--rate", "1000000", "--burst", "1000000",
             "--read-timeout-ms", "10000")
idle = turns(srv.port, 16, 10, 8)  # the same pacing per session, on an otherwise idle server
warm = turns(srv.port, SESSIONS, 20, RATE)  # warm-up: every session once
rss_start, fds_start = proc_stats(srv.proc.pid)
stop = threading.Event()
rng = random.Random(20190804)
bad = [threading.Thread(target=misbehave, args=(srv.port, stop, kind, random.Random(rng.random())))
       for kind in ("slowloris", "half-body", "pipelined", "garbage") for _ in range(5)]
for t in bad:
    t.start()
samples = []
sampler_stop = threading.Event()


def sample():
    while not sampler_stop.wait(10):
        samples.append(proc_stats(srv.proc.pid))


sampler = threading.Thread(target=sample)
sampler.start()
load = turns(srv.port, SESSIONS, SECONDS, RATE)
stop.set()
sampler_stop.set()
for t in bad + [sampler]:
    t.join()
time.sleep(12)  # the misbehaving clients' connections time out (--read-timeout-ms 10000)
rss_end, fds_end = proc_stats(srv.proc.pid)
s, _, _ = call(srv, "GET", "/healthz")
check("the server is up after the soak", s == 200 and srv.proc.poll() is None)
check("no errors among the well-behaved turns", load["errors"] == 0, str(load))
check("RSS stays flat (end within 1.5x of after warm-up)", rss_end <= 1.5 * rss_start,
      f"{rss_start:.1f} -> {rss_end:.1f} MiB")
check("file descriptors do not leak", fds_end <= fds_start + 5, f"{fds_start} -> {fds_end}")
check("p99 of well-behaved turns within 2x of an idle server's", load["p99_ms"] <= 2 * idle["p99_ms"],
      f"{load['p99_ms']:.2f} ms against idle {idle['p99_ms']:.2f} ms")
peak = max((m for m, _ in samples), default=rss_end)
print(f"soak: {SECONDS} s, {SESSIONS} sessions paced at {RATE:.0f} turns/s, 20 misbehaving clients "
      f"({'flooding' if FLOOD else f'pipelined and garbage ones every {PAUSE} s'}); "
      f"{load['turns']} turns ({load['turns_per_second']:.0f}/s), {load['errors']} errors; p99 "
      f"{load['p99_ms']:.2f} ms (idle {idle['p99_ms']:.2f} ms, warm-up {warm['p99_ms']:.2f} ms); "
      f"RSS {rss_start:.1f} -> {rss_end:.1f} MiB (peak {peak:.1f}); fds {fds_start} -> {fds_end}")
code = srv.stop()
check("the server stops cleanly after the soak", code == 0, str(code))
subprocess.run(["rm", "-rf", TMP])
finish()
