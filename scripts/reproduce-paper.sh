#!/usr/bin/env bash
# Runs the paper's experiments end to end (and the comparisons beyond it) and
# writes docs/results/: PNG figures and RESULTS.md with the measured tables,
# the command behind each and the time it took.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF
/usr/bin/python3 scripts/reproduce_paper.py
