#!/usr/bin/env bash
# The main job, from a fresh machine: set-up and build, then the reference study of the
# reference hybrid: key figures, then `hevsim study` (an NEDC run with its time series, the
# fuel test matrix corrected to zero battery balance, the performance summary and the
# traction diagrams, in one HTML report with JSON, CSV and .mat exports), and the comparison
# with the conventional cars. Everything is written to results/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
out=results
mkdir -p "$out"
hevsim=build/hevsim
$hevsim check reference-hev
$hevsim compare reference-hev conventional-120kw conventional-96kw | tee "$out/compare.txt"
echo
# Last, so that its table of key figures and the report's place end the output.
$hevsim study reference-hev --out "$out/study"
echo
echo "results in $out/: compare.txt, study/ (report.html: open it in a browser; study.json, study.mat,"
echo "  nedc.mat, nedc/timeseries.csv, fuel_matrix.csv, performance.csv, dimensioning.csv, traction_curves.csv, ...)"
