#!/usr/bin/env bash
# The main job on a fresh machine: installs what is needed, builds, and
# evaluates the ten initial chromosomes of the paper's Table 1 on case1.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF
build/cli/deburr simulate --case case1 --table1 all
