#!/usr/bin/env bash
# The whole test suite, from a fresh machine: set-up, build, tests, then the same tests
# built with AddressSanitizer and UndefinedBehaviorSanitizer, then the fuzz targets for a bounded
# time (scripts/fuzz.sh: 4 targets x HEVSIM_FUZZ_SECONDS, default 15 s; HEVSIM_SKIP_FUZZ=1 skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
(cd build && ctest --output-on-failure --parallel "$(nproc)")
if [ "${HEVSIM_SKIP_SANITIZERS:-0}" != 1 ]; then
  scripts/setup.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEVSIM_SANITIZE=ON -DHEVSIM_BUILD_BENCHMARKS=OFF
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure --parallel "$(nproc)")
fi
if [ "${HEVSIM_SKIP_FUZZ:-0}" != 1 ]; then
  scripts/fuzz.sh
fi
