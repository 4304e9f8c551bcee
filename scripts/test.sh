#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs what is needed, builds
# with the tests, and runs them through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_TESTS=ON
ctest --test-dir build --output-on-failure -j "$(nproc)"
