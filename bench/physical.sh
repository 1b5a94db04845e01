#!/bin/sh
# physical.sh - `fit seed=N` on the shipped Table 1 under the default
# (stable and resolved) against `constrain none` (the paper's free fit),
# each fit in a biodyn process of its own from the model file's start, so
# that no fit starts from the one before; the two of a seed run one after
# the other, so that their ratio compares runs made under the same load.
# usage: physical.sh BIODYN SHAREDIR [SEEDS]    (SEEDS default "1 2 3")
# FIT, when set, is added to both fit commands (say FIT=budget=1000, so
# that a loaded machine's 60 s budget cuts no start).
# Prints `name value unit` lines, for each seed N and each of default and
# free: fit_NAME_J_total_seedN, fit_NAME_stable_seedN (yes or no),
# fit_NAME_peaks_seedN (the peaks between measured frequencies the fit's
# warning counts, 0 without one), fit_NAME_starts_seedN (the starts that
# ran), fit_NAME_wall_s_seedN and fit_NAME_cpu_s_seedN (user and system
# time of the process, all its threads); then
# fit_default_wall_ratio_seedN and fit_default_cpu_ratio_seedN, the
# default's over the free fit's; at the end fit_NAME_J_total_median over
# the seeds and fit_default_wall_ratio and fit_default_cpu_ratio, the
# sums' ratios.
set -eu
d=$(mktemp -d "${TMPDIR:-/tmp}/biodyn-bench.XXXXXX")
trap 'rm -rf "$d"' EXIT
seeds=${3:-1 2 3}
now() { date +%s.%N; }
# seconds from the children's line of `times`: "0m1.5s 0m0.2s"
secs() { awk '{ s = 0; for (i = 1; i <= 2; i++) { split($i, a, "m");
	s += a[1] * 60 + a[2] } printf "%.2f", s }'; }
for seed in $seeds; do
	for name in free default; do
		{
			printf 'load data %s/data/mandapuram2012_table1.txt\n' "$2"
			printf 'load model %s/models/paper15.model\n' "$2"
			test $name = free && echo 'constrain none'
			printf 'fit seed=%s %s\n' "$seed" "${FIT:-}"
		} > "$d/run.bd"
		t0=$(now)
		( "$1" -q "$d/run.bd" > "$d/out" 2> "$d/err" || {
			cat "$d/err" >&2
			exit 1
		}
		# not in a pipeline: there times would run in a child of
		# its own, which has no children to count
		times > "$d/times" )
		t=$(echo "$(now) $t0" | awk '{ printf "%.2f", $1 - $2 }')
		cpu=$(sed -n 2p "$d/times" | secs)
		J=$(sed -n 's/^J total //p' "$d/out" | tail -1)
		stable=$(sed -n 's/^model: \([a-zA-Z]*\),.*/\1/p' "$d/out" | tail -1)
		case $stable in stable) stable=yes ;; *) stable=no ;; esac
		peaks=$(sed -n 's/.*; \([0-9]*\) such peaks* over the channels.*/\1/p' \
			"$d/err" | tail -1)
		if test -z "$peaks" && grep -q 'peak' "$d/err"; then peaks=1; fi
		starts=$(sed -n 's/^starts: \([0-9]*\) run.*/\1/p' "$d/out" | tail -1)
		echo "fit_${name}_J_total_seed$seed $J"
		echo "fit_${name}_stable_seed$seed $stable"
		echo "fit_${name}_peaks_seed$seed ${peaks:-0}"
		echo "fit_${name}_starts_seed$seed ${starts:-0}"
		echo "fit_${name}_wall_s_seed$seed $t s"
		echo "fit_${name}_cpu_s_seed$seed $cpu s"
		echo "$name $J $t $cpu" >> "$d/all"
		eval "${name}_t=\$t ${name}_c=\$cpu"
	done
	echo "$default_t $free_t $default_c $free_c" | awk -v s="$seed" '{
		printf "fit_default_wall_ratio_seed%s %.2f x\n", s, $1 / $2
		printf "fit_default_cpu_ratio_seed%s %.2f x\n", s, $3 / $4 }'
done
for name in free default; do
	awk -v n=$name '$1 == n { print $2 }' "$d/all" | sort -g | awk -v n=$name '
	    { v[NR] = $1 } END {
	    m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
	    printf "fit_%s_J_total_median %.4f\n", n, m }'
done
awk '{ t[$1] += $3; c[$1] += $4 } END {
	printf "fit_default_wall_ratio %.2f x\n", t["default"] / t["free"]
	printf "fit_default_cpu_ratio %.2f x\n", c["default"] / c["free"] }' \
	"$d/all"
