#!/usr/bin/python3
"""Trains jobs/robust.toml and scores its selected rules on unseen workpieces.

For each job seed (--seeds) it trains the job into a results file of its own
(or, with --db, takes every finished run of that file), draws workpiece sets
at seeds the job never uses (--sets), scores the selected rules on each at
SPEC's default settings (the rules' genes alone, so a job's own score weights
do not apply) and prints per run and set the least burr removed, the highest
burr left, the deepest gouge and the mean line score, each against its
target, with PASS or FAIL. Exits 1 if any set fails, 2 on bad arguments.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent

# The shop-floor targets, on every unseen workpiece (the score: on average).
MIN_REMOVED = 0.975
MAX_LEFT_MM = 0.08
MAX_GOUGE_MM = 0.03
MIN_MEAN_SCORE = 25.0

# Family mixes a set may be drawn with, besides the generator's defaults.
MIXES = {
    "default": "",
    "spike-multi": "[generator]\nweights = { spike = 1, multi = 1 }\n",
    "3mm": "[generator]\nheight = [0.003, 0.003]\n",
}
DEFAULT_SETS = "1000,1001,1002,1003,1004,1005:spike-multi,1006:3mm"


def run(cmd):
    """Runs a deburr command; its standard output, or exits with its error."""
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"check-robust: {' '.join(map(str, cmd))} failed: {done.stderr.strip()}")
    return done.stdout


def parse_sets(text):
    """'SEED[:MIX],...' as (seed, mix) pairs."""
    sets = []
    for item in text.split(","):
        seed, _, mix = item.partition(":")
        mix = mix or "default"
        if not seed.isdigit() or mix not in MIXES:
            sys.exit(f"check-robust: bad set '{item}': SEED[:MIX], MIX one of {', '.join(MIXES)}")
        sets.append((int(seed), mix))
    return sets


def draw_set(deburr, seed, mix, count, folder):
    """Draws one unseen set into folder; the path of its manifest."""
    out = folder / f"unseen-{seed}-{mix}"
    cmd = [deburr, "workpieces", "--seed", str(seed), "--count", str(count), "--out", out]
    if MIXES[mix]:
        config = folder / f"{mix}.toml"
        config.write_text(MIXES[mix])
        cmd += ["--config", config]
    run(cmd)
    return out / "workpieces.toml"


def train(deburr, job, seed, db, threads):
    """Trains the job at a seed into db; the wall time in seconds."""
    start = time.monotonic()
    run([deburr, "train", "--config", job, "--db", db, "--seed", str(seed),
         "--threads", str(threads), "--quiet"])
    return time.monotonic() - start


def selected_genes(deburr, db, run_id, folder):
    """Writes the run's selected rules to a genes file; its path."""
    best = json.loads(run([deburr, "best", str(run_id), "--db", db, "--json"]))
    path = folder / f"run{run_id}.genes"
    path.write_text(" ".join(repr(g) for g in best["genes"]) + "\n")
    return path


def score_set(deburr, genes, manifest, threads):
    """The four figures of the rules on a set, at SPEC's default settings."""
    scored = json.loads(run([deburr, "evaluate", "--genes", genes, "--cases", manifest,
                             "--threads", str(threads), "--json"]))[0]
    results = scored["results"]
    return {
        "removed": min(r["removed_frac"] for r in results),
        "left_mm": 1e3 * max(r["max_burr_left"] for r in results),
        "gouge_mm": 1e3 * max(r["max_gouge"] for r in results),
        "score": scored["mean"],
        "failed": sum(r["fail_reason"] != "none" for r in results),
    }


def passes(figures):
    return (figures["removed"] >= MIN_REMOVED and figures["left_mm"] <= MAX_LEFT_MM
            and figures["gouge_mm"] <= MAX_GOUGE_MM and figures["score"] >= MIN_MEAN_SCORE
            and figures["failed"] == 0)


def finished_runs(deburr, db):
    return [r["id"] for r in json.loads(run([deburr, "runs", "--db", db, "--json"]))
            if r["status"] == "finished"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deburr", default=str(ROOT / "build/cli/deburr"))
    parser.add_argument("--job", default=str(ROOT / "jobs/robust.toml"))
    parser.add_argument("--seeds", default="1", help="job seeds to train, comma-separated")
    parser.add_argument("--db", help="score this results file's finished runs instead of training")
    parser.add_argument("--sets", default=DEFAULT_SETS,
                        help=f"unseen sets, SEED[:MIX],... with MIX one of {', '.join(MIXES)} "
                             f"(default {DEFAULT_SETS})")
    parser.add_argument("--count", type=int, default=48, help="workpieces per unseen set")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    sets = parse_sets(args.sets)

    with tempfile.TemporaryDirectory(prefix="check-robust-") as tmp:
        folder = pathlib.Path(tmp)
        runs = []  # (label, db, run id)
        if args.db:
            runs = [(f"run {i}", args.db, i) for i in finished_runs(args.deburr, args.db)]
        else:
            for seed in (int(s) for s in args.seeds.split(",")):
                db = folder / f"seed{seed}.db"
                seconds = train(args.deburr, args.job, seed, db, args.threads)
                print(f"job seed {seed}: trained, validated and tested in {seconds:.0f} s wall "
                      f"on {args.threads} threads")
                runs.append((f"seed {seed}", db, 1))
        manifests = [(seed, mix, draw_set(args.deburr, seed, mix, args.count, folder))
                     for seed, mix in sets]

        print(f"targets on every workpiece: removed >= {100 * MIN_REMOVED:.1f}%, left <= "
              f"{MAX_LEFT_MM} mm, gouge <= {MAX_GOUGE_MM} mm; mean line score >= {MIN_MEAN_SCORE}")
        print(f"{'rules':10} {'set':>18} {'min removed':>12} {'max left mm':>12} "
              f"{'max gouge mm':>13} {'mean score':>11} {'failed':>7}  verdict")
        all_pass = True
        for label, db, run_id in runs:
            genes = selected_genes(args.deburr, db, run_id, folder)
            for seed, mix, manifest in manifests:
                f = score_set(args.deburr, genes, manifest, args.threads)
                ok = passes(f)
                all_pass &= ok
                print(f"{label:10} {f'{seed} {mix}':>18} {100 * f['removed']:11.2f}% "
                      f"{f['left_mm']:12.4f} {f['gouge_mm']:13.4f} {f['score']:11.3f} "
                      f"{f['failed']:7d}  {'PASS' if ok else 'FAIL'}")
    return 0 if all_pass else 1


if __name__ == "__main__":
    sys.exit(main())
