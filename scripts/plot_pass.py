#!/usr/bin/python3
"""Plots one deburring pass from `deburr simulate --trace T.csv --surface S.csv`.

Writes PREFIX-surface.png (initial and final surface against the desired line,
burr left and gouges marked) and PREFIX-signals.png (forces, impedance and the
commanded point over time).
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LINE = 0.4  # the desired line x1 = 0.4 m


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [float(row[key]) for row in rows] for key in rows[0]}


def plot_surface(surface, title, path, length):
    mm = 1e3
    x = [v * mm for v in surface["x2"]]
    # Heights above the desired line, in mm (positive: material towards the tool).
    initial = [(LINE - s) * mm for s in surface["initial"]]
    final = [(LINE - s) * mm for s in surface["final"]]
    fig, ax = plt.subplots(figsize=(9, 4.2))
    ax.plot(x, initial, color="0.55", label="initial surface (burr)")
    ax.plot(x, final, color="tab:blue", linewidth=1.6, label="final surface")
    ax.axhline(0, color="black", linestyle="--", linewidth=1, label="desired line x1 = 0.4 m")
    ax.fill_between(x, 0, final, where=[f > 0 for f in final], color="tab:orange", alpha=0.45,
                    label="burr left")
    ax.fill_between(x, 0, final, where=[f < 0 for f in final], color="tab:red", alpha=0.6,
                    label="gouge")
    ax.set_xlim(0, length * mm)
    ax.set_xlabel("position along the line x2 [mm]")
    ax.set_ylabel("height above the desired line [mm]")
    # The measures of SPEC 6 over the cells of the line (centres in [0, L]).
    on_line = [i for i, v in enumerate(surface["x2"]) if v <= length]
    left = max([final[i] for i in on_line if final[i] > 0], default=0)
    gouge = max([-final[i] for i in on_line if final[i] < 0], default=0)
    burr = sum(initial[i] for i in on_line)
    removed = 1 - sum(max(0, final[i]) for i in on_line) / burr if burr > 0 else 1
    ax.set_title(f"{title}\nburr removed {100 * removed:.1f}%, max burr left {left:.3f} mm, "
                 f"max gouge {gouge:.3f} mm")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_signals(trace, title, path):
    t = trace["t"]
    fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    panels = [
        ("force on the tool [N]", [("F1", "F1 (normal)"), ("F2", "F2 (tangential)")], 1),
        ("target mass M [kg]", [("M1", "M1"), ("M2", "M2")], 1),
        ("target damping B [N s/m]", [("B1", "B1"), ("B2", "B2")], 1),
        ("target stiffness K [N/m]", [("K1", "K1"), ("K2", "K2")], 1),
        ("commanded point [mm]", [("xd1", "xd1 - 400 mm"), ("xd2", "xd2")], 1e3),
    ]
    for ax, (label, series, scale) in zip(axes, panels):
        for key, name in series:
            values = [v * scale for v in trace[key]]
            if key == "xd1":
                values = [v - LINE * 1e3 for v in values]
            ax.plot(t, values, label=name)
        ax.set_ylabel(label)
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].axhline(-15, color="black", linestyle=":", linewidth=1, label="desired F1 = -15 N")
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--trace", required=True, help="trace CSV of deburr simulate --trace")
    parser.add_argument("--surface", required=True, help="surface CSV of deburr simulate --surface")
    parser.add_argument("--title", default="deburring pass")
    parser.add_argument("--length", type=float, default=0.05, help="line length L [m]")
    parser.add_argument("--out", required=True, help="prefix of the PNG files")
    args = parser.parse_args()
    plot_surface(read_columns(args.surface), args.title, f"{args.out}-surface.png", args.length)
    plot_signals(read_columns(args.trace), args.title, f"{args.out}-signals.png")


if __name__ == "__main__":
    main()
