#!/usr/bin/env bash
# The main job on a fresh machine: installs what is needed, builds, and runs
# the paper's training job (case1, the ten Table-1 chromosomes, 100
# generations of the evolution strategy), stored in deburr.db; then prints the
# learned rule base.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF
build/cli/deburr train --db deburr.db --name paper
build/cli/deburr best paper --db deburr.db --rules
