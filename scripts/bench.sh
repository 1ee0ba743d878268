#!/usr/bin/env bash
# Benchmarks: Google Benchmark programs (one step, whole NEDC runs) and whole-command
# timings of `hevsim cycle`, with the machine they ran on. Writes bench/results.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
out=bench/results.md
{
  echo "# Benchmark results"
  echo
  echo "Run by scripts/bench.sh on $(date -u +%Y-%m-%d) at commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')."
  echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')."
  echo
  echo '## Google Benchmark (one core)'
  echo
  echo '```'
  taskset -c 0 build/bench/hevsim_bench --benchmark_min_time=1 2>&1 | grep -vE '^\*\*\*|^$'
  echo '```'
  echo
  echo '## Whole command: `hevsim cycle reference-hev nedc --json` (10 runs, one core)'
  echo
  best=1e9; total=0
  for i in $(seq 10); do
    s=$(date +%s.%N); taskset -c 0 build/hevsim cycle reference-hev nedc --json >/dev/null; e=$(date +%s.%N)
    t=$(echo "$e - $s" | bc -l); total=$(echo "$total + $t" | bc -l)
    best=$(echo "if ($t < $best) $t else $best" | bc -l)
  done
  printf 'best %.1f ms, mean %.1f ms (includes loading the vehicle and printing)\n' \
    "$(echo "$best * 1000" | bc -l)" "$(echo "$total * 100" | bc -l)"
  echo
  echo "Peak memory of one run: $( { /usr/bin/time -v build/hevsim cycle reference-hev nedc --json >/dev/null; } 2>&1 | awk -F: '/Maximum resident/ {print $2}' | sed 's/^ //') kB"
} | tee "$out"
