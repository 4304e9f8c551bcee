#!/usr/bin/python3
"""Runs the paper's experiments and more with deburr, and writes docs/results/:
PNG figures and RESULTS.md with the measured tables and the command behind
each. Called by scripts/reproduce-paper.sh after the build; fixed seeds, so a
second run gives the same tables.
"""
import json
import os
import shlex
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEBURR = os.path.join(ROOT, "build", "cli", "deburr")
OUT = os.path.join(ROOT, "docs", "results")
WORK = os.path.join(ROOT, "build", "reproduce")
DB = os.path.join(WORK, "results.db")
SEEDS = [1, 2, 3, 4, 5]
CASES = ["case1", "case2", "case3"]
ALGORITHMS = ["LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_COBYLA", "LN_PRAXIS",
              "GN_ESCH", "GN_CRS2_LM", "GN_ISRES"]
BUDGET = 910  # the paper job's evaluations: 10 + 100 x 9

commands = []  # (what, command) for RESULTS.md


def shown(args):
    return " ".join(shlex.quote(a) for a in args).replace(ROOT + "/", "")


def deburr(args, what=None):
    full = [DEBURR] + args
    if what:
        commands.append((what, shown(["build/cli/deburr"] + args)))
    done = subprocess.run(full, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"reproduce: '{shown(full)}' failed: {done.stderr.strip()}")
    return done.stdout


def deburr_json(args, what=None):
    return json.loads(deburr(args, what))


def train(name, extra, what):
    """Trains a run into the results database; returns its id."""
    out = deburr(["train", "--db", DB, "--name", name, "--quiet"] + extra, what)
    return int(out.split()[1])


def job_file(name, text):
    path = os.path.join(WORK, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def genes_file(run, name):
    genes = deburr_json(["best", str(run), "--db", DB, "--json"])["genes"]
    path = os.path.join(WORK, name + ".genes")
    with open(path, "w") as f:
        f.write(" ".join(repr(g) for g in genes) + "\n")
    return path


def plot_pass(rules, case, title, figure, what):
    trace = os.path.join(WORK, figure + "-trace.csv")
    surface = os.path.join(WORK, figure + "-surface.csv")
    result = deburr_json(["simulate", "--case", case] + rules +
                         ["--trace", trace, "--surface", surface, "--json"], what)
    plot = [os.path.join(ROOT, "scripts", "plot_pass.py"), "--trace", trace, "--surface", surface,
            "--title", f"{title}: score {result['score']:.3f}", "--out", os.path.join(OUT, figure)]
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


def best_of(run):
    return deburr_json(["best", str(run), "--db", DB, "--json"])["fitness"]


def evaluation_table(rows, with_min):
    """Markdown lines of a `deburr evaluate --json` result: rules x cases."""
    lines = ["| rules | " + " | ".join(CASES) + " | mean |" + (" min |" if with_min else ""),
             "| --- | " + " | ".join("---" for _ in CASES) + " | --- |" + (" --- |" if with_min else "")]
    for row in rows:
        cells = [f"{r['score']:.4f}" if r["fail_reason"] == "none" else f"0 ({r['fail_reason']})"
                 for r in row["results"]]
        lines.append(f"| {row['rules']} | " + " | ".join(cells) + f" | {row['mean']:.4f} |" +
                     (f" {row['min']:.4f} |" if with_min else ""))
    return lines


def spread(values):
    return (statistics.mean(values), statistics.pstdev(values), min(values), max(values))


def main():
    start = time.time()
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(WORK, exist_ok=True)
    for suffix in ("", "-wal", "-shm"):
        if os.path.exists(DB + suffix):
            os.remove(DB + suffix)
    md = []

    # The paper: training on each burr, seed 1.
    trained = {}
    for case in CASES:
        job = job_file(f"paper-{case}", f'name = "paper-{case}"\ncases = ["{case}"]\n')
        trained[case] = train(f"paper-{case}", ["--config", job, "--seed", "1"],
                              f"train the paper's job on {case}")

    table1 = deburr_json(["simulate", "--case", "case1", "--table1", "all", "--json"],
                         "the ten Table-1 chromosomes on case1")["results"]
    initial_best = max(range(10), key=lambda i: table1[i]["score"]) + 1

    md.append("## The paper's figures\n")
    md.append("Every pass below is one `deburr simulate` of the rules named, plotted by "
              "`scripts/plot_pass.py`: the surface (`*-surface.png`) and forces, impedance "
              "and commanded point over time (`*-signals.png`).\n")
    md.append("| figure | rules | case | score | count | max burr left [mm] | max gouge [mm] | files |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- |")

    def figure_row(label, rules_label, rules, case, figure, title):
        r = plot_pass(rules, case, title, figure, f"{label}: {rules_label} on {case}")
        md.append(f"| {label} | {rules_label} | {case} | {r['score']:.4f} | {r['count']} | "
                  f"{r['max_burr_left'] * 1e3:.4f} | {r['max_gouge'] * 1e3:.4f} | "
                  f"`{figure}-surface.png`, `{figure}-signals.png` |")

    figure_row("Fig. 3", f"Table-1 chromosome {initial_best} (best initial)",
               ["--table1", str(initial_best)], "case1", "fig3-initial-case1",
               f"Fig. 3: initial rules (Table-1 chromosome {initial_best}) on case1")
    genes = {case: genes_file(trained[case], f"trained-{case}") for case in CASES}
    for number, case in zip((5, 6, 7), CASES):
        figure_row(f"Fig. {number}", f"trained on {case} (run {trained[case]})",
                   ["--genes", genes[case]], case, f"fig{number}-trained-{case}",
                   f"Fig. {number}: rules trained on {case}")
    figure_row("Fig. 8", "trained on case1", ["--genes", genes["case1"]], "case2",
               "fig8-case1-rules-on-case2", "Fig. 8: rules trained on case1, on case2")
    figure_row("Fig. 9", "trained on case2", ["--genes", genes["case2"]], "case1",
               "fig9-case2-rules-on-case1", "Fig. 9: rules trained on case2, on case1")
    plot_convergence([trained[c] for c in CASES], "training on case1, case2, case3 (seed 1)",
                     "convergence-paper", "convergence of the three trainings")
    md.append("\nConvergence of the three trainings: `convergence-paper-generations.png`.\n")

    # Trained against initial rules, on every case.
    md.append("## Trained rules against the initial ones, on every case\n")
    rows = deburr_json(["evaluate", "--db", DB, "--run", str(trained["case1"]), "--run",
                        str(trained["case2"]), "--run", str(trained["case3"]), "--table1", "all",
                        "--cases", ",".join(CASES), "--json"],
                       "trained and initial rules on every case")
    md.extend(evaluation_table(rows, with_min=False))
    best_initial = {c: max(r["results"][i]["score"] for r in rows[3:]) for i, c in enumerate(CASES)}
    beats = all(rows[k]["results"][i]["score"] > best_initial[c]
                for k in range(3) for i, c in enumerate(CASES))
    md.append(f"\nEvery trained rule base beats the best initial chromosome on every case: "
              f"**{'yes' if beats else 'no'}**.\n")

    # Which rules matter.
    md.append("## Which rules matter\n")
    md.append("`deburr explain`: the fitness change when a rule's consequents move by ±3 "
              "table units; the five most influential rules of each trained rule base.\n")
    for case in CASES:
        report = deburr_json(["explain", str(trained[case]), "--db", DB, "--json"],
                             f"explain the rules trained on {case}")
        md.append(f"**Trained on {case}** (fitness {report['fitness']:.4f}):\n")
        md.append("| rank | rule | +3 | -3 |")
        md.append("| --- | --- | --- | --- |")
        for rank, entry in enumerate(report["influence"][:5], 1):
            rule = entry["table"] + (f" rule {entry['rule']}" if entry["rule"] else " (whole table)")
            md.append(f"| {rank} | {rule} | {entry['up']:+.4f} | {entry['down']:+.4f} |")
        top = [r["statement"] for r in report["rules"]
               if r["table"] == report["influence"][0]["table"]]
        md.append(f"\nThe most influential table, as rules:\n")
        md.extend(f"- `{s}`" for s in top)
        md.append("")

    # Fuzzy against crisp.
    md.append("## Fuzzy (softness 0.5) against crisp (softness 0) rules\n")
    md.append("The paper's job on case1, seeds 1–5; best score after 100 generations.\n")
    md.append("| rules | mean | std | min | max |")
    md.append("| --- | --- | --- | --- | --- |")
    for softness in ("0.5", "0"):
        job = job_file(f"softness-{softness}", f"[settings]\nsoftness = {softness}\n")
        bests = [best_of(train(f"softness-{softness}", ["--config", job, "--seed", str(s)],
                               f"train with softness {softness}, seed {s}")) for s in SEEDS]
        md.append("| softness " + softness + " | %.4f | %.4f | %.4f | %.4f |" % spread(bests))
    md.append("")

    # Optimizers at equal budgets.
    md.append(f"## The ES against CMA-ES and NLopt, at {BUDGET} evaluations\n")
    md.append(f"case1, seeds 1–5. The ES is the paper's job (10 + 100 × 9 = {BUDGET} "
              "evaluations); CMA-ES evaluates Table 1 and then 64 generations of 14 (906); "
              f"each NLopt algorithm refines the best Table-1 chromosome with {BUDGET} "
              "evaluations (`--from initial`), its seed set to the run's. The local NLopt "
              "algorithms are deterministic from a fixed start, so their spread is 0.\n")
    results = {"ES": [], "CMA-ES": []}
    results.update({a: [] for a in ALGORITHMS})
    es_runs, cma_runs = {}, {}
    cma_job = job_file("cmaes", 'optimizer = "cmaes"\n[stop]\nmax_generations = 64\n')
    for s in SEEDS:
        es_runs[s] = train(f"es-seed{s}", ["--seed", str(s)], f"ES, seed {s}")
        results["ES"].append(best_of(es_runs[s]))
        cma_runs[s] = train(f"cmaes-seed{s}", ["--config", cma_job, "--seed", str(s)],
                            f"CMA-ES, seed {s}")
        results["CMA-ES"].append(best_of(cma_runs[s]))
        for algorithm in ALGORITHMS:
            out = deburr(["refine", str(es_runs[s]), "--db", DB, "--from", "initial",
                          "--algorithm", algorithm, "--max-evals", str(BUDGET), "--seed", str(s)],
                         f"{algorithm} from the best Table-1 chromosome, seed {s}")
            results[algorithm].append(float(out.split("-> ")[1].split()[0]))
    md.append("| optimizer | mean best | std | min | max |")
    md.append("| --- | --- | --- | --- | --- |")
    for name, values in results.items():
        md.append(f"| {name} | %.4f | %.4f | %.4f | %.4f |" % spread(values))
    plot_convergence([es_runs[1], cma_runs[1]], "case1, seed 1: ES, CMA-ES and NLopt",
                     "comparison", "ES, CMA-ES and every NLopt refinement, seed 1")
    md.append("\nBest so far against evaluations, seed 1: `comparison-evaluations.png`.\n")

    # Multi-case training.
    md.append("## Rules trained on all three cases against rules trained on one\n")
    job = job_file("all-cases", 'name = "all-cases"\ncases = ["case1", "case2", "case3"]\n')
    multi = train("all-cases", ["--config", job, "--seed", "1"],
                  "train on case1, case2 and case3 at once (fitness: mean)")
    rows = deburr_json(["evaluate", "--db", DB, "--run", str(multi), "--run", str(trained["case1"]),
                        "--run", str(trained["case2"]), "--run", str(trained["case3"]),
                        "--cases", ",".join(CASES), "--json"],
                       "rules trained on all cases and on one, on every case")
    md.extend(evaluation_table(rows, with_min=True))

    elapsed = time.time() - start
    header = [
        "# Results",
        "",
        "Made by `scripts/reproduce-paper.sh` (the experiments of Su, Horng and Young's paper "
        "and more) on this machine: 2 vCPUs, Debian 12. Every run uses a fixed seed, so running "
        "the script again gives the same tables. The stored runs are in "
        "`build/reproduce/results.db`.",
        "",
        f"It took **{elapsed:.0f} s** this time.",
        "",
        "The score is SPEC section 6's: position (W1 = 50), force (W2 = 30) and a time term "
        "(20 exp(-0.005 count)). Training drives the passes shorter: fewer control instants "
        "raise the time term and the averaged position and force parts, so trained rules "
        "run the tool along the line several times faster than the initial ones.",
        "",
    ]
    footer = ["", "## Commands", "", "Each table and figure above was made by these commands, "
              "in this order:", ""]
    footer += [f"- {what}: `{command}`" for what, command in commands]
    with open(os.path.join(OUT, "RESULTS.md"), "w") as f:
        f.write("\n".join(header + md + footer) + "\n")
    print(f"reproduce: wrote {OUT}/RESULTS.md and {len([p for p in os.listdir(OUT) if p.endswith('.png')])} "
          f"figures in {elapsed:.0f} s")


if __name__ == "__main__":
    main()
