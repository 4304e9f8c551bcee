#!/usr/bin/python3
"""Predicted MPI efficiency at many ranks, from the costs measured on two.

Reads deburr_mpi_benchmark's lines (as scripts/bench.sh collects them: one
JSON object per layout and population) and predicts the wall time of one
generation of P evaluations on R ranks of one thread each:

  T(R, P) = max(t_e * ceil(P / R) + c_tail + c_chunk * chunks(R, P),  t_store * P)

  t_e      one evaluation on one thread (1 rank x 1 thread, the largest population)
  c_chunk  rank 0's trading per chunk handed out: its first thread's time in
           messages between its own passes (measured on 2 ranks, the largest
           population), which does not shrink with more ranks
  chunks   how many chunks the guided hand-out makes: a quarter of what is
           left over all threads, 4 to 8 passes per thread (one to two
           passes per lane)
  c_tail   the rest of what 2 ranks x 1 thread take over 1 rank x 2 threads
           (the last chunks, a result waiting for rank 0's next look), per
           generation: the least over the populations from 100 up, since it
           does not grow with the population and noise only adds to it
  t_store  committing one individual; rank 0's writer thread does it while
           the next generation is evaluated, so it bounds a generation from below

Efficiency is P * t_e / (R * T).

Usage: scaling_model.py MPI_LINES [--benchmarks JSON | --store-us US] [--ranks R ...]
                        [--populations P ...]
"""
import argparse
import math

from bench_table import fastest, fastest_layouts

LANES = 4  # kLanes (core/simulator.hpp): passes side by side on each thread


def chunks(ranks, population):
    """Chunks the guided hand-out makes for ranks - 1 workers of one thread."""
    left, count = population, 0
    while left > 0:
        left -= min(left, max(LANES, min(2 * LANES, left // (4 * ranks))))
        count += 1
    return count * (ranks - 1) / ranks  # rank 0's own share is single passes


def fit(lines):
    runs = fastest_layouts(lines)
    populations = sorted({p for p, _, _ in runs})
    largest = max(populations)
    t_e = runs[(largest, 1, 1)]["seconds"] / runs[(largest, 1, 1)]["evaluations"]
    two = runs[(largest, 2, 1)]
    c_chunk = two["trading_seconds"] / two["chunks"]
    tails = [runs[(p, 2, 1)]["seconds"] - runs[(p, 1, 2)]["seconds"] -
             runs[(p, 2, 1)]["trading_seconds"] for p in populations if p >= 100]
    c_tail = max(min(tails), 0.0)
    return t_e, c_chunk, c_tail


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("lines")
    parser.add_argument("--benchmarks",
                        help="deburr_benchmarks' JSON: t_store from BM_StoreGeneration/1000")
    parser.add_argument("--store-us", type=float, default=10.0,
                        help="committing one individual, us, without --benchmarks")
    parser.add_argument("--ranks", type=int, nargs="+", default=[2, 16, 64, 256])
    parser.add_argument("--populations", type=int, nargs="+", default=[100, 1000, 10000])
    args = parser.parse_args()
    t_e, c_chunk, c_tail = fit(args.lines)
    if args.benchmarks:
        args.store_us = fastest(args.benchmarks)[1]["BM_StoreGeneration/1000"]["ms"]
    t_store = args.store_us * 1e-6
    print(f"fitted: t_e = {t_e * 1e3:.3f} ms per evaluation, c_chunk = {c_chunk * 1e6:.1f} us of "
          f"rank 0 per chunk, c_tail = {c_tail * 1e6:.0f} us per generation; t_store = "
          f"{args.store_us:.1f} us per individual")
    print(f"{'population':>10} " + " ".join(f"{f'{r} ranks':>18}" for r in args.ranks))
    for p in args.populations:
        cells = []
        for r in args.ranks:
            compute = t_e * math.ceil(p / r) + c_tail + c_chunk * chunks(r, p)
            wall = max(compute, t_store * p)
            efficiency = p * t_e / (r * wall)
            mark = "*" if t_store * p > compute else " "
            cells.append(f"{efficiency:6.1%} {wall * 1e3:7.1f} ms{mark}")
        print(f"{p:>10} " + " ".join(f"{c:>18}" for c in cells))
    print("(efficiency, and wall time per generation; * bound by storing the generation)")


if __name__ == "__main__":
    main()
