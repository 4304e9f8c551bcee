"""What the Python tests share: the deburr CLI the module is compared with,
and a small results file trained by it.

CTest (python/CMakeLists.txt) sets DEBURR_CLI to the built program,
DEBURR_SOURCE_DIR to the checkout and PYTHONPATH to the built module.
"""
import json
import os
import subprocess

import pytest

CLI = os.environ.get("DEBURR_CLI", "")
SOURCE_DIR = os.environ.get("DEBURR_SOURCE_DIR", "")
ERROR_PREFIX = "deburr: error: "


def run_cli(*args, cwd=None):
    """Runs the CLI; returns its standard output, failing on a non-zero exit."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 0, f"deburr {' '.join(map(str, args))}: {done.stderr}"
    return done.stdout


def cli_json(*args, cwd=None):
    """The JSON the CLI prints for `args`."""
    return json.loads(run_cli(*args, cwd=cwd))


def cli_error(*args, cwd=None):
    """The one-line message the CLI refuses `args` with (exit status 2)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 2, f"deburr {' '.join(map(str, args))} exited {done.returncode}"
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(ERROR_PREFIX), done.stderr
    return lines[0][len(ERROR_PREFIX):]


def source_path(*parts):
    return os.path.join(SOURCE_DIR, *parts)


@pytest.fixture(scope="session", autouse=True)
def check_environment():
    assert os.access(CLI, os.X_OK), "set DEBURR_CLI to the built deburr program"
    assert os.path.isdir(source_path("profiles")), "set DEBURR_SOURCE_DIR to the checkout"


@pytest.fixture(scope="session")
def results_file(tmp_path_factory):
    """A results file of two short runs: the paper's job (run 1, "default")
    and a CMA-ES run named "pair" on case1 and case2 with fitness min."""
    folder = tmp_path_factory.mktemp("results")
    db = folder / "runs.db"
    run_cli("train", "--db", db, "--generations", 2, "--population", 6, "--quiet")
    job = folder / "pair.toml"
    job.write_text('name = "pair"\noptimizer = "cmaes"\ncases = ["case1", "case2"]\n'
                   'fitness = "min"\n[cmaes]\npopulation = 6\n[stop]\nmax_generations = 2\n')
    run_cli("train", "--db", db, "--config", job, "--quiet")
    return db


@pytest.fixture(scope="session")
def held_out_file(tmp_path_factory):
    """A results file of one short run "held-out" on case1, validated on case2
    and tested on case3, under a burr and a force bound."""
    folder = tmp_path_factory.mktemp("held-out")
    db = folder / "runs.db"
    job = folder / "held-out.toml"
    job.write_text('name = "held-out"\ncases = ["case1"]\nvalidation = ["case2"]\n'
                   'test = ["case3"]\n[es]\npopulation = 4\n[stop]\nmax_generations = 1\n'
                   '[constraints]\nburr_left = 0.5\nmax_force = 30\n')
    run_cli("train", "--db", db, "--config", job, "--quiet")
    return db
