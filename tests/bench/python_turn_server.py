"""The screening turn served by Python, for the ratio against screener-server
(scripts/bench; docs/benchmarks.md). Flask (Debian python3-flask, threaded
development server) + PyTorch (python3-torch) + sqlite3, reading the same
bundle files.

usage: python_turn_server.py BUNDLE_DIR DB_FILE PORT TOKEN

It implements the subset of the API the load client drives
(POST /v1/sessions, POST /v1/sessions/{id}/turns, POST /v1/sessions/{id}/end)
with the same work per turn: bearer-token check against a SHA-256 in
SQLite, strict JSON validation, lexical encoding of the answer (the same
category file; word-category rates and type/token measures), scaling, the
classifier on the moving average, the state vector, the Q-network forward
(torch, one thread) with masks, and a durable insert (WAL,
synchronous=FULL) before answering.
"""
import hashlib
import json
import math
import os
import re
import secrets
import sqlite3
import struct
import sys
import threading

import numpy as np
import torch
from flask import Flask, Response, request

torch.set_num_threads(1)
BUNDLE, DB, PORT, TOKEN = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
manifest = json.load(open(os.path.join(BUNDLE, "manifest.json")))


def read(name):
    return open(os.path.join(BUNDLE, name), "rb").read()


class R:
    def __init__(self, b, magic):
        assert b[:len(magic)] == magic, magic
        self.b, self.p = b, len(magic)

    def u64(self):
        v = struct.unpack_from("<Q", self.b, self.p)[0]
        self.p += 8
        return v

    def f64(self):
        v = struct.unpack_from("<d", self.b, self.p)[0]
        self.p += 8
        return v

    def arr(self, dt):
        n = self.u64()
        a = np.frombuffer(self.b, dtype=dt, count=n, offset=self.p)
        self.p += n * np.dtype(dt).itemsize
        return a


r = R(read("scaler.bin"), b"SCRSCAL1")
sc_mean, sc_sd = r.arr("<f8"), r.arr("<f8")
r = R(read("scorer.bin"), b"SCRMCI1\n")
klen = r.u64()
r.p += klen
w_sc, b_sc = r.arr("<f8"), r.f64()
platt, pa, pb = r.u64(), r.f64(), r.f64()
r = R(read("qnet.bin"), b"SCRQNET1")
sd, na, h, mode, scale = r.u64(), r.u64(), r.u64(), r.u64(), r.f64()
ws = [torch.from_numpy(r.arr("<f4").copy()) for _ in range(6)]
qnet = torch.nn.Sequential(torch.nn.Linear(sd, h), torch.nn.ReLU(), torch.nn.Linear(h, h),
                           torch.nn.ReLU(), torch.nn.Linear(h, na))
with torch.no_grad():
    for layer, (w, b) in zip([qnet[0], qnet[2], qnet[4]], [(ws[0], ws[1]), (ws[2], ws[3]), (ws[4], ws[5])]):
        layer.weight.copy_(w.view(layer.weight.shape))
        layer.bias.copy_(b)
catalogue = json.load(open(os.path.join(os.path.dirname(__file__), "../../schema/questions.json")))
questions = catalogue["questions"]
qids = [q["id"] for q in questions]
greeting = qids.index(manifest["greeting"])
goodbye = qids.index("goodbye")
gated = {i for i, q in enumerate(questions) if q["category"] in ("confirmation", "clarification")}
topical = {i for i, q in enumerate(questions) if q["category"] in (
    "social", "activity_check", "tech", "picture", "hobbies", "occupation", "travel",
    "entertainment", "family")}
# Mean participant summary: the greeting column of every simulator's W1.
summ = np.zeros(h, dtype=np.float32)
for p in manifest["participants"]:
    b = read(p["file"])
    d, c, hh = struct.unpack_from("<QQQ", b, 8)
    w1 = np.frombuffer(b, dtype="<f4", count=hh * d, offset=32).reshape(hh, d)
    summ += w1[:, greeting]
summ /= len(manifest["participants"])
cats = json.load(open(os.path.join(BUNDLE, "encoder/lexical-categories.json")))["categories"]
cat_words = [set(w for w in c["words"] if " " not in w) for c in cats]
dim = len(sc_mean)
T = manifest["environment"]["max_turns"]
thr = manifest["environment"]["confidence_threshold"]
WORD = re.compile(r"[a-z']+")


def encode(text):
    toks = WORD.findall(text.lower())
    n = max(1, len(toks))
    v = np.zeros(dim)
    for i, ws_ in enumerate(cat_words[:dim]):
        v[i] = sum(1 for t in toks if t in ws_) / n
    types = len(set(toks))
    extra = [types / n, len(toks), sum(len(t) for t in toks) / n,
             n ** (types ** -0.165) if types else 0, 100 * math.log(n) / max(1e-9, 1 - 1 / max(1, types))]
    for j, x in enumerate(extra):
        if len(cat_words) + j < dim:
            v[len(cat_words) + j] = x
    sdv = np.where(sc_sd > 0, sc_sd, 1)
    return np.where(sc_sd > 0, (v - sc_mean) / sdv, 0).astype(np.float32)


def p_mci(avg):
    d = float(np.dot(w_sc, avg) + b_sc)
    if platt:
        return 1 / (1 + math.exp(pa * d + pb))
    return 1 / (1 + math.exp(-d))


db_lock = threading.Lock()
db = sqlite3.connect(DB, check_same_thread=False, isolation_level=None)
db.execute("PRAGMA journal_mode=WAL")
db.execute("PRAGMA synchronous=FULL")
db.execute("CREATE TABLE IF NOT EXISTS tokens(sha TEXT PRIMARY KEY)")
db.execute("CREATE TABLE IF NOT EXISTS turns(session TEXT, turn INTEGER, question TEXT, text TEXT,"
           " vec BLOB, p REAL, tau INTEGER, PRIMARY KEY(session, turn))")
db.execute("INSERT OR IGNORE INTO tokens VALUES(?)", (hashlib.sha256(TOKEN.encode()).hexdigest(),))
sessions = {}
app = Flask(__name__)


def problem(code, detail):
    return Response(json.dumps({"type": "about:blank", "title": "error", "status": code,
                                "detail": detail}), code, mimetype="application/problem+json")


def authorised():
    a = request.headers.get("Authorization", "")
    if not a.startswith("Bearer "):
        return False
    sha = hashlib.sha256(a[7:].encode()).hexdigest()
    with db_lock:
        return db.execute("SELECT 1 FROM tokens WHERE sha=?", (sha,)).fetchone() is not None


def next_question(s):
    if s["done"]:
        return {"done": True}
    if s["answered"] == 0:
        return {"done": False, "turn": 1, "question": {"id": qids[greeting]}}
    state = np.concatenate([s["last"], s["sum"] / s["n"], summ,
                            [1 - s["p"], s["p"], s["tau"] / T]]).astype(np.float32)
    with torch.no_grad():
        q = qnet(torch.from_numpy(state).unsqueeze(0))[0].numpy() / scale
    mask = np.ones(na, dtype=bool)
    for a in s["asked"]:
        mask[a] = False
    if not s["unlocked"]:
        for a in gated:
            mask[a] = False
    mask[goodbye] = True
    a = int(np.argmax(np.where(mask, q, -np.inf)))
    s["pending"] = a
    return {"done": False, "turn": s["answered"] + 1, "question": {"id": qids[a]}}


@app.post("/v1/sessions")
def create():
    if not authorised():
        return problem(401, "bad token")
    body = request.get_json(silent=True)
    if not isinstance(body, dict) or not isinstance(body.get("participant_ref"), str):
        return problem(400, "participant_ref required")
    sid = secrets.token_hex(16)
    s = {"answered": 0, "done": False, "asked": set(), "unlocked": False, "sum": np.zeros(dim),
         "n": 0, "p": 0.5, "tau": 0, "last": np.zeros(dim, dtype=np.float32), "pending": greeting,
         "lock": threading.Lock()}
    sessions[sid] = s
    return Response(json.dumps({"session_id": sid, "next_question": next_question(s)}), 201,
                    mimetype="application/json")


@app.post("/v1/sessions/<sid>/turns")
def turn(sid):
    if not authorised():
        return problem(401, "bad token")
    s = sessions.get(sid)
    if s is None:
        return problem(404, "no session")
    body = request.get_json(silent=True)
    if not isinstance(body, dict) or set(body) - {"turn", "question_id", "response_text"}:
        return problem(400, "bad body")
    if not isinstance(body.get("turn"), int) or not isinstance(body.get("question_id"), str):
        return problem(400, "bad types")
    text = body.get("response_text", "")
    with s["lock"]:
        if s["done"] or body["turn"] != s["answered"] + 1 or body["question_id"] != qids[s["pending"]]:
            return problem(409, "conflict")
        v = encode(text)
        q = s["pending"]
        s["last"] = v
        s["sum"] = s["sum"] + v
        s["n"] += 1
        s["p"] = p_mci(s["sum"] / s["n"])
        s["asked"].add(q)
        if q in topical:
            s["unlocked"] = True
        if s["answered"] > 0:
            if max(s["p"], 1 - s["p"]) >= thr:
                s["tau"] += 1
        s["answered"] += 1
        if q == goodbye or s["answered"] - 1 >= T:
            s["done"] = True
        with db_lock:
            db.execute("BEGIN")
            db.execute("INSERT INTO turns VALUES(?,?,?,?,?,?,?)",
                       (sid, body["turn"], body["question_id"], text, v.tobytes(), s["p"], s["tau"]))
            db.execute("COMMIT")
        out = {"turn": body["turn"], "prediction": {"p_mci": s["p"], "tau": s["tau"]},
               "next_question": next_question(s)}
    return Response(json.dumps(out), 200, mimetype="application/json")


@app.post("/v1/sessions/<sid>/end")
def end(sid):
    if not authorised():
        return problem(401, "bad token")
    if sessions.pop(sid, None) is None:
        return problem(404, "no session")
    return Response(json.dumps({"status": "ended"}), 200, mimetype="application/json")


@app.get("/healthz")
def healthz():
    return Response('{"status":"ok"}', 200, mimetype="application/json")


if __name__ == "__main__":
    import logging
    from werkzeug.serving import WSGIRequestHandler
    WSGIRequestHandler.protocol_version = "HTTP/1.1"  # keep-alive, as the load client expects
    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    print(f"listening on 127.0.0.1:{PORT}", flush=True)
    app.run(host="127.0.0.1", port=PORT, threaded=True, request_handler=WSGIRequestHandler)
