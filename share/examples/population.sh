#!/bin/sh
# population.sh - fits every table of a folder with biodyn, two (or -j N)
# at a time, with GNU parallel (Debian package parallel); every fit and
# diagnosis adds a row to one results table.
#
# usage: share/examples/population.sh [-j N] TABLES_DIR [RESULTS.tsv]
#   e.g. share/examples/population.sh -j 4 tables results.tsv
# Tables are the folder's *.txt, *.tsv and *.csv files.  Each gets a log,
# RESULTS.logs/NAME.log, and a table whose run fails is named on the
# terminal.  BIODYN names the program (default: the biodyn built beside
# this file, ../../biodyn, else biodyn on PATH) and SCRIPT the script run
# on each table (default: fit-subject.bd beside this file).
set -eu
here=$(dirname "$0")
me=population.sh
. "$here/find-biodyn.sh"
: "${SCRIPT:=$here/fit-subject.bd}"
export BIODYN SCRIPT
if [ "${1:-}" = "--one" ]; then
	# One table (parallel runs this): quote its name for biodyn.
	table=$2
	results=$3
	name=$(basename "$table")
	q=$(printf '%s' "$table" | sed 's/[\\"]/\\&/g')
	log=$results.logs/${name%.*}.log
	rc=0
	"$BIODYN" -q --keep-going --results "$results" \
	    -e "load data \"$q\"" "$SCRIPT" > "$log" 2>&1 || rc=$?
	# A row that could not be written (whole) fails the table's run,
	# whatever biodyn's status: the study must not miss it.
	if grep -q -e '--results .*no row written' -e '--results .*row is cut' \
	    "$log"; then
		echo "population.sh: $table: a results row was lost (see $log)" >&2
		[ "$rc" -ne 0 ] || rc=1
	elif [ "$rc" -ne 0 ]; then
		echo "population.sh: $table: biodyn failed (status $rc):" \
		    "$(grep -m1 -i 'error' "$log" || tail -n1 "$log")" \
		    "(see $log)" >&2
	fi
	exit "$rc"
fi
jobs=2
if [ "${1:-}" = "-j" ]; then
	jobs=$2
	shift 2
fi
dir=${1:?usage: population.sh [-j N] TABLES_DIR [RESULTS.tsv]}
results=${2:-results.tsv}
command -v parallel > /dev/null 2>&1 || {
	echo "population.sh: GNU parallel is missing (apt-get install parallel)" >&2
	exit 2
}
mkdir -p "$results.logs"
# One biodyn a table; --results appends safely from every process.  The
# status is parallel's: the number of tables whose run failed.
find "$dir" -maxdepth 1 -type f \( -name '*.txt' -o -name '*.tsv' -o \
    -name '*.csv' \) | sort |
	parallel -j "$jobs" --halt never "$0" --one {} "$results"
