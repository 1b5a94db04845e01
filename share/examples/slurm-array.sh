#!/bin/sh
# slurm-array.sh - fits every table of a folder as a Slurm job array, one
# table a task; every fit and diagnosis adds a row to one results table.
#
# Submit from the folder that holds tables/ (N tables):
#   sbatch --array=1-N share/examples/slurm-array.sh
# or with another folder and table:
#   TABLES=subjects RESULTS=study.tsv sbatch --array=1-N slurm-array.sh
# --results appends with O_APPEND under a lock, so the tasks can share
# the file on one file system.
#SBATCH --job-name=biodyn-fit
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=biodyn-%A_%a.log
# BIODYN names the program (default: the biodyn built beside this file,
# ../../biodyn, else biodyn on PATH: find-biodyn.sh).
set -eu
here=$(dirname "$0")
me=slurm-array.sh
# sbatch runs a copy of this script: the recipes are then those of the
# folder it was submitted from.
[ -f "$here/find-biodyn.sh" ] || here=share/examples
. "$here/find-biodyn.sh"
: "${TABLES:=tables}"
: "${RESULTS:=results.tsv}"
: "${SCRIPT:=share/examples/fit-subject.bd}"
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=1-N}"
# The task's table: the N-th in sorted order.
table=$(find "$TABLES" -maxdepth 1 -type f \( -name '*.txt' -o \
    -name '*.tsv' -o -name '*.csv' \) | sort | sed -n "${SLURM_ARRAY_TASK_ID}p")
[ -n "$table" ] || { echo "no table number $SLURM_ARRAY_TASK_ID in $TABLES" >&2; exit 1; }
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# The name quoted for biodyn: \ and " escaped.
q=$(printf '%s' "$table" | sed 's/[\\"]/\\&/g')
err=$(mktemp "${TMPDIR:-/tmp}/biodyn-task.XXXXXX")
trap 'rm -f "$err"' EXIT
rc=0
"$BIODYN" -q --keep-going --results "$RESULTS" \
    -e "load data \"$q\"" "$SCRIPT" 2> "$err" || rc=$?
cat "$err" >&2
# A row that could not be written (whole) fails the task, whatever
# biodyn's status: the study must not miss it.
if grep -q -e '--results .*no row written' -e '--results .*row is cut' \
    "$err"; then
	echo "slurm-array.sh: $table: a results row was lost" >&2
	[ "$rc" -ne 0 ] || rc=1
fi
exit "$rc"
