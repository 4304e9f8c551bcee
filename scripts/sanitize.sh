#!/usr/bin/env bash
# The checks under sanitizers, each in its own build directory:
#   address  the test suite built with AddressSanitizer and UndefinedBehavior-
#            Sanitizer (float-to-integer overflow included), clang-14, which
#            builds it in 200 s where g++ took 266; the longest end-to-end
#            tests and the bit-for-bit repeats are left out (they run in the
#            plain build).
#   thread   a two-thread training, with its writer thread, then an interrupt
#            and a resume, and a training on two MPI ranks, under ThreadSanitizer: clang-14 with LLVM's OpenMP
#            and its Archer tool, which tells ThreadSanitizer about OpenMP's
#            own synchronisation.
# Any report fails the run. Usage: scripts/sanitize.sh [address|thread|all]
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-all}"
jobs="$(nproc)"

# The end-to-end trainings of tests/cli/train_test.cpp (kills at every
# moment, signals, concurrent starts and resumes, readers beside a writer, a
# full disk) and of tests/cli/batch_test.cpp (workers killed, paused and
# drained against leases of half a second), 10 to 50 s each when sanitized;
# the plain build's suite runs them, and the thread mode below trains,
# interrupts, resumes and works a queue sanitized. So do the README's
# commands in order (tests/scripts/readme_test.py, 106 s sanitized: its
# trainings), the readers beside a training worker (63 s) and the plotting
# scripts on real output (28 s, matplotlib most of it).
# The tests under mpirun (tests/cli/mpi_test.cpp) are left out too: Open MPI
# keeps allocations to its exit, which LeakSanitizer reports; the thread mode
# trains under mpirun instead.
# And the tests that train or evaluate the same thing again to compare the
# bits (on one and two threads, before and after a resume, in one to eight
# lanes): a repeat runs the code the first run ran, on memory laid out alike,
# so it shows a sanitizer nothing new; they are about a third of the
# sanitized suite's time, and the plain build runs them.
long_tests='^Train\.|^Batch\.|^Mpi|^Readme\.|^Serve\.ManyReadersBesideAWorker|^Scripts\.PlotsDrawFromRealOutput'
repeats='BitIdentical|ContinuesExactly|ResumesToTheUninterruptedResult|ContinuesWithItsValidationBestSoFar|IsTheSameOnAnyThreads'

# -O1 with line tables: reports name the file and line, and the build stays
# within a few minutes on 2 cores. "Sanitized" is no CMake build type, so
# these flags are all there is.
flags=(-DCMAKE_BUILD_TYPE=Sanitized "-DCMAKE_CXX_FLAGS=-O1 -g1" -DDEBURR_BUILD_BENCHMARKS=OFF)

address() {
  local start=$SECONDS
  cmake -S . -B build-asan "${flags[@]}" -DCMAKE_CXX_COMPILER=clang++-14 \
    -DDEBURR_SANITIZE=address -DDEBURR_BUILD_TESTS=ON >/dev/null
  cmake --build build-asan -j "$jobs" >/dev/null
  local built=$SECONDS
  ASAN_OPTIONS=detect_leaks=1:exitcode=86 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -j "$jobs" --output-on-failure -E "$long_tests|$repeats"
  echo "sanitize: address: built in $((built - start)) s, tests in $((SECONDS - built)) s"
}

thread() {
  local start=$SECONDS
  cmake -S . -B build-tsan "${flags[@]}" -DCMAKE_CXX_COMPILER=clang++-14 \
    -DDEBURR_SANITIZE=thread -DDEBURR_BUILD_TESTS=OFF >/dev/null
  cmake --build build-tsan -j "$jobs" --target deburr >/dev/null
  local built=$SECONDS
  local dir
  dir="$(mktemp -d)"
  trap 'rm -rf "$dir"' RETURN
  export OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so
  export TSAN_OPTIONS="halt_on_error=1 exitcode=66 ignore_noninstrumented_modules=1"
  local deburr=build-tsan/cli/deburr
  "$deburr" train --db "$dir/t.db" --threads 2 --population 40 --generations 8 --quiet >/dev/null
  "$deburr" train --db "$dir/t.db" --threads 2 --population 400 --generations 50 --quiet \
    >/dev/null 2>"$dir/interrupted.err" &
  local pid=$!
  sleep 3
  kill -INT "$pid"
  local status=0
  wait "$pid" || status=$?
  if [ "$status" -ne 130 ] && [ "$status" -ne 0 ]; then
    cat "$dir/interrupted.err" >&2
    echo "sanitize: thread: the interrupted training exited with $status" >&2
    exit 1
  fi
  if [ "$status" -eq 130 ]; then
    "$deburr" resume 2 --db "$dir/t.db" --threads 2 --quiet >/dev/null
  fi
  # Rank 0's dispatcher thread beside its OpenMP threads, under mpirun.
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun -np 2 -x TSAN_OPTIONS -x OMP_TOOL_LIBRARIES "$deburr" train --db "$dir/m.db" \
    --threads 2 --population 40 --generations 8 --quiet >/dev/null
  # A worker's heartbeat thread beside training and the writer thread, and
  # the HTTP server's request threads.
  printf '[es]\npopulation = 40\n[stop]\nmax_generations = 20\n' >"$dir/job.toml"
  "$deburr" submit "$dir/job.toml" --seeds 1-2 --db "$dir/q.db" >/dev/null
  "$deburr" worker --db "$dir/q.db" --once --threads 2 --heartbeat 0.01 --lease-timeout 5 \
    --quiet
  "$deburr" serve --db "$dir/q.db" --listen 127.0.0.1:0 >"$dir/serve.out" &
  local server=$!
  local url=""
  for _ in $(seq 100); do
    url=$(grep -o 'http://[^ ]*' "$dir/serve.out" || true)
    [ -n "$url" ] && break
    sleep 0.1
  done
  local requests=()
  for path in api/runs api/jobs api/runs/1/generations api/runs/1/best api/runs/2/best/pass; do
    for _ in 1 2; do
      curl -sf "${url}${path}" >/dev/null &
      requests+=($!)
    done
  done
  for request in "${requests[@]}"; do wait "$request"; done
  kill -TERM "$server"
  wait "$server"
  printf 'optimizer = "cmaes"\n' >"$dir/cmaes.toml"
  "$deburr" train --db "$dir/t.db" --threads 2 --generations 5 --quiet --set objective=paper \
    --config "$dir/cmaes.toml" >/dev/null
  echo "sanitize: thread: built in $((built - start)) s, trainings in $((SECONDS - built)) s"
}

case "$mode" in
  address) address ;;
  thread) thread ;;
  all) address && thread ;;
  *) echo "usage: scripts/sanitize.sh [address|thread|all]" >&2; exit 2 ;;
esac
