#!/usr/bin/python3
"""DEAP's (mu, lambda) evolution strategy on deburr's fitness.

algorithms.eaMuCommaLambda breeds chromosomes of 34 genes with a step size
per gene (self-adaptive: tools.mutESLogNormal, tools.cxESBlend), kept within
the gene bounds, on one case under the default objective (line). It starts
from the paper's Table 1 (the ten chromosomes; beyond ten, copies moved by
U(-3, 3) per gene, as deburr's ES seeds them). Every offspring is crossed or
mutated, so each generation costs lambda evaluations; toolbox.map scores a
generation's whole offspring in one deburr.evaluate_batch call. At the end:
the best score, the burr its pass removes and the burr it leaves.

    PYTHONPATH=build/python examples/deap_es.py --mu 10 --lambda 50 --generations 40 --seed 1
"""
import argparse
import random
import time

import numpy as np
from deap import algorithms, base, creator, tools

import deburr
from example_support import report

creator.create("FitnessMax", base.Fitness, weights=(1.0,))
creator.create("Individual", list, fitness=creator.FitnessMax, strategy=None)


def initial_population(mu, sigma, lo, hi):
    table1 = deburr.table1()
    population = []
    for i in range(mu):
        genes = table1[i % len(table1)]
        if i >= len(table1):
            genes = np.clip(genes + [random.uniform(-3, 3) for _ in genes], lo, hi)
        individual = creator.Individual(genes.tolist())
        individual.strategy = [sigma] * len(individual)
        population.append(individual)
    return population


def within_bounds(lo, hi, min_strategy):
    """Decorates mate and mutate: their children's genes are clamped to the
    gene bounds, their step sizes kept at min_strategy or above."""
    def decorator(operator):
        def bounded(*args, **kwargs):
            children = operator(*args, **kwargs)
            for child in children:
                for i, gene in enumerate(child):
                    child[i] = min(max(gene, lo[i]), hi[i])
                    child.strategy[i] = max(child.strategy[i], min_strategy)
            return children
        return bounded
    return decorator


class BatchMap:
    """toolbox.map for the evaluations: the whole batch in one call of
    `evaluate` (a function of an (n, 34) array), with a progress line every
    `every` generations."""

    def __init__(self, every, generations):
        self.every, self.generations = every, generations
        self.batches, self.evaluations, self.best = 0, 0, -np.inf
        self.start = time.monotonic()

    def __call__(self, evaluate, individuals):
        scores = evaluate(np.array(individuals, dtype=np.float64)) if individuals else []
        self.evaluations += len(individuals)
        self.best = max([self.best, *scores])
        generation, self.batches = self.batches, self.batches + 1
        if generation > 0 and (generation % self.every == 0 or generation == self.generations):
            print(f"generation {generation}/{self.generations}  evaluations {self.evaluations}  "
                  f"best {self.best:.6f}  {time.monotonic() - self.start:.1f} s", flush=True)
        return [(score,) for score in scores]


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mu", type=int, default=10, help="parents (default 10)")
    parser.add_argument("--lambda", dest="lambda_", type=int, default=50,
                        help="offspring per generation (default 50)")
    parser.add_argument("--generations", type=int, default=40, help="default 40")
    parser.add_argument("--seed", type=int, default=1, help="Python's random seed (default 1)")
    parser.add_argument("--case", default="case1", help="built-in case or profile CSV")
    parser.add_argument("--sigma", type=float, default=3.0,
                        help="initial step size per gene, table units (default 3)")
    parser.add_argument("--indpb", type=float, default=0.2,
                        help="probability that a mutation changes a gene (default 0.2)")
    parser.add_argument("--cxpb", type=float, default=0.3,
                        help="share of offspring by crossover, the others by mutation (0.3)")
    parser.add_argument("--threads", type=int, default=0, help="0: one per core")
    parser.add_argument("--progress", type=int, default=0,
                        help="generations between progress lines (default: a tenth)")
    parser.add_argument("--genes-out", help="write the best chromosome here (for --genes)")
    args = parser.parse_args()
    if args.mu < 1 or args.lambda_ < args.mu or args.generations < 0:
        parser.error("need --mu >= 1, --lambda >= --mu and --generations >= 0")
    random.seed(args.seed)
    lo, hi = deburr.gene_bounds()

    toolbox = base.Toolbox()
    toolbox.register("evaluate", lambda genes: deburr.evaluate_batch(
        genes, cases=[args.case], threads=args.threads))
    batch_map = BatchMap(args.progress or max(1, args.generations // 10), args.generations)
    toolbox.register("map", batch_map)
    toolbox.register("mate", tools.cxESBlend, alpha=0.1)
    toolbox.register("mutate", tools.mutESLogNormal, c=1.0, indpb=args.indpb)
    toolbox.register("select", tools.selBest)
    toolbox.decorate("mate", within_bounds(lo, hi, min_strategy=1e-3))
    toolbox.decorate("mutate", within_bounds(lo, hi, min_strategy=1e-3))

    best = tools.HallOfFame(1)
    algorithms.eaMuCommaLambda(
        initial_population(args.mu, args.sigma, lo, hi), toolbox, mu=args.mu,
        lambda_=args.lambda_, cxpb=args.cxpb, mutpb=1 - args.cxpb, ngen=args.generations,
        halloffame=best, verbose=False)

    genes = list(best[0])
    if args.genes_out:
        with open(args.genes_out, "w") as f:
            f.write(" ".join(repr(g) for g in genes) + "\n")
    seconds = time.monotonic() - batch_map.start
    print(report(genes, args.case, batch_map.evaluations, seconds))


if __name__ == "__main__":
    main()
