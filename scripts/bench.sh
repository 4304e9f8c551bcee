#!/usr/bin/env bash
# The benchmark harness: builds Release with the benchmarks, runs them (5
# repetitions each, the fastest kept) and prints one table: ns per physics
# step, evaluations per second at 1 and 2 threads, speedup and parallel
# efficiency per population, and storage as a share of a training run's wall
# time, each against its target. `--json FILE` also writes it as JSON.
set -euo pipefail
cd "$(dirname "$0")/.."
json_out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json_out="${2:?--json needs a file name}"; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown option '$1' (use --json FILE)" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_BENCHMARKS=ON >/dev/null
raw=$(mktemp)
trap 'rm -f "$raw"' EXIT
build/benchmarks/deburr_benchmarks --benchmark_repetitions=5 --benchmark_min_time=0.2 \
  --benchmark_format=json --benchmark_out="$raw" --benchmark_out_format=json >/dev/null
/usr/bin/python3 scripts/bench_table.py "$raw" ${json_out:+--json "$json_out"}
