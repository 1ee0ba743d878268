#!/usr/bin/env bash
# Two builds measured in one run, interleaved, on the same machine state:
#   bench/side_by_side.sh OLD_COMMIT [NEW_BUILD_DIR]
# builds OLD_COMMIT (Release) in a temporary worktree, then for the old and the new build:
# Google Benchmark's NEDC and step figures (one core, rounds alternating old/new, best median),
# start-up and whole commands with hyperfine (median, minimum), the sweep on 1 and 2 threads.
# Prints a Markdown section for bench/results.md. Needs an idle machine: the load average is
# printed with the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
old_commit=${1:?usage: bench/side_by_side.sh OLD_COMMIT [NEW_BUILD_DIR]}
new=${2:-build}
rounds=${HEVSIM_BENCH_ROUNDS:-3}
command -v hyperfine >/dev/null || { echo "side_by_side.sh: needs hyperfine (apt-get install hyperfine)" >&2; exit 2; }

old_tree=$(mktemp -d)
cleanup() { git worktree remove --force "$old_tree" >/dev/null 2>&1 || rm -rf "$old_tree"; }
trap cleanup EXIT
git worktree add --detach "$old_tree" "$old_commit" >/dev/null 2>&1
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$old_tree")}
fi
cmake -S "$old_tree" -B "$old_tree/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHEVSIM_BUILD_TESTS=OFF "${launcher[@]}" >/dev/null
cmake --build "$old_tree/build" --target hevsim hevsim_bench -j"$(nproc)" >/dev/null
cmake --build "$new" --target hevsim hevsim_bench -j"$(nproc)" >/dev/null
old=$old_tree/build

# Google Benchmark: the best of the rounds' medians, per benchmark and build.
gb() {  # build_dir -> "name median_ms" lines
  taskset -c 1 "$1/bench/hevsim_bench" --benchmark_filter='Nedc|Step' --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null | python3 -c '
import json, sys
scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("aggregate_name") == "median":
        print(b["run_name"], "%.9f" % (b["real_time"] * scale[b["time_unit"]]))'
}
declare -A best_old best_new
for r in $(seq "$rounds"); do
  while read -r name t; do
    [[ -z ${best_old[$name]:-} ]] || (( $(echo "$t < ${best_old[$name]}" | bc -l) )) && best_old[$name]=$t
  done < <(gb "$old")
  while read -r name t; do
    [[ -z ${best_new[$name]:-} ]] || (( $(echo "$t < ${best_new[$name]}" | bc -l) )) && best_new[$name]=$t
  done < <(gb "$new")
done

hf() {  # label command... -> "median min" in ms for old and new
  local json; json=$(mktemp)
  hyperfine -N --warmup 10 --runs "${HEVSIM_BENCH_RUNS:-100}" --export-json "$json" "$old/hevsim $*" "$new/hevsim $*" >/dev/null 2>&1
  python3 - "$json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
print(" ".join(f"{x['median'] * 1e3:.2f} {x['min'] * 1e3:.2f} {(x['user'] + x['system']) * 1e3:.2f}" for x in r))
EOF
  rm -f "$json"
}
help=$(hf --help)
check=$(hf check reference-hev)
cycle=$(hf cycle reference-hev nedc --json)

sweep() {  # build threads -> best of 3 in ms
  local b=1000000000 s e t
  for i in 1 2 3; do
    s=$(date +%s.%N); "$1/hevsim" sweep data/sweeps/scaling.toml --threads "$2" >/dev/null; e=$(date +%s.%N)
    t=$(echo "($e - $s) * 1000" | bc -l); b=$(echo "if ($t < $b) $t else $b" | bc -l)
  done
  printf '%.0f' "$b"
}
so1=$(sweep "$old" 1); so2=$(sweep "$old" 2); sn1=$(sweep "$new" 1); sn2=$(sweep "$new" 2)

nedc_s=1180
echo "## Side by side: $(git -C "$old_tree" rev-parse --short HEAD) (old) and $(git rev-parse --short HEAD)$(git diff --quiet || echo ' with local changes') (new), $(date -u +%Y-%m-%d)"
echo
echo "bench/side_by_side.sh, $rounds interleaved rounds; load average before the start-up timings: $(cut -d' ' -f1-3 /proc/loadavg)."
echo
echo "| figure | old | new | new / old |"
echo "| --- | --- | --- | --- |"
for name in BM_NedcSummaryOnly BM_NedcWithTimeSeries BM_SimulationStep; do
  o=${best_old[$name]:-nan} n=${best_new[$name]:-nan}
  case $name in
    BM_SimulationStep) printf '| one step (best median), ns | %.0f | %.0f | %.3f |\n' "$(echo "$o * 1000000" | bc -l)" "$(echo "$n * 1000000" | bc -l)" "$(echo "$n / $o" | bc -l)" ;;
    *) printf '| %s (best median), ms = x real time | %.2f = %.0f x | %.2f = %.0f x | %.3f |\n' "$name" "$o" "$(echo "$nedc_s * 1000 / $o" | bc -l)" \
         "$n" "$(echo "$nedc_s * 1000 / $n" | bc -l)" "$(echo "$n / $o" | bc -l)" ;;
  esac
done
row() {  # label "om omin ocpu nm nmin ncpu"
  read -r om omin ocpu nm nmin ncpu <<<"$2"
  printf '| %s: median / min, CPU (ms) | %s / %s, %s | %s / %s, %s | %.3f |\n' "$1" "$om" "$omin" "$ocpu" "$nm" "$nmin" "$ncpu" "$(echo "$nm / $om" | bc -l)"
}
row '`hevsim --help`' "$help"
row '`hevsim check reference-hev` (start-up + loading)' "$check"
row '`hevsim cycle reference-hev nedc --json` (whole command)' "$cycle"
read -r cm _ _ nm _ _ <<<"$cycle"
printf '| whole NEDC command at its median, x real time | %.0f x | %.0f x | |\n' "$(echo "$nedc_s * 1000 / $cm" | bc -l)" "$(echo "$nedc_s * 1000 / $nm" | bc -l)"
printf '| sweep scaling.toml, 1 / 2 threads (best of 3), ms | %s / %s = %.2f x | %s / %s = %.2f x | |\n' \
  "$so1" "$so2" "$(echo "$so1 / $so2" | bc -l)" "$sn1" "$sn2" "$(echo "$sn1 / $sn2" | bc -l)"
echo
echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)."
