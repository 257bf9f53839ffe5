"""The screening turn served by Python, for the ratio against screener-server
(scripts/bench; docs/benchmarks.md). Flask (Debian python3-flask, threaded
development server) + NumPy + sqlite3, reading the same bundle files.

usage: python_turn_server.py BUNDLE_DIR DB_FILE PORT TOKEN

It implements the subset of the API the load client drives
(POST /v1/sessions, POST /v1/sessions/{id}/turns, POST /v1/sessions/{id}/end)
with the same work per turn as the bundle's runtime (models/runtime): a
bearer-token check against a SHA-256 in SQLite, strict JSON validation,
lexical encoding of the answer (the same category file; word-category rates
and type/token measures), scaling, the answer model (the answer's score
against its question, the evidence, the calibrated P(MCI)), the confidence
streak and the stop rule's advice, the outlook's range over the questions
the policy would ask next (the same moments and quantiles), the next
question and its candidates by the served policy (ranked: the bundle's
fixed order under the category masks), and a durable insert (WAL,
synchronous=FULL) before answering. Only bundles that serve `ranked` are
supported. The encoder is an approximation of the lexical encoder (single
words and prefixes of the same categories and the same 11 measures; no
phrases, suffixes or except lists), so its P(MCI) is near, not equal to,
screener-server's; the work per turn is of the same kind and size.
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
from flask import Flask, Response, request

BUNDLE, DB, PORT, TOKEN = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
manifest = json.load(open(os.path.join(BUNDLE, "manifest.json")))
if manifest["policy"]["served"] != "ranked":
    sys.exit(f"python_turn_server.py: the bundle serves {manifest['policy']['served']!r}; "
             "only 'ranked' is implemented here (train with --policy ranked)")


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

    def at_end(self):
        return self.p == len(self.b)


r = R(read("scaler.bin"), b"SCRSCAL1")
sc_mean, sc_sd = r.arr("<f8"), r.arr("<f8")
# The answer model (models/agent/answer_model.h).
r = R(read("answer_model.bin"), b"SCRANSW1")
dim, nq = r.u64(), r.u64()
q_mean, q_sd, direction, mu0, mu1, noise = (r.arr("<f8") for _ in range(6))
q_mean, q_sd = q_mean.reshape(nq, dim), q_sd.reshape(nq, dim)
mu = (mu0, mu1)
tau2, prior, cal_a, cal_b = r.f64(), r.f64(), r.f64(), r.f64()
spread_k = r.f64() if not r.at_end() else 1.0
HERMITE_X = np.array([-3.4361591188377376, -2.5327316742327897, -1.7566836492998818,
                      -1.0366108297895136, -0.3429013272237046, 0.3429013272237046,
                      1.0366108297895136, 1.7566836492998818, 2.5327316742327897,
                      3.4361591188377376])
HERMITE_W = np.array([7.640432855232621e-06, 0.0013436457467812327, 0.033874394455481063,
                      0.2401386110823147, 0.6108626337353258, 0.6108626337353258,
                      0.2401386110823147, 0.033874394455481063, 0.0013436457467812327,
                      7.640432855232621e-06])
catalogue = json.load(open(os.path.join(os.path.dirname(__file__), "../../schema/questions.json")))
questions = catalogue["questions"]
qids = [q["id"] for q in questions]
greeting = qids.index(manifest["greeting"])
goodbye = qids.index("goodbye")
gated = {i for i, q in enumerate(questions) if q["category"] in ("confirmation", "clarification")}
topical = {i for i, q in enumerate(questions) if q["category"] in (
    "social", "activity_check", "tech", "picture", "hobbies", "occupation", "travel",
    "entertainment", "family")}
cats = json.load(open(os.path.join(BUNDLE, "encoder/lexical-categories.json")))["categories"]
by_name = {c["name"]: c for c in cats}


def members(c, seen=()):
    words = set(c.get("words", []))
    for inc in c.get("includes", []):
        if inc not in seen:
            words |= members(by_name[inc], seen + (c["name"],))
    return words


# Single words and "remember*" prefixes per category (phrases, suffixes,
# digits and except lists are left out: the approximation of the lexical
# encoder noted in the module comment).
cat_words = [{w for w in members(c) if " " not in w and not w.endswith("*")} for c in cats]
cat_prefixes = [tuple(w[:-1] for w in members(c) if w.endswith("*")) for c in cats]
um = next(i for i, c in enumerate(cats) if c["name"] == "filler_um")
uh = next(i for i, c in enumerate(cats) if c["name"] == "filler_uh")
T = manifest["environment"]["max_turns"]
thr = manifest["environment"]["confidence_threshold"]
stop_min, stop_conf = manifest["stop_rule"]["min_answers"], manifest["stop_rule"]["confidence"]
WORD = re.compile(r"[a-z']+")


def encode(text):
    """The lexical encoder's 11 measures and its category rates
    (models/text/lexical_encoder.h), with the matching approximated."""
    toks = WORD.findall(text.lower())
    n = len(toks)
    v = np.zeros(dim)
    if n:
        counts = [sum(1 for t in toks if t in ws or (ps and t.startswith(ps)))
                  for ws, ps in zip(cat_words, cat_prefixes)]
        matched = sum(1 for t in toks if any(t in ws for ws in cat_words))
        types = len(set(toks))
        once = sum(1 for t in set(toks) if toks.count(t) == 1)
        once = once - 1 if once == types else once
        windows = [len(set(toks[i:i + 10])) / 10 for i in range(n - 9)] or [types / n]
        bigrams = list(zip(toks, toks[1:]))
        measures = [math.log1p(n), sum(len(t) for t in toks) / n, sum(len(t) > 6 for t in toks) / n,
                    matched / n, types / n, sum(windows) / len(windows), n ** (types ** -0.165),
                    100 * math.log(n) / max(1e-9, 1 - once / types),
                    sum(a == b for a, b in bigrams) / n,
                    sum(bigrams[i] in bigrams[:i] for i in range(len(bigrams))) / max(1, n - 1),
                    counts[um] / (counts[um] + counts[uh]) if counts[um] + counts[uh] else 0.0]
        v[:len(measures)] = measures
        v[len(measures):len(measures) + len(counts)] = np.array(counts) / n
    sdv = np.where(sc_sd > 0, sc_sd, 1)
    return np.where(sc_sd > 0, (v - sc_mean) / sdv, 0).astype(np.float32)


def logistic(x):
    return 1 / (1 + math.exp(-x)) if x >= 0 else math.exp(x) / (1 + math.exp(x))


# Evidence: [answers, W, B0, B1, A0, A1] (AnswerModel::Evidence).
def add(e, q, score):
    w = 1 / noise[q]
    r0, r1 = score - mu0[q], score - mu1[q]
    return [e[0] + 1, e[1] + w, e[2] + w * r0, e[3] + w * r1, e[4] + w * r0 * r0, e[5] + w * r1 * r1]


def log_odds(e):
    shrink = tau2 / (1 + tau2 * e[1])
    return prior - 0.5 * (e[5] - shrink * e[3] ** 2) + 0.5 * (e[4] - shrink * e[2] ** 2)


def p_mci(e):
    return logistic(cal_a * log_odds(e) + cal_b)


def entropy(p):
    return 0.0 if p <= 0 or p >= 1 else -(p * math.log(p) + (1 - p) * math.log(1 - p))


def expected_information(e, q):
    p = p_mci(e)
    denom = 1 + tau2 * e[1]
    spread = math.sqrt(2 * (noise[q] + tau2 / denom))
    w = 1 / noise[q]
    shrink = tau2 / (1 + tau2 * (e[1] + w))
    expected = 0.0
    for c, weight in ((0, 1 - p), (1, p)):
        if weight <= 0:
            continue
        s = mu[c][q] + tau2 * e[2 + c] / denom + spread * HERMITE_X
        ll = []
        for k in (0, 1):
            rr = s - mu[k][q]
            ll.append(-0.5 * (e[4 + k] + w * rr * rr - shrink * (e[2 + k] + w * rr) ** 2))
        z = np.abs(cal_a * (prior + ll[1] - ll[0]) + cal_b)
        t = np.exp(-z)
        expected += weight * float(np.sum(HERMITE_W * (np.log1p(t) + z * t / (1 + t)))) / math.sqrt(math.pi)
    return entropy(p) - expected


EMPTY = [0, 0.0, 0.0, 0.0, 0.0, 0.0]
ranked = sorted(range(nq), key=lambda q: (-expected_information(EMPTY, q), q))
ranked_value = {q: expected_information(EMPTY, q) for q in ranked}


def normal_cdf(x, mean, var):
    if var <= 0:
        return 1.0 if x >= mean else 0.0
    return 0.5 * math.erfc(-(x - mean) / math.sqrt(2 * var))


def normal_pdf(x, mean, var):
    return 0.0 if var <= 0 else math.exp(-(x - mean) ** 2 / (2 * var)) / math.sqrt(2 * math.pi * var)


def mixture_quantile(m, w, q):
    lo = min(m[0][0], m[1][0]) - 9 * math.sqrt(max(m[0][1], m[1][1])) - 1e-9
    hi = max(m[0][0], m[1][0]) + 9 * math.sqrt(max(m[0][1], m[1][1])) + 1e-9
    x = (1 - w) * m[0][0] + w * m[1][0]
    for _ in range(100):
        if hi - lo <= 1e-12:
            break
        f = (1 - w) * normal_cdf(x, *m[0]) + w * normal_cdf(x, *m[1]) - q
        if f < 0:
            lo = x
        else:
            hi = x
        d = (1 - w) * normal_pdf(x, *m[0]) + w * normal_pdf(x, *m[1])
        nxt = x - f / d if d > 0 else 0.5 * (lo + hi)
        if not (lo < nxt < hi):
            nxt = 0.5 * (lo + hi)
        done = abs(nxt - x) < 1e-12
        x = nxt
        if done:
            break
    return x


def outlook(e, cand, ahead, coverage=0.8):
    p = p_mci(e)
    if ahead <= 0 or not cand:
        return p, p
    n = len(cand)
    m = min(ahead, n)
    mean_w = sum(1 / noise[q] for q in cand) / n
    mean_wd = sum((mu1[q] - mu0[q]) / noise[q] for q in cand) / n
    shrink = tau2 / (1 + tau2 * (e[1] + m * mean_w))
    delta = e[3] - e[2] - m * mean_wd
    base = prior - 0.5 * (e[5] - e[4]) + 0.5 * shrink * delta * (e[3] + e[2])
    post_var = tau2 / (1 + tau2 * e[1])
    fpc = (n - m) / (n - 1) if n > 1 else 0.0
    moments = []
    for c, sign in ((0, -1.0), (1, 1.0)):
        b = tau2 * e[2 + c] / (1 + tau2 * e[1])
        e_beta = e_x = e_x2 = e_noise = 0.0
        for q in cand:
            d = mu1[q] - mu0[q]
            beta = (d + shrink * delta) / noise[q]
            x = beta * (sign * d / 2 + b)
            e_beta += beta / n
            e_x += x / n
            e_x2 += x * x / n
            e_noise += beta * beta * noise[q] / n
        var = (m * e_noise + m * max(0.0, e_x2 - e_x * e_x) * fpc + post_var * (m * e_beta) ** 2)
        moments.append((base + m * e_x, var * spread_k * spread_k))
    tail = (1 - coverage) / 2
    return (logistic(cal_a * mixture_quantile(moments, p, tail) + cal_b),
            logistic(cal_a * mixture_quantile(moments, p, 1 - tail) + cal_b))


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


def allowed(s):
    return [q for q in ranked if q not in s["asked"] and q != goodbye and
            (s["unlocked"] or q not in gated)]


def next_question(s):
    if s["done"]:
        return {"done": True}
    if s["answered"] == 0:
        return {"done": False, "turn": 1, "question": {"id": qids[greeting]}}
    top = allowed(s)[:3]
    s["pending"] = top[0]
    return {"done": False, "turn": s["answered"] + 1, "question": {"id": qids[top[0]]},
            "policy": "ranked", "value_kind": "expected_information",
            "candidates": [{"question_id": qids[q], "value": ranked_value[q]} for q in top],
            "masked_categories": [] if s["unlocked"] else ["confirmation", "clarification"]}


def prediction(s):
    p = p_mci(s["e"])
    ahead = min(max(0, T + 1 - s["e"][0]), len(allowed(s)))
    low, high = outlook(s["e"], allowed(s)[:ahead], ahead)
    return {"turns": s["answered"], "label": "MCI" if p >= 0.5 else "NL", "p_mci": p, "p_nl": 1 - p,
            "answers": s["e"][0], "tau": s["tau"], "confident_streak": s["tau"],
            "early_stop": s["e"][0] >= stop_min and max(p, 1 - p) >= stop_conf,
            "p_mci_low": low, "p_mci_high": high, "outlook_answers": ahead}


@app.post("/v1/sessions")
def create():
    if not authorised():
        return problem(401, "bad token")
    body = request.get_json(silent=True)
    if not isinstance(body, dict) or not isinstance(body.get("participant_ref"), str):
        return problem(400, "participant_ref required")
    sid = secrets.token_hex(16)
    s = {"answered": 0, "done": False, "asked": set(), "unlocked": False, "e": list(EMPTY),
         "tau": 0, "pending": greeting, "lock": threading.Lock()}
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
        score = float(np.dot(direction, (v - q_mean[q]) / q_sd[q]))
        s["e"] = add(s["e"], q, score)
        p = p_mci(s["e"])
        s["asked"].add(q)
        if q in topical:
            s["unlocked"] = True
        s["tau"] = s["tau"] + 1 if max(p, 1 - p) >= thr else 0
        s["answered"] += 1
        if s["answered"] - 1 >= T:
            s["done"] = True
        with db_lock:
            db.execute("BEGIN")
            db.execute("INSERT INTO turns VALUES(?,?,?,?,?,?,?)",
                       (sid, body["turn"], body["question_id"], text, v.tobytes(), p, s["tau"]))
            db.execute("COMMIT")
        out = {"turn": body["turn"], "prediction": prediction(s), "next_question": next_question(s)}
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
