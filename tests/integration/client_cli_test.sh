#!/usr/bin/env bash
# Integration test of the `screener` client against a real screener-server on
# a loopback port, with tiny bundles trained here: simulate (one participant
# and --all), interview driven through a pipe, sessions list/show/export (the
# export re-imported by screener-lab), offline replay through the same and
# through another bundle, HTTPS with --cacert / --insecure, and the error
# exits (bad token 1, unreachable 3, bad URL 2).
# Usage: client_cli_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
LAB="$BIN/screener-lab"
SERVER="$BIN/screener-server"
CLI="$BIN/screener"
TMP=$(mktemp -d)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  rm -rf "$TMP"
}
trap cleanup EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"
json_ok() {  # json_ok NAME FILE PYTHON: assertions on d = the file's JSON
  local name=$1 file=$2 code=$3
  if /usr/bin/python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
$code" "$file" 2>"$TMP/pyerr"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: $name"; cat "$TMP/pyerr"; fi
}
start_server() {  # start_server NAME ARGS... : sets PORT
  local name=$1
  shift
  "$SERVER" "$@" --listen 127.0.0.1:0 --threads 2 >"$TMP/$name.out" 2>"$TMP/$name.log" &
  PIDS+=($!)
  for _ in $(seq 1 100); do
    if grep -q "^listening on" "$TMP/$name.out" 2>/dev/null; then break; fi
    sleep 0.1
  done
  PORT=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$TMP/$name.out")
  if [ -z "$PORT" ]; then echo "server $name did not start:"; cat "$TMP/$name.log"; exit 1; fi
}

# ---------------------------------------------------------------- setup
run 0 "synth" "$LAB" synth --participants 10 --mci-fraction 0.4 --seed 3 --out "$TMP/raw"
run 0 "import" "$LAB" import "$TMP/raw/transcripts.jsonl" --labels "$TMP/raw/labels.csv" --out "$TMP/c"
TRAIN=(train --corpus "$TMP/c" --profile quick --episodes 2 --simulator-hidden 16 --dqn-hidden 16 --quiet)
# Seed 7: a bundle whose agent does not say goodbye within the interview's
# three answers below (training is deterministic), so the pipe reaches EOF.
run 0 "train bundle" "$LAB" "${TRAIN[@]}" --out "$TMP/bundle" --seed 7
run 0 "train another bundle" "$LAB" "${TRAIN[@]}" --out "$TMP/bundle2"
DB="$TMP/screener.db"
"$SERVER" token create --db "$DB" --role clinician --label client-test >"$TMP/token.out"
TOKEN=$(awk '{w=$NF} END {print w}' "$TMP/token.out")
run 0 "token create --json" "$SERVER" token create --db "$DB" --role admin --label json-test --json
json_ok "token create --json gives the token as a field" "$TMP/out" "
assert set(d) == {'id', 'role', 'label', 'status', 'created_ms', 'revoked_ms', 'expires_ms', 'token'}, d
assert d['expires_ms'] is None, d
assert d['role'] == 'admin' and d['label'] == 'json-test' and d['status'] == 'active', d
assert d['token'].startswith('scr_') and isinstance(d['id'], int), d
"
ADMIN_ID=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['id'])" "$TMP/out")
run 0 "token revoke" "$SERVER" token revoke --db "$DB" --id "$ADMIN_ID"
run 0 "token list" "$SERVER" token list --db "$DB"
check "token list has a header" bash -c "head -1 '$TMP/out' | grep -qx 'ID.ROLE.STATUS.EXPIRES.LABEL'"
check "token list has both tokens" test "$(wc -l <"$TMP/out")" -eq 3
run 0 "token list --json" "$SERVER" token list --db "$DB" --json
json_ok "token list --json" "$TMP/out" "
t = d['tokens']
assert [x['role'] for x in t] == ['clinician', 'admin'], t
assert t[1]['status'] == 'revoked' and t[1]['revoked_ms'] > 0 and 'token' not in t[0], t
"
start_server main --bundle "$TMP/bundle" --db "$DB"
URL="http://127.0.0.1:$PORT"
C=(--server "$URL" --token "$TOKEN")
P1=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['participants'][0]['id'])" \
  "$TMP/bundle/manifest.json")

# ---------------------------------------------------------------- simulate
run 0 "simulate one participant" "$CLI" simulate "${C[@]}" --participant "$P1" --json
cp "$TMP/out" "$TMP/sim1.json"
json_ok "simulate one: result and summary" "$TMP/sim1.json" "
assert len(d['results']) == 1 and d['results'][0]['participant'] == '$P1'
r = d['results'][0]
assert r['label'] in ('MCI', 'NL') and 0 <= r['p_mci'] <= 1 and r['turns'] >= 2
assert r['end_reason'] in ('goodbye', 'budget')
assert r['answers'] == r['turns'] and isinstance(r['early_stop'], bool), r
assert r['stop_advised_at'] is None or 1 <= r['stop_advised_at'] <= r['answers'], r
assert set(d['summary']) == {'participants', 'labelled', 'accuracy', 'auc', 'mean_turns'}
assert d['summary']['auc'] is None  # one participant: one class
"
run 0 "simulate --all" "$CLI" simulate "${C[@]}" --all --turns 6 --json
cp "$TMP/out" "$TMP/simall.json"
json_ok "simulate --all: summary" "$TMP/simall.json" "
s = d['summary']
assert set(s) == {'participants', 'labelled', 'accuracy', 'auc', 'mean_turns'}, s
assert s['participants'] == 10 and s['labelled'] == 10, s
assert isinstance(s['auc'], float) and 0 <= s['auc'] <= 1, s
assert 0 <= s['accuracy'] <= 1 and 2 <= s['mean_turns'] <= 7, s
assert all(r['turns'] <= 7 for r in d['results'])
assert len({r['session_id'] for r in d['results']}) == 10
"
run 0 "simulate text" "$CLI" simulate "${C[@]}" --participant "$P1" --turns 2
check "simulate text has the summary" grep -q "^summary: 1 participants" "$TMP/out"
run 2 "simulate without participants" "$CLI" simulate "${C[@]}"
check "missing selection explained" err_has "give --participant ID or --all"
run 1 "simulate an unknown participant" "$CLI" simulate "${C[@]}" --participant nobody
check "unknown participant named" err_has "'nobody'"

# ---------------------------------------------------------------- interview
printf 'oh I am fine thank you, a bit tired\n\nI like to walk in the park with my dog\nmy daughter visits on sundays\n' |
  "$CLI" interview "${C[@]}" --participant-ref INT-1 --json >"$TMP/iv.json" 2>"$TMP/iv.err" &&
  pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: interview"; cat "$TMP/iv.err"; }
json_ok "interview ended at eof" "$TMP/iv.json" "
assert d['end_reason'] != 'goodbye', ('the test bundle said goodbye before the pipe ended; '
                                      'train it with another --seed', d)
assert d['end_reason'] == 'eof' and d['status'] == 'ended', d
assert d['prediction']['turns'] == 3 and d['prediction']['label'] in ('MCI', 'NL'), d
"
check "interview shows questions and predictions" grep -q "P(MCI)" "$TMP/iv.err"
check "interview shows the answers and the advice" grep -q "from 3 answers (advice: \(stop\|continue\))" "$TMP/iv.err"
check "interview re-asks an empty line" grep -q "an empty answer is not sent" "$TMP/iv.err"
run 0 "interview with no answers" "$CLI" interview "${C[@]}" --participant-ref INT-0 --json </dev/null
json_ok "no answers: ended at eof" "$TMP/out" "
assert d['end_reason'] == 'eof' and d['status'] == 'ended' and d['prediction']['turns'] == 0, d
"
IV=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['session_id'])" "$TMP/iv.json")
run 0 "sessions show --json" "$CLI" sessions show "${C[@]}" "$IV" --json
cp "$TMP/out" "$TMP/show.json"
json_ok "interview session is ended with the 3 answers" "$TMP/show.json" "
assert d['session_id'] == '$IV' and d['status'] == 'ended' and d['mode'] == 'live', d
t = d['transcript']
assert [x['turn'] for x in t] == [1, 2, 3], t
assert t[1]['response_text'] == 'I like to walk in the park with my dog', t
"
run 0 "replay of the interview session" "$CLI" replay --db "$DB" --bundle "$TMP/bundle" --session "$IV" --json
json_ok "stored end reason is eof" "$TMP/out" "
assert d['sessions'][0]['end_reason'] == 'eof', d['sessions'][0]
"

# ---------------------------------------------------------------- sessions
run 0 "sessions list --json" "$CLI" sessions list "${C[@]}" --json
json_ok "list covers every session" "$TMP/out" "
ids = [s['session_id'] for s in d['sessions']]
assert len(ids) == 14 and len(set(ids)) == 14 and '$IV' in ids, len(ids)
assert sum(s['mode'] == 'live' for s in d['sessions']) == 2
"
run 0 "sessions list" "$CLI" sessions list "${C[@]}"
check "list table has the interview" grep -q "$IV" "$TMP/out"
run 0 "sessions show" "$CLI" sessions show "${C[@]}" "$IV"
check "show has the transcript" grep -q "my daughter visits on sundays" "$TMP/out"
run 1 "show an unknown session" "$CLI" sessions show "${C[@]}" nope
check "404 detail shown" err_has "no session nope"
run 0 "sessions export --all" "$CLI" sessions export "${C[@]}" --all --out "$TMP/export.jsonl" --json
cp "$TMP/out" "$TMP/export.json"
check "simulated sessions skipped with a note" err_has "(simulated: no text)"
check "sessions without turns skipped with a note" err_has "(no turns)"
json_ok "export summary" "$TMP/export.json" "
assert d['sessions'] == 1 and d['lines'] == 6 and len(d['skipped']) == 13, d
"
run 0 "screener-lab import of the export" "$LAB" import "$TMP/export.jsonl" --out "$TMP/reimported"
run 0 "summary of the re-import" "$LAB" summary --corpus "$TMP/reimported" --json
json_ok "re-imported corpus has the interview" "$TMP/out" "
assert d['participants'] == 1 and d['conversations'] == 1 and d['answered_turns'] == 3, d
"
SIM=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['results'][0]['session_id'])" "$TMP/sim1.json")
run 1 "export of a simulated session only" "$CLI" sessions export "${C[@]}" "$SIM" --out "$TMP/none.jsonl"
check "nothing to export explained" err_has "nothing to export"
check "nothing written" test ! -e "$TMP/none.jsonl"

# ---------------------------------------------------------------- replay
run 0 "replay --all through the same bundle" "$CLI" replay --db "$DB" --bundle "$TMP/bundle" --all --json
json_ok "same bundle: 0 differences" "$TMP/out" "
s = d['summary']
assert s['sessions'] == 14 and s['differences'] == 0 and s['identical'] == 14, s
"
run 0 "replay --all through another bundle" "$CLI" replay --db "$DB" --bundle "$TMP/bundle2" --all --json
json_ok "another bundle: differences reported" "$TMP/out" "
s = d['summary']
assert s['sessions'] == 14 and s['with_differences'] > 0 and (s['differences'] > 0 or s['diverged'] > 0), s
"
run 0 "replay text" "$CLI" replay --db "$DB" --bundle "$TMP/bundle2" --all
check "replay text summary" grep -q "^summary: 14 sessions" "$TMP/out"
run 1 "replay of a missing database" "$CLI" replay --db "$TMP/nope.db" --bundle "$TMP/bundle" --all
check "missing database named" err_has "nope.db"
check "missing database not created" test ! -e "$TMP/nope.db"
run 1 "replay of an unknown session" "$CLI" replay --db "$DB" --bundle "$TMP/bundle" --session nope
run 2 "replay without a selection" "$CLI" replay --db "$DB" --bundle "$TMP/bundle"

# ---------------------------------------------------------------- errors
run 1 "bad token" "$CLI" sessions list --server "$URL" --token scr_not_a_token
check "bad token explained" err_has "the server refused the token"
run 3 "unreachable server" "$CLI" sessions list --server http://127.0.0.1:9 --token "$TOKEN"
check "unreachable explained" err_has "cannot connect to http://127.0.0.1:9: Connection refused"
run 2 "bad URL" "$CLI" simulate --server 127.0.0.1:8080 --token "$TOKEN" --all
check "bad URL explained" err_has "--server: expected http://HOST:PORT or https://HOST:PORT"
run 2 "unknown flag" "$CLI" sessions list "${C[@]}" --bogus
check "unknown flag named" err_has "screener: error: sessions list: unknown flag '--bogus'"

# ---------------------------------------------------------------- CLI conventions
# docs/cli.md, "Conventions": the same on all three binaries.
run 2 "unknown command" "$CLI" nosuchcmd
check "unknown command named" err_has "screener: error: unknown command 'nosuchcmd'"
run 2 "unknown top-level flag" "$CLI" --bogus
check "unknown top-level flag named" err_has "screener: error: unknown flag '--bogus'"
run 2 "unknown flag before required ones" "$CLI" simulate --bogus
check "unknown flag named, not --server" err_has "screener: error: simulate: unknown flag '--bogus'"
check "no complaint about --server" bash -c "! grep -q -- '--server is required' '$TMP/err'"
run 2 "unknown sub-subcommand" "$CLI" sessions nope
check "unknown sub-subcommand named" err_has "screener: error: sessions: unknown command 'nope'"
run 2 "missing required flag" "$CLI" simulate --all
check "missing flag has the prefix" err_has "screener: error: simulate: --server is required"
run 0 "help simulate" "$CLI" help simulate
check "help simulate is simulate's help" grep -q -- "--participant" "$TMP/out"
run 0 "help sessions export" "$CLI" help sessions export
check "help of a sub-subcommand" grep -q -- "--out" "$TMP/out"
run 0 "help" "$CLI" help
check "help lists the commands" grep -q "interview" "$TMP/out"
run 2 "help of an unknown command" "$CLI" help nosuchcmd
check "help names the unknown command" err_has "screener: error: unknown command 'nosuchcmd'"
for bin in screener screener-lab screener-server; do
  run 0 "$bin --version" "$BIN/$bin" --version
  check "$bin --version: version, commit, build type" \
    grep -Eqx "$bin [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]{12}(-dirty)?|unknown), [A-Za-z]+ build\)" "$TMP/out"
  run 2 "$bin --bogus" "$BIN/$bin" --bogus
  check "$bin --bogus named" err_has "$bin: error: unknown flag '--bogus'"
  run 2 "$bin nosuchcmd" "$BIN/$bin" nosuchcmd
  check "$bin nosuchcmd named" err_has "$bin: error: unknown command 'nosuchcmd'"
done
run 2 "screener-server token create --bogus" "$SERVER" token create --bogus
check "server: unknown flag first" err_has "screener-server: error: token create: unknown flag '--bogus'"
run 0 "screener-server help token create" "$SERVER" help token create
check "server: help of token create" grep -q -- "--role" "$TMP/out"
run 2 "screener-server without --bundle" "$SERVER" --db "$TMP/x.db"
check "server: missing --bundle has the prefix" err_has "screener-server: error: --bundle and --db are required"

# ---------------------------------------------------------------- HTTPS
openssl req -x509 -newkey rsa:2048 -nodes -keyout "$TMP/key.pem" -out "$TMP/cert.pem" -days 1 \
  -subj /CN=127.0.0.1 -addext subjectAltName=IP:127.0.0.1 >/dev/null 2>&1
start_server tls --bundle "$TMP/bundle" --db "$DB" --tls-cert "$TMP/cert.pem" --tls-key "$TMP/key.pem"
TLS=(--server "https://127.0.0.1:$PORT" --token "$TOKEN")
run 0 "https with --cacert" "$CLI" sessions list "${TLS[@]}" --cacert "$TMP/cert.pem" --json
json_ok "https list" "$TMP/out" "assert len(d['sessions']) == 14"
run 1 "https without the CA" "$CLI" sessions list "${TLS[@]}"
check "certificate failure explained" err_has "certificate verify failed"
run 0 "https --insecure" "$CLI" sessions list "${TLS[@]}" --insecure
run 1 "plain http to the TLS port" "$CLI" sessions list --server "http://127.0.0.1:$PORT" --token "$TOKEN" --timeout-ms 3000

# ---------------------------------------------------------------- interview: Ctrl-C
# (last: it adds a session) While the interview waits for an answer: the
# session is ended, exit 130.
mkfifo "$TMP/iv.fifo"
"$CLI" interview "${TLS[@]}" --cacert "$TMP/cert.pem" --participant-ref INT-C --json <"$TMP/iv.fifo" >"$TMP/ivc.json" 2>"$TMP/ivc.err" &
ivpid=$!
exec 7>"$TMP/iv.fifo"
printf 'I am well thank you, I slept badly\n' >&7
for _ in $(seq 100); do grep -q "P(MCI)" "$TMP/ivc.err" && break; sleep 0.1; done
sleep 0.3 # blocked reading the second answer
kill -INT "$ivpid"
for _ in $(seq 100); do kill -0 "$ivpid" 2>/dev/null || break; sleep 0.1; done
exec 7>&- # a client that ignored Ctrl-C ends at this EOF instead (and fails below)
wait "$ivpid" && code=0 || code=$?
check "Ctrl-C exits 130" test "$code" -eq 130
json_ok "Ctrl-C ends the session" "$TMP/ivc.json" "
assert d['end_reason'] == 'interrupted' and d['status'] == 'ended', d
assert d['prediction']['turns'] == 1, d
"
check "Ctrl-C is reported, not as an error" grep -q "^screener: interrupted: session .* ended" "$TMP/ivc.err"

finish
