# Shared by the shell tests of tests/batch: counts into $passed and $failed, logs in $work.

passed=0
failed=0

record() {  # description, status, log
  if [ "$2" -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $1"
    sed 's/^/    /' "$3" | tail -n 20
  fi
}

check() {  # description, command...: the command succeeds
  local description="$1"
  shift
  "$@" > "$work/last.log" 2>&1
  record "$description" $? "$work/last.log"
}

# The command fails as a user error should: an exit status from 1 to 127 (not a crash or
# an abort), with TEXT in what it prints.
refuses() {  # description, text, command...
  local description="$1" text="$2"
  shift 2
  "$@" > "$work/last.log" 2>&1
  local status=$?
  local ok=1
  if [ "$status" -ge 1 ] && [ "$status" -le 127 ] && grep -qF -- "$text" "$work/last.log"; then
    ok=0
  else
    echo "    exit status $status; expected the message: $text" >> "$work/last.log"
  fi
  record "$description" "$ok" "$work/last.log"
}
