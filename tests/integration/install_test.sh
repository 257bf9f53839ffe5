#!/usr/bin/env bash
# Integration test of `cmake --install`: into a staging root (DESTDIR) under
# a temporary prefix, the binaries run from there and find the installed
# schema (not the source tree's: a damaged installed copy is what they
# report), and the bash completions
# and man pages are installed.
# Usage: install_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"
ROOT="$TMP/root"
P="$ROOT/opt/screener"
check "cmake --install" env DESTDIR="$ROOT" cmake --install "$BIN/.." --prefix /opt/screener
check "binaries installed" test -x "$P/bin/screener" -a -x "$P/bin/screener-lab" -a -x "$P/bin/screener-server"
check "schema installed" test -s "$P/share/screener/schema/questions.json"
check "bash completions installed" grep -q "complete -F _screener_lab screener-lab" \
  "$P/share/bash-completion/completions/screener-lab"
if command -v help2man >/dev/null; then
  check "man pages installed" test -s "$P/share/man/man1/screener-server.1"
fi
cd "$TMP"
check "the installed screener-lab runs with its installed schema" \
  env -u SCREENER_SCHEMA_DIR "$P/bin/screener-lab" synth --participants 4 --out "$TMP/syn"
echo '{"version": 1, "questions": "damaged"}' >"$P/share/screener/schema/questions.json"
if env -u SCREENER_SCHEMA_DIR "$P/bin/screener-lab" synth --participants 4 --out "$TMP/syn2" 2>"$TMP/err"; then
  check "a damaged installed schema is what the installed binary reads" false
else
  check "a damaged installed schema is what the installed binary reads" \
    grep -q "$P/share/screener/schema/questions.json" "$TMP/err"
fi
finish
