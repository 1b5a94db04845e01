#!/bin/sh
# docs/joint-subjects.sh [BIODYN [GEN_CASES [FIGURE]]]: the README's worked example
# of a joint fit.  Five subjects share one structure (the diagonal,
# passive truth tests/gen_cases draws for seed 11) and differ in their
# seat stiffness K1[z,z] alone (seeded factors 0.6 to 1.5); each table
# is the six channels at 40 frequencies with 3 % noise from a seeded
# awk.  One subject is fitted as usual, then all five jointly with
# K1[z,z] per subject, and differ says which entries differ.  Prints
# the truths beside what the fit found, and with FIGURE draws each
# subject's APMS z and its model from the joint fit there (a PNG).  Run
# from the build folder after `make tests/gen_cases`; it takes about
# 20 s of CPU.  The fits run 8 starts each, so that the 60 s budget
# does not cut them on a slow machine.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
bin=$(readlink -f "${1:-./biodyn}")
gen=$(readlink -f "${2:-./tests/gen_cases}")
fig=${3:+$(readlink -f "$(dirname "$3")")/$(basename "$3")}
d=$(mktemp -d "${TMPDIR:-/tmp}/biodyn-joint.XXXXXX")
trap 'rm -rf "$d"' EXIT
cd "$d"
"$gen" make . none 11 > /dev/null
awk 'BEGIN { srand(7); for (i = 1; i <= 5; i++)
	printf "%.4g\n", 0.6 + 0.9 * rand() }' > factors
k=$(awk '$1 == "K1[z,z]" { print $2 }' truth.model)
i=0
{
	echo "load model truth.model"
	while read -r f; do
		i=$((i + 1))
		awk -v k="$k" -v f="$f" -v i=$i \
		    'BEGIN { printf "set K1[z,z] %.6g\n", k * f }'
		echo "export model s$i.tsv grid=40"
	done < factors
} > truth.bd
"$bin" -q truth.bd
for i in 1 2 3 4 5; do
	awk -v seed=$((100 + i)) 'function g(u) {
		u = sqrt(-2 * log(1 - rand()))
		return u * cos(6.283185307 * rand()) }
	BEGIN { srand(seed) }
	NR == 1 { print; next }
	{ printf "%s", $1
	  for (c = 2; c <= NF; c++) printf "\t%.7g", $c * (1 + 0.03 * g())
	  printf "\n" }' s$i.tsv > s$i.txt
done
echo "truth: K1[z,z] of s1..s5:" $(awk -v k="$k" '{ printf " %.0f", k * $1 }' factors)
echo "truth:" $(grep -E '^(C1|K2|K3|C2)\[z,z\]' truth.model | awk '{ printf " %s %.0f", $1, $2 }')
cat > joint.bd <<'EOF2'
load data s1=s1.txt
load data s2=s2.txt
load data s3=s3.txt
load data s4=s4.txt
load data s5=s5.txt
set offdiag 0
freeze offdiag
use data s1
fit seed=1 starts=8
per K1[z,z]
fit sets=all seed=1 starts=8
save session joint-session.bd
differ K1[z,z] C1[z,z] K2[z,z] K3[z,z] C2[z,z]
EOF2
"$bin" -q joint.bd > joint.out 2>&1
grep -E '^(joint|value|chi2|all shared|  K1\[z,z\]@|  C1\[z,z\]|  K2\[z,z\]|.* differ)' joint.out
[ -n "$fig" ] || exit 0
# Each subject's model: the joint fit's shared values with its own
# K1[z,z], as a model named after its set, so that the overlay draws it.
{
	echo "source joint-session.bd"
	echo "unper K1[z,z]"
	awk '/^  K1\[z,z\]@s[0-9]/ { split($1, w, "@")
		printf "use paper15\nclone %s\nset K1[z,z] %s\n", w[2], $2 }' joint.out
	echo "plot apms z sets=all to \"$fig\""
} > fig.bd
"$bin" -q fig.bd 2>&1 | grep '^plot:'

