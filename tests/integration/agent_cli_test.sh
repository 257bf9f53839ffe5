#!/usr/bin/env bash
# Integration test of the agent commands of screener-lab on a small synthetic
# cohort: evaluate --tables (schema-valid document), the screening evaluation
# (restricted and live protocols), report of an evaluation (HTML with charts),
# train (schema-valid bundle manifest, --force; truth.json never read), and
# bad flags.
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

# The screening evaluation: restricted by default on an imported corpus (no
# truth.json), live with the generator's truth.
S="$SRC/schema/screening-evaluation.schema.json"
run 0 "evaluate (restricted)" "$LAB" evaluate --corpus "$TMP/c" --out "$TMP/r.json" --profile quick --splits 2 --quiet --json
check "evaluate --json prints the document" /usr/bin/python3 -c "import json,sys
assert json.load(open(sys.argv[1])) == json.load(open(sys.argv[2]))" "$TMP/out" "$TMP/r.json"
check "restricted document matches schema" $V "$S" "$TMP/r.json"
check "restricted has every policy, corpus order included" /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert d['protocol'] == 'restricted', d['protocol']
assert {r['policy'] for r in d['rows']} == {'dqn', 'greedy', 'ranked', 'random', 'corpus', 'served'}
assert 'yield' not in d
assert len(d['selections']) == 2 and all(s['served'] in ('dqn', 'greedy', 'ranked') for s in d['selections'])
" "$TMP/r.json"
run 0 "evaluate (live)" "$LAB" evaluate --corpus "$TMP/c" --truth "$TMP/raw/truth.json" --fresh 6 --no-dqn \
  --out "$TMP/l.json" --html "$TMP/l.html" --profile quick --splits 2 --quiet
check "live document matches schema" $V "$S" "$TMP/l.json"
check "live has the yield check and fresh people" /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert d['protocol'] == 'live' and d['yield']['yield_profile'] == 'default'
assert {'oracle', 'served'} <= {r['policy'] for r in d['rows']}
assert d['test_people_per_split'] > 6, d['test_people_per_split']
" "$TMP/l.json"
check "live html has the reliability plot" grep -q "Reliability after 5 questions" "$TMP/l.html"
run 1 "evaluate live without truth" "$LAB" evaluate --corpus "$TMP/c" --protocol live --out "$TMP/y.json" --quiet
check "missing truth explained" err_has "truth.json"
run 1 "evaluate with the corpus's seed for fresh people" "$LAB" evaluate --corpus "$TMP/c" --truth "$TMP/raw/truth.json" \
  --fresh-seed 5 --out "$TMP/y.json" --quiet
check "seed clash explained" err_has "seed other than the corpus"

# Evaluate --tables: a schema-valid evaluation document.
run 0 "evaluate --tables" "$LAB" evaluate --tables --corpus "$TMP/c" --out "$TMP/eval.json" --profile quick --splits 2 --quiet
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
# The default training path (OpenBLAS DQN, population simulator) needs no libtorch.
run 0 "train without the libtorch plugin" env SCREENER_TORCH_PLUGIN=/nonexistent/libscreener-torch.so \
  "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle-no-torch" --profile quick --quiet --episodes 2
check "manifest matches schema" $V "$SRC/schema/bundle-manifest.schema.json" "$TMP/bundle/manifest.json"
run 1 "train again without --force" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --quiet --episodes 2
check "existing bundle reported" err_has "exists"
check "existing bundle kept" test -s "$TMP/bundle/manifest.json"
run 0 "train again with --force" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle" --profile quick --quiet --episodes 2 --force --json
check "train --json prints the manifest" /usr/bin/python3 -c "import json,sys
assert json.load(open(sys.argv[1])) == json.load(open(sys.argv[2]))" "$TMP/out" "$TMP/bundle/manifest.json"
check "forced manifest matches schema" $V "$SRC/schema/bundle-manifest.schema.json" "$TMP/bundle/manifest.json"
check "the served policy was selected on held-out folds" /usr/bin/python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))['policy']
assert p['chosen_by'] == 'selection' and p['protocol'] == 'restricted', p
assert [s['policy'] for s in p['scores']] == ['dqn', 'greedy', 'ranked'], p
best = max(s['auc'] for s in p['scores'])
assert [s['auc'] for s in p['scores'] if s['policy'] == p['served']] == [best], p
" "$TMP/bundle/manifest.json"
check "the stop rule was chosen on the served policy's held-out interviews" /usr/bin/python3 -c "
import json, sys
m = json.load(open(sys.argv[1]))
assert m['stop_rule']['path_order'] == m['policy']['served'], m['stop_rule']
assert m['stop_rule']['paths'] == 4 * m['corpus']['participants'], m['stop_rule']
" "$TMP/bundle/manifest.json"
run 0 "train --policy ranked" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle-r" --profile quick --quiet --episodes 2 \
  --policy ranked
check "a forced policy is served and says so" /usr/bin/python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))['policy']
assert p['served'] == 'ranked' and p['chosen_by'] == 'forced', p
assert json.load(open(sys.argv[1]))['stop_rule']['path_order'] == 'ranked'
" "$TMP/bundle-r/manifest.json"
run 2 "train --policy random" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle-x" --profile quick --quiet --policy random
check "unservable policy named" err_has "random"
# A frozen bundle on a corpus it has never seen (another seed): restricted
# protocol, every policy the bundle serves, nothing refitted.
run 0 "synth another cohort" "$LAB" synth --participants 10 --mci-fraction 0.4 --seed 6 --out "$TMP/raw2"
run 0 "import it" "$LAB" import "$TMP/raw2/transcripts.jsonl" --labels "$TMP/raw2/labels.csv" --out "$TMP/c2"
run 0 "evaluate --bundle" "$LAB" evaluate --bundle "$TMP/bundle" --corpus "$TMP/c2" --out "$TMP/b.json" --quiet
check "bundle evaluation matches schema" $V "$S" "$TMP/b.json"
check "bundle evaluation scores every person with every policy" /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1]))
assert d['protocol'] == 'restricted' and d['participants'] == 10 and d['test_people_per_split'] == 10
assert {r['policy'] for r in d['rows']} == {'dqn', 'greedy', 'ranked', 'random', 'corpus', 'served'}
assert 'bundle' in d['respondent']
" "$TMP/b.json"
run 1 "evaluate --bundle live" "$LAB" evaluate --bundle "$TMP/bundle" --corpus "$TMP/c2" --protocol live --out "$TMP/y.json" --quiet
check "bundle protocol explained" err_has "only --protocol restricted"

# Training never reads the generator's truth: the same bundle with truth.json
# in the corpus directory.
cp "$TMP/raw/truth.json" "$TMP/c/truth.json"
run 0 "train with truth.json beside the corpus" "$LAB" train --corpus "$TMP/c" --out "$TMP/bundle-t" --profile quick --quiet --episodes 2
rm "$TMP/c/truth.json"
check "bundle identical with and without truth.json (files and bundle id)" bash -c \
  "cd '$TMP' && for f in \$(cd bundle && find . -type f ! -name manifest.json | sort); do cmp -s bundle/\$f bundle-t/\$f || exit 1; done"
check "same bundle id" /usr/bin/python3 -c "
import json, sys
a, b = (json.load(open(p))['bundle_id'] for p in sys.argv[1:3])
assert a == b, (a, b)
" "$TMP/bundle/manifest.json" "$TMP/bundle-t/manifest.json"

# Bad flags.
run 1 "evaluate with a fitted encoder" "$LAB" evaluate --tables --corpus "$TMP/c" --out "$TMP/y.json" --profile quick --splits 2 \
  --quiet --encoder counts
check "fitted encoder explained" err_has "fitted per split"
run 1 "evaluate with unknown masking" "$LAB" evaluate --tables --corpus "$TMP/c" --out "$TMP/y.json" --profile quick --splits 2 \
  --quiet --masking bogus
check "unknown masking named" err_has "bogus"
check "no results for bad flags" test ! -e "$TMP/y.json"

finish
