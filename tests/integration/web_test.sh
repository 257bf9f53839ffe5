#!/usr/bin/env bash
# Browser end-to-end test of the clinician's page (client/web/test/e2e/run.mjs):
# trains a tiny bundle here, then Debian's chromium (playwright-core) drives the
# real screener-server on loopback. Screenshots, the export and the measures
# go to BIN_DIR/../test-artifacts/web (listed in docs/web.md). Fails, never
# skips, when node, the npm packages, the built page or chromium are missing.
# Usage: web_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
WEB="$BIN/../web"
ART="$BIN/../test-artifacts/web"
for need in node /usr/bin/chromium "$SRC/client/web/node_modules/playwright-core" "$WEB/index.html"; do
  if ! command -v "$need" >/dev/null 2>&1 && [ ! -e "$need" ]; then
    echo "FAIL: $need is missing (scripts/build installs node and builds the page; scripts/test installs chromium)"
    echo "0 passed, 1 failed"
    exit 1
  fi
done
"$BIN/screener-lab" synth --participants 10 --mci-fraction 0.4 --seed 3 --out "$TMP/raw" >/dev/null
"$BIN/screener-lab" import "$TMP/raw/transcripts.jsonl" --labels "$TMP/raw/labels.csv" \
  --source synthetic --out "$TMP/c" >/dev/null
"$BIN/screener-lab" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --episodes 2 \
  --simulator-hidden 16 --dqn-hidden 16 --quiet >/dev/null
rm -rf "$ART"
exec node "$SRC/client/web/test/e2e/run.mjs" --server "$BIN/screener-server" --bundle "$TMP/bundle" \
  --db "$TMP/screener.db" --web-root "$WEB" --artifacts "$ART"
