#!/usr/bin/python3
"""Runs the paper's experiments and more with deburr, and writes docs/results/:
PNG figures, bests.csv and RESULTS.md with the measured tables and the command
behind each. Called by scripts/reproduce-paper.sh after the build; fixed
seeds, so a second run gives the same tables.

1. The paper's experiments (Figs. 3 and 5-9, transfer between cases, fuzzy
   against crisp, training on all cases) under the paper's score, then the same
   under the default objective, line.
2. The ES, CMA-ES and every NLopt algorithm at equal budgets under both
   objectives: what each best scores and what it does to the burr.
3. Rules trained on case1, case2, case3 and all three, scored on the burrs
   they did not see (the built-in cases and profiles/).
"""
import concurrent.futures
import csv
import json
import os
import statistics
import subprocess
import time

from deburr_commands import ROOT, Deburr, shown
from deburr_commands import job_file as write_job_file

OUT = os.path.join(ROOT, "docs", "results")
WORK = os.path.join(ROOT, "build", "reproduce")
DB = os.path.join(WORK, "results.db")
SEEDS = [1, 2, 3, 4, 5]
CASES = ["case1", "case2", "case3"]
OBJECTIVES = ["paper", "line"]
COMPARED_CASES = ["case1", "case2"]
ALGORITHMS = ["LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_COBYLA", "LN_PRAXIS",
              "GN_ESCH", "GN_CRS2_LM", "GN_ISRES"]
BUDGET = 910  # the paper job's evaluations: 10 + 100 x 9
PROFILES = ["profiles/step.csv", "profiles/sawtooth.csv", "profiles/rough.csv"]

cli = Deburr("reproduce")  # its commands are RESULTS.md's, in the order they ran
commands = cli.commands
deburr = cli.run
deburr_json = cli.json


def objective_set(objective):
    return ["--set", f"objective={objective}"]


def train(name, extra, what):
    """Trains a run into the results database; returns its id."""
    return cli.train(DB, name, extra, what)


def job_file(name, text):
    return write_job_file(WORK, name, text)


def best(run):
    """The best individual of a run: fitness, genes and one result per case."""
    return cli.best(DB, run)


def genes_file(run, name):
    path = os.path.join(WORK, name + ".genes")
    with open(path, "w") as f:
        f.write(" ".join(repr(g) for g in best(run)["genes"]) + "\n")
    return path


def pct(fraction):
    return f"{100 * fraction:.1f}%"


def plot_pass(rules, case, objective, title, figure, what):
    trace = os.path.join(WORK, figure + "-trace.csv")
    surface = os.path.join(WORK, figure + "-surface.csv")
    result = deburr_json(["simulate", "--case", case] + rules + objective_set(objective) +
                         ["--trace", trace, "--surface", surface, "--json"], what)
    plot = [os.path.join(ROOT, "scripts", "plot_pass.py"), "--trace", trace, "--surface", surface,
            "--title", f"{title}: score {result['score']:.3f} ({objective})",
            "--out", os.path.join(OUT, figure)]
    commands.append((what + " (plot)", shown(plot)))
    subprocess.run(plot, check=True)
    return result


def plot_convergence(runs, title, figure, what):
    plot = [os.path.join(ROOT, "scripts", "plot_convergence.py"), "--db", DB, "--title", title,
            "--out", os.path.join(OUT, figure)]
    for run in runs:
        plot += ["--run", str(run)]
    commands.append((what, shown(plot)))
    subprocess.run(plot, check=True)


def cell(r):
    if r["fail_reason"] != "none":
        return f"0 ({r['fail_reason']})"
    return f"{r['score']:.4f} / {pct(r['removed_frac'])}"


def evaluation_table(rows, names, with_min):
    """Markdown lines of a `deburr evaluate --json` result: rules x cases, each
    cell the score and the burr removed."""
    lines = ["| rules | " + " | ".join(names) + " | mean |" + (" min |" if with_min else ""),
             "| --- | " + " | ".join("---" for _ in names) + " | --- |" +
             (" --- |" if with_min else "")]
    for row in rows:
        lines.append(f"| {row['rules']} | " + " | ".join(cell(r) for r in row["results"]) +
                     f" | {row['mean']:.4f} |" + (f" {row['min']:.4f} |" if with_min else ""))
    return lines


def spread(values):
    return (statistics.mean(values), statistics.pstdev(values), min(values), max(values))


def ranks(values):
    """Ranks from 1, ties sharing their mean rank."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    rank = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            rank[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return rank


def spearman(xs, ys):
    rx, ry = ranks(xs), ranks(ys)
    mx, my = statistics.mean(rx), statistics.mean(ry)
    cov = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    norm = (sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry)) ** 0.5
    return cov / norm if norm > 0 else float("nan")


def paper_experiments(objective):
    """The paper's experiments under one objective; returns markdown lines and
    the runs trained on each case."""
    label = "the paper's score" if objective == "paper" else "the line objective"
    tag = objective
    md = [f"## The paper's experiments under {label} (`objective = {objective}`)\n"]
    trained = {}
    for case in CASES:
        job = job_file(f"{tag}-{case}", f'name = "{tag}-{case}"\ncases = ["{case}"]\n')
        trained[case] = train(f"{tag}-{case}",
                              ["--config", job, "--seed", "1"] + objective_set(objective),
                              f"{objective}: train the paper's job on {case}")

    table1 = deburr_json(["simulate", "--case", "case1", "--table1", "all", "--json"] +
                         objective_set(objective),
                         f"{objective}: the ten Table-1 chromosomes on case1")["results"]
    initial_best = max(range(10), key=lambda i: table1[i]["score"]) + 1

    md.append("Every pass below is one `deburr simulate` of the rules named, plotted by "
              "`scripts/plot_pass.py`: the surface (`*-surface.png`) and forces, impedance "
              "and commanded point over time (`*-signals.png`).\n")
    md.append("| figure | rules | case | score | count | burr removed | max burr left [mm] | "
              "max gouge [mm] | files |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")

    def figure_row(name, rules_label, rules, case, figure, title):
        r = plot_pass(rules, case, objective, title, figure,
                      f"{objective}: {name}: {rules_label} on {case}")
        md.append(f"| {name} | {rules_label} | {case} | {r['score']:.4f} | {r['count']} | "
                  f"{pct(r['removed_frac'])} | {r['max_burr_left'] * 1e3:.4f} | "
                  f"{r['max_gouge'] * 1e3:.4f} | `{figure}-surface.png`, `{figure}-signals.png` |")

    figure_row("Fig. 3", f"Table-1 chromosome {initial_best} (best initial)",
               ["--table1", str(initial_best)], "case1", f"{tag}-fig3-initial-case1",
               f"Fig. 3: initial rules (Table-1 chromosome {initial_best}) on case1")
    genes = {case: genes_file(trained[case], f"{tag}-trained-{case}") for case in CASES}
    for number, case in zip((5, 6, 7), CASES):
        figure_row(f"Fig. {number}", f"trained on {case} (run {trained[case]})",
                   ["--genes", genes[case]], case, f"{tag}-fig{number}-trained-{case}",
                   f"Fig. {number}: rules trained on {case}")
    figure_row("Fig. 8", "trained on case1", ["--genes", genes["case1"]], "case2",
               f"{tag}-fig8-case1-rules-on-case2", "Fig. 8: rules trained on case1, on case2")
    figure_row("Fig. 9", "trained on case2", ["--genes", genes["case2"]], "case1",
               f"{tag}-fig9-case2-rules-on-case1", "Fig. 9: rules trained on case2, on case1")
    plot_convergence([trained[c] for c in CASES],
                     f"{objective}: training on case1, case2, case3 (seed 1)",
                     f"{tag}-convergence", f"{objective}: convergence of the three trainings")
    md.append(f"\nConvergence of the three trainings: `{tag}-convergence-generations.png`.\n")

    md.append(f"### Transfer: trained against initial rules on every case ({label})\n")
    md.append("Each cell: score / burr removed.\n")
    rows = deburr_json(["evaluate", "--db", DB, "--run", str(trained["case1"]), "--run",
                        str(trained["case2"]), "--run", str(trained["case3"]), "--table1", "all",
                        "--cases", ",".join(CASES), "--json"] + objective_set(objective),
                       f"{objective}: trained and initial rules on every case")
    md.extend(evaluation_table(rows, CASES, with_min=False))
    best_initial = {c: max(r["results"][i]["score"] for r in rows[3:]) for i, c in enumerate(CASES)}
    beats = all(rows[k]["results"][i]["score"] > best_initial[c]
                for k in range(3) for i, c in enumerate(CASES))
    md.append(f"\nEvery trained rule base beats the best initial chromosome on every case: "
              f"**{'yes' if beats else 'no'}**.\n")

    md.append(f"### Which rules matter ({label})\n")
    md.append("`deburr explain`: the fitness change when a rule's consequents move by ±3 "
              "table units; the three most influential rules of each trained rule base.\n")
    md.append("| trained on | fitness | 1st | 2nd | 3rd |")
    md.append("| --- | --- | --- | --- | --- |")
    for case in CASES:
        report = deburr_json(["explain", str(trained[case]), "--db", DB, "--json"],
                             f"{objective}: explain the rules trained on {case}")
        top = []
        for entry in report["influence"][:3]:
            rule = entry["table"] + (f" rule {entry['rule']}" if entry["rule"] else " (table)")
            top.append(f"{rule} ({entry['up']:+.3f} / {entry['down']:+.3f})")
        md.append(f"| {case} | {report['fitness']:.4f} | " + " | ".join(top) + " |")
    md.append("")

    md.append(f"### Fuzzy (softness 0.5) against crisp (softness 0) rules ({label})\n")
    md.append("The paper's job on case1, seeds 1–5; the best after 100 generations.\n")
    md.append("| rules | mean score | std | min | max | mean burr removed |")
    md.append("| --- | --- | --- | --- | --- | --- |")
    for softness in ("0.5", "0"):
        job = job_file(f"{tag}-softness-{softness}",
                       f'[settings]\nobjective = "{objective}"\nsoftness = {softness}\n')
        bests = [best(train(f"{tag}-softness-{softness}", ["--config", job, "--seed", str(s)],
                            f"{objective}: train with softness {softness}, seed {s}"))
                 for s in SEEDS]
        scores = [b["fitness"] for b in bests]
        removed = statistics.mean(b["results"][0]["removed_frac"] for b in bests)
        mean, sd, low, high = spread(scores)
        md.append(f"| softness {softness} | {mean:.4f} | {sd:.4f} | {low:.4f} | {high:.4f} | "
                  f"{pct(removed)} |")
    md.append("")

    md.append(f"### Rules trained on all three cases against rules trained on one ({label})\n")
    job = job_file(f"{tag}-all-cases",
                   f'name = "{tag}-all-cases"\ncases = ["case1", "case2", "case3"]\n')
    multi = train(f"{tag}-all-cases", ["--config", job, "--seed", "1"] + objective_set(objective),
                  f"{objective}: train on case1, case2 and case3 at once (fitness: mean)")
    rows = deburr_json(["evaluate", "--db", DB, "--run", str(multi), "--run", str(trained["case1"]),
                        "--run", str(trained["case2"]), "--run", str(trained["case3"]),
                        "--cases", ",".join(CASES), "--json"],
                       f"{objective}: rules trained on all cases and on one, on every case")
    md.extend(evaluation_table(rows, CASES, with_min=True))
    md.append("")
    return md, trained


def comparison():
    """Every optimizer at equal budgets under both objectives; returns one row
    per best (the columns of bests.csv and its genes)."""
    rows = []
    refinements = []  # (objective, case, seed, algorithm, parent run), run two at a time
    for objective in OBJECTIVES:
        for case in COMPARED_CASES:
            settings = f'[settings]\nobjective = "{objective}"\n'
            es_job = job_file(f"es-{objective}-{case}", f'cases = ["{case}"]\n' + settings)
            cma_job = job_file(f"cmaes-{objective}-{case}",
                               f'optimizer = "cmaes"\ncases = ["{case}"]\n'
                               f'[stop]\nmax_generations = 64\n' + settings)
            for s in SEEDS:
                es = train(f"es-{objective}-{case}-seed{s}", ["--config", es_job, "--seed", str(s)],
                           f"{objective}: ES on {case}, seed {s}")
                cma = train(f"cmaes-{objective}-{case}-seed{s}",
                            ["--config", cma_job, "--seed", str(s)],
                            f"{objective}: CMA-ES on {case}, seed {s}")
                for name, run in (("ES", es), ("CMA-ES", cma)):
                    b = best(run)
                    rows.append(best_row(objective, case, name, s, b["fitness"], b["results"][0],
                                         b["genes"]))
                for algorithm in ALGORITHMS:
                    refinements.append((objective, case, s, algorithm, es))
                    commands.append((f"{objective}: {algorithm} on {case} from the best Table-1 "
                                     f"chromosome, seed {s}",
                                     shown(["build/cli/deburr"] + refine_args(es, algorithm, s))))
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        outcomes = list(pool.map(lambda r: json.loads(deburr(refine_args(r[4], r[3], r[2]))),
                                 refinements))
    for (objective, case, s, algorithm, _), out in zip(refinements, outcomes):
        rows.append(best_row(objective, case, algorithm, s, out["best_fitness"], out["results"][0],
                             out["genes"]))
    return rows


def refine_args(parent, algorithm, seed):
    """An NLopt refinement from the best Table-1 chromosome of run `parent`."""
    return ["refine", str(parent), "--db", DB, "--from", "initial", "--algorithm", algorithm,
            "--max-evals", str(BUDGET), "--seed", str(seed), "--json"]


def best_row(objective, case, optimizer, seed, score, result, genes):
    return {"objective": objective, "case": case, "optimizer": optimizer, "seed": seed,
            "score": score, "count": result["count"], "removed_frac": result["removed_frac"],
            "max_burr_left": result["max_burr_left"], "max_gouge": result["max_gouge"],
            "genes": genes}


def comparison_tables(rows):
    md = [f"## The ES against CMA-ES and NLopt at {BUDGET} evaluations, under both objectives\n",
          f"Seeds 1–5 on case1 and case2. The ES is the paper's job (10 + 100 × 9 = {BUDGET} "
          "evaluations); CMA-ES evaluates Table 1 and then 64 generations of 14 (906); each "
          f"NLopt algorithm refines the best Table-1 chromosome with {BUDGET} evaluations "
          "(`--from initial`), its seed set to the run's. The local NLopt algorithms are "
          "deterministic from a fixed start, so their spread is 0. Every value is of the best "
          "chromosome of one run: the mean over the five seeds, and for the burr removed also "
          "the lowest. All bests are in `bests.csv`.\n"]
    for objective in OBJECTIVES:
        mine = [r for r in rows if r["objective"] == objective]
        below = sum(r["removed_frac"] < 0.5 for r in mine)
        rho = {case: spearman([r["score"] for r in mine if r["case"] == case],
                              [r["removed_frac"] for r in mine if r["case"] == case])
               for case in COMPARED_CASES}
        md.append(f"### Objective `{objective}`\n")
        md.append(f"**{below} of {len(mine)}** bests remove less than half the burr. Rank "
                  "correlation (Spearman) of score and burr removed over all bests: " +
                  ", ".join(f"{case} {rho[case]:+.2f}" for case in COMPARED_CASES) + ".\n")
        md.append("| case | optimizer | score (mean ± sd) | count | burr removed (mean, min) | "
                  "max burr left [mm] | max gouge [mm] | bests < 50% removed |")
        md.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for case in COMPARED_CASES:
            for name in ["ES", "CMA-ES"] + ALGORITHMS:
                group = [r for r in mine if r["case"] == case and r["optimizer"] == name]
                scores = [r["score"] for r in group]
                removed = [r["removed_frac"] for r in group]
                md.append(
                    f"| {case} | {name} | {statistics.mean(scores):.4f} ± "
                    f"{statistics.pstdev(scores):.4f} | "
                    f"{statistics.mean(r['count'] for r in group):.0f} | "
                    f"{pct(statistics.mean(removed))}, {pct(min(removed))} | "
                    f"{statistics.mean(r['max_burr_left'] for r in group) * 1e3:.3f} | "
                    f"{max(r['max_gouge'] for r in group) * 1e3:.3f} | "
                    f"{sum(v < 0.5 for v in removed)} of {len(group)} |")
        md.append("")
    return md


def write_bests(rows):
    path = os.path.join(OUT, "bests.csv")
    columns = ["objective", "case", "optimizer", "seed", "score", "count", "removed_frac",
               "max_burr_left", "max_gouge"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{r[k]:.10g}" if isinstance(r[k], float) else r[k])
                             for k in columns})
    plot = [os.path.join(ROOT, "scripts", "plot_score_vs_removed.py"), "--csv", path,
            "--out", os.path.join(OUT, "score-vs-removed")]
    commands.append(("burr removed against score, every best (plot)", shown(plot)))
    subprocess.run(plot, check=True)


def generalisation():
    """Rules trained on case1, case2, case3 and all three (mean, min), scored
    on every burr they did not see; returns markdown lines."""
    trainings = [("case1", ["case1"], "mean"), ("case2", ["case2"], "mean"),
                 ("case3", ["case3"], "mean"), ("all three, mean", CASES, "mean"),
                 ("all three, min", CASES, "min")]
    unseen_all = CASES + PROFILES
    md = ["## Robust rules on unseen burrs (objective `line`)\n",
          "Rules trained (seed 1, the paper's budget per case set) on case1, case2, case3 and on "
          "all three at once (fitness mean or min), then scored on every burr they did not see: "
          "the other built-in cases and the measured-style profiles of `profiles/` (a sharp "
          "step, a sawtooth, a rough random burr; `profiles/README.md`). Each cell: score / "
          "burr removed / max gouge [mm]; — where the rules saw that burr in training.\n",
          "The profiles are unseen by every training, so their columns compare all five on "
          "the same ground; the last three columns are over every burr each did not see.\n",
          "| trained on | " + " | ".join(os.path.basename(p) for p in unseen_all) +
          " | mean removed (profiles) | mean removed (all unseen) | min removed (all unseen) | "
          "mean score (all unseen) |",
          "| --- | " + " | ".join("---" for _ in unseen_all) + " | --- | --- | --- | --- |"]
    summary = []
    for label, cases, fitness in trainings:
        name = "robust-" + label.replace(" ", "-").replace(",", "")
        job = job_file(name, f'name = "{name}"\ncases = {json.dumps(cases)}\n'
                             f'fitness = "{fitness}"\n')
        run = train(name, ["--config", job, "--seed", "1"],
                    f"train on {label} for the unseen burrs")
        unseen = [c for c in unseen_all if c not in cases]
        row = deburr_json(["evaluate", "--db", DB, "--run", str(run), "--cases", ",".join(unseen),
                           "--json"], f"rules trained on {label}, on the burrs it did not see")[0]
        by_case = dict(zip(unseen, row["results"]))
        cells = []
        for c in unseen_all:
            r = by_case.get(c)
            cells.append("—" if r is None else
                         f"{r['score']:.3f} / {pct(r['removed_frac'])} / "
                         f"{r['max_gouge'] * 1e3:.3f}")
        removed = [r["removed_frac"] for r in row["results"]]
        scores = [r["score"] for r in row["results"]]
        on_profiles = statistics.mean(by_case[p]["removed_frac"] for p in PROFILES)
        profile_gouge = max(by_case[p]["max_gouge"] for p in PROFILES)
        summary.append((on_profiles, statistics.mean(removed), min(removed), profile_gouge, label))
        md.append(f"| {label} | " + " | ".join(cells) + f" | {pct(on_profiles)} | "
                  f"{pct(statistics.mean(removed))} | {pct(min(removed))} | "
                  f"{statistics.mean(scores):.3f} |")
    ranked = sorted(summary, reverse=True)
    top = ranked[0]
    md.append(f"\nBest generalisation, on the three profiles no training saw: the rules "
              f"trained on **{top[4]}** remove {pct(top[0])} of the burr on average (max gouge "
              f"{top[3] * 1e3:.3f} mm), and {pct(top[1])} over all burrs they did not see (the "
              f"lowest {pct(top[2])}). Then: " +
              "; ".join(f"{s[4]} {pct(s[0])} (all unseen {pct(s[1])}, lowest {pct(s[2])}, "
                        f"max gouge {s[3] * 1e3:.3f} mm)" for s in ranked[1:]) + ".")
    clean = [s for s in ranked if s[3] == 0]
    if clean and clean[0] is not top:
        md.append(f"The best that gouges none of the profiles: **{clean[0][4]}**, "
                  f"{pct(clean[0][0])} removed on them.")
    md.append("")
    return md


def step(what):
    """A line saying which part starts: the whole takes minutes."""
    print(f"reproduce: {what} ...", flush=True)


def main():
    start = time.time()
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(WORK, exist_ok=True)
    for suffix in ("", "-wal", "-shm"):
        if os.path.exists(DB + suffix):
            os.remove(DB + suffix)
    for old in os.listdir(OUT):
        if old.endswith(".png") and not old.startswith("robust-"):  # scripts/robustness.py's
            os.remove(os.path.join(OUT, old))

    timings = []
    md = []
    for objective in OBJECTIVES:
        began = time.time()
        step(f"the paper's experiments under {objective}")
        part, _ = paper_experiments(objective)
        md += part
        timings.append((f"the paper's experiments under {objective}", time.time() - began))

    began = time.time()
    step("every optimizer at equal budgets (the longest part)")
    rows = comparison()
    write_bests(rows)
    compared = comparison_tables(rows)
    top = max((r for r in rows if r["objective"] == "line"), key=lambda r: r["score"])
    line_genes = os.path.join(WORK, "best-line.genes")
    with open(line_genes, "w") as f:
        f.write(" ".join(repr(g) for g in top["genes"]) + "\n")
    line_name, line_case, line_seed = top["optimizer"], top["case"], top["seed"]
    compared.append(f"### The best `line`-trained rules of the comparison\n")
    compared.append(f"The highest `line` score of all {len(rows) // 2} bests: {line_name} on "
                    f"{line_case}, seed {line_seed}, score {top['score']:.4f}. On both cases:\n")
    compared.append("| case | score | count | burr removed | max burr left [mm] | max gouge [mm] |"
                    " files |")
    compared.append("| --- | --- | --- | --- | --- | --- | --- |")
    for case in COMPARED_CASES:
        r = plot_pass(["--genes", line_genes], case, "line",
                      f"best line-trained rules ({line_name}, {line_case}, seed {line_seed})",
                      f"best-line-on-{case}", f"line: the best line-trained rules on {case}")
        compared.append(f"| {case} | {r['score']:.4f} | {r['count']} | {pct(r['removed_frac'])} "
                        f"| {r['max_burr_left'] * 1e3:.4f} | {r['max_gouge'] * 1e3:.4f} | "
                        f"`best-line-on-{case}-surface.png`, `best-line-on-{case}-signals.png` |")
    compared.append("\nBurr removed against score for every best, one panel per objective: "
                    "`score-vs-removed.png`.\n")
    timings.append(("the comparison at equal budgets", time.time() - began))

    began = time.time()
    step("rules on burrs they never saw")
    robust = generalisation()
    timings.append(("the unseen burrs", time.time() - began))

    paper_rows = [r for r in rows if r["objective"] == "paper"]
    line_rows = [r for r in rows if r["objective"] == "line"]
    elapsed = time.time() - start
    header = [
        "# Results",
        "",
        "Made by `scripts/reproduce-paper.sh` (the experiments of Su, Horng and Young's paper "
        "and more) on this machine: 2 vCPUs, Debian 12. Every run uses a fixed seed, so running "
        "the script again gives the same tables. The stored runs are in "
        "`build/reproduce/results.db`. The robustness evidence (training sets, fitness, "
        "optimizers on held-out workpieces, long jobs) is in `ROBUST.md`, made by "
        "`scripts/robustness.sh`.",
        "",
        f"It took **{elapsed:.0f} s** this time: " +
        ", ".join(f"{what} {seconds:.0f} s" for what, seconds in timings) + ".",
        "",
        "## Two scores",
        "",
        "The paper's score (`objective = paper`, SPEC 6a) samples the position term once per "
        "control instant, where the tool happens to be: a pass that hurries over the burr "
        "shrinks the weight of the burr it leaves and keeps the speed reward. The default "
        "objective (`line`, SPEC 6b) samples the finished line once per cell and pays the force "
        "and speed rewards only in proportion to q, the share of the possible improvement the "
        "pass achieved. Under both, W1 = 50, W2 = 30 and the time term 20 exp(-0.005 count).",
        "",
        f"At equal budgets ({BUDGET} evaluations; ES, CMA-ES and 8 NLopt algorithms; case1 and "
        "case2; seeds 1–5):",
        "",
        f"- under `paper`, **{sum(r['removed_frac'] < 0.5 for r in paper_rows)} of "
        f"{len(paper_rows)}** bests remove less than half the burr; their passes take "
        f"{statistics.mean(r['count'] for r in paper_rows):.0f} control instants on average "
        f"and remove {pct(statistics.mean(r['removed_frac'] for r in paper_rows))};",
        f"- under `line`, **{sum(r['removed_frac'] < 0.5 for r in line_rows)} of "
        f"{len(line_rows)}** do; their passes take "
        f"{statistics.mean(r['count'] for r in line_rows):.0f} control instants and remove "
        f"{pct(statistics.mean(r['removed_frac'] for r in line_rows))} "
        f"(lowest {pct(min(r['removed_frac'] for r in line_rows))}).",
        "",
    ]
    footer = ["", "## Commands", "", "Each table and figure above was made by these commands, "
              "in this order (the refinements ran two at a time):", ""]
    footer += [f"- {what}: `{command}`" for what, command in commands]
    with open(os.path.join(OUT, "RESULTS.md"), "w") as f:
        f.write("\n".join(header + compared + robust + md + footer) + "\n")
    print(f"reproduce: wrote {OUT}/RESULTS.md and "
          f"{len([p for p in os.listdir(OUT) if p.endswith('.png')])} figures in {elapsed:.0f} s")


if __name__ == "__main__":
    main()
