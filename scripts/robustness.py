#!/usr/bin/python3
"""The robustness evidence: trains rules on one case, on three and on drawn
workpieces, under the mean, min and CVaR fitness, with the ES, CMA-ES and
CMA-ES with IPOP restarts, seeds 1-5, each selected on one validation set and
scored on one test set; then the long job, the same job at 1 and 30 times the
paper's budget. Writes docs/results/ROBUST.md, robust-runs.csv and the
robust-*.png figures. Called by scripts/robustness.sh after the build; fixed
seeds, so a second run gives the same tables (not the same timings).
"""
import concurrent.futures
import csv
import math
import os
import shutil
import sqlite3
import statistics
import sys
import time
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from deburr_commands import ROOT, Deburr, job_file  # noqa: E402
from robust_stats import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED  # noqa: E402
from robust_stats import bootstrap_interval, wilcoxon_exact  # noqa: E402

OUT = os.path.join(ROOT, "docs", "results")
WORK = os.path.join(ROOT, "build", "robustness")
DB = os.path.join(WORK, "robust.db")
SEEDS = [1, 2, 3, 4, 5]
PAPER_BUDGET = 910  # the paper job's evaluations: 10 + 100 x 9
LONG_FACTOR = 30
CVAR_ALPHA = 0.2
WORKERS = 2  # trainings side by side, one thread each: the 2 cores
AIM_MINUTES = 30

# The common sets, each drawn once with the default generator: (seed, count).
VALIDATION = (9101, 48)
SMALL_VALIDATION = 16  # its first 16, a smaller validation set the runs are also read by
STALLS = [100, 300]  # validation_stall values the long runs are read by afterwards
TEST = (9202, 48)
TRAINING_DRAW = (9303, 16)
RESAMPLE = 10  # generated training draws its 16 afresh every this many generations

DRAWN = f"[{{ generate = {TRAINING_DRAW[1]}, seed = {TRAINING_DRAW[0]} }}]"
TRAININGS = {  # the cases of each training, and its resample
    "case1": ('["case1"]', 0),
    "case1-3": ('["case1", "case2", "case3"]', 0),
    "generated": (DRAWN, RESAMPLE),
}
# One case: mean, min and CVaR are its score, so it trains once; its job's
# fitness is cvar, which is what it is selected by on validation.
FITNESSES = {"case1": ["cvar"], "case1-3": ["mean", "min", "cvar"],
             "generated": ["mean", "min", "cvar"]}
OPTIMIZERS = ["ES", "CMA-ES", "IPOP-CMA-ES"]
IPOP_RESTARTS = 9
VALIDATION_TOP_K = 1  # the generation's best by training fitness is the one validated
LONG_TRAINING, LONG_FITNESS = "generated", "cvar"
LONG_CANDIDATES = ["ES", "IPOP-CMA-ES"]
OVERFITTING_SEED = 1
PLOTTED_GENERATIONS = 300  # at most, evenly spaced: each is scored on the test set

cli = Deburr("robustness")


@dataclass(frozen=True)
class Method:
    training: str
    fitness: str
    optimizer: str

    @property
    def key(self):
        return f"{self.training}-{self.fitness}-{self.optimizer.lower()}"

    @property
    def label(self):
        fitness = "one case" if self.training == "case1" else self.fitness
        return f"{self.training} / {fitness} / {self.optimizer}"


@dataclass(frozen=True)
class Run:
    method: Method
    budget: int
    seed: int

    @property
    def name(self):
        return f"{self.method.key}-{self.budget}-seed{self.seed}"


def job_text(method, budget):
    """The job file of a method at a budget in evaluations; the sets are the
    manifests beside it."""
    optimizer = "es" if method.optimizer == "ES" else "cmaes"
    cases, resample = TRAININGS[method.training]
    lines = [f'name = "{method.key}-{budget}"',
             f"cases = {cases}",
             'validation = ["validation/workpieces.toml"]',
             'test = ["test/workpieces.toml"]',
             f"validation_top_k = {VALIDATION_TOP_K}",
             f'fitness = "{method.fitness}"',
             f"cvar_alpha = {CVAR_ALPHA}",
             f'optimizer = "{optimizer}"']
    if resample:
        lines.append(f"resample = {resample}")
    if method.optimizer == "IPOP-CMA-ES":
        lines += ["", "[cmaes]", f"restarts = {IPOP_RESTARTS}"]
    lines += ["", "[stop]", "max_generations = 1000000", f"max_evaluations = {budget}"]
    return "\n".join(lines) + "\n"


def job_path(method, budget):
    return os.path.join(WORK, f"{method.key}-{budget}.toml")


def draw_sets():
    for folder, (seed, count) in (("validation", VALIDATION), ("test", TEST)):
        cli.run(["workpieces", "--seed", str(seed), "--count", str(count), "--out",
                 os.path.join(WORK, folder)], f"the {folder} set: {count} drawn, seed {seed}")


def expected_cost(run):
    """A rough relative cost, to start the longest trainings first."""
    cases = {"case1": 1, "case1-3": 3}.get(run.method.training, TRAINING_DRAW[1])
    pass_length = 2.5 if run.method.optimizer == "ES" else 1  # the ES's passes are longer
    return run.budget * (cases + VALIDATION[1]) * pass_length


def train_all(runs):
    """Trains every run, WORKERS at a time on one thread each, longest first;
    records one command per job file."""
    for method, budget in dict.fromkeys((r.method, r.budget) for r in runs):
        job_file(WORK, f"{method.key}-{budget}", job_text(method, budget))
        cli.record_deburr(f"{method.label} at {budget} evaluations, S = 1 to 5",
                          ["train", "--config", job_path(method, budget), "--db", DB,
                           "--name", f"{method.key}-{budget}-seedS", "--seed", "S",
                           "--threads", "1", "--quiet"])
    order = sorted(runs, key=expected_cost, reverse=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=WORKERS) as pool:
        list(pool.map(lambda r: cli.train(DB, r.name, ["--config", job_path(r.method, r.budget),
                                                       "--seed", str(r.seed), "--threads", "1"]),
                      order))


def cvar(scores, alpha=CVAR_ALPHA):
    """docs/MODEL.md's CVaR: the mean of the worst ceil(alpha n) scores."""
    k = min(len(scores), max(1, math.ceil(alpha * len(scores))))
    return sum(s / k for s in sorted(scores)[:k])


def run_record(run, listed):
    """The per-run figures of robust-runs.csv, and the test workpieces' scores
    and burr removed of its selected rules."""
    best = cli.best(DB, run.name)
    held = best["held_out"]
    test = held["test"]
    on_test = [w for w in held["workpieces"] if w["set"] == "test"]
    record = {
        "training": run.method.training, "fitness": run.method.fitness,
        "optimizer": run.method.optimizer, "budget": run.budget, "seed": run.seed,
        "run": run.name, "evaluations": listed["evaluations"],
        "generations": listed["generations"], "selected_gen": held["gen"],
        "training_fitness": held["training"]["fitness"],
        "validation_fitness": held["validation"]["fitness"],
        "test_cvar": test["cvar"], "test_mean": test["mean"], "test_min": test["min"],
        "test_removed_mean": statistics.mean(w["removed_frac"] for w in on_test),
        "test_removed_worst": test["worst_removed_frac"],
        "test_burr_left_mm": test["max_burr_left"] * 1e3,
        "test_gouge_mm": test["max_gouge"] * 1e3,
        "test_force_n": test["max_force"],
    }
    workpieces = {"score": [w["score"] for w in on_test],
                  "removed": [w["removed_frac"] for w in on_test]}
    return record, workpieces


CSV_COLUMNS = ["training", "fitness", "optimizer", "budget", "seed", "run", "evaluations",
               "generations", "selected_gen", "training_fitness", "validation_fitness",
               "test_cvar", "test_mean", "test_min", "test_removed_mean", "test_removed_worst",
               "test_burr_left_mm", "test_gouge_mm", "test_force_n"]


def write_runs_csv(records):
    with open(os.path.join(OUT, "robust-runs.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for r in records:
            writer.writerow({k: (f"{r[k]:.10g}" if isinstance(r[k], float) else r[k])
                             for k in CSV_COLUMNS})


# The per-method figures: (record key, column head, format of one value).
FIGURES = [("test_cvar", "test CVaR 0.2", "{:.3f}"),
           ("test_removed_mean", "burr removed, mean", "{:.1%}"),
           ("test_removed_worst", "burr removed, worst", "{:.1%}"),
           ("test_burr_left_mm", "max burr left [mm]", "{:.3f}"),
           ("test_gouge_mm", "max gouge [mm]", "{:.4f}")]


def with_interval(values, fmt):
    low, high = bootstrap_interval(values)
    return f"{fmt.format(statistics.mean(values))} [{fmt.format(low)}, {fmt.format(high)}]"


def by_seed(records, method, budget):
    rows = [r for r in records if Method(r["training"], r["fitness"], r["optimizer"]) == method
            and r["budget"] == budget]
    return sorted(rows, key=lambda r: r["seed"])


def figure_table(groups, first_head):
    """Markdown rows, one per (label, records of seeds 1-5): each figure's mean
    over seeds with its bootstrap interval."""
    md = [f"| {first_head} | " + " | ".join(h for _, h, _ in FIGURES) +
          " | validation fitness | evaluations |",
          "| --- | " + " | ".join("---" for _ in FIGURES) + " | --- | --- |"]
    for label, rows in groups:
        cells = [with_interval([r[k] for r in rows], fmt) for k, _, fmt in FIGURES]
        md.append(f"| {label} | " + " | ".join(cells) +
                  f" | {statistics.mean(r['validation_fitness'] for r in rows):.3f} | "
                  f"{statistics.mean(r['evaluations'] for r in rows):.0f} |")
    return md


def paired_test_line(label_a, rows_a, label_b, rows_b):
    a = [r["test_cvar"] for r in rows_a]
    b = [r["test_cvar"] for r in rows_b]
    w, n, p = wilcoxon_exact(a, b)
    wins = sum(x > y for x, y in zip(a, b))
    ties = sum(x == y for x, y in zip(a, b))
    return (f"Paired by seed, test CVaR of {label_a} minus {label_b}: " +
            ", ".join(f"{x - y:+.3f}" for x, y in zip(a, b)) +
            f" (seeds 1-5); {label_a} is higher on {wins} of {len(a)} seeds"
            f"{f', equal on {ties}' if ties else ''}. Exact two-sided Wilcoxon signed-rank: "
            f"W+ = {w:g} over {n} non-zero differences, **p = {p:.4f}**.")


def ipop_equals_cmaes_at(records, budget):
    """Whether every IPOP run at BUDGET trained as CMA-ES did: the same training
    best in every generation (no restart fired within the budget)."""
    db = sqlite3.connect(f"file:{DB}?mode=ro", uri=True)

    def bests(name):
        return db.execute("SELECT g.best FROM generations g JOIN runs r ON r.id = g.run_id "
                          "WHERE r.name = ? ORDER BY g.gen", (name,)).fetchall()

    pairs = [(r["run"], r["run"].replace("-ipop-cma-es-", "-cma-es-")) for r in records
             if r["optimizer"] == "IPOP-CMA-ES" and r["budget"] == budget]
    return all(bests(a) == bests(b) for a, b in pairs), len(pairs)


def min_equals_cvar_in_training(records):
    """Whether case1-3's cvar runs trained as its min runs (CVaR 0.2 of three
    scores is their min): the same training best in every generation."""
    db = sqlite3.connect(f"file:{DB}?mode=ro", uri=True)
    query = ("SELECT g.best FROM generations g JOIN runs r ON r.id = g.run_id "
             "WHERE r.name = ? ORDER BY g.gen")
    names = [r["run"] for r in records if r["training"] == "case1-3" and r["fitness"] == "cvar"]
    return all(db.execute(query, (n,)).fetchall() ==
               db.execute(query, (n.replace("-cvar-", "-min-"),)).fetchall() for n in names)


GENERATION_BESTS = (
    "SELECT g.gen, g.best, g.validation_best, " + ", ".join(f"i.g{k}" for k in range(1, 35)) +
    " FROM generations g JOIN runs r ON r.id = g.run_id JOIN individuals i ON i.run_id = "
    "g.run_id AND i.gen = g.gen AND i.idx = g.best_index WHERE r.name = '{}' ORDER BY g.gen")


def generation_bests(name):
    """Each generation of a run: (gen, training fitness of its best, its
    validation best, genes of its best), from the results file's generations
    and individuals tables (docs/SCHEMA.md)."""
    db = sqlite3.connect(f"file:{DB}?mode=ro", uri=True)
    rows = db.execute(GENERATION_BESTS.replace("'{}'", "?"), (name,)).fetchall()
    return [(r[0], r[1], r[2], tuple(r[3:])) for r in rows]


def score_on_test(chromosomes, name, what):
    """The test CVaR of each chromosome, all scored by one evaluate call (its
    genes files in a folder NAME)."""
    folder = os.path.join(WORK, "generation-bests", name)
    os.makedirs(folder, exist_ok=True)
    args = ["evaluate"]
    for i, genes in enumerate(chromosomes):
        path = os.path.join(folder, f"{i:05d}.genes")
        with open(path, "w") as f:
            f.write(" ".join(repr(g) for g in genes) + "\n")
        args += ["--genes", path]
    args += ["--cases", os.path.join(WORK, "test", "workpieces.toml"), "--threads", "2", "--json"]
    cli.record_deburr(what, args[:3] + ["..."] + args[-5:])
    return [cvar([r["score"] for r in row["results"]]) for row in cli.json(args)]


@dataclass
class Curves:
    """A run's plotted generations: each one's best by training fitness, that
    fitness, the generation's validation best and the best's test CVaR."""
    record: dict
    gens: list
    training: list
    validation: list
    test: list
    distinct: int
    total: int

    def at(self, gen):
        return self.gens.index(gen)

    @property
    def peak(self):
        """The index of the highest test CVaR, the first of equal ones."""
        return max(range(len(self.gens)), key=lambda i: (self.test[i], -i))


def generation_curves(record):
    """Scores the bests of at most PLOTTED_GENERATIONS generations of a run,
    evenly spaced with the last and the selected one, on the test set."""
    every = generation_bests(record["run"])
    cli.record(f"each generation's best of {record['run']} and its genes",
               ["sqlite3", DB, GENERATION_BESTS.format(record["run"])])
    stride = math.ceil(len(every) / PLOTTED_GENERATIONS)
    wanted = {g[0] for g in every[::stride]} | {every[-1][0], record["selected_gen"]}
    picked = [g for g in every if g[0] in wanted]
    distinct = list(dict.fromkeys(g[3] for g in picked))  # a best that stays best is carried
    test_of = dict(zip(distinct, score_on_test(
        distinct, record["run"], f"the plotted generations' bests of {record['run']}, on the "
        "test set")))
    curves = Curves(record, [g[0] for g in picked], [g[1] for g in picked],
                    [g[2] for g in picked], [test_of[g[3]] for g in picked], len(distinct),
                    len(every))
    selected = curves.test[curves.at(record["selected_gen"])]
    if abs(selected - record["test_cvar"]) > 1e-9:  # evaluate against the run's own test scores
        sys.exit(f"robustness: the selected rules of {record['run']} score {selected!r} on "
                 f"test by evaluate, {record['test_cvar']!r} in the run")
    return curves


def overfitting_panel(ax, curves, title, training_label):
    peak, selected = curves.peak, curves.record["selected_gen"]
    ax.plot(curves.gens, curves.training, label=training_label, linewidth=0.8)
    ax.plot(curves.gens, curves.validation,
            label=f"validation CVaR ({VALIDATION[1]} workpieces)", linewidth=0.8)
    ax.plot(curves.gens, curves.test, label="test CVaR (48 workpieces), scored afterwards",
            linewidth=1.2)
    ax.axvline(curves.gens[peak], color="grey", linestyle="--",
               label=f"test at its highest: generation {curves.gens[peak]}")
    ax.axvline(selected, color="black", linestyle=":",
               label=f"selected on validation: generation {selected}")
    ax.set_ylabel("CVaR 0.2 of the scores")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)


def overfitting_lines(curves, label):
    """What a run's curves say: where test stops improving, what training
    does after, what validation selected."""
    c, peak = curves, curves.peak
    sel = c.at(c.record["selected_gen"])
    md = [f"**{label}, seed {c.record['seed']}**: {len(c.gens)} of its {c.total} generations "
          f"plotted ({c.distinct} distinct rule bases scored).\n"]
    if peak == len(c.gens) - 1:
        md.append(f"- Test was **still improving at the last generation**, {c.gens[peak]}: "
                  f"its best's test CVaR {c.test[peak]:.3f}, the highest of the run.")
    else:
        md.append(
            f"- **Test stops improving at generation {c.gens[peak]}**: its best's test CVaR "
            f"is then {c.test[peak]:.3f}, the highest of the run, and {c.test[-1]:.3f} at the "
            f"end (generation {c.gens[-1]}, {c.test[-1] - c.test[peak]:+.3f}). Training "
            f"fitness of the generation's best meanwhile: {c.training[peak]:.3f} there, "
            f"{max(c.training[peak:]):.3f} at its highest after it, {c.training[-1]:.3f} at "
            f"the end.")
    md += [f"- Validation selects generation {c.gens[sel]} (validation CVaR "
           f"{c.validation[sel]:.3f}); its best scores {c.test[sel]:.3f} on test, "
           f"{c.test[peak] - c.test[sel]:.3f} below the highest test CVaR of any plotted "
           "generation's best (which only the test set could pick).", ""]
    return md


def overfitting(record, label):
    """The plot of one long run's generations; returns what it shows."""
    curves = generation_curves(record)
    fig, ax = plt.subplots(figsize=(10, 5))
    overfitting_panel(ax, curves, f"{label}, seed {record['seed']}, "
                      f"{LONG_FACTOR * PAPER_BUDGET:,} evaluations: each generation's best by "
                      "training fitness", "training fitness (CVaR over the generation's 16 "
                      "training workpieces)")
    ax.set_xlabel("generation")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "robust-overfitting.png"), dpi=120)
    plt.close(fig)
    return (["`robust-overfitting.png`: each plotted generation's best by training fitness was "
             "scored on the test set afterwards, in one `evaluate` call, and is drawn beside "
             "its training fitness and its validation CVaR.\n"] +
            overfitting_lines(curves, label))


def workpiece_plot(groups):
    """Box plots of the selected rules' test workpieces, pooled over seeds:
    the score and the burr removed, one box per method."""
    labels = [label for label, _ in groups]
    fig, axes = plt.subplots(2, 1, figsize=(11, 9), sharex=True)
    for ax, key, title in ((axes[0], "score", "test score per workpiece"),
                           (axes[1], "removed", "test burr removed per workpiece")):
        data = [[v for w in pieces for v in w[key]] for _, pieces in groups]
        ax.boxplot(data, whis=(0, 100), widths=0.6)
        ax.set_ylabel(title)
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title("The selected rules on the 48 test workpieces, seeds 1-5 pooled "
                      "(box: quartiles; whiskers: min and max)")
    axes[1].set_xticks(range(1, len(labels) + 1), labels, rotation=70, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "robust-workpieces.png"), dpi=120)
    plt.close(fig)


def methods_plot(groups):
    """Each method's test CVaR: every seed's and the mean with its interval."""
    fig, ax = plt.subplots(figsize=(11, 5))
    for i, (label, rows) in enumerate(groups):
        values = [r["test_cvar"] for r in rows]
        low, high = bootstrap_interval(values)
        mean = statistics.mean(values)
        ax.errorbar([i], [mean], yerr=[[mean - low], [high - mean]], fmt="o", color="black",
                    capsize=4)
        for seed, value in zip(SEEDS, values):
            ax.scatter([i], [value], s=14, alpha=0.6, color=f"C{seed - 1}",
                       label=f"seed {seed}" if i == 0 else None)
    ax.set_xticks(range(len(groups)), [label for label, _ in groups], rotation=70, ha="right",
                  fontsize=8)
    ax.set_ylabel("test CVaR 0.2 (48 workpieces)")
    ax.set_title("Test CVaR of the selected rules: each seed, and the mean with its bootstrap "
                 "95% interval")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "robust-methods.png"), dpi=120)
    plt.close(fig)


def grid_methods():
    return [Method(t, f, o) for t in FITNESSES for f in FITNESSES[t] for o in OPTIMIZERS]


def grid_section(records):
    """The methods at the paper's budget, ranked by test CVaR."""
    groups = [(m, by_seed(records, m, PAPER_BUDGET)) for m in grid_methods()]
    ranked = sorted(groups, key=lambda g: -statistics.mean(r["test_cvar"] for r in g[1]))
    same_ipop, ipop_runs = ipop_equals_cmaes_at(records, PAPER_BUDGET)
    md = [f"## {len(groups)} methods at the paper's budget, {PAPER_BUDGET} evaluations\n",
          f"Every method trained at seeds 1-5 with `max_evaluations = {PAPER_BUDGET}` (the "
          "last generation may pass it by less than a population: the evaluations column), "
          "was selected on the validation set and scored on the test set. Ranked by the mean "
          "test CVaR over seeds; each figure is the mean over the five seeds of the selected "
          "rules' figure on the test set, with its bootstrap 95% interval in brackets. "
          "`burr removed, mean` is the mean over the 48 test workpieces, `worst` the lowest; "
          "max burr left and max gouge are the largest on any test workpiece.\n"]
    md += figure_table([(f"{i + 1}. {m.label}", rows) for i, (m, rows) in enumerate(ranked)],
                       "method")
    (m1, rows1), (m2, rows2) = ranked[0], ranked[1]
    md += ["", f"**The two best**: {m1.label} and {m2.label}. " +
           paired_test_line(m1.label, rows1, m2.label, rows2), ""]
    md.append(f"- **Restarts at this budget**: the {ipop_runs} IPOP-CMA-ES runs "
              f"{'trained exactly as CMA-ES' if same_ipop else 'differ from CMA-ES'} "
              f"({'the same training best in every generation, checked' if same_ipop else 'at least one run restarted'}). "
              "The first restart needs the default stagnation of 10 + ceil(30 x 34 / 14) = 83 "
              f"generations of 14 (1,172 evaluations with Table 1's ten), more than "
              f"{PAPER_BUDGET}; restarts are compared where they can fire, in the long job "
              "below.")
    md.append("- **case1-3 with cvar** trains as case1-3 with min: the CVaR at 0.2 of three "
              "scores is the worst ceil(0.6) = 1 of them"
              f" ({'the same training best in every generation, checked' if min_equals_cvar_in_training(records) else 'but the runs differ: see robust-runs.csv'}); "
              "the two differ in selection only, by the validation CVaR (the worst "
              f"{math.ceil(CVAR_ALPHA * VALIDATION[1])} of {VALIDATION[1]}) against the "
              "validation min.")
    md.append("- `robust-methods.png`: every seed's test CVaR and the interval, methods in this "
              "order and then the long job's; `robust-workpieces.png`: the distribution over "
              "the test workpieces (score and burr removed, seeds pooled) of each method's "
              "selected rules, in the same order.")
    md.append("")
    return md, [(m.label, rows) for m, rows in ranked]


def validation_by_generation(name):
    """Each generation of a run: (gen, evaluations so far, its validation
    best, the CVaR of the same rules over the first SMALL_VALIDATION
    validation workpieces), from the results file (top-k 1: one validated
    individual per generation)."""
    db = sqlite3.connect(f"file:{DB}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT g.gen, g.evaluations, g.validation_best FROM generations g JOIN runs r "
        "ON r.id = g.run_id WHERE r.name = ? ORDER BY g.gen", (name,)).fetchall()
    scores = {}
    for gen, case, score in db.execute(
            "SELECT h.gen, h.case_index, h.score FROM held_out_results h JOIN runs r "
            "ON r.id = h.run_id WHERE r.name = ? AND h.held_out_set = 'validation' "
            "ORDER BY h.gen, h.case_index", (name,)):
        if case < SMALL_VALIDATION:
            scores.setdefault(gen, []).append(score)
    return [(gen, evaluations, best, cvar(scores[gen])) for gen, evaluations, best in rows]


def select(generations, figure, stall):
    """The generation validation selects by FIGURE (2: the job's set, 3: its
    first SMALL_VALIDATION) and where the run ends under validation_stall =
    STALL (0: off): (selected gen, evaluations spent)."""
    best, chosen, since = None, None, 0
    for g in generations:
        if best is None or g[figure] > best:
            best, chosen, since = g[figure], g[0], 0
        else:
            since += 1
        if stall and since >= stall:
            return chosen, g[1]
    return chosen, generations[-1][1]


def selection_lines(chosen_rows, chosen):
    """The long runs read afterwards as if validated on fewer workpieces or
    stopped by validation_stall: the test CVaR each rule would select."""
    rules = [(f"{VALIDATION[1]} validation workpieces (the job)", 2, 0)]
    rules += [(f"{VALIDATION[1]}, validation_stall = {g}", 2, g) for g in STALLS]
    rules += [(f"the first {SMALL_VALIDATION} validation workpieces", 3, 0)]
    rules += [(f"{SMALL_VALIDATION}, validation_stall = {g}", 3, g) for g in STALLS]
    picks = {}  # (budget, seed, rule) -> (record, gen, evaluations)
    for budget, rows in chosen_rows.items():
        for r in rows:
            generations = validation_by_generation(r["run"])
            for rule in rules:
                picks[budget, r["seed"], rule[0]] = (r, *select(generations, rule[1], rule[2]))
    for (budget, seed, rule), (r, gen, _) in picks.items():
        if rule == rules[0][0] and gen != r["selected_gen"]:
            sys.exit(f"robustness: {r['run']} selected generation {r['selected_gen']}, "
                     f"read afterwards {gen}")
    bests = {(r["run"], gen): None for r, gen, _ in picks.values()}
    genes_of = {name: {g[0]: g[3] for g in generation_bests(name)} for name, _ in bests}
    chromosomes = [genes_of[name][gen] for name, gen in bests]
    for key, value in zip(list(bests), score_on_test(
            chromosomes, "selection-rules", "the rules each selection picks, on the test set")):
        bests[key] = value
    long_budget = LONG_FACTOR * PAPER_BUDGET
    md = [f"**Selection read afterwards.** Validation never steers training, so a job "
          f"validated on fewer workpieces, or stopped by `validation_stall`, trains as these "
          f"runs did and differs only in the generation it selects (and where it stops). With "
          f"`validation_top_k = 1` each generation's validated rules are scored on all "
          f"{VALIDATION[1]} validation workpieces, the first {SMALL_VALIDATION} of which are the "
          f"set of {SMALL_VALIDATION} of the same seed (workpiece i of a seed is the same in "
          f"sets of any size), so each rule's selection is read from the stored validation "
          f"rows and its rules scored on the test set ({chosen}, test CVaR of the selected "
          "rules; evaluations: what the run would have spent).\n",
          "| selection | test CVaR at 1x | test CVaR at 30x | 30x - 1x per seed | "
          "30x evaluations | paired test |",
          "| --- | --- | --- | --- | --- | --- |"]
    for name, _, _ in rules:
        short = [bests[picks[PAPER_BUDGET, s, name][0]["run"], picks[PAPER_BUDGET, s, name][1]]
                 for s in SEEDS]
        long = [bests[picks[long_budget, s, name][0]["run"], picks[long_budget, s, name][1]]
                for s in SEEDS]
        spent = statistics.mean(picks[long_budget, s, name][2] for s in SEEDS)
        w, n, p = wilcoxon_exact(long, short)
        md.append(f"| {name} | {with_interval(short, '{:.3f}')} | "
                  f"{with_interval(long, '{:.3f}')} | " +
                  ", ".join(f"{a - b:+.3f}" for a, b in zip(long, short)) +
                  f" | {spent:,.0f} | W+ = {w:g} of n = {n}, p = {p:.4f} |")
    md.append("")
    return md


def long_section(records):
    """The long job: each candidate at 1x and 30x the paper's budget."""
    long_budget = LONG_FACTOR * PAPER_BUDGET
    rows = {c: {b: by_seed(records, Method(LONG_TRAINING, LONG_FITNESS, c), b)
                for b in (PAPER_BUDGET, long_budget)} for c in LONG_CANDIDATES}
    mean_cvar = {c: {b: statistics.mean(r["test_cvar"] for r in rows[c][b]) for b in rows[c]}
                 for c in rows}
    chosen = max(LONG_CANDIDATES, key=lambda c: mean_cvar[c][long_budget])
    other = [c for c in LONG_CANDIDATES if c != chosen][0]
    gain = mean_cvar[chosen][long_budget] - mean_cvar[chosen][PAPER_BUDGET]
    label = f"{LONG_TRAINING} / {LONG_FITNESS} / {chosen}"
    md = [f"## The long job: {LONG_FACTOR} times the paper's budget\n",
          f"The job of the table above on the {TRAINING_DRAW[1]} drawn training workpieces, "
          f"drawn afresh every {RESAMPLE} generations, with `fitness = \"{LONG_FITNESS}\"` and "
          f"validation, with the ES and with IPOP-CMA-ES (`restarts = {IPOP_RESTARTS}`), at "
          f"{PAPER_BUDGET} evaluations (1x: the runs of the table above) and at "
          f"{long_budget:,} (30x), seeds 1-5, the same sets. The first {PAPER_BUDGET} "
          "evaluations of a 30x run are its 1x run's, bit for bit, and the selected rules are "
          "the best on validation over all generations, so a 30x run selects other rules than "
          "its 1x run only where a later generation's best validates higher.\n"]
    md += figure_table([(f"{c} at {b:,}", rows[c][b]) for c in LONG_CANDIDATES
                        for b in (PAPER_BUDGET, long_budget)], "optimizer, evaluations")
    md.append("")
    for c in LONG_CANDIDATES:
        md.append(f"- {c}: " + paired_test_line("30x", rows[c][long_budget], "1x",
                                               rows[c][PAPER_BUDGET]))
    md.append(f"- At 30x, {chosen} against {other}: " +
              paired_test_line(chosen, rows[chosen][long_budget], other,
                               rows[other][long_budget]))
    md.append("")
    md.append(f"**The recommended optimizer for long robust jobs: {chosen}**, the higher mean "
              f"test CVaR at 30x ({mean_cvar[chosen][long_budget]:.3f} against "
              f"{mean_cvar[other][long_budget]:.3f}). ")
    if gain > 0:
        md.append(f"**30x beats 1x on test CVaR** with {chosen}: {mean_cvar[chosen][long_budget]:.3f} "
                  f"against {mean_cvar[chosen][PAPER_BUDGET]:.3f} ({gain:+.3f}).\n")
    else:
        md.append(f"**30x does not beat 1x on test CVaR** with {chosen}: "
                  f"{mean_cvar[chosen][long_budget]:.3f} against "
                  f"{mean_cvar[chosen][PAPER_BUDGET]:.3f} ({gain:+.3f}).\n")
    md.append("Per seed (selected generation, training fitness, validation and test CVaR of "
              "the selected rules):\n")
    md.append("| optimizer | seed | 1x: gen | training | validation | test | 30x: gen | "
              "training | validation | test |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for c in LONG_CANDIDATES:
        for short, long in zip(rows[c][PAPER_BUDGET], rows[c][long_budget]):
            md.append(f"| {c} | {short['seed']} | " + " | ".join(
                f"{r['selected_gen']} | {r['training_fitness']:.3f} | "
                f"{r['validation_fitness']:.3f} | {r['test_cvar']:.3f}" for r in (short, long)) +
                " |")
    md.append("")
    md += selection_lines(rows[chosen], chosen)
    md.append("### Where overfitting starts\n")
    seed_one = [r for r in rows[chosen][long_budget] if r["seed"] == OVERFITTING_SEED][0]
    md += overfitting(seed_one, f"{LONG_TRAINING} / {LONG_FITNESS} / {chosen}")
    return md, [(f"{LONG_TRAINING} / {LONG_FITNESS} / {c} at {long_budget:,}",
                 rows[c][long_budget]) for c in LONG_CANDIDATES]


def grid_runs():
    return [Run(m, PAPER_BUDGET, s) for m in grid_methods() for s in SEEDS]


def long_runs():
    budget = LONG_FACTOR * PAPER_BUDGET
    return [Run(Method(LONG_TRAINING, LONG_FITNESS, c), budget, s)
            for c in LONG_CANDIDATES for s in SEEDS]


def example_job():
    method = Method(LONG_TRAINING, LONG_FITNESS, "IPOP-CMA-ES")
    return ["```toml", job_text(method, PAPER_BUDGET).rstrip(), "```"]


def header(elapsed, cpu, loads, timings, runs):
    minutes = elapsed / 60
    return [
        "# Robustness: training sets, fitness, optimizers, long jobs",
        "",
        "Made by `scripts/robustness.sh` (which builds and runs `scripts/robustness.py`). "
        "Every run has a fixed seed and every set a fixed seed, so running the script again "
        "gives the same tables and `robust-runs.csv`. The stored runs are in "
        "`build/robustness/robust.db`.",
        "",
        f"It **took {minutes:.1f} min on 2 cores; the aim is at most {AIM_MINUTES}**. "
        f"{len(runs)} trainings ran {WORKERS} at a time, one thread each. Its processes used "
        f"{cpu / 60:.1f} min of CPU time, about {cpu / 120:.1f} min of wall time on two "
        f"otherwise idle cores; the machine was shared with other work (load average "
        f"{loads[0]:.1f} at the start, {loads[1]:.1f} at the end, on 2 cores). Parts: " +
        ", ".join(f"{what} {seconds / 60:.1f} min" for what, seconds in timings) + ".",
        "",
        "## The sets and the jobs",
        "",
        "Three sets drawn by the default generator (docs/MODEL.md, \"Workpieces and the "
        "generator\"), the same for every method and seed:",
        "",
        f"- **validation**: {VALIDATION[1]} workpieces, seed {VALIDATION[0]} "
        "(`build/robustness/validation/workpieces.toml`);",
        f"- **test**: {TEST[1]} workpieces, seed {TEST[0]} "
        "(`build/robustness/test/workpieces.toml`), seen by no training or selection;",
        f"- **generated training**: {TRAINING_DRAW[1]} workpieces drawn with seed "
        f"{TRAINING_DRAW[0]} (`{{ generate = {TRAINING_DRAW[1]}, seed = {TRAINING_DRAW[0]} }}`) "
        f"and **resampled**, `resample = {RESAMPLE}`: drawn afresh every {RESAMPLE} generations "
        "(docs/MODEL.md, \"Domain randomisation\"), so a generation's training fitness is on "
        "its epoch's 16.",
        "",
        "The other trainings are the built-in case1 alone (the paper's job) and case1, case2 "
        "and case3 together. Fitness `mean`, `min` or `cvar` at 0.2 (docs/MODEL.md, \"The "
        "fitness over several cases\"); on case1 alone the three are its score, so it trains "
        "once, with `fitness = \"cvar\"`, which is also what it is selected by on validation. "
        "Optimizers: the paper's ES (population 10, one elite), CMA-ES (lambda = 14, sigma = "
        f"3) and CMA-ES with IPOP restarts (`restarts = {IPOP_RESTARTS}`, the other restart "
        "keys at their defaults). Each method's job is the one below with its cases, fitness "
        "and optimizer; `validation_top_k = 1`, so each generation's best by training fitness "
        "is the one validated, and the run's selected rules are the generation best that "
        "validates highest. A budget is `max_evaluations`, shared by optimizers of any "
        "population. Generated training, cvar, IPOP-CMA-ES at 1x:",
        "",
    ] + example_job() + [
        "",
        "**Statistics.** A figure over seeds is the mean of the five runs' figures with a "
        f"percentile bootstrap 95% interval ({BOOTSTRAP_RESAMPLES:,} resamples of the five "
        f"with replacement, numpy's generator seeded {BOOTSTRAP_SEED}, the same draws for "
        "every column): with five values it is a rough interval, inside their min and max. "
        "Two methods are compared by the exact two-sided paired Wilcoxon signed-rank test "
        "over the seeds (zero differences dropped, ties at their mean rank; "
        "`scripts/robust_stats.py`). **With 5 pairs the smallest two-sided exact p is 2/32 = "
        "0.0625**, reached when one method is higher at every seed: no 5-seed comparison can "
        "be significant at 5%, and p = 0.0625 is the strongest evidence it can give.",
        "",
    ]


def main():
    start = time.time()
    loads = [os.getloadavg()[0]]
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    os.makedirs(OUT, exist_ok=True)
    for old in os.listdir(OUT):
        if old.startswith("robust-") and old.endswith(".png"):
            os.remove(os.path.join(OUT, old))
    timings = []

    print("robustness: drawing the sets and training every run (the longest part) ...",
          flush=True)
    draw_sets()
    runs = grid_runs() + long_runs()
    train_all(runs)
    timings.append(("training", time.time() - start))

    began = time.time()
    print("robustness: reading the runs, the tables and the plots ...", flush=True)
    listed = {r["name"]: r for r in cli.json(["runs", "--db", DB, "--json"])}
    records, pieces = [], {}
    for run in runs:
        record, workpieces = run_record(run, listed[run.name])
        records.append(record)
        pieces[run.name] = workpieces
    write_runs_csv(records)
    grid, grid_groups = grid_section(records)
    long, long_groups = long_section(records)
    groups = grid_groups + long_groups
    methods_plot(groups)
    workpiece_plot([(label, [pieces[r["run"]] for r in rows]) for label, rows in groups])
    timings.append(("tables, the test scores of the overfitting plot and the plots",
                    time.time() - began))

    elapsed = time.time() - start
    children = os.times()
    loads.append(os.getloadavg()[0])
    footer = ["## Commands", "",
              "In this order (S is the seed, 1 to 5; the trainings ran two at a time, longest "
              "first):", ""]
    footer += [f"- {what}: `{command}`" for what, command in cli.commands]
    md = header(elapsed, children.children_user + children.children_system, loads, timings,
                runs) + grid + long + footer
    with open(os.path.join(OUT, "ROBUST.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"robustness: wrote {OUT}/ROBUST.md, robust-runs.csv and the figures in "
          f"{elapsed / 60:.1f} min", flush=True)


if __name__ == "__main__":
    main()
