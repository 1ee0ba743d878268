#!/usr/bin/env bash
# The main job, from a fresh machine: set-up and build, then the reference study of the
# reference hybrid: key figures, an NEDC run with its time series, the fuel test matrix
# (battery-corrected), the performance summary, and the comparison with the conventional
# cars; then the same study as one HTML report (plots, tables) with JSON, CSV and .mat
# exports in results/study/. Everything is written to results/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
out=results
mkdir -p "$out"
hevsim=build/hevsim
$hevsim check reference-hev
$hevsim cycle reference-hev nedc --out "$out/nedc"
$hevsim fuel reference-hev --matrix --out "$out/fuel"
$hevsim perf reference-hev --out "$out/performance" summary
$hevsim compare reference-hev conventional-120kw conventional-96kw | tee "$out/compare.txt"
echo
# The report: key figures printed, everything else in the HTML file and its exports.
$hevsim study reference-hev --out "$out/study"
echo
echo "results in $out/: nedc/ (summary.json, timeseries.csv), fuel/ (fuel.json, fuel_matrix.csv), performance/, compare.txt,"
echo "  study/ (report.html: open it in a browser; study.json, study.mat, nedc.mat, CSV tables)"
