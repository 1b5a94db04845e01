#!/bin/sh
# diagnose.sh - wall time of diagnose on the full 15-DoF model (all
# 108 K and C entries free, masses frozen), six channels at 40
# frequencies, data with a hidden segment from tests/gen_diag.
# usage: diagnose.sh BIODYN GEN_DIAG; prints `name value unit`.
set -eu
d=$(mktemp -d "${TMPDIR:-/tmp}/biodyn-bench.XXXXXX")
trap 'rm -rf "$d"' EXIT
"$2" "$d" segment 1 full > /dev/null
printf 'load model %s/base.model\nload data %s/data.txt\nthaw all\nfreeze masses\ndiagnose\n' \
	"$d" "$d" > "$d/run.bd"
"$1" -q "$d/run.bd" | sed -n 's/^diagnose took \([0-9.]*\) s$/diagnose_full15 \1 s/p'
