#!/usr/bin/python3
"""Turns Google Benchmark JSON from deburr_benchmarks, and the lines of
deburr_mpi_benchmark (one JSON object per layout and population), into
bench.sh's table."""
import argparse
import json


def fastest(path):
    """Each benchmark's fastest repetition: its real time (ms) and counters.

    Interference from the rest of the machine only ever adds time, so the
    fastest of several repetitions is the least disturbed measurement.
    """
    data = json.load(open(path))
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        runs.setdefault(name, []).append((b["real_time"] * scale, b))
    result = {}
    for name, entries in runs.items():
        best_time, best = min(entries, key=lambda entry: entry[0])
        counters = {k: float(v) for k, v in best.items() if isinstance(v, (int, float))}
        times = [t for t, _ in entries]
        result[name] = {**counters, "ms": best_time, "spread": max(times) - best_time}
    return data["context"], result


def fastest_layouts(path):
    """The fastest line of each (population, ranks, threads): noise only adds time."""
    runs = {}
    for line in open(path):
        r = json.loads(line)
        key = (r["population"], r["ranks"], r["threads"])
        if key not in runs or r["seconds"] < runs[key]["seconds"]:
            runs[key] = r
    return runs


def mpi_rows(path, disturbed_rounds):
    """1 rank x 2 threads and 2 ranks x 1 thread against 1 x 1 on one generation.

    The rounds take turns and start only once both CPUs run alike, so these
    are the 2-thread efficiency's figures for its targets. Both 2-core
    layouts do the same work; the difference in wall time per generation is
    what MPI coordination costs (messages, waiting for rank 0's next look,
    the last chunks' tail).
    """
    runs = fastest_layouts(path)
    rows = [("rounds of the 2-core comparison started with the two CPUs unlike "
             "(after 20 tries)", f"{disturbed_rounds} of 5", "0", disturbed_rounds == 0)]
    for population in sorted({p for p, _, _ in runs}):
        one, threads, ranks = (runs[(population, 1, 1)], runs[(population, 1, 2)],
                               runs[(population, 2, 1)])
        evaluations = ranks["evaluations"]
        e_threads = one["seconds"] / (2 * threads["seconds"])
        e_ranks = one["seconds"] / (2 * ranks["seconds"])
        extra = ranks["seconds"] - threads["seconds"]
        rows.append((f"population {population}: ms per generation, 2 ranks x 1 thread / "
                     f"1 rank x 2 threads", f"{ranks['seconds'] * 1e3:.2f} / "
                     f"{threads['seconds'] * 1e3:.2f}", "", None))
        target = {100: 0.97, 1000: 0.99}.get(population)
        rows.append((f"population {population}: 2-thread efficiency (line, 4 lanes)",
                     f"{e_threads:.1%}", f">= {target:.0%}" if target else "",
                     e_threads >= target if target else None))
        rows.append((f"population {population}: efficiency, 2 ranks x 1 thread / 2 threads",
                     f"{e_ranks:.1%} / {e_threads:.1%}",
                     "within 2 points" if population >= 1000 else "",
                     e_threads - e_ranks <= 0.02 if population >= 1000 else None))
        rows.append((f"population {population}: MPI coordination per generation / evaluation",
                     f"{extra * 1e6:.0f} us / {extra * 1e6 / evaluations:.1f} us", "", None))
    return rows

def lanes_in(b, prefix):
    """The lane counts of the benchmarks whose names start with `prefix`."""
    return sorted({int(part.split(":")[1]) for name in b if name.startswith(prefix)
                   for part in name.split("/") if part.startswith("lanes:")})


def race_rows(b):
    """The batched simulator against the scalar path it is built beside.

    Lanes 1 is one pass at a time per thread (the scalar path); the largest
    lane count measured is the evaluator's default.
    """
    rows = []
    scalar = b["BM_Evaluate/case1"]
    rows.append(("race: ns per evaluation-step, scalar evaluate() (case1, Table-1 c1)",
                 f"{1e9 / scalar['steps_per_s']:.1f} ({scalar['ms']:.3f} ms an evaluation)", "",
                 None))
    one_lane = b["BM_Lanes/lanes:1"]
    for lanes in lanes_in(b, "BM_Lanes/"):
        e = b[f"BM_Lanes/lanes:{lanes}"]
        ms = e["ms"] / 168
        rows.append((f"race: ns per evaluation-step, {lanes} lane{'s' if lanes > 1 else ''} on one thread",
                     f"{e['ns_per_step']:.1f} ({ms:.3f} ms an evaluation, "
                     f"{one_lane['ms'] / e['ms']:.2f}x)",
                     "<= 0.9 ms an evaluation" if lanes == 4 else "",
                     ms <= 0.9 if lanes == 4 else None))
    batched = max(lanes_in(b, "BM_Generation/"))
    for paper, objective in ((0, "line"), (1, "paper")):
        for population in (10, 100, 1000):
            def gen(threads, lanes):
                return b[f"BM_Generation/population:{population}/threads:{threads}/"
                         f"lanes:{lanes}/paper:{paper}/real_time"]
            s1, b1, b2 = gen(1, 1), gen(1, batched), gen(2, batched)
            efficiency = b1["ms"] / (2 * b2["ms"])
            rows.append((f"race: {objective}, population {population}: evaluations/s per core, "
                         f"scalar / {batched} lanes",
                         f"{s1['evals_per_s']:.0f} / {b1['evals_per_s']:.0f} "
                         f"({s1['ms'] / b1['ms']:.2f}x)", ">= 2x" if paper == 0 else "",
                         s1["ms"] / b1["ms"] >= 2 if paper == 0 else None))
            rows.append((f"race: {objective}, population {population}: 2-thread efficiency, "
                         f"{batched} lanes (one pass; the target's figure is the rounds')",
                         f"{efficiency:.1%} ({b2['evals_per_s']:.0f} evaluations/s)", "", None))
    for population, job in ((10, "the paper's job"), (100, "population-100 job")):
        for paper, objective in ((0, "line"), (1, "paper")):
            for threads in (1, 2):
                def run(lanes):
                    return b[f"BM_Job/population:{population}/threads:{threads}/lanes:{lanes}/"
                             f"paper:{paper}/real_time"]
                scalar_ms, batched_ms = run(1)["ms"], run(batched)["ms"]
                wanted = population == 10 and threads == 1 and paper == 0
                rows.append((f"race: {job}, {objective}, {threads} thread(s): ms scalar / "
                             f"{batched} lanes", f"{scalar_ms:.0f} / {batched_ms:.0f} "
                             f"({scalar_ms / batched_ms:.2f}x)", ">= 1.8x" if wanted else "",
                             scalar_ms / batched_ms >= 1.8 if wanted else None))
    return rows


def storage_rows(path):
    """Storage's share of a training run's wall time, from BM_StorageShare.

    Each repetition reports the median of its pairs (the same run with and
    without storing, back to back); the row is the median repetition, since
    a slow spell of the machine moves a pair's difference either way, where
    it only ever adds to a single time.
    """
    repetitions = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type") == "iteration" and b["name"].startswith("BM_StorageShare/"):
            population = int(b["name"].split("/")[1].split(":")[1])
            repetitions.setdefault(population, []).append(b)
    rows = []
    for population, runs in sorted(repetitions.items()):
        runs.sort(key=lambda r: r["share_pct"])
        r = runs[len(runs) // 2]
        share = r["share_pct"] / 100
        rows.append((f"storage share of a training run's wall time (population {population})",
                     f"{share:.1%} (median of {len(runs)}: {r['stored_ms']:.0f} ms against "
                     f"{r['bare_ms']:.0f} ms; more before training {r['before_ms']:.1f}, "
                     f"in training {r['training_ms']:.1f}, finishing {r['finishing_ms']:.1f}, "
                     f"closing {r['closing_ms']:.1f} ms; the writer {r['writer_ms']:.1f} ms)",
                     "<= 1%", share <= 0.01))
    return rows


def rss_rows(path):
    """Peak resident memory of short training runs at growing populations."""
    runs = sorted((json.loads(line) for line in open(path)), key=lambda r: r["population"])
    rows = []
    for previous, r in zip([None] + runs[:-1], runs):
        growth = ""
        if previous:
            per = (r["max_rss_kb"] - previous["max_rss_kb"]) / (
                r["population"] - previous["population"])
            growth = f", +{per:.2f} KiB per individual over {previous['population']}"
        rows.append((f"peak RSS, population {r['population']} ({r['generations']} generations)",
                     f"{r['max_rss_kb'] / 1024:.1f} MiB{growth}", "linear", None))
    return rows



def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("raw")
    parser.add_argument("--mpi", help="deburr_mpi_benchmark's output, one JSON object a line")
    parser.add_argument("--disturbed-rounds", type=int, default=0,
                        help="rounds of --mpi started while the CPUs ran unlike")
    parser.add_argument("--rss", help="peak memory of training runs, one JSON object a line")
    parser.add_argument("--json")
    args = parser.parse_args()
    context, b = fastest(args.raw)
    rows = []  # (measure, value, target, met)

    def spread(name):
        """Slowest minus fastest repetition, as a share of the fastest."""
        return f"spread {b[name]['spread'] / b[name]['ms']:.1%}"

    for case in ("case1", "case2", "case3"):
        e = b[f"BM_Evaluate/{case}"]
        ns = 1e9 / e["steps_per_s"]
        rows.append((f"ns per physics step ({case}, one evaluation {e['ms']:.2f} ms)",
                     f"{ns:.1f} ({spread(f'BM_Evaluate/{case}')})", "as low as the model allows",
                     None))
    rows.append(("ns per control step (rule inference, 8 tables)",
                 f"{b['BM_ControlStep']['ms'] * 1e6:.1f}", "", None))
    rows.append(("us to score a pass, objective line / paper (case1, 558 samples)",
                 f"{b['BM_ScorePass/line']['ms'] * 1e3:.2f} / "
                 f"{b['BM_ScorePass/paper']['ms'] * 1e3:.2f}", "", None))
    rows += race_rows(b)
    rows += storage_rows(args.raw)
    for n in (10, 100, 1000):
        s = b[f"BM_StoreGeneration/{n}"]
        rows.append((f"storing one generation of {n}", f"{s['ms'] * 1e3:.0f} us", "", None))
    rows.append(("opening a run for resume (101 generations)",
                 f"{b['BM_OpenRunForResume']['ms'] * 1e3:.0f} us", "", None))
    def sweep_order(item):
        args = item[0].replace("BM_EvaluateSweep/", "").split("/")
        return tuple(int(a.split(":")[1]) for a in args)

    sweeps = [(n, e) for n, e in b.items() if n.startswith("BM_EvaluateSweep")]
    for name, e in sorted(sweeps, key=sweep_order):
        rows.append((name.replace("BM_EvaluateSweep/", "sweep "),
                     f"{e['physics_steps']:.0f} steps, {e['ms']:.2f} ms, "
                     f"{1e9 / e['steps_per_s']:.1f} ns/step", "linear: ns/step flat", None))

    if args.mpi:
        rows += mpi_rows(args.mpi, args.disturbed_rounds)
    if args.rss:
        rows += rss_rows(args.rss)

    width = max(len(r[0]) for r in rows)
    print(f"deburr benchmarks on {context.get('host_name', '?')}: {context.get('num_cpus')} CPUs, "
          f"fastest of 5 repetitions")
    print(f"{'measure':<{width}}  {'measured':<34} {'target':<28} met")
    for measure, value, target, met in rows:
        verdict = "" if met is None else ("yes" if met else "NO")
        print(f"{measure:<{width}}  {value:<34} {target:<28} {verdict}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"context": context,
                       "rows": [{"measure": m, "measured": v, "target": t, "met": ok}
                                for m, v, t, ok in rows]}, f, indent=1)


if __name__ == "__main__":
    main()
