# Helpers shared by the *_test.sh integration scripts (source it after
# setting TMP). Counts checks in $pass / $fail; finish() prints the summary
# and gives the script's exit status.
pass=0
fail=0
check() {  # check NAME CMD... : passes when CMD succeeds
  local name=$1
  shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $name"; fi
}
run() {  # run CODE NAME CMD... : passes when CMD exits CODE; stdout in $TMP/out, stderr in $TMP/err
  local code=$1 name=$2 got=0
  shift 2
  "$@" >"$TMP/out" 2>"$TMP/err" || got=$?
  if [ "$got" -eq "$code" ]; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL: $name: exit $got, expected $code"; cat "$TMP/err"; fi
}
err_has() { grep -qF -- "$1" "$TMP/err"; }
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
