#!/bin/sh
# constrained.sh - J and time of `fit seed=N` on the shipped Table 1 under
# `constrain psd` and `constrain stable`, beside the unconstrained fit run
# the same way, so that the times can be read as ratios to it.
# usage: constrained.sh BIODYN SHAREDIR [SEEDS]
# Prints `name value unit` lines for seed 1 (the default SEEDS):
#   fit_free_J_total, fit_free_time_s,
#   fit_psd_J_total, fit_psd_time_s, fit_psd_time_ratio, fit_psd_zeta_min,
#   fit_stable_J_total, fit_stable_time_s, fit_stable_time_ratio,
#   fit_stable_zeta_min;
# with several seeds (SEEDS="1 2 3"), the same names with _seedN added.
# Times are wall seconds of the whole biodyn run (the fit is nearly all
# of it); zeta_min is the smallest damping ratio of any mode.
set -eu
d=$(mktemp -d "${TMPDIR:-/tmp}/biodyn-bench.XXXXXX")
trap 'rm -rf "$d"' EXIT
seeds=${3:-1}
now() { date +%s.%N; }
for seed in $seeds; do
	suffix=
	test "$seeds" = 1 || suffix=_seed$seed
	free_t=
	for c in none psd stable; do
		printf 'load data %s/data/mandapuram2012_table1.txt\nconstrain %s\nfit seed=%s\n' \
			"$2" "$c" "$seed" > "$d/run.bd"
		t0=$(now)
		"$1" -q "$d/run.bd" > "$d/out" 2> "$d/err" || {
			cat "$d/err" >&2
			exit 1
		}
		t=$(echo "$(now) $t0" | awk '{ printf "%.2f", $1 - $2 }')
		name=$c
		test "$c" = none && name=free
		J=$(sed -n 's/^J total //p' "$d/out")
		echo "fit_${name}_J_total$suffix $J"
		echo "fit_${name}_time_s$suffix $t s"
		if test "$c" = none; then
			free_t=$t
			continue
		fi
		echo "$t $free_t" | awk -v n="fit_${name}_time_ratio$suffix" \
			'{ printf "%s %.2f x\n", n, $1 / $2 }'
		sed -n "s/^class: .*smallest damping ratio \([^ ]*\) at.*/fit_${name}_zeta_min$suffix \1/p" \
			"$d/out"
	done
done
