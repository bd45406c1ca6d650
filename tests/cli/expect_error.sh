#!/usr/bin/env bash
# expect_error.sh REGEX COMMAND...: passes when COMMAND exits non-zero and its output matches
# REGEX (the message must name the cause).
set -u
regex=$1
shift
output=$("$@" 2>&1)
status=$?
if [ "$status" -eq 0 ]; then
  echo "FAIL: exit status 0, expected an error; output:"
  echo "$output"
  exit 1
fi
if ! grep -Eq -- "$regex" <<<"$output"; then
  echo "FAIL: output does not match '$regex'; output:"
  echo "$output"
  exit 1
fi
echo "ok: exit $status, message: $(grep -E -- "$regex" <<<"$output" | head -1)"
