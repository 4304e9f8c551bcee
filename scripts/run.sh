#!/usr/bin/env bash
# The main job on a fresh machine: installs what is needed, builds, and runs
# the paper's training job (case1, the ten Table-1 chromosomes, 100
# generations of the evolution strategy) under the default objective, line,
# stored in deburr.db. It ends with the score, the burr removed and the max
# burr left of the best initial chromosome and of the trained rules
# ('deburr best main --rules' then prints the learned rule base).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF
build/cli/deburr train --db deburr.db --name main
