# Spectral configuration of tools/api-lint/lint.sh.
extends: ["spectral:oas"]
