#!/usr/bin/env bash
# The benchmark harness: builds Release with the benchmarks, runs them (5
# repetitions each, the fastest kept) and prints one table: ns per physics
# step, evaluations per second at 1 and 2 threads, speedup and parallel
# efficiency per population, storage as a share of a training run's wall
# time, and 2 MPI ranks x 1 thread against 1 rank x 2 threads (efficiency,
# coordination cost per generation and per evaluation), each against its
# target. `--json FILE` also writes it as JSON.
set -euo pipefail
cd "$(dirname "$0")/.."
json_out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json_out="${2:?--json needs a file name}"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown option '$1' (use --json FILE)" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_BENCHMARKS=ON >/dev/null
raw=$(mktemp)
mpi=$(mktemp)
trap 'rm -f "$raw" "$mpi"' EXIT
build/benchmarks/deburr_benchmarks --benchmark_repetitions=5 --benchmark_min_time=0.2 \
  --benchmark_format=json --benchmark_out="$raw" --benchmark_out_format=json >/dev/null
# One generation on 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1
# thread (each the fastest of about 2 s of repetitions), in five rounds
# taking turns, so that a slow spell of the machine hits every layout alike.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
for round in 1 2 3 4 5; do
  for population in 10 100 1000; do
    for threads in 1 2; do
      build/benchmarks/deburr_mpi_benchmark --population "$population" --threads "$threads" \
        >>"$mpi"
    done
    mpirun -np 2 build/benchmarks/deburr_mpi_benchmark --population "$population" --threads 1 \
      >>"$mpi"
  done
done
/usr/bin/python3 scripts/bench_table.py "$raw" --mpi "$mpi" ${json_out:+--json "$json_out"}
echo
echo "MPI scaling model (scripts/scaling_model.py, docs/SCALING.md):"
/usr/bin/python3 scripts/scaling_model.py "$mpi" --benchmarks "$raw"
