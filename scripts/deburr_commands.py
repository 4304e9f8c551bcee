"""Running build/cli/deburr from the scripts that write docs/results/.

Each script keeps the commands behind its tables and figures in the order they
ran, as a reader would type them from the top of the repository, and ends in
one line naming the command when one fails.
"""
import json
import os
import shlex
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEBURR = os.path.join(ROOT, "build", "cli", "deburr")


def shown(args):
    """A command as text, its paths relative to the top of the repository."""
    return " ".join(shlex.quote(a) for a in args).replace(ROOT + "/", "")


def job_file(folder, name, text):
    """Writes a job file FOLDER/NAME.toml; returns its path."""
    path = os.path.join(folder, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


class Deburr:
    """build/cli/deburr as one script runs it: `commands` holds (what, command)
    for each command given a `what`, in the order they were recorded."""

    def __init__(self, script):
        self.script = script  # the name a failure is reported under
        self.commands = []

    def record(self, what, full):
        """Keeps a command (its whole argument list) for the doc."""
        self.commands.append((what, shown(full)))

    def record_deburr(self, what, args):
        self.record(what, ["build/cli/deburr"] + args)

    def run(self, args, what=None):
        """Runs deburr with ARGS (recorded under WHAT if given); its stdout."""
        full = [DEBURR] + args
        if what:
            self.record_deburr(what, args)
        done = subprocess.run(full, capture_output=True, text=True, cwd=ROOT)
        if done.returncode != 0:
            sys.exit(f"{self.script}: '{shown(full)}' failed: {done.stderr.strip()}")
        return done.stdout

    def json(self, args, what=None):
        return json.loads(self.run(args, what))

    def train(self, db, name, extra, what=None):
        """Trains a run into DB; returns its id."""
        out = self.run(["train", "--db", db, "--name", name, "--quiet"] + extra, what)
        return int(out.split()[1])

    def best(self, db, run):
        """The selected rules of a run: fitness, genes, results, held_out."""
        return self.json(["best", str(run), "--db", db, "--json"])
