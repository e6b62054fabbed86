# Shared helpers of the command-line test scripts, sourced after they set `gibench` (the
# binary) and `work` (a scratch folder): `check NAME CONDITION...` counts a pass or prints
# the failure; `run ARGS...` runs gibench keeping stdout, stderr and `status`;
# `stderr_has` / `stdout_has TEXT` and `no_files DIR` are conditions for `check`.
passed=0
failed=0

check() {  # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name"
  fi
}

run() {
  "$gibench" "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
}
stderr_has() { grep -qF -- "$1" "$work/stderr"; }
stdout_has() { grep -qF -- "$1" "$work/stdout"; }
no_files() { [ -z "$(ls -A "$1" 2>/dev/null)" ]; }
