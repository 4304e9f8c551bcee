#!/usr/bin/env bash
# The benchmark harness: builds Release with the benchmarks, runs them (5
# repetitions each, the fastest kept) and prints one table: the race of the
# batched simulator against the scalar path built beside it (ns per
# evaluation-step at 1 to 8 lanes, evaluations per second per core on real
# generations, whole jobs at 1 and 2 threads), storage as a share of a
# training run's wall time, 2 MPI ranks x 1 thread against 1 rank x 2
# threads, and peak memory up to population 10,000, each against its
# target. `--json FILE` also writes it as JSON.
set -euo pipefail
cd "$(dirname "$0")/.."
json_out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --json) json_out="${2:?--json needs a file name}"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench.sh: unknown option '$1' (use --json FILE)" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
scripts/build.sh -DDEBURR_BUILD_BENCHMARKS=ON >/dev/null
raw=$(mktemp)
mpi=$(mktemp)
rss=$(mktemp)
scratch=$(mktemp -d)
trap 'rm -rf "$raw" "$mpi" "$rss" "$scratch"' EXIT
build/benchmarks/deburr_benchmarks --benchmark_repetitions=5 --benchmark_min_time=0.2 \
  --benchmark_format=json --benchmark_out="$raw" --benchmark_out_format=json >/dev/null
# Whether the first two CPUs run alike now: a population-100 generation
# pinned to each, within 5%. On a shared VM they can be 1.5x apart for
# minutes, and then a 1-thread run is fast or slow by where it lands while
# 2 threads always get the slow one: every 2-core comparison is wrong.
generation_seconds_on() {
  taskset -c "$1" build/benchmarks/deburr_mpi_benchmark --population 100 --threads 1 |
    /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["seconds"])'
}
cpus_alike() {
  /usr/bin/python3 -c 'import sys; a, b = map(float, sys.argv[1:]); sys.exit(max(a, b) > 1.05 * min(a, b))' \
    "$(generation_seconds_on 0)" "$(generation_seconds_on 1)"
}
# One generation on 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1
# thread (each the fastest of about 2 s of repetitions), in five rounds
# taking turns, so that a slow spell of the machine hits every layout alike;
# a round starts only once the two CPUs run alike (up to 20 tries 10 s apart,
# then it runs anyway, and the table says how many rounds were disturbed).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
disturbed=0
for round in 1 2 3 4 5; do
  tries=0
  until cpus_alike; do
    tries=$((tries + 1))
    if [ "$tries" -ge 20 ]; then disturbed=$((disturbed + 1)); break; fi
    sleep 10
  done
  for population in 10 100 1000; do
    for threads in 1 2; do
      build/benchmarks/deburr_mpi_benchmark --population "$population" --threads "$threads" \
        >>"$mpi"
    done
    mpirun -np 2 build/benchmarks/deburr_mpi_benchmark --population "$population" --threads 1 \
      >>"$mpi"
  done
done
# Peak memory (RSS) of a training run of one generation after the initial
# population, on 2 threads, at growing populations: it must grow no more
# than linearly.
for population in 100 1000 10000; do
  kb=$( { /usr/bin/time -f '%M' build/cli/deburr train --quiet --threads 2 \
          --population "$population" --generations 1 --db "$scratch/rss-$population.db" \
          --name rss >/dev/null; } 2>&1 | tail -1)
  echo "{\"population\": $population, \"generations\": 1, \"max_rss_kb\": $kb}" >>"$rss"
done
/usr/bin/python3 scripts/bench_table.py "$raw" --mpi "$mpi" --disturbed-rounds "$disturbed" \
  --rss "$rss" ${json_out:+--json "$json_out"}
echo
echo "MPI scaling model (scripts/scaling_model.py, docs/SCALING.md):"
/usr/bin/python3 scripts/scaling_model.py "$mpi" --benchmarks "$raw"
