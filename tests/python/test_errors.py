"""Bad arguments raise exceptions with one-line messages: deburr.InputError
(a ValueError) with the very message the CLI prints after "deburr: error: "
where the CLI has the same mistake, deburr.StorageError (a RuntimeError) for
a results file that cannot be read; and no input crashes the module."""
import math

import numpy as np
import pytest

import deburr
from conftest import cli_error

GENES = deburr.table1()[0]


def input_error(call, *args, **kwargs):
    """The message of the deburr.InputError that call(*args, **kwargs) raises."""
    with pytest.raises(deburr.InputError) as raised:
        call(*args, **kwargs)
    message = str(raised.value)
    assert "\n" not in message
    return message


def test_the_exception_classes():
    assert issubclass(deburr.InputError, ValueError)
    assert issubclass(deburr.InputError, deburr.Error)
    assert issubclass(deburr.StorageError, RuntimeError)
    assert issubclass(deburr.StorageError, deburr.Error)
    assert not issubclass(deburr.StorageError, ValueError)


@pytest.mark.parametrize("genes, message", [
    (GENES[:33], "genes has 33 values; a chromosome has 34"),
    (list(GENES) + [1.0], "genes has 35 values; a chromosome has 34"),
    ([], "genes has 0 values; a chromosome has 34"),
    (deburr.table1()[:2], "genes has shape (2, 34): a chromosome is one row of 34 values"),
    (5.0, "genes has shape (): a chromosome is one row of 34 values"),
    (np.where(np.arange(34) == 4, np.nan, GENES), "genes[4] is nan, not a finite number"),
    (np.where(np.arange(34) == 33, -np.inf, GENES), "genes[33] is -inf, not a finite number"),
    (["x"] * 34, "genes must be 34 numbers, a sequence or an array"),
    ([[1, 2], [3]], "genes must be 34 numbers, a sequence or an array"),
])
def test_bad_chromosomes(genes, message):
    assert input_error(deburr.simulate, genes) == message


@pytest.mark.parametrize("genes, message", [
    (GENES, "genes_2d has shape (34,): give one chromosome per row, shape (n, 34)"),
    (deburr.table1()[:, :33], "genes_2d has 33 values per row; a chromosome has 34"),
    (np.zeros((2, 3, 34)),
     "genes_2d has shape (2, 3, 34): give one chromosome per row, shape (n, 34)"),
    (np.where(np.arange(34) == 5, np.inf, deburr.table1())[[0, 1]],
     "genes_2d[0, 5] is inf, not a finite number"),
    ([list(GENES), list(GENES[:30])],
     "genes_2d must be an (n, 34) array of numbers, or n sequences of 34"),
])
def test_bad_batches(genes, message):
    assert input_error(deburr.evaluate_batch, genes) == message


def test_a_genes_file_says_the_same_of_the_same_mistakes(tmp_path):
    short = tmp_path / "short.txt"
    short.write_text(" ".join(["1"] * 33))
    assert cli_error("simulate", "--genes", short) == f"{short}: expected 34 numbers, found 33"
    nan = tmp_path / "nan.txt"
    nan.write_text(" ".join(["1"] * 4 + ["nan"] + ["1"] * 29))
    assert cli_error("simulate", "--genes", nan) == f"{nan}: gene 5 'nan' is not a finite number"


@pytest.mark.parametrize("name, value, cli_value", [
    ("nope", 1, "1"),
    ("kb", -1, "-1"),
    ("kb", "fast", "fast"),
    ("kb", math.nan, "nan"),
    ("kb", math.inf, "inf"),
    ("objective", "best", "best"),
    ("max_count", 1.5, "1.5"),
    ("max_count", 10**30, "1000000000000000000000000000000"),
])
def test_bad_settings_say_what_set_says(name, value, cli_value):
    expected = cli_error("simulate", "--set", f"{name}={cli_value}")
    assert input_error(deburr.simulate, GENES, settings={name: value}) == expected
    assert input_error(deburr.evaluate_batch, [GENES], settings={name: value}) == expected
    assert input_error(deburr.gene_bounds, settings={name: value}) == expected


@pytest.mark.parametrize("settings, assignments", [
    ({"gene_min": 5, "gene_max": 1}, ["gene_min=5", "gene_max=1"]),
    ({"M_min": 2}, ["M_min=2"]),
    ({"dt": 0.02}, ["dt=0.02"]),
])
def test_contradicting_settings_say_what_the_cli_says(settings, assignments):
    args = [arg for a in assignments for arg in ("--set", a)]
    expected = cli_error("simulate", *args)
    assert input_error(deburr.simulate, GENES, settings=settings) == expected
    assert input_error(deburr.evaluate_batch, [GENES], settings=settings) == expected
    assert input_error(deburr.settings, settings=settings) == expected


def test_settings_of_other_types():
    assert input_error(deburr.simulate, GENES, settings={"kb": None}) == (
        "setting kb = None: give a number, or a name such as 'paper'")
    assert input_error(deburr.simulate, GENES, settings={"kb": True}) == (
        "setting kb = True: give a number, or a name such as 'paper'")
    assert input_error(deburr.simulate, GENES, settings={3: 1}) == (
        "settings: 3 is not a setting's name (a str, as 'deburr settings' lists them)")


def test_unknown_cases_say_what_the_cli_says(tmp_path):
    assert input_error(deburr.simulate, GENES, case="case9") == cli_error(
        "simulate", "--case", "case9")
    assert input_error(deburr.evaluate_batch, [GENES], cases=["case1", "nope.csv"]) == cli_error(
        "evaluate", "--table1", 1, "--cases", "case1,nope.csv")
    missing = tmp_path / "missing.csv"
    assert input_error(deburr.simulate, GENES, profile=missing) == cli_error(
        "simulate", "--profile", missing)
    bad = tmp_path / "bad.csv"
    bad.write_text("x2,h\n0,0.001\n0.01,-0.001\n")
    assert input_error(deburr.simulate, GENES, profile=bad) == cli_error(
        "simulate", "--profile", bad)
    assert input_error(deburr.evaluate_batch, [GENES], cases=[bad]) == cli_error(
        "evaluate", "--table1", 1, "--cases", bad)


def test_other_bad_arguments():
    assert input_error(deburr.evaluate_batch, [GENES], cases=[]) == (
        "cases needs at least one case, e.g. ['case1', 'case2']")
    assert input_error(deburr.evaluate_batch, [GENES], cases=3) == (
        "cases must be a list of case names or profile CSV paths, e.g. ['case1']")
    assert input_error(deburr.evaluate_batch, [GENES], cases=[None]) == (
        "cases: None is not a path (a str or an os.PathLike)")
    assert input_error(deburr.evaluate_batch, [GENES], aggregation="max") == (
        'aggregation must be "mean", "min" or "cvar", not "max"')
    for alpha in (0, -1, 1.5, math.nan, math.inf):
        assert input_error(deburr.evaluate_batch, [GENES], aggregation="cvar",
                           cvar_alpha=alpha) == (
            f"cvar_alpha = {alpha:g} is out of range: it must be in (0, 1]")
    assert input_error(deburr.evaluate_batch, [GENES], threads=-1) == (
        "threads = -1 is out of range: use 0 to 1024")
    assert input_error(deburr.evaluate_batch, [GENES], threads=2000) == (
        "threads = 2000 is out of range: use 0 to 1024")
    assert input_error(deburr.simulate, GENES, case="case2", profile="p.csv") == (
        "simulate takes a case or a profile, not both")
    assert input_error(deburr.simulate, GENES, case=2) == (
        "case must be the name of a built-in case: case1, case2 or case3")
    with pytest.raises(TypeError):
        deburr.evaluate_batch([GENES], threads="2")


def test_an_empty_path_is_refused_as_the_cli_refuses_it():
    """profile="" simulated the built-in case1, as --profile '' did."""
    assert input_error(deburr.simulate, GENES, profile="") == (
        "profile: the path is empty: name a file")
    assert input_error(deburr.evaluate_batch, [GENES], cases=[""]) == (
        "cases: the path is empty: name a file")
    assert input_error(deburr.open_results, "") == "path: the path is empty: name a file"


def test_unknown_runs_and_generations_say_what_the_cli_says(results_file):
    with deburr.open_results(results_file) as db:
        for run in (99, "nobody"):
            assert input_error(db.run, run) == cli_error("show", run, "--db", results_file)
            assert input_error(db.best, run) == cli_error("best", run, "--db", results_file)
        assert input_error(db.individuals, 1, 99) == cli_error(
            "show", 1, "--gen", 99, "--db", results_file)
        assert input_error(db.generations, 1.5) == (
            "run must be a run's id (an int) or name (a str), not 1.5")


def test_unreadable_results_files(tmp_path):
    missing = tmp_path / "missing.db"
    with pytest.raises(deburr.StorageError) as raised:
        deburr.open_results(missing)
    assert str(raised.value) == cli_error("runs", "--db", missing)
    assert not missing.exists()
    text = tmp_path / "notes.db"
    text.write_text("not a database\n" * 100)
    with pytest.raises(deburr.StorageError) as raised:
        deburr.open_results(text)
    assert str(raised.value) == cli_error("runs", "--db", text)
    with pytest.raises(deburr.StorageError):
        deburr.open_results(tmp_path)


ODD_VALUES = [None, "", "case1", 0, -1, 2**70, math.nan, [], [[]], {}, object(), b"x",
              np.zeros(0), np.zeros((0, 34)), np.zeros((3, 0)), np.full(34, 1e308),
              np.array(["a"] * 34), [None] * 34, np.arange(34, dtype=np.int8)]


@pytest.mark.parametrize("value", ODD_VALUES, ids=range(len(ODD_VALUES)))
def test_no_input_crashes(value):
    """Whatever an argument is, the call returns or raises a Python exception."""
    calls = [
        lambda: deburr.simulate(value),
        lambda: deburr.simulate(GENES, case=value),
        lambda: deburr.simulate(GENES, profile=value),
        lambda: deburr.simulate(GENES, settings={"kb": value}),
        lambda: deburr.evaluate_batch(value),
        lambda: deburr.evaluate_batch([GENES], cases=value),
        lambda: deburr.evaluate_batch([GENES], threads=value),
        lambda: deburr.evaluate_batch([GENES], aggregation=value),
        lambda: deburr.evaluate_batch([GENES], aggregation="cvar", cvar_alpha=value),
        lambda: deburr.gene_bounds(settings=value),
        lambda: deburr.open_results(value),
    ]
    for call in calls:
        try:
            call()
        except (ValueError, TypeError, RuntimeError):
            pass
