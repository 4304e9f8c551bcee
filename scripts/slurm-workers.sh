#!/usr/bin/env bash
# deburr batch workers as a Slurm job array: every array task is one worker
# on its allocated cores, taking jobs from one results file until the queue
# is empty (--once). SQLite's WAL mode needs every process of a results file
# on the host that holds it, so the array runs on one node: the one whose
# local disk holds the file (name it with --nodelist). docs/SERVICE.md.
#
#   deburr submit sweep.toml --db /local/$USER/runs.db
#   sbatch --array=0-7 --nodelist=node17 scripts/slurm-workers.sh /local/$USER/runs.db
#
# scancel sends SIGTERM first: each worker drains (stores the generation in
# flight and hands its job back), within Slurm's KillWait.
#SBATCH --job-name=deburr-worker
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --signal=B:TERM@60
set -euo pipefail

db=${1:?usage: sbatch --array=0-N scripts/slurm-workers.sh RESULTS.db}
deburr=${DEBURR:-deburr}
# exec: the signals Slurm sends reach the worker itself.
exec "$deburr" worker --db "$db" --once --threads "${SLURM_CPUS_PER_TASK:-0}"
