# Redocly CLI configuration of tools/api-lint/lint.sh.
extends:
  - recommended-strict
