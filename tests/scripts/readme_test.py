"""The README's commands work in the order it shows them.

Runs every command of the README's sh blocks, in order, in a fresh folder
that holds the build and the profiles where the README expects them, after
the main job's training as scripts/run.sh runs it, and checks that each
succeeds: a name or a run id used before a command made it fails here. Left out, as other tests cover them or they do not end: the
install-and-build scripts, the reproduction, the cluster launchers, the
worker, the server, the plots and the Python examples.

Usage: readme_test.py BUILD_DIR SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

LEFT_OUT = ("scripts/", "mpirun ", "srun ", "PYTHONPATH=", "build/cli/deburr worker",
            "build/cli/deburr serve", "build/cli/deburr train --config jobs/robust.toml")

# A command that fails as the README says it may: resume continues a run
# only after an interruption, and the README shows none.
EXPECTED_FAILURES = {
    "build/cli/deburr resume 1 --db runs.db": "run 1 is finished",
}


def readme_commands(readme):
    """The README's shell commands, in order, without their comments."""
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", readme, re.S):
        for line in block.replace("\\\n", " ").splitlines():
            command = re.sub(r"\s+# .*$", "", line).strip()
            if command and not command.startswith(LEFT_OUT):
                commands.append(command)
    return commands


def main_job(source):
    """The training command scripts/run.sh ends with: the README's commands
    start from what it leaves."""
    with open(os.path.join(source, "scripts", "run.sh"), encoding="utf-8") as f:
        return [line for line in f.read().splitlines() if line.startswith("build/cli/deburr ")]


def main():
    build, source = sys.argv[1], sys.argv[2]
    with open(os.path.join(source, "README.md"), encoding="utf-8") as f:
        commands = main_job(source) + readme_commands(f.read())
    failures = []
    with tempfile.TemporaryDirectory() as work:
        os.symlink(build, os.path.join(work, "build"))
        os.symlink(os.path.join(source, "profiles"), os.path.join(work, "profiles"))
        for command in commands:
            done = subprocess.run(command, shell=True, cwd=work, capture_output=True, text=True,
                                  stdin=subprocess.DEVNULL, timeout=300)
            expected = EXPECTED_FAILURES.get(command)
            if expected is not None:
                ok = done.returncode == 2 and expected in done.stderr
            else:
                ok = done.returncode == 0
            if not ok:
                failures.append(f"{command}: exit {done.returncode}: {done.stderr.strip()}")
    for failure in failures:
        print(failure)
    print(f"README: {len(commands) - len(failures)} of {len(commands)} commands work in order")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
