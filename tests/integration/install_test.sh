#!/usr/bin/env bash
# Integration test of `cmake --install`: into a staging root (DESTDIR) under
# a temporary prefix, the binaries run from there and find the installed
# schema (not the source tree's: a damaged installed copy is what they
# report), and the bash completions
# and man pages are installed; then the Debian package (cpack), unpacked,
# runs `screener-server --version` and declares the shared libraries it needs.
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
check "the libtorch plugin installed where the binaries look" test -s "$P/lib/screener/libscreener-torch.so"
check "the installed binaries link no libtorch (they open the plugin)" \
  sh -c "! ldd '$P/bin/screener-server' '$P/bin/screener-lab' | grep -q libtorch"
check "bash completions installed" grep -q "complete -F _screener_lab screener-lab" \
  "$P/share/bash-completion/completions/screener-lab"
if command -v help2man >/dev/null; then
  check "man pages installed" test -s "$P/share/man/man1/screener-server.1"
fi
cd "$TMP"
check "the installed screener-lab runs with its installed schema" \
  env -u SCREENER_SCHEMA_DIR "$P/bin/screener-lab" synth --participants 12 --mci-fraction 0.4 --seed 5 --out "$TMP/syn"
# The libtorch DQN backend runs in the plugin: the installed screener-lab
# opens the installed plugin, and says where it looked without it.
check "the installed screener-lab imports" env -u SCREENER_SCHEMA_DIR -u SCREENER_TORCH_PLUGIN \
  "$P/bin/screener-lab" import "$TMP/syn/transcripts.jsonl" --labels "$TMP/syn/labels.csv" --out "$TMP/c"
check "the installed screener-lab trains with the installed plugin" \
  env -u SCREENER_SCHEMA_DIR -u SCREENER_TORCH_PLUGIN "$P/bin/screener-lab" train --corpus "$TMP/c" \
  --out "$TMP/bundle" --profile quick --quiet --episodes 2 --dqn-backend torch
mv "$P/lib/screener/libscreener-torch.so" "$TMP/plugin.so"
if env -u SCREENER_SCHEMA_DIR -u SCREENER_TORCH_PLUGIN "$P/bin/screener-lab" train --corpus "$TMP/c" \
  --out "$TMP/bundle2" --profile quick --quiet --episodes 2 --dqn-backend torch 2>"$TMP/err"; then
  check "without the plugin, training fails" false
else
  check "without the plugin, the error names where it looked" \
    grep -q "$P/bin/../lib/screener/libscreener-torch.so" "$TMP/err"
fi
check "without the plugin, no bundle is left" test ! -e "$TMP/bundle2"
mv "$TMP/plugin.so" "$P/lib/screener/libscreener-torch.so"

echo '{"version": 1, "questions": "damaged"}' >"$P/share/screener/schema/questions.json"
if env -u SCREENER_SCHEMA_DIR "$P/bin/screener-lab" synth --participants 4 --out "$TMP/syn2" 2>"$TMP/err"; then
  check "a damaged installed schema is what the installed binary reads" false
else
  check "a damaged installed schema is what the installed binary reads" \
    grep -q "$P/share/screener/schema/questions.json" "$TMP/err"
fi

# The .deb: built by cpack, unpacked without root (dpkg-deb -x), run from there.
check "cpack builds the .deb" cpack --config "$BIN/../CPackConfig.cmake" -B "$TMP/pkg"
deb=$(ls "$TMP"/pkg/screener_*.deb)
check "the .deb depends on the libraries the binaries link" \
  sh -c "dpkg-deb -f '$deb' Depends | grep -q libsqlite3"
# The container's runtime stage (docker/Dockerfile) installs its libraries by
# name: each package the binaries need (the .deb's Depends, from
# dpkg-shlibdeps) must be one of them, provided by one, or a metapackage that
# one of them satisfies; the C and C++ runtimes come with the base image.
runtime=$(sed -n '/AS runtime/,/useradd/p' "$SRC/docker/Dockerfile" | grep -o 'lib[a-z0-9.+-]*' | sort -u)
covered() {  # covered PKG: PKG is a runtime package or satisfied by one
  local r
  for r in $runtime; do
    [ "$r" = "$1" ] && return 0
    dpkg-query -W -f='${Provides}' "$r" 2>/dev/null | tr ',' '\n' | grep -qw "$1" && return 0
    dpkg-query -W -f='${Depends}' "$1" 2>/dev/null | tr ',|' '\n\n' | grep -qw "$r" && return 0
  done
  return 1
}
missing=""
for d in $(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/(.*//; s/ //g'); do
  case "$d" in libc6 | libgcc-s1 | libstdc++6) continue ;; esac
  covered "$d" || missing="$missing $d"
done
check "the container's runtime packages cover the binaries' libraries (missing:${missing:- none})" \
  test -z "$missing"
dpkg-deb -c "$deb" >"$TMP/contents"
check "the .deb installs under /usr" grep -q './usr/bin/screener-server$' "$TMP/contents"
check "the .deb carries the libtorch plugin" grep -q './usr/lib/screener/libscreener-torch.so$' "$TMP/contents"
check "the .deb depends on libtorch (for the plugin)" sh -c "dpkg-deb -f '$deb' Depends | grep -q libtorch"
dpkg-deb -x "$deb" "$TMP/debroot"
check "the packaged screener-server runs" sh -c "'$TMP/debroot/usr/bin/screener-server' --version | grep -q screener-server"
check "the packaged schema is where the binaries look" test -s "$TMP/debroot/usr/share/screener/schema/questions.json"
finish
