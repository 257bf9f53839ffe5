#!/usr/bin/env bash
# Integration test of the agent commands of screener-lab on a small synthetic
# cohort: evaluate (schema-valid document), report of an evaluation (HTML with
# charts), train (schema-valid bundle manifest, --force), and bad flags.
# Usage: agent_cli_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
BIN=$1
SRC=$2
LAB="$BIN/screener-lab"
V="/usr/bin/python3 $SRC/tests/integration/validate_json.py"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"

run 0 "synth" "$LAB" synth --participants 12 --mci-fraction 0.4 --seed 5 --out "$TMP/raw"
run 0 "import" "$LAB" import "$TMP/raw/transcripts.jsonl" --labels "$TMP/raw/labels.csv" --out "$TMP/c"

# Evaluate: a schema-valid evaluation document.
run 0 "evaluate" "$LAB" evaluate --corpus "$TMP/c" --out "$TMP/eval.json" --profile quick --splits 2 --quiet
check "evaluation matches schema" $V "$SRC/schema/evaluation.schema.json" "$TMP/eval.json"
check "evaluation has every policy" /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert {r['policy'] for r in d['rows']} == {'corpus_all', 'corpus', 'rl_T', 'pi', 'pi_real', 'random', 'ranked'}
assert d['splits']['count'] == 2 and d['participants'] == 12
" "$TMP/eval.json"
# The schema catches a damaged document.
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); d['rows'][0]['policy']='oracle'; json.dump(d, open(sys.argv[2],'w'))" \
  "$TMP/eval.json" "$TMP/bad-eval.json"
check "schema rejects an unknown policy" bash -c "! $V '$SRC/schema/evaluation.schema.json' '$TMP/bad-eval.json' 2>/dev/null"

# Report of an evaluation: self-contained HTML with the charts, and Markdown.
run 0 "report of an evaluation" "$LAB" report --results "$TMP/eval.json" --out "$TMP/eval.html" --markdown "$TMP/eval.md"
check "html has svg" grep -q "<svg" "$TMP/eval.html"
check "html has the AUC chart and the histogram" bash -c \
  "grep -q 'class=\"auc-chart\"' '$TMP/eval.html' && grep -q 'class=\"mse-histogram\"' '$TMP/eval.html'"
check "html is self-contained" bash -c "! grep -Eq '(src|href)=\"(http|//)|<script' '$TMP/eval.html'"
check "markdown has the policy tables" grep -q "^### Corpus, all turns" "$TMP/eval.md"
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); del d['rows']; json.dump(d, open(sys.argv[2],'w'))" \
  "$TMP/eval.json" "$TMP/norows.json"
run 1 "report of a damaged evaluation" "$LAB" report --results "$TMP/norows.json" --out "$TMP/x.html"
check "missing field named" err_has "rows"

# Train: a bundle whose manifest matches its schema; no overwrite without --force.
run 0 "train" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --quiet --episodes 2
check "manifest matches schema" $V "$SRC/schema/bundle-manifest.schema.json" "$TMP/bundle/manifest.json"
run 1 "train again without --force" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --quiet --episodes 2
check "existing bundle reported" err_has "exists"
check "existing bundle kept" test -s "$TMP/bundle/manifest.json"
run 0 "train again with --force" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --quiet --episodes 2 --force
check "forced manifest matches schema" $V "$SRC/schema/bundle-manifest.schema.json" "$TMP/bundle/manifest.json"

# Bad flags.
run 1 "evaluate with a fitted encoder" "$LAB" evaluate --corpus "$TMP/c" --out "$TMP/y.json" --profile quick --splits 2 \
  --quiet --encoder counts
check "fitted encoder explained" err_has "fitted per split"
run 1 "evaluate with unknown masking" "$LAB" evaluate --corpus "$TMP/c" --out "$TMP/y.json" --profile quick --splits 2 \
  --quiet --masking bogus
check "unknown masking named" err_has "bogus"
check "no results for bad flags" test ! -e "$TMP/y.json"

finish
