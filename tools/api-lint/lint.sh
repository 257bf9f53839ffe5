#!/usr/bin/env bash
# Lints schema/openapi.yaml as API tooling users would: Redocly CLI with
# recommended-strict (redocly.yaml) and Spectral with spectral:oas
# (.spectral.yaml; a warning fails too); then generates the TypeScript types
# a client would (openapi-typescript, into generated/) and type-checks a
# small client against them with tsc --strict (client_example.ts, whose
# @ts-expect-error lines must stay errors). Installs the pinned npm packages
# of package-lock.json into tools/api-lint/node_modules when they are
# missing or older than the lock file (npm ci). Called by scripts/test.
# Usage: tools/api-lint/lint.sh
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -d node_modules ] || [ package-lock.json -nt node_modules ]; then
  echo "tools/api-lint: installing the linters (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error
fi
spec=../../schema/openapi.yaml
npx --no-install redocly lint --config redocly.yaml "$spec"
npx --no-install spectral lint --ruleset .spectral.yaml --fail-severity=warn "$spec"
npx --no-install openapi-typescript "$spec" -o generated/openapi.d.ts --silent
npx --no-install tsc -p tsconfig.json
echo "tools/api-lint: the generated TypeScript client type-checks (tsc --strict)"
