#!/usr/bin/env bash
# Integration test of screener-server over real HTTP/HTTPS on loopback
# (tests/integration/server_api.py has the checks).
# Usage: server_api_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
exec /usr/bin/python3 "$2/tests/integration/server_api.py" "$1" "$2"
