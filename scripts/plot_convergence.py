#!/usr/bin/python3
"""Plots convergence from a deburr results database.

PREFIX-generations.png: best and mean fitness per generation of each run.
PREFIX-evaluations.png: best fitness so far against evaluations spent, for
each run's optimizer and each NLopt refinement of it, on one chart.
"""
import argparse
import sqlite3

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def run_label(db, run):
    name, optimizer, seed = db.execute(
        "SELECT name, optimizer, seed FROM runs WHERE id = ?", (run,)).fetchone()
    return f"run {run} {name} ({optimizer}, seed {seed})"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--db", required=True)
    parser.add_argument("--run", type=int, action="append", required=True, help="repeatable")
    parser.add_argument("--title", default="convergence")
    parser.add_argument("--out", required=True, help="prefix of the PNG files")
    args = parser.parse_args()
    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)

    fig, ax = plt.subplots(figsize=(9, 4.8))
    for run in args.run:
        rows = db.execute("SELECT gen, best, mean FROM generations WHERE run_id = ? ORDER BY gen",
                          (run,)).fetchall()
        line, = ax.plot([r[0] for r in rows], [r[1] for r in rows], label=f"{run_label(db, run)}: best")
        ax.plot([r[0] for r in rows], [r[2] for r in rows], linestyle="--", color=line.get_color(),
                alpha=0.7, label=f"{run_label(db, run)}: mean")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (score)")
    ax.set_title(f"{args.title}: best and mean per generation")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{args.out}-generations.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 4.8))
    for run in args.run:
        rows = db.execute("SELECT evaluations, best FROM generations WHERE run_id = ? ORDER BY gen",
                          (run,)).fetchall()
        best, xs, ys = None, [], []
        for evaluations, value in rows:
            best = value if best is None else max(best, value)
            xs.append(evaluations)
            ys.append(best)
        ax.step(xs, ys, where="post", linewidth=2, label=run_label(db, run))
        for rid, algorithm, start in db.execute(
                "SELECT id, algorithm, start FROM refinements WHERE run_id = ? ORDER BY id", (run,)):
            points = db.execute("SELECT evaluation, best_so_far FROM refinement_evaluations "
                                "WHERE refinement_id = ? ORDER BY evaluation", (rid,)).fetchall()
            ax.step([p[0] for p in points], [p[1] for p in points], where="post", linewidth=1,
                    label=f"refinement {rid}: {algorithm} from {start} of run {run}")
    ax.set_xscale("log")
    ax.set_xlabel("evaluations spent (log scale)")
    ax.set_ylabel("best fitness so far")
    ax.set_title(f"{args.title}: best so far against evaluations")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(f"{args.out}-evaluations.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
