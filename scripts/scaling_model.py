#!/usr/bin/python3
"""Predicted MPI efficiency at many ranks, from the costs measured on two.

Reads deburr_mpi_benchmark's lines (as scripts/bench.sh collects them: one
JSON object per layout and population) and fits

  T(R, P) = max(t_e * ceil(P / R) + c_gen + c_eval * P,  t_store * P)

the wall time of one generation of P evaluations on R ranks of one thread:
t_e is one evaluation (1 rank x 1 thread, population 1000), c_gen and
c_eval the coordination per generation and per evaluation (least squares on
the measured excess of 2 ranks x 1 thread over 1 rank x 2 threads: the
last chunks' tail, waiting for rank 0's next look, and rank 0's share of
every message), and t_store the commit of one individual, which rank 0's
writer thread does while the next generation is evaluated (it bounds the
generation from below). Efficiency is P * t_e / (R * T).

Usage: scaling_model.py MPI_LINES [--store-us US] [--ranks R ...] [--populations P ...]
"""
import argparse
import json
import math


def fit(lines):
    runs = {}
    for line in open(lines):
        r = json.loads(line)
        runs[(r["population"], r["ranks"], r["threads"])] = r
    populations = sorted({p for p, _, _ in runs})
    xs, ys = [], []
    for p in populations:
        xs.append(runs[(p, 2, 1)]["evaluations"])
        ys.append(runs[(p, 2, 1)]["seconds"] - runs[(p, 1, 2)]["seconds"])
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    c_eval = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    c_eval = max(c_eval, 0.0)
    c_gen = max(my - c_eval * mx, 0.0)
    big = runs[(max(populations), 1, 1)]
    t_e = big["seconds"] / big["evaluations"]
    return t_e, c_gen, c_eval


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("lines")
    parser.add_argument("--store-us", type=float, default=6.5,
                        help="committing one individual, us (docs/BENCHMARKS.md: 6.5 ms per 1000)")
    parser.add_argument("--ranks", type=int, nargs="+", default=[2, 16, 64, 256])
    parser.add_argument("--populations", type=int, nargs="+", default=[100, 1000, 10000])
    args = parser.parse_args()
    t_e, c_gen, c_eval = fit(args.lines)
    t_store = args.store_us * 1e-6
    print(f"fitted: t_e = {t_e * 1e3:.3f} ms per evaluation, c_gen = {c_gen * 1e6:.0f} us per "
          f"generation, c_eval = {c_eval * 1e6:.2f} us per evaluation; t_store = "
          f"{args.store_us:.1f} us per individual")
    print(f"{'population':>10} " + " ".join(f"{f'{r} ranks':>18}" for r in args.ranks))
    for p in args.populations:
        cells = []
        for r in args.ranks:
            compute = t_e * math.ceil(p / r) + c_gen + c_eval * p
            wall = max(compute, t_store * p)
            efficiency = p * t_e / (r * wall)
            bound = "storage" if t_store * p > compute else ""
            cells.append(f"{efficiency:6.1%} {wall * 1e3:7.1f} ms{'*' if bound else ' '}")
        print(f"{p:>10} " + " ".join(f"{c:>18}" for c in cells))
    print("(efficiency, and wall time per generation; * bound by storing the generation)")


if __name__ == "__main__":
    main()
