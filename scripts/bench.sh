#!/usr/bin/env bash
# Benchmarks: Google Benchmark programs (one step, whole NEDC runs) and whole-command
# timings of `hevsim cycle`, with the machine they ran on. Writes bench/results.md.
set -euo pipefail
cd "$(dirname "$0")/.."
# HEVSIM_BUILD_DIR: an already configured build folder to use instead of setting up build/.
b=${HEVSIM_BUILD_DIR:-build}
if [ -z "${HEVSIM_BUILD_DIR:-}" ]; then scripts/setup.sh build; fi
cmake --build "$b" --target hevsim hevsim_bench hevsim_optimal_bench -j"$(nproc)" >/dev/null
out=bench/results.md
{
  echo "# Benchmark results"
  echo
  echo "Run by scripts/bench.sh on $(date -u +%Y-%m-%d) at commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')."
  echo "Machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')."
  echo
  echo '## Google Benchmark (one core; 5 repetitions: mean, median, spread)'
  echo
  echo 'The virtual machine shows occasional slow spells (a run 50 % slower on one core than on the'
  echo 'other a minute apart): the median is the figure to read.'
  echo
  echo '```'
  gb=$(mktemp)
  taskset -c 0 $b/bench/hevsim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>&1 | grep -vE '^\*\*\*|^$' >"$gb"
  cat "$gb"
  echo '```'
  echo
  # Targets of issue 9 (NEDC: 1180 s simulated): 50 000 x real time (< 23.6 ms) with the
  # summary only, 20 000 x (< 59 ms) with the time series.
  awk '/BM_NedcSummaryOnly_median/ {s=$4} /BM_NedcWithTimeSeries_median/ {t=$4}
       END {printf "Targets: summary only %.1f ms = %.0f x real time (target 50 000 x: %s); with the time series %.1f ms = %.0f x (target 20 000 x: %s)\n",
            s, 1180000/s, (1180000/s >= 50000 ? "met" : "NOT met"), t, 1180000/t, (1180000/t >= 20000 ? "met" : "NOT met")}' "$gb"
  rm -f "$gb"
  echo
  echo '## Whole command: `hevsim cycle reference-hev nedc --json` (10 runs, one core)'
  echo
  best=1000000000; total=0
  for i in $(seq 10); do
    s=$(date +%s.%N); taskset -c 0 $b/hevsim cycle reference-hev nedc --json >/dev/null; e=$(date +%s.%N)
    t=$(echo "$e - $s" | bc -l); total=$(echo "$total + $t" | bc -l)
    best=$(echo "if ($t < $best) $t else $best" | bc -l)
  done
  printf 'best %.1f ms, mean %.1f ms (includes loading the vehicle and printing)\n' \
    "$(echo "$best * 1000" | bc -l)" "$(echo "$total * 100" | bc -l)"
  echo
  echo "Peak memory of one run: $( { /usr/bin/time -v $b/hevsim cycle reference-hev nedc --json >/dev/null; } 2>&1 | awk -F: '/Maximum resident/ {print $2}' | sed 's/^ //') kB"
  echo
  echo '## Sweep throughput: `hevsim sweep data/sweeps/scaling.toml` (32 NEDC/FTP-75 runs), 1 vs 2 threads'
  echo
  t1=1000000000; t2=1000000000
  for i in 1 2 3; do
    s=$(date +%s.%N); "$b/hevsim" sweep data/sweeps/scaling.toml --threads 1 >/tmp/hevsim_sweep1.csv; e=$(date +%s.%N)
    t1=$(echo "t=$e - $s; if (t < $t1) t else $t1" | bc -l)
    s=$(date +%s.%N); "$b/hevsim" sweep data/sweeps/scaling.toml --threads 2 >/tmp/hevsim_sweep2.csv; e=$(date +%s.%N)
    t2=$(echo "t=$e - $s; if (t < $t2) t else $t2" | bc -l)
  done
  cmp -s /tmp/hevsim_sweep1.csv /tmp/hevsim_sweep2.csv && same=identical || same=DIFFERENT
  printf 'best of 3: 1 thread %.0f ms, 2 threads %.0f ms, speed-up %.2fx (target >= 1.8x); tables %s\n' \
    "$(echo "$t1 * 1000" | bc -l)" "$(echo "$t2 * 1000" | bc -l)" "$(echo "$t1 / $t2" | bc -l)" "$same"
  echo
  echo "Load average while measuring: $(cut -d' ' -f1-3 /proc/loadavg) (the 2-thread figure needs both cores free)"
  echo
  rss() { { /usr/bin/time -v "$b/hevsim" sweep "$1" --threads 2 >/dev/null; } 2>&1 | awk -F: '/Maximum resident/ {print $2}' | sed 's/^ //'; }
  echo "Peak memory (2 threads): 8 runs (data/sweeps/example.toml) $(rss data/sweeps/example.toml) kB," \
       "32 runs (data/sweeps/scaling.toml) $(rss data/sweeps/scaling.toml) kB: summaries only, no growth with the run count"
  echo
  echo '## DP fuel bound: `hevsim_optimal_bench` (NEDC, default grid, 1 and 2 threads) and the whole `hevsim optimal` command'
  echo
  echo "Issue 19's target: the NEDC solve within 20 s and 2 GB on the two cores, the same result for 1 and 2 threads"
  echo '(same_as_1_thread = 1: the 2-thread bound and cost-to-go are the 1-thread ones bit for bit).'
  echo
  echo '```'
  $b/bench/hevsim_optimal_bench 2>&1 | grep -vE '^\*\*\*|^$'
  echo '```'
  echo
  tv=$(mktemp)
  { /usr/bin/time -v "$b/hevsim" optimal reference-hev nedc --threads 2 >/dev/null; } 2>"$tv" || true
  echo "Whole command \`hevsim optimal reference-hev nedc --threads 2\` (the DP, the rule-based and ECMS figures):" \
       "elapsed $(awk -F': ' '/Elapsed/ {print $2}' "$tv"), peak memory $(awk -F: '/Maximum resident/ {print $2}' "$tv" | sed 's/^ //') kB"
  rm -f "$tv"
  echo
  echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out"
