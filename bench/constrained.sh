#!/bin/sh
# constrained.sh - J and time of `fit seed=N` on the shipped Table 1 under
# `constrain psd`, `constrain stable`, `constrain none resolved` and
# `constrain psd resolved`, beside the unconstrained fit run the same way,
# so that the times can be read as ratios to it.
# usage: constrained.sh BIODYN SHAREDIR [SEEDS]
# Prints `name value unit` lines for seed 1 (the default SEEDS):
#   fit_free_J_total, fit_free_time_s,
#   fit_psd_J_total, fit_psd_time_s, fit_psd_time_ratio, fit_psd_zeta_min,
#   fit_stable_J_total, fit_stable_time_s, fit_stable_time_ratio,
#   fit_stable_zeta_min, the same for resolved (none resolved) and
#   psd_resolved, and fit_NAME_peaks for each: how many peaks between the
#   measured frequencies the fit's warning counts (0 without one);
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
	for c in none psd stable none:resolved psd:resolved; do
		printf 'load data %s/data/mandapuram2012_table1.txt\nconstrain %s\nfit seed=%s\n' \
			"$2" "$(echo "$c" | tr : ' ')" "$seed" > "$d/run.bd"
		t0=$(now)
		"$1" -q "$d/run.bd" > "$d/out" 2> "$d/err" || {
			cat "$d/err" >&2
			exit 1
		}
		t=$(echo "$(now) $t0" | awk '{ printf "%.2f", $1 - $2 }')
		name=$(echo "$c" | tr : _)
		test "$c" = none && name=free
		test "$c" = none:resolved && name=resolved
		J=$(sed -n 's/^J total //p' "$d/out")
		echo "fit_${name}_J_total$suffix $J"
		echo "fit_${name}_time_s$suffix $t s"
		peaks=$(sed -n 's/.*; \([0-9]*\) such peaks* over the channels.*/\1/p' \
			"$d/err")
		echo "fit_${name}_peaks$suffix ${peaks:-0}"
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
