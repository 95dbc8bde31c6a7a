# Shared by the CLI end-to-end scripts (sourced; needs $work): check a command's exit code, and a
# pattern in a file, counting passes and failures.
failures=0 passes=0
check() {  # check NAME EXPECTED_RC CMD...
  local name=$1 want=$2
  shift 2
  "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL $name: exit $rc, want $want"; cat "$work/$name.err"; failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}
expect_in() {  # expect_in NAME FILE PATTERN
  if ! grep -q -- "$3" "$2"; then echo "FAIL $1: '$3' not in $2"; cat "$2"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
}
