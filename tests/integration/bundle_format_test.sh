#!/usr/bin/env bash
# Integration test of bundle formats at start-up: `screener-lab version
# --bundle-format` reports the build's format; screener-server refuses a
# bundle of another format naming both; scripts/retire-old-bundle (run by
# scripts/serve before it retrains a missing bundle) moves such a bundle
# aside and leaves a current one alone. Manifests are written by hand: the
# format is checked before anything else, so no training is needed.
# Usage: bundle_format_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
LAB="$BIN/screener-lab"
RETIRE="$SRC/scripts/retire-old-bundle"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"

run 0 "version --bundle-format" "$LAB" version --bundle-format
FORMAT=$(cat "$TMP/out")
check "format is a positive integer" bash -c "[[ '$FORMAT' =~ ^[1-9][0-9]*$ ]]"
check "format is the one the schema describes" /usr/bin/python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
assert s['properties']['format_version']['const'] == int(sys.argv[2])
" "$SRC/schema/bundle-manifest.schema.json" "$FORMAT"
run 0 "version" "$LAB" version
check "version names the format" grep -qx "bundle format $FORMAT" "$TMP/out"

OLD=$((FORMAT - 1))
mkdir -p "$TMP/data/bundle"
printf '{\n  "format_version": %d,\n  "bundle_id": "0123456789abcdef"\n}\n' "$OLD" \
  >"$TMP/data/bundle/manifest.json"

# The server refuses it, naming both formats and the file.
run 1 "server refuses an old bundle" "$BIN/screener-server" --bundle "$TMP/data/bundle" \
  --db "$TMP/data/screener.db" --listen 127.0.0.1:0
check "both formats named" err_has "bundle format $OLD in $TMP/data/bundle/manifest.json; this build reads format $FORMAT: retrain it"

# retire-old-bundle moves it aside (scripts/serve then retrains it).
run 0 "retire an old bundle" "$RETIRE" "$TMP/data/bundle" "$LAB"
check "old bundle moved" test ! -e "$TMP/data/bundle"
ASIDE=$(find "$TMP/data" -maxdepth 1 -name "bundle.format$OLD-*" | head -n 1)
check "kept aside with its manifest" test -s "$ASIDE/manifest.json"
check "aside name carries a UTC time" bash -c "[[ '$ASIDE' =~ bundle\.format$OLD-[0-9]{8}T[0-9]{6}Z$ ]]"
check "said on stderr" err_has "is bundle format $OLD, this build reads format $FORMAT"

# A bundle of the build's format, and no bundle at all, are left alone.
mkdir -p "$TMP/data/bundle"
printf '{\n  "format_version": %d\n}\n' "$FORMAT" >"$TMP/data/bundle/manifest.json"
run 0 "keep a current bundle" "$RETIRE" "$TMP/data/bundle" "$LAB"
check "current bundle kept" test -s "$TMP/data/bundle/manifest.json"
check "nothing said" test ! -s "$TMP/err"
run 0 "no bundle" "$RETIRE" "$TMP/none" "$LAB"
check "nothing created" test ! -e "$TMP/none"

# A manifest without a readable format is of no format this build reads.
echo '{}' >"$TMP/data/bundle/manifest.json"
run 0 "retire a bundle without a format" "$RETIRE" "$TMP/data/bundle" "$LAB"
check "formatless bundle moved" bash -c "ls -d '$TMP'/data/bundle.formatunknown-* >/dev/null"
finish
