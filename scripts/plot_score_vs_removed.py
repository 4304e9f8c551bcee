#!/usr/bin/python3
"""Plots the burr removed against the score of the best chromosome of each
optimizer run, one panel per objective, from the CSV that
scripts/reproduce_paper.py writes (columns objective, case, optimizer, seed,
score, count, removed_frac, max_burr_left, max_gouge). Writes PREFIX.png.
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"case1": "o", "case2": "s", "case3": "^"}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--csv", required=True, help="one row per best: objective, case, ...")
    parser.add_argument("--out", required=True, help="prefix of the PNG file")
    args = parser.parse_args()
    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    objectives = list(dict.fromkeys(r["objective"] for r in rows))
    optimizers = list(dict.fromkeys(r["optimizer"] for r in rows))
    colours = {name: plt.get_cmap("tab10")(i % 10) for i, name in enumerate(optimizers)}
    fig, axes = plt.subplots(1, len(objectives), figsize=(6.2 * len(objectives), 5.2),
                             squeeze=False)
    for ax, objective in zip(axes[0], objectives):
        mine = [r for r in rows if r["objective"] == objective]
        for name in optimizers:
            for case, marker in MARKERS.items():
                points = [r for r in mine if r["optimizer"] == name and r["case"] == case]
                if not points:
                    continue
                ax.scatter([float(r["score"]) for r in points],
                           [100 * float(r["removed_frac"]) for r in points], marker=marker,
                           color=colours[name], s=30, alpha=0.8,
                           label=f"{name}" if case == mine[0]["case"] else None)
        ax.axhline(50, color="black", linestyle=":", linewidth=1)
        below = sum(float(r["removed_frac"]) < 0.5 for r in mine)
        ax.set_title(f"objective {objective}: {below} of {len(mine)} bests remove < 50%")
        ax.set_xlabel(f"score ({objective})")
        ax.set_ylabel("burr removed [%]")
        ax.set_ylim(-2, 102)
        ax.grid(alpha=0.3)
    cases = sorted({r["case"] for r in rows})
    axes[0][0].legend(loc="lower left", fontsize=7, ncol=2,
                      title="marker: " + ", ".join(f"{c} {MARKERS[c]}" for c in cases))
    fig.tight_layout()
    fig.savefig(f"{args.out}.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
