#!/usr/bin/env bash
# The main job, from a fresh machine: set-up and build, then the reference study of the
# reference hybrid. Extra arguments go to the study command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
build/hevsim check reference-hev
