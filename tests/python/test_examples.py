"""The examples run to the end on a small budget and report a best that is
what re-simulating its chromosome gives, and at least the best Table-1
chromosome they start from."""
import re
import subprocess
import sys

import numpy as np
import pytest

import deburr
from conftest import cli_json, source_path

REPORT = re.compile(r"best score (\S+), burr removed (\S+)%, max burr left (\S+) mm "
                    r"\((\d+) evaluations, \S+ s\)$")


def run_example(name, *args):
    done = subprocess.run([sys.executable, source_path("examples", name), *map(str, args)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) >= 2, done.stdout  # progress, then the report
    match = REPORT.match(lines[-1])
    assert match, lines[-1]
    score, removed, left, evaluations = match.groups()
    return float(score), float(removed), float(left), int(evaluations)


@pytest.mark.parametrize("example, args, evaluations", [
    ("optuna_cmaes.py", ["--trials", 38, "--popsize", 14, "--progress", 14], 38),
    ("deap_es.py", ["--mu", 10, "--lambda", 20, "--generations", 3, "--progress", 1], 70),
])
def test_example_reports_its_best(tmp_path, example, args, evaluations):
    genes_file = tmp_path / "best.txt"
    score, removed, left, spent = run_example(example, *args, "--seed", 1, "--case", "case2",
                                              "--threads", 2, "--genes-out", genes_file)
    assert spent == evaluations
    genes = [float(g) for g in genes_file.read_text().split()]
    result = deburr.simulate(genes, case="case2")
    assert f"{result['score']:.6f}" == f"{score:.6f}"
    assert f"{100 * result['removed_frac']:.1f}" == f"{removed:.1f}"
    assert f"{1e3 * result['max_burr_left']:.4f}" == f"{left:.4f}"
    table1_best = deburr.evaluate_batch(deburr.table1(), cases=["case2"]).max()
    assert result["score"] >= table1_best > 0
    lo, hi = deburr.gene_bounds()
    assert np.all((lo <= genes) & (genes <= hi))
    cli = cli_json("simulate", "--case", "case2", "--genes", genes_file, "--json")
    assert cli["score"] == result["score"]


def test_examples_repeat_with_a_seed():
    args = ["--mu", 5, "--lambda", 10, "--generations", 2, "--seed", 7]
    assert run_example("deap_es.py", *args) == run_example("deap_es.py", *args)
    args = ["--trials", 24, "--popsize", 7, "--seed", 7]
    assert run_example("optuna_cmaes.py", *args) == run_example("optuna_cmaes.py", *args)


@pytest.mark.parametrize("example, args", [
    ("optuna_cmaes.py", ["--trials", 14]),
    ("deap_es.py", ["--mu", 5, "--lambda", 10, "--generations", 1]),
])
def test_examples_search_a_measured_profile(tmp_path, example, args):
    profile = source_path("profiles", "step.csv")
    genes_file = tmp_path / "best.txt"
    score, _, _, _ = run_example(example, *args, "--case", profile, "--genes-out", genes_file)
    genes = [float(g) for g in genes_file.read_text().split()]
    assert f"{deburr.simulate(genes, profile=profile)['score']:.6f}" == f"{score:.6f}"
