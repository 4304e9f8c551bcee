"""deburr.simulate and deburr.evaluate_batch against the CLI, bit for bit
(the CLI prints JSON numbers that read back as the same doubles), and the
chromosome layout against the paper's Table 1."""
import csv
import math

import numpy as np
import pytest

import deburr
from conftest import cli_json, run_cli, source_path

PROFILE = source_path("profiles", "sawtooth.csv")


def random_chromosomes(count, seed):
    """Table-1 chromosomes moved by U(-3, 3) per gene: passes of every kind."""
    rng = np.random.default_rng(seed)
    rows = deburr.table1()[np.arange(count) % 10]
    return rows + rng.uniform(-3, 3, rows.shape)


def hex_floats(values):
    return [float(v).hex() for v in np.ravel(values)]


def test_batch_scores_equal_the_cli_scores_of_table1():
    cli = cli_json("simulate", "--table1", "all", "--json")
    scores = deburr.evaluate_batch(deburr.table1())
    assert scores.dtype == np.float64 and scores.shape == (10,)
    assert hex_floats(scores) == hex_floats([r["score"] for r in cli["results"]])


def test_batch_scores_with_settings_equal_the_cli_with_set():
    settings = {"objective": "paper", "kb": 2e-4, "max_count": 800}
    cli = cli_json("simulate", "--table1", "all", "--set", "objective=paper", "--set", "kb=2e-4",
                   "--set", "max_count=800", "--json")
    scores = deburr.evaluate_batch(deburr.table1(), settings=settings)
    assert hex_floats(scores) == hex_floats([r["score"] for r in cli["results"]])


def test_mean_min_and_per_case_equal_cli_evaluate():
    cases = ["case1", "case2", PROFILE]
    cli = cli_json("evaluate", "--table1", "all", "--cases", ",".join(cases), "--json")
    table1 = deburr.table1()
    mean = deburr.evaluate_batch(table1, cases=cases)
    low = deburr.evaluate_batch(table1, cases=cases, aggregation="min")
    per_case = deburr.evaluate_batch(table1, cases=cases, per_case=True)
    assert hex_floats(mean) == hex_floats([row["mean"] for row in cli])
    assert hex_floats(low) == hex_floats([row["min"] for row in cli])
    assert per_case.shape == (10, 3)
    assert hex_floats(per_case) == hex_floats(
        [[r["score"] for r in row["results"]] for row in cli])
    # mean is the sum of score / n in case order, min the lowest score
    assert hex_floats(mean) == hex_floats(per_case[:, 0] / 3 + per_case[:, 1] / 3
                                          + per_case[:, 2] / 3)
    assert hex_floats(low) == hex_floats(per_case.min(axis=1))


def test_cvar_is_the_mean_of_the_worst_share_of_the_case_scores():
    cases = ["case1", "case2", "case3", PROFILE]
    genes = random_chromosomes(20, seed=3)
    per_case = deburr.evaluate_batch(genes, cases=cases, per_case=True)
    worst = np.sort(per_case, axis=1)
    # ceil(0.5 * 4) = 2 worst cases, summed as score / 2 in ascending order
    half = deburr.evaluate_batch(genes, cases=cases, aggregation="cvar", cvar_alpha=0.5)
    assert hex_floats(half) == hex_floats(worst[:, 0] / 2 + worst[:, 1] / 2)
    # the default cvar_alpha, 0.2: ceil(0.8) = 1 case, the min
    lowest = deburr.evaluate_batch(genes, cases=cases, aggregation="cvar")
    assert hex_floats(lowest) == hex_floats(per_case.min(axis=1))
    whole = deburr.evaluate_batch(genes, cases=cases, aggregation="cvar", cvar_alpha=1)
    mean = deburr.evaluate_batch(genes, cases=cases)
    assert np.allclose(whole, mean, rtol=0, atol=1e-12)


def test_scores_do_not_depend_on_threads():
    genes = random_chromosomes(40, seed=1)
    one = deburr.evaluate_batch(genes, cases=["case1", "case2"], threads=1, per_case=True)
    two = deburr.evaluate_batch(genes, cases=["case1", "case2"], threads=2, per_case=True)
    default = deburr.evaluate_batch(genes, cases=["case1", "case2"], per_case=True)
    assert one.tobytes() == two.tobytes() == default.tobytes()


def test_batch_takes_lists_and_empty_batches():
    table1 = deburr.table1()
    assert hex_floats(deburr.evaluate_batch(table1[:2].tolist())) == hex_floats(
        deburr.evaluate_batch(table1[:2]))
    assert deburr.evaluate_batch(np.empty((0, 34))).shape == (0,)
    assert deburr.evaluate_batch(np.empty((0, 34)), cases=["case1", "case2"],
                                 per_case=True).shape == (0, 2)


def test_simulate_equals_cli_simulate_json():
    genes = deburr.table1()[2]
    cli = cli_json("simulate", "--case", "case2", "--table1", 3, "--set", "softness=0",
                   "--set", "objective=paper", "--json")
    del cli["rules"]
    ours = deburr.simulate(genes, case="case2", settings={"softness": 0, "objective": "paper"})
    assert ours == cli
    assert {k: float(v).hex() for k, v in ours.items() if isinstance(v, float)} == {
        k: float(v).hex() for k, v in cli.items() if isinstance(v, float)}


def test_simulate_on_a_profile_equals_the_cli(tmp_path):
    genes = random_chromosomes(1, seed=2)[0]
    genes_file = tmp_path / "genes.txt"
    genes_file.write_text(" ".join(repr(float(g)) for g in genes))
    cli = cli_json("simulate", "--genes", genes_file, "--profile", PROFILE, "--json")
    del cli["rules"]
    assert deburr.simulate(genes, profile=PROFILE) == cli


def test_simulate_score_equals_the_batch_score():
    genes = random_chromosomes(12, seed=3)
    batch = deburr.evaluate_batch(genes, cases=["case3"])
    single = [deburr.simulate(g, case="case3")["score"] for g in genes]
    assert hex_floats(batch) == hex_floats(single)


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], list(zip(*rows[1:]))


def test_trace_and_surface_equal_the_cli_csv_files(tmp_path):
    trace_csv, surface_csv = tmp_path / "t.csv", tmp_path / "s.csv"
    run_cli("simulate", "--case", "case2", "--table1", 4, "--trace", trace_csv,
            "--surface", surface_csv)
    result = deburr.simulate(deburr.table1()[3], case="case2", trace=True, surface=True)
    for arrays, path in ((result["trace"], trace_csv), (result["surface"], surface_csv)):
        header, columns = read_csv_columns(path)
        assert list(arrays) == header
        for name, column in zip(header, columns):
            values = arrays[name]
            assert values.dtype == np.float64 and values.shape == (len(column),)
            # The CLI writes 17 significant digits (%.17g): the same doubles.
            assert ["%.17g" % v for v in values] == list(column), name
    trace = result["trace"]
    assert len(trace["t"]) == result["count"]  # one row per control instant
    assert result["surface"]["x2"].shape == (510,)
    assert "trace" not in deburr.simulate(deburr.table1()[3], case="case2")


def test_table1_is_the_papers_table():
    path = source_path("tests", "data", "paper", "table1_initial_population.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    table1 = deburr.table1()
    assert table1.shape == (10, 34) and table1.dtype == np.float64
    for n in range(10):
        assert table1[n].tolist() == [float(row[f"c{n + 1}"]) for row in rows]
    tables = deburr.rule_tables()
    assert [t["name"] for t in tables] == ["M1", "M2", "B1", "B2", "K1", "K2", "X1d", "X2d"]
    assert sum(t["regions"] for t in tables) == deburr.GENE_COUNT == 34
    for t in tables:
        own = rows[t["first_gene"]:t["first_gene"] + t["regions"]]
        assert {row["table"] for row in own} == {t["name"]}
        assert {row["input"] for row in own} == {t["input"]}
        assert t["bounds"] == [float(row["upper"]) for row in own[:-1]]
    assert tables[0]["scale"] == 5e-4
    assert deburr.rule_tables(settings={"scale_M1": 1e-3})[0]["scale"] == 1e-3


def test_settings_and_gene_bounds_are_the_defaults():
    cli = {s["name"]: s["default"] for s in cli_json("settings", "--json")}
    ours = deburr.settings()
    assert list(ours) == list(cli)
    for name, value in ours.items():
        if name == "objective":
            assert value == "line"
        else:
            assert value == cli[name], name
    assert type(ours["max_count"]) is int and type(ours["kb"]) is float
    assert deburr.settings(settings={"objective": "paper"})["objective"] == "paper"
    lo, hi = deburr.gene_bounds()
    assert lo.shape == hi.shape == (34,)
    assert set(lo) == {ours["gene_min"]} and set(hi) == {ours["gene_max"]}
    lo, hi = deburr.gene_bounds(settings={"gene_min": -5, "gene_max": 7.5})
    assert set(lo) == {-5.0} and set(hi) == {7.5}


def test_settings_take_numbers_of_every_kind():
    genes = deburr.table1()[:3]
    expected = deburr.evaluate_batch(genes, settings={"kb": "2e-4", "max_count": "900"})
    for kb, count in ((2e-4, 900), (np.float64(2e-4), np.int64(900)), ("0.0002", 900.0)):
        scores = deburr.evaluate_batch(genes, settings={"kb": kb, "max_count": count})
        assert hex_floats(scores) == hex_floats(expected)
    assert not math.isclose(expected[0], deburr.evaluate_batch(genes)[0])


@pytest.mark.parametrize("name", deburr.CASES)
def test_every_builtin_case_runs(name):
    result = deburr.simulate(deburr.table1()[0], case=name)
    assert result["case"] == name and result["fail_reason"] == "none"
