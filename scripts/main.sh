#!/usr/bin/env bash
# The main job, from a fresh machine: set-up and build, then the reference hybrid checked and
# run on the NEDC (results in results/). Extra arguments go to the cycle command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
mkdir -p results
build/hevsim check reference-hev
build/hevsim cycle reference-hev nedc --out results/nedc "$@"
echo "results: results/nedc/summary.json, results/nedc/timeseries.csv"
