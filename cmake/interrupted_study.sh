#!/usr/bin/env bash
# An interrupted study leaves nothing behind: run a study into WORK/study, then run it again and
# interrupt it (SIGINT, then SIGTERM) while it writes into its hidden staging folder. Passes when
# the interrupted run dies of the signal, no hidden staging folder or temporary file is left in
# WORK or in the study folder, and the earlier study is intact (the same files, byte for byte).
#   interrupted_study.sh HEVSIM WORK
set -euo pipefail
set -m  # job control: a background job keeps SIGINT (a non-interactive shell would ignore it there)
hevsim=$1
work=$2
args=(study reference-hev --out "$work/study" --no-traction --no-compare --no-optimal)
rm -rf "$work"
mkdir -p "$work"
"$hevsim" "${args[@]}" >/dev/null
checksums() { (cd "$work/study" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
before=$(checksums)
for sig in INT TERM; do
  "$hevsim" "${args[@]}" >/dev/null 2>&1 &
  pid=$!
  staged=no
  for _ in $(seq 1 400); do
    if ls -A "$work" | grep -q '^\.study\.tmp'; then staged=yes; break; fi
    sleep 0.025
  done
  [ "$staged" = yes ] || { echo "FAIL: no staging folder appeared"; kill -KILL $pid; exit 1; }
  sleep 1  # mid-run: the study takes several seconds
  kill -s "$sig" $pid
  status=0
  wait $pid || status=$?
  expected=$((128 + $(kill -l "$sig")))
  [ "$status" -eq "$expected" ] || { echo "FAIL: SIG$sig: exit status $status, expected $expected (did it finish first?)"; exit 1; }
  leftovers=$(ls -A "$work" | grep -vx study || true)
  [ -z "$leftovers" ] || { echo "FAIL: SIG$sig left behind in $work: $leftovers"; exit 1; }
  hidden=$(find "$work/study" -name '.*' -print)
  [ -z "$hidden" ] || { echo "FAIL: SIG$sig left temporary files in the study: $hidden"; exit 1; }
  [ "$(checksums)" = "$before" ] || { echo "FAIL: SIG$sig: the earlier study changed"; exit 1; }
  echo "SIG$sig: exit $status, nothing left behind, the earlier study intact"
done
