#!/usr/bin/env bash
# Integration test of screener-lab: the real executable on real files.
# Usage: lab_cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
BIN=$1
SRC=$2
LAB="$BIN/screener-lab"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $name"
  fi
}
# expect_exit CODE NAME CMD... : runs CMD, keeps stderr in $TMP/err
expect_exit() {
  local code=$1 name=$2
  shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -eq "$code" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $name: exit $got, expected $code"
    cat "$TMP/err"
  fi
}
err_has() { grep -qF -- "$1" "$TMP/err"; }

# Synth: same seed -> byte-identical files; another seed differs.
expect_exit 0 "synth a" "$LAB" synth --seed 7 --participants 12 --out "$TMP/a"
expect_exit 0 "synth b" "$LAB" synth --seed 7 --participants 12 --out "$TMP/b"
expect_exit 0 "synth c" "$LAB" synth --seed 8 --participants 12 --out "$TMP/c"
check "same seed same transcripts" cmp -s "$TMP/a/transcripts.jsonl" "$TMP/b/transcripts.jsonl"
check "same seed same truth" cmp -s "$TMP/a/truth.json" "$TMP/b/truth.json"
check "other seed differs" bash -c "! cmp -s '$TMP/a/transcripts.jsonl' '$TMP/c/transcripts.jsonl'"
check "no question ids by default" bash -c "! grep -q question_id '$TMP/a/transcripts.jsonl'"

# Import the synthetic cohort; every interviewer line gets a question_id.
expect_exit 0 "import synth" "$LAB" import "$TMP/a/transcripts.jsonl" --labels "$TMP/a/labels.csv" --out "$TMP/corpus"
check "report written" test -s "$TMP/corpus/import-report.json"
check "labels written" cmp -s "$TMP/a/labels.csv" "$TMP/corpus/labels.csv"
interviewer=$(grep -c '"speaker":"interviewer"' "$TMP/corpus/transcripts.jsonl")
with_id=$(grep '"speaker":"interviewer"' "$TMP/corpus/transcripts.jsonl" | grep -c '"question_id"')
check "every interviewer line mapped ($with_id/$interviewer)" test "$interviewer" -eq "$with_id" -a "$interviewer" -gt 100
check "truth.json not copied into the corpus" test ! -e "$TMP/corpus/truth.json"
expect_exit 0 "summary" "$LAB" summary --corpus "$TMP/corpus" --json
check "summary counts participants" grep -q '"participants": 12' "$TMP/out"

# Every file written matches its JSON Schema in schema/.
V="/usr/bin/python3 $SRC/tests/integration/validate_json.py"
check "catalogue matches schema" $V "$SRC/schema/questions.schema.json" "$SRC/schema/questions.json"
check "transcripts match schema" $V "$SRC/schema/transcript-line.schema.json" "$TMP/corpus/transcripts.jsonl" --jsonl
check "raw synth matches schema" $V "$SRC/schema/transcript-line.schema.json" "$TMP/a/transcripts.jsonl" --jsonl
check "import report matches schema" $V "$SRC/schema/import-report.schema.json" "$TMP/corpus/import-report.json"
# A line that breaks the schema is caught by the validator itself.
printf '{"participant":"P","conversation":"C","turn":1,"speaker":"nurse","text":"x"}\n' >"$TMP/off.jsonl"
check "validator rejects a bad line" bash -c "! $V '$SRC/schema/transcript-line.schema.json' '$TMP/off.jsonl' --jsonl 2>/dev/null"

# Bad input: exit 1 with file:line; nothing written.
printf '{"participant":"P1","conversation":"C1","turn":1,"speaker":"interviewer","text":"hi"}\n{oops\n' >"$TMP/bad.jsonl"
expect_exit 1 "malformed line fails" "$LAB" import "$TMP/bad.jsonl" --out "$TMP/badout"
check "error names file:line" err_has "bad.jsonl:2: malformed JSON"
check "failed import writes nothing" test ! -e "$TMP/badout/transcripts.jsonl"
expect_exit 0 "skip-bad imports the rest" "$LAB" import "$TMP/bad.jsonl" --out "$TMP/badout" --skip-bad
check "skip reported" grep -q '"problem"' "$TMP/badout/import-report.json"

# CHAT: eve.cha imports with its two main roles mapped; its extra speakers
# (COL, RIC) are dropped with a warning and counted, or refused with
# --strict-speakers.
expect_exit 1 "eve strict without all roles" "$LAB" import "$SRC/tests/fixtures/chat/eve.cha" \
  --speakers MOT=interviewer,CHI=participant --strict-speakers --out "$TMP/eve"
check "unknown speaker named" err_has "unknown speaker"
expect_exit 0 "eve with the main roles" "$LAB" import "$SRC/tests/fixtures/chat/eve.cha" \
  --speakers MOT=interviewer,CHI=participant --out "$TMP/eve" --json
check "eve zero skips" grep -q '"skipped": \[\]' "$TMP/out"
check "eve's extra speakers are warned of" err_has "speakers not mapped by --speakers were dropped: COL"
check "eve's extra speakers are counted" /usr/bin/python3 -c "import json,sys
d = json.load(open(sys.argv[1]))
assert d['unmapped_speakers'].get('COL', 0) > 0, d['unmapped_speakers']
assert d['counts']['unmapped_speaker_lines'] == sum(d['unmapped_speakers'].values()), d" "$TMP/eve/import-report.json"
check "eve's report matches schema" $V "$SRC/schema/import-report.schema.json" "$TMP/eve/import-report.json"
expect_exit 1 "re-import without --force" "$LAB" import "$SRC/tests/fixtures/chat/eve.cha" \
  --speakers MOT=interviewer,CHI=participant,COL=other,RIC=other --out "$TMP/eve"
check "re-import names --force" err_has "holds an earlier import (transcripts.jsonl); pass --force"
expect_exit 0 "re-import with --force" "$LAB" import "$SRC/tests/fixtures/chat/eve.cha" \
  --speakers MOT=interviewer,CHI=participant,COL=other,RIC=other --out "$TMP/eve" --force --json
check "every speaker mapped: nothing unmapped" grep -q '"unmapped_speakers": {}' "$TMP/out"

# Usage errors: exit 2.
expect_exit 2 "missing --out" "$LAB" import "$TMP/bad.jsonl"
expect_exit 2 "unknown command" "$LAB" frobnicate
check "unknown command named" err_has "screener-lab: error: unknown command 'frobnicate'"
expect_exit 2 "unknown flag before a missing one" "$LAB" import --bogus
check "unknown flag named first" err_has "screener-lab: error: import: unknown flag '--bogus'"
expect_exit 2 "missing flag" "$LAB" import "$TMP/bad.jsonl"
check "missing flag has the prefix" err_has "screener-lab: error: import: --out is required"
expect_exit 0 "help import" "$LAB" help import
check "help import is import's help" grep -q -- "--speakers" "$TMP/out"
# Bash completion generated from the command line, run by bash itself.
expect_exit 0 "completion bash" "$LAB" completion bash
cp "$TMP/out" "$TMP/completion.bash"
complete_words() {  # complete_words WORD... -> the candidates for the last word
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _screener_lab; echo "${COMPREPLY[*]}"' _ "$TMP/completion.bash" "$@"
}
check "completes a command" test "$(complete_words screener-lab im)" = import
check "completes a command's flag" test "$(complete_words screener-lab import --out x --str)" = --strict-speakers
check "completes a subcommand" test "$(complete_words screener-lab embed "")" = "train --help -h"
expect_exit 2 "completion of another shell" "$LAB" completion zsh
expect_exit 0 "--version" "$LAB" --version
check "--version names the commit" grep -q "(commit " "$TMP/out"
expect_exit 0 "version --json" "$LAB" version --json
check "version --json" /usr/bin/python3 -c "import json,sys
d = json.load(open(sys.argv[1]))
assert set(d) == {'version', 'commit', 'build_type', 'bundle_format'}, d
assert isinstance(d['bundle_format'], int), d" "$TMP/out"
expect_exit 2 "bad mci fraction" "$LAB" synth --out "$TMP/x" --mci-fraction 1.5
expect_exit 1 "bad speakers spec" "$LAB" import "$TMP/bad.jsonl" --speakers MOT --out "$TMP/y"
check "speakers error explained" err_has "is not CODE=role"

# Mapping evaluation on the held-out set (reported, threshold checked in unit tests).
expect_exit 0 "mapping-eval" "$LAB" mapping-eval --labelled "$SRC/tests/fixtures/mapping/test.jsonl"
cat "$TMP/out"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
