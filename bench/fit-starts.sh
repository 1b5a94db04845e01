#!/bin/sh
# fit-starts.sh - the parallel starts and the anytime fit on Table 1.
# usage: fit-starts.sh BIODYN TABLE1; prints `name value unit` lines:
#   fit_starts_per_s_1thread, fit_starts_per_s_2threads (8 starts of
#   `fit seed=1`, wall time), their ratio, and fit_budget_J_10s,
#   fit_budget_J_20s, fit_budget_J_30s: J1+J2+J3 that `fit seed=1
#   budget=S` reaches (the default bounds), with the starts it ran;
#   fit_starts_J_N and fit_starts_wall_N for N = 8, 16, 32, 64, 128:
#   J1+J2+J3 that `fit seed=1 starts=N` reaches and its wall seconds
#   (the evidence behind the default of 32 starts).
set -eu
b=$1
t=$2
now() { date +%s.%N; }
for th in 1 2; do
	t0=$(now)
	printf 'load data %s\nfit seed=1 starts=8 threads=%s\n' "$t" "$th" |
	    "$b" -q > /dev/null
	t1=$(now)
	r=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", 8 / (b - a) }')
	[ "$th" = 1 ] && r1=$r || r2=$r
	s=threads; [ "$th" = 1 ] && s=thread
	echo "fit_starts_per_s_${th}$s $r starts/s"
done
awk -v a="$r1" -v b="$r2" 'BEGIN { printf "fit_starts_speedup_2threads %.2f ratio\n", b / a }'
for s in 10 20 30; do
	printf 'load data %s\nfit seed=1 budget=%s\n' "$t" "$s" | "$b" -q |
	    awk -v s="$s" '/^starts:/ { n = $2 } /^J total/ { j = $3 }
	        END { printf "fit_budget_J_%ss %s J (%s starts)\n", s, j, n }'
done
for n in 8 16 32 64 128; do
	t0=$(now)
	printf 'load data %s\nfit seed=1 starts=%s\n' "$t" "$n" | "$b" -q 2> /dev/null |
	    awk -v n="$n" '/^J total/ { printf "fit_starts_J_%s %s J\n", n, $3 }'
	t1=$(now)
	awk -v n="$n" -v a="$t0" -v b="$t1" \
	    'BEGIN { printf "fit_starts_wall_%s %.1f s\n", n, b - a }'
done
