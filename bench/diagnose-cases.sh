#!/bin/sh
# diagnose-cases.sh - the user's diagnosis on tables whose truths biodyn
# never saw: a confusion matrix, the rate of right verdicts and the time
# per case.
#
# usage: diagnose-cases.sh BIODYN GEN_CASES [CASES] [DIAGNOSE_OPTIONS]
#   CASES: space-separated KIND:SEED words (default: the 46 cases below,
#   three on the full-matrix base and 43 under other conditions);
#   KIND:SEED:full fits the base with every K and C entry free (no `set
#   offdiag 0`, `freeze offdiag`), where a verdict must be right or none,
#   never a wrong cause; KIND:SEED@COND draws the table under gen_cases's
#   condition COND (grid=, noise=, corr=, ch=, comma-separated: another
#   grid, noise level, noise correlated along frequency, some channels
#   only; see tests/gen_cases.c);
#   DIAGNOSE_OPTIONS: words added to the diagnose command (e.g. budget=40).
# Each case is made by gen_cases (a drawn passive diagonal truth, one
# hidden effect proven detectable under the case's condition, by default
# 3 % independent noise at 40 frequencies) and diagnosed with the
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
# Prints one line a case, then the confusion matrix of the cases on the
# diagonal base, the same matrix for each condition (std: the default
# one), and `name value unit` lines; with KEEP_DIR=DIR keeps every
# case's files there.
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
	# Other conditions, one changed at a time: the grid, the noise,
	# its correlation, the channels.
	for cond in grid=fine grid=third grid=sixth grid=log grid=wide \
	    grid=band25 noise=1.5 noise=5 corr=0.7; do
		cases="$cases none:1@$cond segment:1@$cond mass:1@$cond sensor:1@$cond"
	done
	cases="$cases none:1@ch=stht segment:1@ch=stht sensor:1@ch=stht"
	cases="$cases none:1@ch=z segment:1@ch=z mass:1@ch=z sensor:1@ch=z"
fi
top=${KEEP_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/biodyn-cases.XXXXXX")}
[ -n "${KEEP_DIR:-}" ] || trap 'rm -rf "$top"' EXIT
mkdir -p "$top"
results=$top/results.txt
: > "$results"
for c in $cases; do
	word=${c%%@*}
	cond=std
	case $c in *@*) cond=${c#*@} ;; esac
	kind=${word%%:*}
	seed=${word#*:}
	base=diag
	case $seed in *:full) seed=${seed%:full}; base=full ;; esac
	d=$top/$kind-$seed-$base
	[ "$cond" = std ] || d=$d-$(echo "$cond" | tr ',=' '-_')
	mkdir -p "$d"
	# a case the generator cannot draw (no detectable effect in 50
	# draws, or a mass case without APMS) is said and skipped
	if ! "$gen" make "$d" "$kind" "$seed" ${cond#std} > "$d/gen.txt" \
	    2> "$d/gen-err.txt"; then
		echo "case $c skipped: $(cat "$d/gen-err.txt")"
		continue
	fi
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
	    -v chi2="$chi2" -v cond="$cond" '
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
		printf "%s %s %s %d %.1f %.1f %s %s %d %s %s %s\n", kind, seed, named, ok,
		    t1 - t0, dt, chi2, truth["chi2_base_truth"], fitok, base, cond, key
	}' "$d/case.txt" "$d/out.txt" >> "$results"
	tail -n 1 "$results" | awk '{ printf "case %s:%s%s%s named %s right %d wall %.1f s diagnose %s s fit_chi2 %s truth_chi2 %s %s %s %s %s %s\n", $1, $2, $10 == "full" ? ":full" : "", $11 == "std" ? "" : "@" $11, $3, $4, $5, $6, $7, $8, $12, $13, $14, $15, $16 }'
done
}
awk '
# the confusion matrix of the cases of condition c ("" for all)
function matrix(c,    i, k, j) {
	printf "%-11s", "true\\named"
	for (j = 1; j <= nn; j++) printf " %18s", order[j]
	printf "\n"
	for (i = 1; i <= nkind; i++) {
		k = korder[i]
		if (c != "" && !nk[c "|" k]) continue
		printf "%-11s", k
		for (j = 1; j <= nn; j++) printf " %18d", conf[c "|" k "|" order[j]]
		printf "\n"
	}
}
$10 == "full" { nfull++; fright += $4; fwrong += $3 != "none" && !$4; next }
{ if (!($1 in kinds)) korder[++nkind] = $1
  if (!($11 in conds)) corder[++ncond_] = $11
  n[$1]++; names[$3] = 1; kinds[$1] = 1
  for (i = 0; i < 2; i++) { c = i ? $11 : ""; conf[c "|" $1 "|" $3]++; nk[c "|" $1]++ }
  conds[$11] = 1; ncond[$11]++; rcond[$11] += $4
  if ($1 == "none") { ncn[$11]++; facond[$11] += $3 != "none" }
  right[$1] += $4; wall += $5; if ($5 > maxw) maxw = $5; cases++
  if ($1 == "none") { nnull++; fa += $3 != "none"; fitn += $9 } else { neff++; reff += $4 } }
END {
	split("none missing-segment mass-mismatch sensor-resonance hysteretic-damping axis-coupling seat-cushion", fixed, " ")
	for (j = 1; j in fixed; j++) if (fixed[j] in names) { order[++nn] = fixed[j]; delete names[fixed[j]] }
	for (m in names) order[++nn] = m
	printf "confusion matrix (rows: true cause, columns: named cause)\n"
	matrix("")
	if (ncond_ > 1)
		for (i = 1; i <= ncond_; i++) {
			c = corder[i]
			printf "condition %s: %d/%d right, false alarms %d of %d\n",
			    c, rcond[c], ncond[c], facond[c], ncn[c]
			matrix(c)
		}
	for (i = 1; i <= nkind; i++) printf "diagnose_right_%s %d/%d cases\n", korder[i], right[korder[i]], n[korder[i]]
	if (neff) printf "diagnose_effect_right_rate %.3f fraction (%d/%d)\n", reff / neff, reff, neff
	if (nnull) printf "diagnose_null_false_alarms %d cases (of %d)\n", fa, nnull
	if (nnull) printf "fit_null_within_10pct_rate %.3f fraction (%d/%d)\n", fitn / nnull, fitn, nnull
	if (nfull) printf "diagnose_full_base_right %d/%d cases, wrong causes %d\n", fright, nfull, fwrong
	printf "diagnose_case_wall_mean %.1f s\n", wall / cases
	printf "diagnose_case_wall_max %.1f s\n", maxw
	printf "diagnose_cases %d cases, total %.0f s\n", cases, wall
}' "$results"
