#!/usr/bin/env bash
# Integration test of the container's entrypoint (docker/entrypoint.sh), run
# directly as an unprivileged user where the test runs as root (no
# container engine here): first start generates the cohort, trains the
# bundle (quick profile) with its progress in the log and creates a mode-600
# token; the server is the process the script exec'ed into (same PID), answers
# /readyz on the address given, and stops cleanly (exit 0) on SIGTERM.
# A second start reuses everything.
# Usage: entrypoint_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d)
chmod 755 "$TMP"
PID=""
cleanup() {
  [ -n "$PID" ] && kill "$PID" 2>/dev/null || true
  rm -rf "$TMP"
}
trap cleanup EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"
AS=()
if [ "$(id -u)" -eq 0 ] && id nobody >/dev/null 2>&1; then
  AS=(setpriv --reuid=nobody --regid="$(id -g nobody)" --clear-groups)
  mkdir -p "$TMP/data" && chown nobody "$TMP/data"
fi
start() {  # start LOG: runs the entrypoint in the background, sets PID and PORT
  SCREENER_DATA="$TMP/data" SCREENER_BIN="$BIN" SCREENER_LISTEN=127.0.0.1:0 SCREENER_THREADS=2 \
    SCREENER_PARTICIPANTS=10 SCREENER_TRAIN_ARGS="--profile quick --episodes 2" \
    "${AS[@]}" "$SRC/docker/entrypoint.sh" >"$TMP/$1.out" 2>"$TMP/$1.log" &
  PID=$!
  PORT=""
  for _ in $(seq 1 1200); do
    PORT=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$TMP/$1.out")
    [ -n "$PORT" ] && break
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.25
  done
  if [ -z "$PORT" ]; then echo "entrypoint did not start the server:"; cat "$TMP/$1.log"; exit 1; fi
}
ready() { /usr/bin/python3 -c "import sys, urllib.request
sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:$PORT/readyz', timeout=5).status == 200 else 1)"; }
stop() {  # stop: SIGTERM to the entrypoint's PID; passes when it exits 0
  kill -TERM "$PID"
  local code=0
  wait "$PID" || code=$?
  PID=""
  check "SIGTERM to the entrypoint's PID stops the server cleanly (exit $code)" test "$code" -eq 0
}

start first
check "first start: cohort generated" test -s "$TMP/data/cohort/transcripts.jsonl"
check "first start: bundle trained" test -s "$TMP/data/bundle/manifest.json"
check "training progress in the log" grep -q "training the bundle" "$TMP/first.log"
check "bundle trained, with its time" grep -q "bundle trained in [0-9]* s" "$TMP/first.log"
check "token file is mode 600" test "$(stat -c %a "$TMP/data/clinician.token")" = 600
check "token file holds a token" grep -q '^scr_' "$TMP/data/clinician.token"
check "the server is the entrypoint's process (exec)" \
  bash -c "tr '\0' ' ' </proc/$PID/cmdline | grep -q '^$BIN/screener-server '"
if [ ${#AS[@]} -gt 0 ]; then
  check "runs as the unprivileged user" test "$(stat -c %U /proc/$PID)" = nobody
  check "data files belong to that user" test "$(stat -c %U "$TMP/data/screener.db")" = nobody
fi
check "/readyz answers 200" ready
stop
check "stopped cleanly" grep -q "stopped cleanly" "$TMP/first.log"

start second
check "second start trains nothing" bash -c "! grep -q 'first start' '$TMP/second.log'"
check "second start: /readyz answers 200" ready
stop
finish
