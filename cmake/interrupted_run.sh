#!/usr/bin/env bash
# A run that writes no file, interrupted (SIGINT, then SIGTERM), dies of the signal: with no
# temporary output registered there is nothing to remove, and the signals keep their default
# action (src/io/output.cpp). Fails if the run ignores the signal and finishes.
#   interrupted_run.sh HEVSIM
set -euo pipefail
set -m  # job control: a background job keeps SIGINT (a non-interactive shell would ignore it there)
hevsim=$1
for sig in INT TERM; do
  "$hevsim" optimal reference-hev nedc >/dev/null 2>&1 &  # several seconds of work, no output file
  pid=$!
  sleep 0.5
  kill -s "$sig" $pid
  status=0
  wait $pid || status=$?
  expected=$((128 + $(kill -l "$sig")))
  [ "$status" -eq "$expected" ] || { echo "FAIL: SIG$sig: exit status $status, expected $expected"; exit 1; }
  echo "SIG$sig: exit $status"
done
