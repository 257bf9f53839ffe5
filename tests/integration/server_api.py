"""Integration test of screener-server: the real server on a loopback port
with a tiny bundle trained here, driven over HTTP (and HTTPS) with every
response checked against schema/openapi.yaml.

usage: server_api.py BIN_DIR SOURCE_DIR
Prints one line per failed check and a summary; exit 1 on any failure.
"""
import http.client
import json
import os
import re
import signal
import socket
import sqlite3
import ssl
import subprocess
import sys
import tempfile
import threading
import time
import warnings

import jsonschema
import yaml
from prometheus_client.openmetrics.parser import text_string_to_metric_families

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import server_lib as lib  # noqa: E402
from server_lib import Server, call, check, finish, run, train_tiny_bundle  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]
LAB = os.path.join(BIN, "screener-lab")
SERVER = os.path.join(BIN, "screener-server")
TMP = tempfile.mkdtemp(prefix="screener-server-test-")
OPENAPI = yaml.safe_load(open(os.path.join(SRC, "schema/openapi.yaml")))
# openapi.yaml's BundleManifest is a reference to the manifest's own schema
# file, which is checked directly (Debian's jsonschema 4.10 resolves the
# file's internal #/$defs against the OpenAPI document instead).
MANIFEST_SCHEMA = json.load(open(os.path.join(SRC, "schema/bundle-manifest.schema.json")))


def schema_ok(name, body, schema_name):
    root = dict(OPENAPI)
    root["$ref"] = f"#/components/schemas/{schema_name}"
    try:
        if schema_name == "BundleManifest":
            assert OPENAPI["components"]["schemas"][schema_name]["$ref"] == "bundle-manifest.schema.json"
            root = MANIFEST_SCHEMA
        jsonschema.Draft202012Validator(root).validate(body)
        check(name + " matches " + schema_name, True)
    except jsonschema.ValidationError as e:
        check(name + " matches " + schema_name, False, e.message)


def raw_request(server, data):
    """Sends `data` (bytes, a whole request) on a new connection; returns the
    status code and the body (b"" when the server sent nothing)."""
    sock = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    sock.sendall(data)
    out = b""
    try:
        while True:
            chunk = sock.recv(65536)
            if not chunk:
                break
            out += chunk
    except socket.timeout:
        pass
    sock.close()
    m = re.match(rb"HTTP/1\.1 (\d+)", out)
    return (int(m.group(1)) if m else None), out.partition(b"\r\n\r\n")[2]


PROBLEMS = "https://screener.invalid/problems/"


def problem(name, status, body, want, kind=None):
    check(f"{name}: status {want}", status == want, f"(got {status}: {body})")
    if want >= 400 and isinstance(body, dict):
        schema_ok(name, body, "Problem")
    if kind is not None:
        got = body.get("type") if isinstance(body, dict) else None
        check(f"{name}: type {kind}", got == PROBLEMS + kind, f"(got {got})")


# ---------------------------------------------------------------- setup
lib.SERVER, lib.LOG_DIR = SERVER, TMP
lib.BUNDLE = train_tiny_bundle(LAB, TMP)
DB = f"{TMP}/screener.db"
tokens = {}
for name, role in (("a", "clinician"), ("b", "clinician"), ("admin", "admin")):
    r = run(SERVER, "token", "create", "--db", DB, "--role", role, "--label", name)
    check(f"token create {name}", r.returncode == 0, r.stderr)
    tokens[name] = r.stdout.split()[-1]
check("token is printed as the last word", tokens["a"].startswith("scr_"))
r = run(SERVER, "token", "create", "--db", DB, "--role", "superuser")
check("token create refuses an unknown role", r.returncode == 2)
A, B, ADMIN = tokens["a"], tokens["b"], tokens["admin"]
sims = [p["id"] for p in json.load(open(f"{TMP}/bundle/manifest.json"))["participants"]]

srv = Server(DB, "--read-timeout-ms", "800")

# ---------------------------------------------------------------- operational
s, b, _ = call(srv, "GET", "/healthz")
check("healthz 200", s == 200)
schema_ok("healthz", b, "Health")
s, b, _ = call(srv, "GET", "/readyz")
check("readyz 200", s == 200)
schema_ok("readyz", b, "Ready")
s, b, r = call(srv, "POST", "/healthz")
problem("POST /healthz", s, b, 405)
check("405 Allow lists GET and HEAD", r.getheader("Allow") == "GET, HEAD", r.getheader("Allow"))
# HEAD wherever GET is (RFC 9110, 9.3.2): GET's status and headers, no body.
for path, token in (("/healthz", None), ("/readyz", None), ("/metrics", None), ("/v1/questions", A)):
    gs, gb, gr = call(srv, "GET", path, token=token)
    hs, hb, hr = call(srv, "HEAD", path, token=token)
    check(f"HEAD {path}: GET's status", hs == gs == 200, f"{hs} {gs}")
    check(f"HEAD {path}: no body", hb == "", repr(hb)[:80])
    check(f"HEAD {path}: GET's Content-Type", hr.getheader("Content-Type") == gr.getheader("Content-Type"))
    if path != "/metrics":  # the metrics change between the two requests
        check(f"HEAD {path}: GET's Content-Length", hr.getheader("Content-Length") == gr.getheader("Content-Length"),
              f"{hr.getheader('Content-Length')} {gr.getheader('Content-Length')}")
s, b, _ = call(srv, "HEAD", "/v1/questions")
check("HEAD of a /v1 path needs the token", s == 401, str(s))
s, b, _ = call(srv, "GET", "/nowhere")
problem("unknown path", s, b, 404)

# ---------------------------------------------------------------- auth
s, b, r = call(srv, "GET", "/v1/questions")
problem("no token", s, b, 401, "token-missing")
check("401 says Bearer", (r.getheader("WWW-Authenticate") or "").startswith("Bearer"))
s, b, _ = call(srv, "GET", "/v1/questions", token="scr_not_a_token")
problem("bad token", s, b, 401, "token-invalid")
s, b, _ = call(srv, "GET", "/v1/questions", token=A)
check("questions 200", s == 200 and len(b["questions"]) == 107)
s, b, _ = call(srv, "GET", "/v1/model", token=A)
manifest = json.load(open(f"{TMP}/bundle/manifest.json"))
check("model is the manifest", s == 200 and b == manifest)
schema_ok("model", b, "BundleManifest")
check("bundle format 4: answer model, stop rule, served policy, one simulator", b.get("format_version") == 4
      and "answer_model.bin" in b["files"] and "simulator.bin" in b["files"] and "min_answers" in b["stop_rule"]
      and b["policy"]["served"] in ("dqn", "greedy", "ranked"))

# ---------------------------------------------------------------- a live session
s, b, r = call(srv, "POST", "/v1/sessions", token=A,
               body={"participant_ref": "P-001", "mode": "live", "max_turns": 3})
check("create live 201", s == 201, str(b))
schema_ok("create", b, "SessionCreated")
sid = b["session_id"]
check("Location header", r.getheader("Location") == f"/v1/sessions/{sid}")
first = b["next_question"]
check("first question is the greeting", first["question"]["category"] == "greetings")
s1, n1, _ = call(srv, "GET", f"/v1/sessions/{sid}/next-question", token=A)
s2, n2, _ = call(srv, "GET", f"/v1/sessions/{sid}/next-question", token=A)
check("next-question is side-effect free", s1 == 200 and n1 == n2 and n1 == first)
schema_ok("next-question", n1, "NextQuestion")

turn1 = {"turn": 1, "question_id": first["question"]["id"],
         "response_text": "oh I am fine thank you, um, a bit tired today"}
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A, body=turn1)
check("turn 1 200", s == 200, str(b))
schema_ok("turn", b, "TurnResult")
check("prediction after turn 1", b["prediction"]["turns"] == 1 and b["prediction"]["label"] in ("MCI", "NL"))
rule = manifest["stop_rule"]
p1 = b["prediction"]
check("prediction rests on 1 answer", p1["answers"] == 1, str(p1))
check("early_stop is the bundle's stop rule", p1["early_stop"] == (
    rule["min_answers"] > 0 and p1["answers"] >= rule["min_answers"]
    and max(p1["p_mci"], p1["p_nl"]) >= rule["confidence"]), str((p1, rule)))
# A bundle of a plain encoder needs no libtorch: after a whole turn the
# server still has not opened the libtorch plugin (nor libtorch itself).
with open(f"/proc/{srv.proc.pid}/maps") as fh:
    maps = fh.read()
check("a turn of a plain-encoder bundle maps no libtorch",
      "libtorch" not in maps and "libscreener-torch" not in maps)
nq = b["next_question"]
check("agent question has candidates", 1 <= len(nq.get("candidates", [])) <= 3
      and nq["candidates"][0]["id"] == nq["question"]["id"])
check("the served policy names itself and its values",
      nq.get("policy") in ("dqn", "greedy", "ranked")
      and nq.get("value_kind") == ("q_value" if nq.get("policy") == "dqn" else "expected_information")
      and all(isinstance(c.get("value"), (int, float)) for c in nq["candidates"]))
s, b2, r = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A, body=turn1)
check("retried turn is idempotent", s == 200 and r.getheader("Idempotent-Replay") == "true"
      and b2["prediction"] == b["prediction"])
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={**turn1, "response_text": "something else"})
problem("conflicting retry", s, b, 409, "turn-conflict")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 3, "question_id": nq["question"]["id"], "response_text": "x"})
problem("out-of-order turn", s, b, 409, "turn-out-of-order")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 2, "question_id": "goodbye" if nq["question"]["id"] != "goodbye"
                     else "hobbies.any_hobbies", "response_text": "x"})
problem("not the pending question", s, b, 409, "not-pending-question")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A, raw="{not json")
problem("malformed JSON", s, b, 400)
check("malformed JSON: a plain message with the byte offset, not the JSON library's",
      isinstance(b, dict) and b.get("detail") == "malformed JSON at byte 3", str(b))
# Issue 14, section 0: each of these was a 500.
for name, path, body, field in (
        ("max_turns 1e400", "/v1/sessions", b'{"participant_ref":"x","max_turns":1e400}', "max_turns"),
        ("max_turns -1e400", "/v1/sessions", b'{"participant_ref":"x","max_turns":-1e400}', "max_turns"),
        ("reason 1e999", f"/v1/sessions/{sid}/end", b'{"reason":1e999}', "reason"),
        ("response_text \\xff", f"/v1/sessions/{sid}/turns",
         b'{"turn":2,"question_id":"q","response_text":"abc\xff"}', None),
        ("overlong \\xc0\\xaf", f"/v1/sessions/{sid}/turns",
         b'{"turn":2,"question_id":"q","response_text":"\xc0\xaf"}', None),
        ("surrogate \\xed\\xa0\\x80", f"/v1/sessions/{sid}/turns",
         b'{"turn":2,"question_id":"\xed\xa0\x80"}', None),
        ("truncated \\xe2\\x82 in a key", f"/v1/sessions/{sid}/turns",
         b'{"turn":2,"\xe2\x82":1}', None),
        ("duplicate key", f"/v1/sessions/{sid}/turns",
         b'{"turn":5,"turn":2,"question_id":"q","response_text":"x"}', "turn")):
    s, b, _ = call(srv, "POST", path, token=A, raw=body)
    problem(name, s, b, 400)
    if field:
        check(f"{name}: names the field", isinstance(b, dict) and f"'{field}'" in b.get("detail", ""), str(b))
for target in (b"/\xff", b"/healthz\xff"):
    st, body = raw_request(srv, b"GET " + target + b" HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    check(f"GET {target!r} without a token is 404", st == 404, str((st, body)))
st, body = raw_request(srv, b"GET /v1/sessions/a\xffb HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer "
                       + A.encode() + b"\r\nConnection: close\r\n\r\n")
check("GET /v1/sessions/a\\xffb is 404", st == 404, str((st, body)))
# RFC 7235: the auth scheme is case-insensitive.
s, b, _ = call(srv, "GET", "/v1/questions", headers={"Authorization": "bearer " + A})
check("'bearer <token>' is accepted", s == 200, str(s))
s, b, _ = call(srv, "GET", "/v1/questions", headers={"Authorization": "Bearer  \t" + A})
check("'Bearer  <tab><token>' is accepted", s == 200, str(s))
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": "2", "question_id": nq["question"]["id"], "response_text": "x"})
problem("wrong type", s, b, 400)
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 2, "question_id": nq["question"]["id"], "response_text": "x", "mood": 1})
problem("unknown field", s, b, 400)
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 2, "question_id": nq["question"]["id"], "response_text": ""})
problem("empty live answer", s, b, 400)
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A, raw="[1, 2]")
problem("non-object body", s, b, 400)
s, b, r = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               raw=json.dumps({"turn": 2, "question_id": "x", "response_text": "a" * 70000}))
problem("huge body", s, b, 413)
check("413 reason phrase is the problem's title (RFC 9110)",
      r.reason == "Content Too Large" and isinstance(b, dict) and b.get("title") == r.reason,
      f"{r.reason!r} {b}")
s, b, r = call(srv, "POST", "/v1/sessions", token=A, raw=json.dumps({"participant_ref": "P"}),
               headers={"Content-Type": "text/plain"})
problem("wrong Content-Type", s, b, 415, "unsupported-media-type")
check("415 reason phrase and title", r.reason == "Unsupported Media Type" and
      isinstance(b, dict) and b.get("title") == r.reason, f"{r.reason!r} {b}")
s, b, _ = call(srv, "POST", "/v1/sessions", token=A, body={"participant_ref": "P", "max_turns": 99})
problem("max_turns out of range", s, b, 400)
s, b, _ = call(srv, "POST", "/v1/sessions", token=A, body={"participant_ref": "P", "mode": "simulated"})
problem("simulated without simulator", s, b, 400)
s, b, _ = call(srv, "POST", "/v1/sessions", token=A,
               body={"participant_ref": "P", "mode": "simulated", "simulator": "nobody"})
problem("unknown simulator", s, b, 400)

# Isolation.
s, b, _ = call(srv, "GET", f"/v1/sessions/{sid}", token=B)
problem("another clinician's session is 404", s, b, 404)
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=B, body=turn1)
problem("another clinician cannot post", s, b, 404)
s, b, _ = call(srv, "GET", f"/v1/sessions/{sid}", token=ADMIN)
check("admin sees every session", s == 200 and b["session_id"] == sid)
schema_ok("session detail", b, "SessionDetail")
check("transcript has turn 1", len(b["transcript"]) == 1 and b["transcript"][0]["turn"] == 1)

# A clinician's question instead of the suggestion: stored with who chose it
# and the text asked; the same question again is not askable.
s, qs, _ = call(srv, "GET", "/v1/questions", token=A)
s, n, _ = call(srv, "GET", f"/v1/sessions/{sid}/next-question", token=A)
masked = set(n.get("masked_categories", [])) | {"greetings", "goodbye"}
pick = next(q for q in qs["questions"]
            if q["category"] not in masked and q["id"] != n["question"]["id"])
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 2, "question_id": pick["id"], "chosen_by": "clinician",
                     "question_text": "asked in my own words", "response_text": "we had a dog"})
check("a clinician's question is accepted", s == 200, str(b))
schema_ok("turn after a clinician's question", b, "TurnResult")
check("the agent goes on from there", b["next_question"]["done"]
      or b["next_question"]["question"]["id"] != pick["id"])
s, d, _ = call(srv, "GET", f"/v1/sessions/{sid}", token=A)
schema_ok("session detail with a clinician's question", d, "SessionDetail")
check("the transcript says who chose and what was asked",
      d["transcript"][1]["chosen_by"] == "clinician"
      and d["transcript"][1]["question_text"] == "asked in my own words"
      and d["transcript"][0]["chosen_by"] == "agent", str(d["transcript"]))
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 3, "question_id": pick["id"], "chosen_by": "clinician",
                     "response_text": "again"})
problem("a question already asked", s, b, 409, "question-not-askable")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": 3, "question_id": pick["id"], "chosen_by": "nurse",
                     "response_text": "x"})
problem("an unknown chooser", s, b, 400)

# Finish the live session.
turn = 3
while True:
    s, n, _ = call(srv, "GET", f"/v1/sessions/{sid}/next-question", token=A)
    if n["done"]:
        break
    s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
                   body={"turn": turn, "question_id": n["question"]["id"],
                         "response_text": "I like to walk in the park with my dog"})
    check(f"live turn {turn}", s == 200, str(b))
    turn += 1
check("live session ends within 1 + max_turns turns", turn - 1 <= 4)
s, p, _ = call(srv, "GET", f"/v1/sessions/{sid}/prediction", token=A)
check("prediction 200", s == 200)
schema_ok("prediction", p, "Prediction")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/turns", token=A,
               body={"turn": turn, "question_id": "goodbye", "response_text": "x"})
problem("turn after done", s, b, 409, "screening-finished")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/end", token=A, body={"reason": "finished"})
check("end 200", s == 200 and b["status"] == "ended", str(b))
schema_ok("end", b, "SessionEnded")
s, b, _ = call(srv, "POST", f"/v1/sessions/{sid}/end", token=A)
problem("end twice", s, b, 409, "session-ended")
with sqlite3.connect(DB) as db:
    row = db.execute("SELECT episode_json FROM episodes WHERE session_id=?", (sid,)).fetchone()
check("episode stored", row is not None and json.loads(row[0])["session_id"] == sid)
check("the episode says who chose each question",
      [t["chosen_by"] for t in json.loads(row[0])["turns"]][:2] == ["agent", "clinician"])

# ---------------------------------------------------------------- simulated sessions, pagination
sim_ids = []
for i in range(3):
    s, b, _ = call(srv, "POST", "/v1/sessions", token=A,
                   body={"participant_ref": f"SIM-{i}", "mode": "simulated", "simulator": sims[i]})
    check("create simulated", s == 201, str(b))
    sim_ids.append(b["session_id"])
    t = 1
    while True:
        s, n, _ = call(srv, "GET", f"/v1/sessions/{b['session_id']}/next-question", token=A)
        if n["done"]:
            break
        s, res, _ = call(srv, "POST", f"/v1/sessions/{b['session_id']}/turns", token=A,
                         body={"turn": t, "question_id": n["question"]["id"]})
        check("simulated turn", s == 200, str(res))
        t += 1
        if t > 40:
            break
    check("simulated session finishes within the budget", t <= 37)
s, page1, _ = call(srv, "GET", "/v1/sessions?limit=2", token=A)
check("page 1", s == 200 and len(page1["sessions"]) == 2 and page1["next"])
schema_ok("session list", page1, "SessionList")
s, page2, _ = call(srv, "GET", f"/v1/sessions?limit=2&after={page1['next']}", token=A)
ids = [x["session_id"] for x in page1["sessions"] + page2["sessions"]]
check("pages do not overlap and cover all", len(set(ids)) == 4 and set(ids) == {sid, *sim_ids})
s, pb, _ = call(srv, "GET", "/v1/sessions", token=B)
check("B sees none of A's sessions", s == 200 and pb["sessions"] == [])
s, pa, _ = call(srv, "GET", "/v1/sessions?limit=100", token=ADMIN)
check("admin sees all", len(pa["sessions"]) == 4)
s, b, _ = call(srv, "GET", "/v1/sessions?limit=0", token=A)
problem("bad limit", s, b, 400)

# ---------------------------------------------------------------- concurrency on one session
s, b, _ = call(srv, "POST", "/v1/sessions", token=A,
               body={"participant_ref": "C", "mode": "simulated", "simulator": sims[0]})
csid = b["session_id"]
qid = b["next_question"]["question"]["id"]
codes = []
lock = threading.Lock()


def racer():
    st, _, _ = call(srv, "POST", f"/v1/sessions/{csid}/turns", token=A,
                    body={"turn": 1, "question_id": qid})
    with lock:
        codes.append(st)


threads = [threading.Thread(target=racer) for _ in range(8)]
for t in threads:
    t.start()
for t in threads:
    t.join()
s, b, _ = call(srv, "GET", f"/v1/sessions/{csid}", token=A)
check("8 concurrent posts of one turn store it once", len(b["transcript"]) == 1 and
      all(c == 200 for c in codes), str(codes))

# Lengths in characters (schema/openapi.yaml's maxLength), not bytes.
s, b, _ = call(srv, "POST", "/v1/sessions", token=A, body={"participant_ref": "\u00e9" * 200})
check("participant_ref of 200 x U+00E9 (400 bytes) is 201", s == 201, str(b))
if s == 201:
    s, b, _ = call(srv, "POST", f"/v1/sessions/{b['session_id']}/turns", token=A,
                   body={"turn": 1, "question_id": b["next_question"]["question"]["id"],
                         "response_text": "\u00e9" * 10000})
    check("response_text of 10,000 x U+00E9 (20,000 bytes) is 200", s == 200, str(b))

# ---------------------------------------------------------------- slow and malformed requests
sock = socket.create_connection(("127.0.0.1", srv.port))
sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")  # never finishes the headers
time.sleep(1.5)
sock.settimeout(2)
try:
    data = sock.recv(100)
    check("slow client is disconnected", data == b"")
except (ConnectionResetError, socket.timeout) as e:
    check("slow client is disconnected", isinstance(e, ConnectionResetError), repr(e))
sock.close()
sock = socket.create_connection(("127.0.0.1", srv.port))
sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 20000 + b"\r\n\r\n")
data = sock.recv(4096)
check("huge headers get 431", data.startswith(b"HTTP/1.1 431"), data[:40])
sock.close()
c = srv.conn()
for i in range(3):
    s, b, _ = call(srv, "GET", "/healthz", conn=c)
check("keep-alive serves several requests on one connection", s == 200)
c.close()

# ---------------------------------------------------------------- metrics and logs
s, m, r = call(srv, "GET", "/metrics")
check("metrics has request counters with a method label", s == 200 and
      'screener_http_requests_total{method="POST",route="/v1/sessions/{id}/turns",code="200"}' in m)
check("metrics count HEAD apart", 'screener_http_requests_total{method="HEAD",route="/healthz",code="200"}' in m)
check("metrics are text/plain in UTF-8",
      r.getheader("Content-Type") == "text/plain; version=0.0.4; charset=utf-8", r.getheader("Content-Type"))
check("metrics have screener_build_info", re.search(
    r'^screener_build_info\{version="[0-9.]+",commit="[0-9a-z-]+",build_type="\w+"\} 1$', m, re.M) is not None)
for name in ("process_cpu_seconds_total", "process_resident_memory_bytes", "process_start_time_seconds",
             "process_open_fds", "process_max_fds", "process_virtual_memory_bytes"):
    mm = re.search(rf"^{name} ([0-9.e+]+)$", m, re.M)
    check(f"metrics have {name}", mm is not None and float(mm.group(1)) > 0)
st = re.search(r"^process_start_time_seconds ([0-9.e+]+)$", m, re.M)
check("process start time is within the last hour", st is not None and time.time() - 3600 < float(st.group(1)) <= time.time() + 5)
check("metrics has latency histograms", "screener_http_request_duration_seconds_bucket" in m)
check("metrics has open sessions", re.search(r"^screener_open_sessions \d+", m, re.M) is not None)
check("metrics say they vary by Accept", r.getheader("Vary") == "Accept", str(r.getheader("Vary")))
# A scraper that asks for OpenMetrics (as Prometheus does) gets it, checked by
# prometheus_client's strict parser (it raises on any violation, # EOF included).
PROM_ACCEPT = ("application/openmetrics-text;version=1.0.0,application/openmetrics-text;version=0.0.1;q=0.75,"
               "text/plain;version=0.0.4;q=0.5,*/*;q=0.1")
s, om, r = call(srv, "GET", "/metrics", headers={"Accept": PROM_ACCEPT})
check("OpenMetrics on request", s == 200 and r.getheader("Content-Type")
      == "application/openmetrics-text; version=1.0.0; charset=utf-8", str(r.getheader("Content-Type")))
try:
    families = {f.name: f for f in text_string_to_metric_families(om)}
    check("OpenMetrics parses strictly", True)
except ValueError as e:
    families = {}
    check("OpenMetrics parses strictly", False, str(e))
check("OpenMetrics names counter families without _total",
      families.get("screener_http_requests") is not None and families["screener_http_requests"].type == "counter"
      and families.get("process_cpu_seconds") is not None, str(sorted(families))[:300])
check("OpenMetrics histograms", families.get("screener_http_request_duration_seconds") is not None
      and families["screener_http_request_duration_seconds"].type == "histogram")
s, pm, r = call(srv, "GET", "/metrics", headers={"Accept": "application/openmetrics-text;q=0, text/plain"})
check("q=0 for OpenMetrics gives Prometheus text", r.getheader("Content-Type").startswith("text/plain")
      and "# EOF" not in pm, str(r.getheader("Content-Type")))
log = srv.logtext()
check("one log line per request with route and status", 'route="GET /healthz" status=200' in log)
check("logs never contain response text", "walk in the park" not in log and "a bit tired" not in log)
check("logs never contain participant refs", "P-001" not in log and "SIM-0" not in log)
check("the logged session segment is escaped", "session=a\\xffb" in log and "a\ufffdb" not in log)
check("every log line is printable ASCII", all(32 <= ord(ch) < 127 for line in log.splitlines()
                                               for ch in line), "")
# Security properties (issue 14, 5): no token value in a log line, no participant
# reference in the metrics, unguessable session ids.
check("logs never contain a token", all(t not in log for t in (A, B, ADMIN)) and "scr_" not in log)
check("metrics never contain a participant reference", "P-001" not in m and "SIM-" not in m
      and "P-001" not in om)
ids_seen = [sid] + sim_ids
check("session ids are 128 random bits (32 hex digits), all distinct",
      all(re.fullmatch(r"[0-9a-f]{32}", x) for x in ids_seen) and len(set(ids_seen)) == len(ids_seen),
      str(ids_seen))
s, b, _ = call(srv, "GET", "/v1/questions", token="scr_" + "x" * 43)
check("a refused token is not echoed in the error body", "x" * 43 not in json.dumps(b), str(b))

# ---------------------------------------------------------------- SIGTERM drain
code = srv.stop(signal.SIGTERM)
check("SIGTERM exits 0", code == 0, str(code))
check("SIGTERM drains and logs a clean stop", "stopped cleanly" in srv.logtext())

# ---------------------------------------------------------------- --sync
r = run(SERVER, "--bundle", f"{TMP}/bundle", "--db", f"{TMP}/sync.db", "--sync", "sometimes")
check("--sync refuses an unknown level", r.returncode != 0 and "--sync" in r.stderr, r.stderr)
fast = Server(f"{TMP}/sync.db", "--sync", "normal")
check("--sync normal warns at start that it is not for clinical use",
      "sync=normal" in fast.logtext() and "not for clinical use" in fast.logtext(), fast.logtext())
check("--sync full is the default", "sync=full" in srv.logtext())
fast.stop()

# ---------------------------------------------------------------- kill -9 under load, restart
srv = Server(DB)
acked = {}  # session -> last acknowledged turn
stop = threading.Event()


def load(idx):
    st, b, _ = call(srv, "POST", "/v1/sessions", token=ADMIN,
                    body={"participant_ref": f"L{idx}", "mode": "simulated",
                          "simulator": sims[idx % len(sims)]})
    if st != 201:
        return
    sess, t = b["session_id"], 1
    conn = srv.conn()
    try:
        while not stop.is_set():
            st, n, _ = call(srv, "GET", f"/v1/sessions/{sess}/next-question", token=ADMIN, conn=conn)
            if st != 200 or n.get("done"):  # done, or refused (429 when the workers outrun the limit)
                return
            st, res, _ = call(srv, "POST", f"/v1/sessions/{sess}/turns", token=ADMIN,
                              body={"turn": t, "question_id": n["question"]["id"]}, conn=conn)
            if st == 200:
                with lock:
                    acked[sess] = t
                t += 1
    except (ConnectionError, http.client.HTTPException, OSError):
        return


workers = [threading.Thread(target=load, args=(i,)) for i in range(6)]
for w in workers:
    w.start()
time.sleep(1.0)
srv.proc.send_signal(signal.SIGKILL)
srv.proc.wait()
stop.set()
for w in workers:
    w.join()
check("turns were acknowledged before the kill", sum(acked.values()) > 0, str(acked))
with sqlite3.connect(DB) as db:
    check("integrity_check ok after kill -9", db.execute("PRAGMA integrity_check").fetchone()[0] == "ok")
srv = Server(DB)
check("restart resumes open sessions", "resumed_sessions=" in srv.logtext())


def missing_turns(srv, acknowledged):
    """The (session, turns acknowledged, status) whose transcript holds fewer turns."""
    out = []
    for sess, t in acknowledged.items():
        st, b, _ = call(srv, "GET", f"/v1/sessions/{sess}", token=ADMIN)
        if st != 200 or len(b["transcript"]) < t:
            out.append((sess, t, st))
    return out


lost = missing_turns(srv, acked)
check("every acknowledged turn survives kill -9", not lost, str(lost))
sess = next(iter(acked))
s, n, _ = call(srv, "GET", f"/v1/sessions/{sess}/next-question", token=ADMIN)
if not n.get("done"):
    s, b, _ = call(srv, "GET", f"/v1/sessions/{sess}", token=ADMIN)
    nt = len(b["transcript"]) + 1
    s, res, _ = call(srv, "POST", f"/v1/sessions/{sess}/turns", token=ADMIN,
                     body={"turn": nt, "question_id": n["question"]["id"]})
    check("a resumed session continues where it was", s == 200, str(res))
else:
    check("a resumed session continues where it was", True)
srv.stop()

# ---------------------------------------------------------------- backup under load, restore
srv = Server(DB)
acked, stop = {}, threading.Event()
workers = [threading.Thread(target=load, args=(100 + i,)) for i in range(4)]
for w in workers:
    w.start()
time.sleep(0.7)
with lock:
    before_backup = dict(acked)
r = run(SERVER, "backup", "--db", DB, "--out", f"{TMP}/backup.db", "--json")
time.sleep(0.3)
stop.set()
for w in workers:
    w.join()
check("backup under load", r.returncode == 0, r.stderr)
report = json.loads(r.stdout) if r.returncode == 0 else {}
check("backup --json reports the copy", report.get("file") == f"{TMP}/backup.db" and report.get("pages", 0) > 0,
      r.stdout)
check("turns were acknowledged before the backup", sum(before_backup.values()) > 0, str(before_backup))
r = run(SERVER, "backup", "--db", DB, "--out", f"{TMP}/backup.db")
check("backup does not replace a file without --force", r.returncode == 1 and "--force" in r.stderr, r.stderr)
r = run(SERVER, "restore", "--from", f"{TMP}/backup.db", "--db", DB, "--force")
check("restore is refused while the server runs", r.returncode == 1 and "stop it" in r.stderr, r.stderr)
srv.stop()
r = run(SERVER, "restore", "--from", f"{TMP}/backup.db", "--db", DB)
check("restore does not replace the store without --force", r.returncode == 1 and "--force" in r.stderr, r.stderr)
r = run(SERVER, "restore", "--from", f"{TMP}/backup.db", "--db", DB, "--force")
check("restore with --force", r.returncode == 0, r.stderr)
srv = Server(DB)
lost = missing_turns(srv, before_backup)
check("the restored store holds every turn acknowledged before the backup", not lost, str(lost))
with sqlite3.connect(DB) as db:
    check("integrity_check ok after restore", db.execute("PRAGMA integrity_check").fetchone()[0] == "ok")

# ---------------------------------------------------------------- deleting a participant's data
s, b, _ = call(srv, "POST", "/v1/sessions", token=A, body={"participant_ref": "DEL-1"})
gone = b["session_id"]
call(srv, "POST", f"/v1/sessions/{gone}/turns", token=A,
     body={"turn": 1, "question_id": b["next_question"]["question"]["id"], "response_text": "hello"})
s, b, _ = call(srv, "POST", "/v1/sessions", token=A, body={"participant_ref": "KEEP-1"})
kept = b["session_id"]
s, b, _ = call(srv, "POST", "/v1/participant-deletions", token=A, body={"participant_ref": "DEL-1"})
problem("a clinician may not delete a participant", s, b, 403)
s, b, _ = call(srv, "POST", "/v1/participant-deletions", token=ADMIN, body={"participant_ref": "DEL-1"})
check("an admin deletes a participant", s == 200 and b["deleted"]["sessions"] == 1 and b["deleted"]["turns"] == 1,
      str((s, b)))
schema_ok("participant deletion", b, "ParticipantDeleted")
s, b, _ = call(srv, "POST", "/v1/participant-deletions", token=ADMIN, body={})
problem("a deletion needs participant_ref", s, b, 400)
s, b, _ = call(srv, "GET", f"/v1/sessions/{gone}", token=A)
problem("a deleted session is gone", s, b, 404)
s, b, _ = call(srv, "GET", f"/v1/sessions/{kept}", token=A)
check("other participants' sessions stay", s == 200, str(s))
with sqlite3.connect(DB) as db:
    left = db.execute("SELECT count(*) FROM sessions WHERE participant_ref = 'DEL-1'").fetchone()[0]
    check("nothing of the participant is left in the file", left == 0, str(left))
    action, detail = db.execute("SELECT action, detail FROM audit_log ORDER BY id DESC LIMIT 1").fetchone()
    check("the deletion is audited without the reference", action == "participant.delete"
          and gone in detail and "DEL-1" not in detail, str((action, detail)))
srv.stop()

# ---------------------------------------------------------------- tokens that expire
r = run(SERVER, "token", "create", "--db", DB, "--role", "clinician", "--expires", "30d", "--json")
made = json.loads(r.stdout) if r.returncode == 0 else {}
check("token create --expires 30d", r.returncode == 0 and made.get("expires_ms", 0) > made.get("created_ms", 0)
      + 29 * 86400000, r.stdout + r.stderr)
r = run(SERVER, "token", "create", "--db", DB, "--role", "clinician", "--expires", "soon")
check("--expires names what it expects", r.returncode == 1 and "followed by d, h or m" in r.stderr, r.stderr)
r = run(SERVER, "token", "list", "--db", DB)
check("token list shows expiry", r.returncode == 0 and r.stdout.startswith("ID\tROLE\tSTATUS\tEXPIRES\tLABEL")
      and "never" in r.stdout, r.stdout)

# ---------------------------------------------------------------- rate limit
srv = Server(DB, "--rate", "1", "--burst", "3")
statuses = []
for i in range(5):
    s, b, r = call(srv, "GET", "/v1/questions", token=B)
    statuses.append((s, r.getheader("Retry-After")))
check("rate limit gives 429 with Retry-After", statuses[3][0] == 429 and statuses[3][1] is not None
      and all(x[0] == 200 for x in statuses[:3]), str(statuses))
s, b, _ = call(srv, "GET", "/v1/questions", token=A)
check("rate limits are per token", s == 200)
# Failed authentications per address: 20 at once (docs/server.md).
statuses = []
for i in range(21):
    s, b, r = call(srv, "GET", "/v1/questions", token=f"scr_guess{i}")
    statuses.append((s, r.getheader("Retry-After")))
check("failed sign-ins are limited per address: 429 with Retry-After",
      all(x[0] == 401 for x in statuses[:20]) and statuses[20][0] == 429
      and statuses[20][1] is not None, str(statuses))
s, b, _ = call(srv, "GET", "/v1/questions", token=A)
check("the address waits, even with a valid token", s == 429, str(s))
srv.stop()

# ---------------------------------------------------------------- connection cap and probe reserve
# A read timeout longer than the checks below: the idle connections must hold
# their slots throughout (at the default 10 s, on a loaded machine, the first
# ones timed out while the probes were still being retried, and a probe found
# room again).
srv = Server(DB, "--max-connections", "2", "--read-timeout-ms", "60000")
idle = [socket.create_connection(("127.0.0.1", srv.port)) for _ in range(2)]
time.sleep(0.3)
s, b, _ = call(srv, "GET", "/healthz")
check("at the connection cap /healthz still answers (probe reserve)", s == 200, str((s, b)))
s, b, _ = call(srv, "GET", "/readyz")
check("at the connection cap /readyz still answers (probe reserve)", s == 200, str((s, b)))
s, b, _ = call(srv, "GET", "/v1/questions", token=A)
problem("at the connection cap other requests get 503", s, b, 503)
more = [socket.create_connection(("127.0.0.1", srv.port)) for _ in range(8)]
# Until the server has accepted them all (slower on a loaded machine), a probe
# may still find room in the reserve: ask again for up to 10 s.
for _ in range(100):
    time.sleep(0.1)
    st, body = raw_request(srv, b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
    if st == 503:
        break
check("over the cap and the reserve, /healthz gets 503", st == 503, str((st, body)))
for c in idle + more:
    c.close()
srv.stop()

# ---------------------------------------------------------------- TLS
cert, key = f"{TMP}/cert.pem", f"{TMP}/key.pem"
r = run("openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", cert,
        "-days", "1", "-subj", "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1")
check("test certificate", r.returncode == 0, r.stderr)
srv = Server(DB, tls=(cert, key))
s, b, _ = call(srv, "GET", "/healthz")
check("HTTPS healthz", s == 200)
s, b, _ = call(srv, "GET", "/v1/questions", token=A)
check("HTTPS API", s == 200)
plain = http.client.HTTPConnection("127.0.0.1", srv.port, timeout=5)
try:
    plain.request("GET", "/healthz")
    plain.getresponse()
    check("plain HTTP to the TLS port fails", False)
except (http.client.HTTPException, ConnectionError, OSError):
    check("plain HTTP to the TLS port fails", True)


def tls_handshake(max_version, port=None):
    """Whether a client limited to `max_version` (down to TLS 1.0, at OpenSSL's
    security level 0 so that the client side allows it) completes a handshake
    with the server on `port` (default: srv's)."""
    warnings.simplefilter("ignore", DeprecationWarning)  # TLS 1.0 and 1.1 are, which is the point
    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_CLIENT)
    ctx.check_hostname, ctx.verify_mode = False, ssl.CERT_NONE
    ctx.set_ciphers("DEFAULT:@SECLEVEL=0")
    ctx.minimum_version, ctx.maximum_version = ssl.TLSVersion.TLSv1, max_version
    try:
        with socket.create_connection(("127.0.0.1", port or srv.port), timeout=5) as sock:
            with ctx.wrap_socket(sock):
                return True
    except (ssl.SSLError, OSError):
        return False


# The control: the same client completes a TLS 1.1 handshake with a server
# that allows it (openssl s_server), so a refusal below is the server's.
with socket.socket() as probe:
    probe.bind(("127.0.0.1", 0))
    legacy_port = probe.getsockname()[1]
legacy = subprocess.Popen(["openssl", "s_server", "-accept", f"127.0.0.1:{legacy_port}", "-cert", cert,
                           "-key", key, "-tls1_1", "-cipher", "DEFAULT@SECLEVEL=0", "-quiet"],
                          stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
for _ in range(50):
    try:
        socket.create_connection(("127.0.0.1", legacy_port), timeout=1).close()
        break
    except OSError:
        time.sleep(0.1)
check("control: this client can speak TLS 1.1", tls_handshake(ssl.TLSVersion.TLSv1_1, legacy_port))
legacy.kill()
legacy.wait()
check("TLS 1.2 is accepted", tls_handshake(ssl.TLSVersion.TLSv1_2))
check("TLS 1.1 and 1.0 are refused", not tls_handshake(ssl.TLSVersion.TLSv1_1)
      and not tls_handshake(ssl.TLSVersion.TLSv1))
srv.stop()
r = run(SERVER, "--bundle", f"{TMP}/bundle", "--db", DB, "--listen", "127.0.0.1:0", "--tls-cert", cert)
check("TLS needs both files", r.returncode == 1 and "tls-key" in r.stderr, r.stderr)
r = run(SERVER, "--bundle", f"{TMP}/nope", "--db", DB, "--listen", "127.0.0.1:0")
check("a missing bundle is a clear error", r.returncode == 1 and "manifest" in r.stderr, r.stderr)

subprocess.run(["rm", "-rf", TMP])
finish()
