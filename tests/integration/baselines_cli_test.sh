#!/usr/bin/env bash
# Integration test of the representation/baseline commands of screener-lab on
# a small synthetic cohort: baselines, features, report, embed train.
# Usage: baselines_cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
BIN=$1
SRC=$2
LAB="$BIN/screener-lab"
V="/usr/bin/python3 $SRC/tests/integration/validate_json.py"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=lib.sh
source "$SRC/tests/integration/lib.sh"

run 0 "synth" "$LAB" synth --participants 24 --mci-fraction 0.4 --seed 3 --out "$TMP/raw"
run 0 "import" "$LAB" import "$TMP/raw/transcripts.jsonl" --labels "$TMP/raw/labels.csv" --out "$TMP/c"

# Baselines: schema-valid, and the same seed gives byte-identical results.
run 0 "baselines a" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/a.json" --splits 3 \
  --encoders lexical,counts --classifiers lr_l1,svm_l2 --quiet --cache-dir "$TMP/cache"
run 0 "baselines b" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/b.json" --splits 3 \
  --encoders lexical,counts --classifiers lr_l1,svm_l2 --quiet --threads 1 --json
check "baselines --json prints the results document" cmp -s "$TMP/out" "$TMP/b.json"
check "results match schema" $V "$SRC/schema/baselines.schema.json" "$TMP/a.json"
check "lexical categories match schema" $V "$SRC/schema/lexical-categories.schema.json" "$SRC/schema/lexical-categories.json"
check "same seed identical results (cache or not, 1 or 2 threads)" cmp -s "$TMP/a.json" "$TMP/b.json"
check "cache written" bash -c "ls '$TMP/cache' | grep -q lexical"
run 0 "baselines cached again" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/a2.json" --splits 3 \
  --encoders lexical,counts --classifiers lr_l1,svm_l2 --quiet --cache-dir "$TMP/cache"
check "cached rerun identical" cmp -s "$TMP/a.json" "$TMP/a2.json"

# Report: self-contained HTML (no external resources) and Markdown.
run 0 "report" "$LAB" report --results "$TMP/a.json" --out "$TMP/r.html" --markdown "$TMP/r.md"
run 0 "report --json" "$LAB" report --results "$TMP/a.json" --out "$TMP/rj.html" --json
check "report --json names the files" /usr/bin/python3 -c "import json,sys
d = json.load(open(sys.argv[1]))
assert d == {'html': sys.argv[2], 'markdown': None}, d" "$TMP/out" "$TMP/rj.html"
check "html has table and chart" bash -c "grep -q '<table' '$TMP/r.html' && grep -q '<svg' '$TMP/r.html'"
check "html is self-contained" bash -c "! grep -Eq '(src|href)=\"(http|//)' '$TMP/r.html'"
check "markdown rows" bash -c "[ \$(grep -c '^| lexical' '$TMP/r.md') -eq 2 ]"
run 1 "report of a non-result" "$LAB" report --results "$TMP/c/import-report.json" --out "$TMP/x.html"
check "report error explained" grep -q "not a baselines result" "$TMP/err"
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); del d['splits']; d['seed']='x'; json.dump(d, open(sys.argv[2],'w'))" "$TMP/a.json" "$TMP/broken.json"
run 1 "report of a damaged result" "$LAB" report --results "$TMP/broken.json" --out "$TMP/y.html"
check "damaged result explained, no crash" grep -q "baselines result" "$TMP/err"

# Features: one row per participant, header names the dimensions.
run 0 "features" "$LAB" features --corpus "$TMP/c" --encoder lexical --out "$TMP/f.csv" --splits-out "$TMP/s.json"
check "features rows" bash -c "[ \$(wc -l < '$TMP/f.csv') -eq 25 ]"
check "features header" bash -c "head -1 '$TMP/f.csv' | grep -q '^participant,label,log_tokens'"
check "splits written" grep -q '"splits"' "$TMP/s.json"
# --fit-split K fits counts exactly as baselines did on split K.
run 0 "features fit-split" "$LAB" features --corpus "$TMP/c" --encoder counts --fit-split 1 --out "$TMP/fc.csv"
want=$(/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print([r for r in d['results'] if r['encoder']=='counts'][0]['encoder_ids'][1])" "$TMP/a.json")
check "fit-split reproduces the split's encoder ($want)" grep -qF "$want" "$TMP/out"
run 0 "features --json" "$LAB" features --corpus "$TMP/c" --encoder lexical --out "$TMP/fj.csv" --splits-out "$TMP/sj.json" --json
check "features --json" /usr/bin/python3 -c "import json,sys
d = json.load(open(sys.argv[1]))
assert d['features'] == sys.argv[2] and d['participants'] == 24 and d['dimensions'] > 0, d
assert d['splits_out'] == sys.argv[3] and d['splits'] == 10, d" "$TMP/out" "$TMP/fj.csv" "$TMP/sj.json"
run 1 "fit-split out of range" "$LAB" features --corpus "$TMP/c" --encoder counts --fit-split 99 --out "$TMP/fc.csv"

# fastText: train on a split's training side, then use the model.
run 0 "embed train" "$LAB" embed train --corpus "$TMP/c" --out "$TMP/ft.bin" --split 0 --quiet
check "model written" test -s "$TMP/ft.bin"
run 0 "baselines fasttext bin" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/ft.json" --splits 2 \
  --encoders fasttext --fasttext-bin "$TMP/ft.bin" --classifiers lr_l1 --quiet

# Bad input: missing model files, unknown encoder, unlabelled corpus.
run 1 "missing fasttext bin" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/x.json" \
  --encoders fasttext --fasttext-bin "$TMP/none.bin" --quiet
check "missing bin named" grep -q "none.bin" "$TMP/err"
run 1 "torchscript without model" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/x.json" --encoders torchscript --quiet
check "torchscript needs --model" grep -q -- "--model" "$TMP/err"
run 1 "unknown encoder" "$LAB" features --corpus "$TMP/c" --encoder bert --out "$TMP/x.csv"
rm "$TMP/c/labels.csv"
run 1 "unlabelled corpus" "$LAB" baselines --corpus "$TMP/c" --out "$TMP/x.json" --quiet
check "labels needed" grep -q "no labels.csv" "$TMP/err"
check "no partial results" test ! -e "$TMP/x.json"

finish
