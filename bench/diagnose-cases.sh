#!/bin/sh
# diagnose-cases.sh - the user's diagnosis on tables whose truths biodyn
# never saw: a confusion matrix, the rate of right verdicts and the time
# per case.
#
# usage: diagnose-cases.sh BIODYN GEN_CASES [CASES] [DIAGNOSE_OPTIONS]
#   CASES: space-separated KIND:SEED words (default: the 46 cases below
#   and three on the full-matrix base); KIND:SEED:full fits the base with
#   every K and C entry free (no `set offdiag 0`, `freeze offdiag`),
#   where a verdict must be right or none, never a wrong cause;
#   DIAGNOSE_OPTIONS: words added to the diagnose command (e.g. budget=40).
# Each case is made by gen_cases (a drawn passive diagonal truth, one
# hidden effect proven detectable, 3 % noise) and diagnosed with the
# script a researcher types:
#     load data data.txt
#     set offdiag 0
#     freeze offdiag
#     fit seed=1
#     diagnose
# (plus `save params`, to measure the fit against the truth's noise).
# A verdict is right when it names the effect and its key value: a
# segment's frequency within 15 % of one of its two resonances, a total
# mass within 10 %, a sensor's channel and its frequency within 10 %, a
# coupling's connection and axis pair, a rotation's segment and axis and
# its mode's frequency within 20 % (the tilt is shown, not required).
# Prints one line a case, then `name value unit` lines, and with
# KEEP_DIR=DIR keeps every case's files there.
set -eu
# --summary FILE: the tables of a results file of an earlier run (its
# results.txt), for example of a run cut short.
if [ "${1:-}" = --summary ]; then
	results=$2
	summary_only=1
else
	summary_only=0
fi
[ "$summary_only" = 1 ] || {
biodyn=$1
gen=$2
cases=${3:-}
dopts=${4:-}
if [ -z "$cases" ]; then
	for s in 1 2 3 4 5 6 7 8 9 10 11 12; do cases="$cases none:$s segment:$s"; done
	for s in 1 2 3 4 5 6; do cases="$cases mass:$s sensor:$s"; done
	# A cushion under the body is left out: the generator finds no
	# cushion case in 50 draws that a base found by a global search
	# does not absorb (see tests/gen_cases.c).
	for s in 1 2 3 4; do cases="$cases hysteretic:$s"; done
	for s in 1 2 3 4 5 6; do cases="$cases coupling:$s"; done
	for s in 1 2 3 4 5 6; do cases="$cases rotation:$s"; done
	cases="$cases none:1:full segment:2:full sensor:2:full"
fi
top=${KEEP_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/biodyn-cases.XXXXXX")}
[ -n "${KEEP_DIR:-}" ] || trap 'rm -rf "$top"' EXIT
mkdir -p "$top"
results=$top/results.txt
: > "$results"
for c in $cases; do
	kind=${c%%:*}
	seed=${c#*:}
	base=diag
	case $seed in *:full) seed=${seed%:full}; base=full ;; esac
	d=$top/$kind-$seed-$base
	mkdir -p "$d"
	"$gen" make "$d" "$kind" "$seed" > "$d/gen.txt"
	if [ "$base" = diag ]; then
		diagonal='set offdiag 0
freeze offdiag'
	else
		diagonal='# every K and C entry free'
	fi
	cat > "$d/run.bd" <<EOF
load data $d/data.txt
$diagonal
fit seed=1
save params $d/fit.params
diagnose $dopts
EOF
	t0=$(date +%s.%N)
	"$biodyn" -q "$d/run.bd" > "$d/out.txt" 2> "$d/err.txt" || true
	t1=$(date +%s.%N)
	chi2=$("$gen" chi2 "$d" "$d/fit.params" 2>/dev/null || echo nan)
	awk -v kind="$kind" -v seed="$seed" -v base="$base" -v t0="$t0" -v t1="$t1" \
	    -v chi2="$chi2" '
	function near(a, b, tol) {
		if (a == "" || b == "" || !(a > 0) || !(b > 0)) return 0
		return a / b - 1 < tol && b / a - 1 < tol
	}
	FNR == 1 { file++ }
	file == 1 { truth[$1] = $2; next }
	/^verdict: / { v = $2
		for (i = 3; i <= NF; i++) { split($i, kv, "="); got[kv[1]] = kv[2] } }
	/^diagnose took / { dt = $3 }
	END {
		named = v == "" ? "error" : v
		split("none none segment missing-segment mass mass-mismatch sensor sensor-resonance hysteretic hysteretic-damping cushion seat-cushion coupling axis-coupling rotation rotation", w, " ")
		for (i = 1; i < 16; i += 2) cause[w[i]] = w[i + 1]
		want = cause[kind]
		ok = named == want
		key = ""
		if (ok && kind == "segment") {
			ok = near(got["freq_hz"], truth["freq_z_hz"], 0.15) ||
			    near(got["freq_hz"], truth["freq_xy_hz"], 0.15)
			key = sprintf("f %s/%s|%s attach %s/%s", got["freq_hz"],
			    truth["freq_z_hz"], truth["freq_xy_hz"], got["attach"],
			    truth["attach"])
		}
		if (ok && kind == "mass") {
			ok = near(got["mass_kg"], truth["mass_kg"], 0.10)
			key = sprintf("mass %s/%s", got["mass_kg"], truth["mass_kg"])
		}
		if (ok && kind == "sensor") {
			ok = got["channel"] == truth["channel"] &&
			    near(got["freq_hz"], truth["freq_hz"], 0.10)
			key = sprintf("%s %s/%s %s", got["channel"], got["freq_hz"],
			    truth["freq_hz"], truth["channel"])
		}
		if (ok && kind == "coupling") {
			ok = got["conn"] == truth["conn"] && got["axes"] == truth["axes"]
			key = sprintf("conn %s/%s axes %s/%s", got["conn"],
			    truth["conn"], got["axes"], truth["axes"])
		}
		if (ok && kind == "rotation") {
			ok = got["segment"] == truth["segment"] &&
			    got["axis"] == truth["axis"] &&
			    near(got["freq_hz"], truth["freq_hz"], 0.20)
			key = sprintf("%s/%s:%s/%s f %s/%s tilt %s/%s",
			    got["segment"], truth["segment"], got["axis"],
			    truth["axis"], got["freq_hz"], truth["freq_hz"],
			    got["tilt"], truth["tilt"])
		}
		fitok = chi2 + 0 > 0 && chi2 <= 1.10 * truth["chi2_base_truth"]
		printf "%s %s %s %d %.1f %.1f %s %s %d %s %s\n", kind, seed, named, ok,
		    t1 - t0, dt, chi2, truth["chi2_base_truth"], fitok, base, key
	}' "$d/case.txt" "$d/out.txt" >> "$results"
	tail -n 1 "$results" | awk '{ printf "case %s:%s%s named %s right %d wall %.1f s diagnose %s s fit_chi2 %s truth_chi2 %s %s %s %s %s %s\n", $1, $2, $10 == "full" ? ":full" : "", $3, $4, $5, $6, $7, $8, $11, $12, $13, $14, $15 }'
done
}
awk '
$10 == "full" { nfull++; fright += $4; fwrong += $3 != "none" && !$4; next }
{ n[$1]++; conf[$1 "|" $3]++; names[$3] = 1; kinds[$1] = 1
  right[$1] += $4; wall += $5; if ($5 > maxw) maxw = $5; cases++
  if ($1 == "none") { nnull++; fa += $3 != "none"; fitn += $9 } else { neff++; reff += $4 } }
END {
	printf "confusion matrix (rows: true cause, columns: named cause)\n"
	printf "%-11s", "true\\named"
	for (m in names) printf " %18s", m
	printf "\n"
	for (k in kinds) {
		printf "%-11s", k
		for (m in names) printf " %18d", conf[k "|" m]
		printf "\n"
	}
	for (k in kinds) printf "diagnose_right_%s %d/%d cases\n", k, right[k], n[k]
	if (neff) printf "diagnose_effect_right_rate %.3f fraction (%d/%d)\n", reff / neff, reff, neff
	if (nnull) printf "diagnose_null_false_alarms %d cases (of %d)\n", fa, nnull
	if (nnull) printf "fit_null_within_10pct_rate %.3f fraction (%d/%d)\n", fitn / nnull, fitn, nnull
	if (nfull) printf "diagnose_full_base_right %d/%d cases, wrong causes %d\n", fright, nfull, fwrong
	printf "diagnose_case_wall_mean %.1f s\n", wall / cases
	printf "diagnose_case_wall_max %.1f s\n", maxw
	printf "diagnose_cases %d cases, total %.0f s\n", cases, wall
}' "$results"
