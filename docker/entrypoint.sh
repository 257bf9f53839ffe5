#!/usr/bin/env bash
# The container's entrypoint (docker/Dockerfile), also runnable by hand:
# on first start generates and imports the default synthetic cohort and
# trains the default bundle into $SCREENER_DATA (progress in the log),
# creates a clinician token ($SCREENER_DATA/clinician.token, mode 600),
# then replaces itself with screener-server (exec: the server is PID 1 in
# the container and gets SIGTERM directly).
# Environment: SCREENER_DATA (default /data), SCREENER_BIN (default
# /opt/screener/build/bin), SCREENER_SEED (default 20190804),
# SCREENER_LISTEN (default 0.0.0.0:8080: every interface of the
# container), SCREENER_THREADS (default 4), SCREENER_PARTICIPANTS (cohort
# size, default the generator's), SCREENER_TRAIN_ARGS (extra words for
# screener-lab train, e.g. "--profile quick" in tests).
set -euo pipefail
DATA=${SCREENER_DATA:-/data}
BIN=${SCREENER_BIN:-/opt/screener/build/bin}
SEED=${SCREENER_SEED:-20190804}
LAB="$BIN/screener-lab"
log() { echo "entrypoint: $*" >&2; }

mkdir -p "$DATA"
if [ ! -f "$DATA/cohort/transcripts.jsonl" ]; then
  log "first start: generating the synthetic cohort (seed $SEED) in $DATA/cohort"
  synth=(synth --seed "$SEED" --out "$DATA/cohort-raw")
  [ -n "${SCREENER_PARTICIPANTS:-}" ] && synth+=(--participants "$SCREENER_PARTICIPANTS")
  "$LAB" "${synth[@]}" >&2
  "$LAB" import "$DATA/cohort-raw/transcripts.jsonl" --labels "$DATA/cohort-raw/labels.csv" \
    --out "$DATA/cohort" >&2
fi
if [ ! -f "$DATA/bundle/manifest.json" ]; then
  log "first start: training the bundle (seed $SEED) in $DATA/bundle; this takes minutes"
  start=$(date +%s)
  # shellcheck disable=SC2086 # SCREENER_TRAIN_ARGS is a list of words
  "$LAB" train --corpus "$DATA/cohort" --out "$DATA/bundle.partial" --seed "$SEED" --force \
    ${SCREENER_TRAIN_ARGS:-} >/dev/null
  mv "$DATA/bundle.partial" "$DATA/bundle"
  log "bundle trained in $(($(date +%s) - start)) s"
fi
DB="$DATA/screener.db"
if [ ! -s "$DATA/clinician.token" ]; then
  (umask 077 && "$BIN/screener-server" token create --db "$DB" --role clinician \
    --label entrypoint | awk '{print $NF}' >"$DATA/clinician.token")
  log "created a clinician token in $DATA/clinician.token"
fi
LISTEN=${SCREENER_LISTEN:-0.0.0.0:8080}
log "starting screener-server on $LISTEN"
exec "$BIN/screener-server" --bundle "$DATA/bundle" --db "$DB" --listen "$LISTEN" \
  --threads "${SCREENER_THREADS:-4}"
