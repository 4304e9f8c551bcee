"""deburr.open_results: the same runs, generations, individuals and bests as
the query commands' --json, read-only, also as pandas DataFrames."""
import hashlib
import sqlite3
import sys

import numpy as np
import pandas
import pytest

import deburr
from conftest import cli_json, run_cli


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_runs_equal_cli_runs(results_file):
    with deburr.open_results(results_file) as db:
        runs = db.runs()
    assert runs == cli_json("runs", "--db", results_file, "--json")
    assert [r["name"] for r in runs] == ["default", "pair"]
    assert [r["status"] for r in runs] == ["finished", "finished"]


def test_a_run_by_id_or_name(results_file):
    with deburr.open_results(str(results_file)) as db:
        cli = cli_json("show", "pair", "--db", results_file, "--json")
        assert db.run("pair") == db.run(2) == db.run(np.int64(2)) == db.run("2") == cli["run"]


@pytest.mark.parametrize("run", [1, "pair"])
def test_generations_equal_cli_show(results_file, run):
    with deburr.open_results(results_file) as db:
        generations = db.generations(run)
    cli = cli_json("show", run, "--db", results_file, "--json")
    assert generations == cli["generations"]
    assert [g["gen"] for g in generations] == [0, 1, 2]


@pytest.mark.parametrize("run", [1, "pair"])
def test_individuals_equal_cli_show_gen_and_export(results_file, run):
    with deburr.open_results(results_file) as db:
        for gen in (0, 2):
            cli = cli_json("show", run, "--gen", gen, "--db", results_file, "--json")
            assert db.individuals(run, gen) == cli["individuals"]
        cli = cli_json("export", run, "--db", results_file, "--json")
        assert db.individuals(run) == cli["individuals"]


@pytest.mark.parametrize("run", [1, "pair"])
def test_best_equals_cli_best(results_file, run):
    with deburr.open_results(results_file) as db:
        assert db.best(run) == cli_json("best", run, "--db", results_file, "--json")
        assert db.best(run, rules=True) == cli_json("best", run, "--rules", "--db",
                                                    results_file, "--json")


def test_stored_fitness_equals_a_batch_of_the_stored_genes(results_file):
    with deburr.open_results(results_file) as db:
        run = db.run("pair")
        individuals = db.individuals("pair")
    genes = np.array([ind["genes"] for ind in individuals])
    fitness = deburr.evaluate_batch(genes, cases=run["cases"], aggregation="min")
    assert [f.hex() for f in fitness] == [float(ind["fitness"]).hex() for ind in individuals]


def test_frames(results_file):
    with deburr.open_results(results_file) as db:
        runs = db.runs(frame=True)
        assert isinstance(runs, pandas.DataFrame)
        assert list(runs["id"]) == [1, 2] and list(runs.columns[:2]) == ["id", "name"]
        assert runs.to_dict("records")[1]["cases"] == ["case1", "case2"]

        generations = db.generations("pair", frame=True)
        assert generations.to_dict("records") == db.generations("pair")

        individuals = db.individuals("pair")
        rows = db.individuals("pair", frame=True)
        assert len(rows) == 2 * len(individuals)
        genes = [f"g{g}" for g in range(1, 35)]
        assert list(rows.columns[:3]) == ["gen", "idx", "fitness"]
        assert list(rows.columns[-34 - len(CONSTRAINT_COLUMNS):-len(CONSTRAINT_COLUMNS)]) == genes
        assert list(rows.columns[-len(CONSTRAINT_COLUMNS):]) == CONSTRAINT_COLUMNS
        assert rows[CONSTRAINT_COLUMNS].isna().all().all()  # a run without constraints
        assert list(rows["case"]) == ["case1", "case2"] * len(individuals)
        assert np.array_equal(rows[genes].to_numpy()[::2],
                              np.array([ind["genes"] for ind in individuals]))
        scores = [r["score"] for ind in individuals for r in ind["results"]]
        assert list(rows["score"]) == scores

        csv_header = run_cli("export", "pair", "--db", results_file, "--format", "csv")
        assert list(rows.columns) == csv_header.splitlines()[0].split(",")

        one = db.individuals(1, 1, frame=True)
        assert list(one["gen"].unique()) == [1] and list(one["case"].unique()) == ["case1"]


CONSTRAINT_COLUMNS = ["feasible", "violation", "burr_left_miss", "gouge_miss", "max_force_miss",
                      "removed_miss"]


def test_an_individuals_constraints_are_the_last_columns_of_its_rows(held_out_file):
    with deburr.open_results(held_out_file) as db:
        individuals = db.individuals(1)
        rows = db.individuals(1, frame=True)
    assert list(rows.columns[-len(CONSTRAINT_COLUMNS):]) == CONSTRAINT_COLUMNS
    assert rows[CONSTRAINT_COLUMNS].to_dict("records") == [
        {key: ind["constraints"][key] for key in CONSTRAINT_COLUMNS} for ind in individuals]
    csv = run_cli("export", 1, "--db", held_out_file, "--format", "csv").splitlines()
    assert list(rows.columns) == csv[0].split(",")
    first = dict(zip(csv[0].split(","), csv[1].split(",")))
    assert first["feasible"] == ("1" if individuals[0]["constraints"]["feasible"] else "0")
    assert float(first["violation"]) == individuals[0]["constraints"]["violation"]
    assert first["gouge_miss"] == ""  # no gouge bound


def test_held_out_equals_cli_best(held_out_file, results_file):
    with deburr.open_results(held_out_file) as db:
        held_out = db.held_out(1)
        workpieces = db.held_out_workpieces(1)
        frame = db.held_out_workpieces("held-out", frame=True)
    best = cli_json("best", 1, "--db", held_out_file, "--json")
    assert held_out == best["held_out"]
    assert list(held_out)[:5] == ["gen", "idx", "training", "validation", "test"]
    assert held_out["test"]["workpieces"] == 1 and held_out["gap"] is not None
    assert [(w["set"], w["case"]) for w in workpieces] == [("validation", "case2"),
                                                           ("test", "case3")]
    for row, cli in zip(workpieces, best["held_out"]["workpieces"]):
        assert row["score"] == cli["score"]
        assert {key: row[key] for key in CONSTRAINT_COLUMNS} == cli["constraints"]
    assert list(frame.columns[:2]) == ["set", "case"]
    assert list(frame.columns[-len(CONSTRAINT_COLUMNS):]) == CONSTRAINT_COLUMNS
    assert frame.to_dict("records") == workpieces
    with deburr.open_results(results_file) as db:
        assert db.held_out(1) is None
        assert db.held_out_workpieces(1) == []
        assert list(db.held_out_workpieces(1, frame=True).columns) == ["set", "case"]


def test_frames_without_pandas_say_so(results_file, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    with deburr.open_results(results_file) as db:
        with pytest.raises(ImportError, match="frame=True needs pandas"):
            db.runs(frame=True)
        assert len(db.runs()) == 2


def test_reading_never_writes(results_file):
    before = digest(results_file)
    with deburr.open_results(results_file) as db:
        db.runs()
        db.individuals("pair")
        db.best(1, rules=True)
    assert digest(results_file) == before


def test_close_and_context_manager(results_file):
    db = deburr.open_results(results_file)
    assert not db.closed and db.path == str(results_file)
    assert repr(db) == f"<deburr.Results '{results_file}'>"
    db.close()
    assert db.closed
    with pytest.raises(deburr.InputError, match="is closed"):
        db.runs()
    db.close()  # twice is harmless
    with deburr.open_results(results_file) as db:
        pass
    assert db.closed


def test_a_name_that_is_not_utf8_is_listed_as_the_cli_lists_it(results_file, tmp_path):
    damaged = tmp_path / "damaged.db"
    damaged.write_bytes(results_file.read_bytes())
    with sqlite3.connect(damaged) as connection:
        connection.execute("UPDATE runs SET name = CAST(x'61ff62' AS TEXT) WHERE id = 1")
    connection.close()
    with deburr.open_results(damaged) as db:
        runs = db.runs()
    assert runs[0]["name"] == "a\ufffdb"
    assert runs == cli_json("runs", "--db", damaged, "--json")
