"""The crash loop (docs/reliability.md, "Crash loop"): screener-server under
steady load is killed with SIGKILL at a random moment, restarted on the same
store, and checked, ROUNDS times. After every restart: every acknowledged turn
is stored exactly once (turns 1..n, no gaps); a session whose last stored turn
is its last acknowledged one resumes with the next question that turn's
answer named (one stored turn more is allowed: written, then killed before
the answer left); PRAGMA integrity_check is ok. Prints the total acknowledged
turns and losses.

usage: crash_loop.py BIN_DIR SOURCE_DIR [ROUNDS] (default 50; seed 20190804)
"""
import http.client
import os
import random
import signal
import sqlite3
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_lib as lib  # noqa: E402
from server_lib import Server, call, check, finish, run, train_tiny_bundle  # noqa: E402

BIN = sys.argv[1]
ROUNDS = int(sys.argv[3]) if len(sys.argv) > 3 else 50
TMP = tempfile.mkdtemp(prefix="screener-crash-loop-")
lib.SERVER, lib.LOG_DIR = os.path.join(BIN, "screener-server"), TMP
lib.BUNDLE = train_tiny_bundle(os.path.join(BIN, "screener-lab"), TMP)
DB = f"{TMP}/screener.db"
TOKEN = run(lib.SERVER, "token", "create", "--db", DB, "--role", "clinician").stdout.split()[-1]
rng = random.Random(20190804)
acked = {}  # session -> (last acknowledged turn, the next question its answer named)
lock = threading.Lock()


def drive(srv, stop, ref):
    """One client: live sessions answered turn after turn, one after another, until stopped."""
    try:
        conn = srv.conn()
        for k in range(1000):
            if stop.is_set():
                return
            st, b, _ = call(srv, "POST", "/v1/sessions", token=TOKEN, conn=conn,
                            body={"participant_ref": f"{ref}S{k}"})
            if st != 201:
                return
            sess, nxt, t = b["session_id"], b["next_question"], 1
            while not stop.is_set() and not nxt.get("done"):
                st, res, _ = call(srv, "POST", f"/v1/sessions/{sess}/turns", token=TOKEN,
                                  conn=conn, body={"turn": t, "question_id": nxt["question"]["id"],
                                                   "response_text": f"answer {t} of {ref}"})
                if st != 200:
                    return
                nxt = res["next_question"]
                with lock:
                    acked[sess] = (t, nxt.get("question", {}).get("id"))
                t += 1
    except (ConnectionError, http.client.HTTPException, OSError, KeyError):
        return


def verify(srv, round_no):
    lost, wrong_next = [], []
    for sess, (t, next_id) in list(acked.items()):
        st, b, _ = call(srv, "GET", f"/v1/sessions/{sess}", token=TOKEN)
        turns = [e["turn"] for e in b.get("transcript", [])] if st == 200 else []
        if turns != list(range(1, len(turns) + 1)) or len(turns) < t or len(turns) > t + 1:
            lost.append((sess, t, len(turns)))
        elif len(turns) == t and next_id is not None:
            st, n, _ = call(srv, "GET", f"/v1/sessions/{sess}/next-question", token=TOKEN)
            if st != 200 or n.get("question", {}).get("id") != next_id:
                wrong_next.append((sess, next_id, n))
    check(f"round {round_no}: every acknowledged turn stored exactly once", not lost, str(lost[:3]))
    check(f"round {round_no}: sessions resume with the same next question", not wrong_next,
          str(wrong_next[:2]))
    with sqlite3.connect(DB) as db:
        check(f"round {round_no}: integrity_check ok",
              db.execute("PRAGMA integrity_check").fetchone()[0] == "ok")
    return len(lost)


losses, started = 0, time.time()
# The rate limit is not under test, and checking every session after every
# restart would exceed a token's burst.
UNLIMITED = ("--rate", "1000000", "--burst", "1000000")
for round_no in range(1, ROUNDS + 1):
    srv = Server(DB, *UNLIMITED)
    if round_no > 1:
        losses += verify(srv, round_no - 1)
    stop = threading.Event()
    clients = [threading.Thread(target=drive, args=(srv, stop, f"R{round_no}C{i}")) for i in range(4)]
    for c in clients:
        c.start()
    time.sleep(rng.uniform(0.2, 1.2))
    srv.proc.send_signal(signal.SIGKILL)
    srv.proc.wait()
    stop.set()
    for c in clients:
        c.join()
srv = Server(DB, *UNLIMITED)
losses += verify(srv, ROUNDS)
srv.stop()
total = sum(t for t, _ in acked.values())  # acknowledged turns
print(f"crash loop: {ROUNDS} kills in {time.time() - started:.0f} s, {len(acked)} sessions, "
      f"{total} acknowledged turns, {losses} sessions with a lost or duplicated turn")
check("answers were acknowledged", total > 0)
run("rm", "-rf", TMP)
finish()
