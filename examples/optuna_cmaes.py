#!/usr/bin/python3
"""Optuna's CMA-ES on deburr's fitness.

Optuna's CmaEsSampler searches the 34 genes within the gene bounds on one
case under the default objective (line). As deburr's own CMA-ES does, it
starts from the paper's Table 1: the ten chromosomes are scored first (and
count against the budget), and the search starts at the best of them with
step size --sigma. The trials of each CMA-ES generation are asked for
together and scored in one deburr.evaluate_batch call. At the end: the best
score, the burr its pass removes and the burr it leaves.

    PYTHONPATH=build/python examples/optuna_cmaes.py --trials 2000 --seed 1
"""
import argparse
import time

import numpy as np
import optuna

import deburr
from example_support import report


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", type=int, default=500,
                        help="evaluations, the ten Table-1 chromosomes included (default 500)")
    parser.add_argument("--seed", type=int, default=1, help="the sampler's seed (default 1)")
    parser.add_argument("--case", default="case1", help="built-in case or profile CSV")
    parser.add_argument("--sigma", type=float, default=3.0,
                        help="initial step size in table units (default 3)")
    parser.add_argument("--popsize", type=int, default=14,
                        help="trials per CMA-ES generation (default 14, as deburr's CMA-ES)")
    parser.add_argument("--threads", type=int, default=0, help="0: one per core")
    parser.add_argument("--progress", type=int, default=0,
                        help="trials between progress lines (default: a tenth of --trials)")
    parser.add_argument("--genes-out", help="write the best chromosome here (for --genes)")
    args = parser.parse_args()
    table1 = deburr.table1()
    if args.trials < len(table1) or args.popsize < 2:
        parser.error(f"--trials must be at least {len(table1)} and --popsize at least 2")
    progress_every = args.progress or max(1, args.trials // 10)

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    names = [f"g{i + 1}" for i in range(deburr.GENE_COUNT)]
    lo, hi = deburr.gene_bounds()
    space = {name: optuna.distributions.FloatDistribution(low, high)
             for name, low, high in zip(names, lo, hi)}

    def score(genes):
        return deburr.evaluate_batch(genes, cases=[args.case], threads=args.threads)

    start = time.monotonic()
    table1_scores = score(table1)
    best_start = table1[int(np.argmax(table1_scores))]
    sampler = optuna.samplers.CmaEsSampler(
        x0=dict(zip(names, best_start)), sigma0=args.sigma, seed=args.seed,
        popsize=args.popsize, n_startup_trials=0)
    study = optuna.create_study(direction="maximize", sampler=sampler)
    for genes, value in zip(table1, table1_scores):
        study.add_trial(optuna.trial.create_trial(
            params=dict(zip(names, genes)), distributions=space, value=value))

    evaluations = len(table1)
    next_progress = progress_every
    while evaluations < args.trials:
        trials = [study.ask(space) for _ in range(min(args.popsize, args.trials - evaluations))]
        scores = score(np.array([[t.params[name] for name in names] for t in trials]))
        for trial, value in zip(trials, scores):
            study.tell(trial, value)
        evaluations += len(trials)
        if evaluations >= next_progress or evaluations == args.trials:
            print(f"trials {evaluations}/{args.trials}  best {study.best_value:.6f}  "
                  f"{time.monotonic() - start:.1f} s", flush=True)
            next_progress += progress_every

    best = [study.best_params[name] for name in names]
    if args.genes_out:
        with open(args.genes_out, "w") as f:
            f.write(" ".join(repr(g) for g in best) + "\n")
    print(report(best, args.case, evaluations, time.monotonic() - start))


if __name__ == "__main__":
    main()
