# find-biodyn.sh - sourced by population.sh and slurm-array.sh, with
# $here their folder and $me their name: sets BIODYN to the program to
# run, or says on stderr that there is none and exits 2.  BIODYN if set,
# else the biodyn built beside the recipes (../../biodyn from the source
# folder), else biodyn on PATH.
[ -n "${BIODYN:-}" ] || { [ -f "$here/../../biodyn" ] &&
    [ -x "$here/../../biodyn" ] && BIODYN=$here/../../biodyn; } ||
    BIODYN=$(command -v biodyn) || BIODYN=
case $BIODYN in
*/*)	[ -f "$BIODYN" ] && [ -x "$BIODYN" ] ;;
*)	command -v "$BIODYN" > /dev/null 2>&1 ;;
esac || {
	echo "$me: biodyn not found (BIODYN=${BIODYN:-unset}; none built at" \
	    "$here/../../biodyn, none on PATH): set BIODYN=/path/to/biodyn" >&2
	exit 2
}
export BIODYN
