#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang-14, AddressSanitizer and UBSan
# at -O1 with line tables (built in 69 s where -O2 -g took 82, with more
# edges to cover and inputs 10% slower) into build-fuzz/ and runs each on a copy of its seed corpus (fuzz/corpus/),
# one target after another. Exits non-zero if any target has a finding (a
# crash, a sanitizer report, an escaped exception, a failed invariant, a hang
# or an out-of-memory); the input is saved in build-fuzz/fuzz-findings/<target>/.
#
#   scripts/fuzz.sh                   # every target, 20000 inputs each (FUZZ_RUNS)
#   scripts/fuzz.sh --runs 100000     # a different count
#   scripts/fuzz.sh --time 600 genes  # one target for 600 s (-max_total_time)
#
# Targets: job_toml job_json profile_csv genes settings generator_toml
# workpiece_manifest.
# Environment: FUZZ_RUNS, FUZZ_BUILD_DIR (build-fuzz), FUZZ_JOBS (build jobs, nproc),
# FUZZ_TIMEOUT (seconds one input may take before it counts as a hang, 10),
# FUZZ_SEED (libFuzzer's random seed, 1).
# Prints one line per target: inputs run, seconds, coverage and features.
set -euo pipefail
cd "$(dirname "$0")/.."

runs="${FUZZ_RUNS:-20000}"
time_limit=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --time) time_limit="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(job_toml job_json profile_csv genes settings generator_toml workpiece_manifest)
for t in "${targets[@]}"; do
  [ -f "fuzz/$t.cpp" ] || { echo "fuzz.sh: unknown target '$t'" >&2; exit 2; }
done

build="${FUZZ_BUILD_DIR:-build-fuzz}"
mkdir -p "$build/fuzz-logs"
if ! {
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Sanitized \
    "-DCMAKE_CXX_FLAGS=-O1 -g1" \
    -DDEBURR_BUILD_FUZZERS=ON -DDEBURR_BUILD_TESTS=OFF -DDEBURR_BUILD_BENCHMARKS=OFF &&
    cmake --build "$build" -j "${FUZZ_JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}"
} >"$build/fuzz-logs/build.log" 2>&1; then
  tail -n 30 "$build/fuzz-logs/build.log" >&2
  echo "fuzz.sh: the build failed; the whole log is $build/fuzz-logs/build.log" >&2
  exit 1
fi

if [ -n "$time_limit" ]; then
  limit=(-max_total_time="$time_limit")
else
  limit=(-runs="$runs")
fi
# Sanitizer reports end the run; a leak is a finding too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=0
for t in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  findings="$build/fuzz-findings/$t"
  log="$build/fuzz-logs/$t.log"
  rm -rf "$corpus"
  mkdir -p "$corpus" "$findings"
  cp fuzz/corpus/"$t"/* "$corpus"/
  start=$(date +%s.%N)
  status=0
  "$build/fuzz/fuzz_$t" "${limit[@]}" -seed="${FUZZ_SEED:-1}" -timeout="${FUZZ_TIMEOUT:-10}" \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 ||
    status=$?
  seconds=$(echo "$start $(date +%s.%N)" | awk '{printf "%.1f", $2 - $1}')
  inputs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  # The last status line: "#N DONE cov: C ft: F corp: K/Sb ..." (or the last "#N ..." line).
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")
  per_second=$(awk -v n="${inputs:-0}" -v s="$seconds" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  if [ "$status" -eq 0 ]; then
    result="ok"
  else
    artifact=$(sed -n 's/.*Test unit written to //p' "$log" | tail -n 1)
    result="FINDING (exit $status; input ${artifact:-in $findings/}, log $log)"
    failed=1
  fi
  printf '%-12s %s: %s inputs in %s s (%s/s), cov %s ft %s, corpus %s\n' "$t" "$result" \
    "${inputs:-?}" "$seconds" "$per_second" "${cov:-?}" "${ft:-?}" "${corp:-?}"
done
exit "$failed"
