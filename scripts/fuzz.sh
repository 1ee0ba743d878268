#!/usr/bin/env bash
# Builds the libFuzzer targets (src/fuzz/) with clang++ in build-fuzz (ASan + UBSan, fatal) and
# runs each for a bounded time, seeded from data/: the TOML reader, the CSV tables, the cycle
# loader, the sweep spec. Fails on any crash, sanitizer report, leak or timeout.
#   scripts/fuzz.sh [extra cmake options...]   HEVSIM_FUZZ_SECONDS=N per target (default 15)
# Findings go to build-fuzz/artifacts/ (rerun one: build-fuzz/src/fuzz/fuzz_toml FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang++ not found, fuzzing skipped (scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 0
fi
seconds=${HEVSIM_FUZZ_SECONDS:-15}
dir=build-fuzz
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DHEVSIM_FUZZ=ON \
      -DHEVSIM_BUILD_TESTS=OFF -DHEVSIM_BUILD_BENCHMARKS=OFF "$@" >/dev/null
cmake --build "$dir" --parallel "$(nproc)" --target fuzz_toml fuzz_csv fuzz_cycle fuzz_sweep

# Seeds: the shipped files of each kind, copied into a fresh working corpus per run (libFuzzer
# adds what it finds there; the seeds in data/ stay as they are).
seed() {  # seed TARGET PATTERN FOLDER...: the files, numbered (many share a name)
  local target=$1 pattern=$2 n=0 f
  shift 2
  while IFS= read -r f; do
    n=$((n + 1))
    cp "$f" "$dir/corpus/$target/$n-$(basename "$f")"
  done < <(find "$@" -name "$pattern" | sort)
}
rm -rf "$dir/corpus" && mkdir -p "$dir"/corpus/{toml,csv,cycle,sweep} "$dir/artifacts"
seed toml '*.toml' data
seed csv '*.csv' data
seed cycle '*.csv' data/cycles data/tests/bad_cycles data/tests/bad_inputs
seed sweep '*.toml' data/sweeps data/tests/bad_inputs

status=0
for t in toml csv cycle sweep; do
  echo "fuzz: fuzz_$t for $seconds s" >&2
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
       "$dir/src/fuzz/fuzz_$t" "$dir/corpus/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$dir/artifacts/fuzz_$t-" \
       >"$dir/fuzz_$t.log" 2>&1; then
    echo "fuzz: fuzz_$t FAILED (log $dir/fuzz_$t.log, input in $dir/artifacts/):" >&2
    tail -40 "$dir/fuzz_$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$dir/fuzz_$t.log" | tail -1 >&2 || true
  fi
done
exit $status
