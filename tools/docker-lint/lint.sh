#!/usr/bin/env bash
# Lints docker/Dockerfile with dockerfilelint (npm), installing the pinned
# package of package-lock.json when it is missing or older than the lock
# file (npm ci). Called by scripts/test; no container engine is needed.
# Usage: tools/docker-lint/lint.sh
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  echo "tools/docker-lint: installing dockerfilelint (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error
fi
npx --no-install dockerfilelint ../../docker/Dockerfile
