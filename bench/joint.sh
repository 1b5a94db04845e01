#!/bin/sh
# bench/joint.sh [BIODYN [GEN_CASES]]: what a joint fit of 5 six-channel data sets
# on the diagonal base (off-diagonal entries 0 and frozen, K1[z,z] per
# set) costs against one set, from the same start and with the same
# objective (noise: the tables have sd columns).  The tables are
# tests/gen_cases' seeds 1-5.  Prints `name value unit` lines:
#   joint_refine_iter_ratio  the time of a refine iteration, 5 sets over 1
#   joint_ga_ratio           ga gens=150, 5 sets over 1 (5 times the
#                            evaluations, so about 5 by construction)
#   joint_fit_ratio          ga gens=40 then refine max_iter=500, 5 over 1
# The issue's bound is 5 for each.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$top/biodyn}
gen=${2:-$top/tests/gen_cases}
d=$(mktemp -d "${TMPDIR:-/tmp}/biodyn-bench.XXXXXX")
trap 'rm -rf "$d"' EXIT
for i in 1 2 3 4 5; do
	mkdir "$d/s$i"
	"$gen" make "$d/s$i" none "$i" > /dev/null
done
base='threads 1
set offdiag 0
freeze offdiag'
one() {	# COMMAND: on set 1 alone
	printf 'load data s1=%s\n%s\n%s\n' "$d/s1/data.txt" "$base" "$1" |
	    "$bin" -q 2>&1
}
five() {	# COMMAND: on the five sets, jointly
	{
		for i in 1 2 3 4 5; do
			echo "load data s$i=$d/s$i/data.txt"
		done
		printf '%s\nper K1[z,z]\n%s sets=all\n' "$base" "$1"
	} | "$bin" -q 2>&1
}
# the iterations of refine's line "after N iterations" and of the joint
# line "N generations, M iterations"
iters() { sed -n 's/.* after \([0-9]*\) iterations.*/\1/p
	s/.* [0-9]* generations, \([0-9]*\) iterations.*/\1/p'; }
now() { date +%s.%N; }
# wall seconds of FUNCTION COMMAND, its output in $d/out
timed() { t0=$(now); "$1" "$2" > "$d/out"; t1=$(now)
	awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'; }

r1=$(timed one 'refine max_iter=300'); n1=$(iters < "$d/out")
r5=$(timed five 'refine max_iter=300'); n5=$(iters < "$d/out")
g1=$(timed one 'ga gens=150')
g5=$(timed five 'ga gens=150')
f1=$(timed one 'ga gens=40
refine max_iter=500')
f5=$(timed five 'fit gens=40 max_iter=500 starts=1')
awk -v r1="$r1" -v n1="$n1" -v r5="$r5" -v n5="$n5" -v g1="$g1" \
    -v g5="$g5" -v f1="$f1" -v f5="$f5" 'BEGIN {
	printf "joint_refine_iter_ratio %.2f x\n", (r5 / n5) / (r1 / n1)
	printf "joint_ga_ratio %.2f x\n", g5 / g1
	printf "joint_fit_ratio %.2f x\n", f5 / f1 }'
