#!/usr/bin/env bash
# Trains rules on one case, three and drawn workpieces under the mean, min and
# CVaR fitness with the ES, CMA-ES and IPOP-CMA-ES, selects each on a
# validation set and scores it on a test set, then the long job at 30 times
# the paper's budget; writes docs/results/ROBUST.md, robust-runs.csv and the
# robust-*.png figures with the time it took (the aim: at most 30 minutes on
# 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF
/usr/bin/python3 scripts/robustness.py
