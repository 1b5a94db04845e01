#!/bin/sh
# cycles.sh - lists the dependency cycles between the source files of src/.
#
#   tests/cycles.sh OBJECT...
#
# A file depends on another when it calls a function or reads a variable
# that the other defines (nm: undefined in the first, defined in the
# second).  Each set of files that reach one another is printed as
# "cycle among a.c b.c:" with its arrows and the symbol behind each, and
# the exit status is 1.  With no cycle it prints nothing and exits 0.
# Automake's object names (src/libbiodyn_core_a-fit.o) are read as fit.c.
set -eu
[ $# -gt 0 ] || { echo "usage: cycles OBJECT..." >&2; exit 2; }
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
for o in "$@"; do
	f=$(basename "$o" .o)
	f=${f#*-}
	nm "$o" | awk -v f="$f" '
		$1 == "U" { print "U", f, $2; next }
		NF == 3 && $2 ~ /^[TDBRCVW]$/ { print "D", f, $3 }'
done | awk '
	$1 == "D" { def[$3] = $2; next }
	$1 == "U" { use[++n] = $2 " " $3 }
	END {
		for (i = 1; i <= n; i++) {
			split(use[i], u, " ")
			if (!(u[2] in def) || def[u[2]] == u[1]) continue
			e = u[1] " " def[u[2]]
			if (!(e in sym)) {
				sym[e] = u[2]
				out[u[1]] = out[u[1]] " " def[u[2]]
			}
			node[u[1]] = 1; node[def[u[2]]] = 1
		}
		for (v in node) if (!(v in idx)) scc(v)
	}
	# Tarjan: a strongly connected set of two or more files is a cycle.
	function scc(v,    k, w, nb, cnt, members, m) {
		idx[v] = low[v] = ++counter
		stack[++sp] = v; on[v] = 1
		cnt = split(out[v], nb, " ")
		for (k = 1; k <= cnt; k++) {
			w = nb[k]
			if (!(w in idx)) {
				scc(w)
				if (low[w] < low[v]) low[v] = low[w]
			} else if (on[w] && idx[w] < low[v])
				low[v] = idx[w]
		}
		if (low[v] == idx[v]) {
			members = ""; m = 0
			do {
				w = stack[sp--]; on[w] = 0
				members = members " " w; m++
			} while (w != v)
			if (m > 1) report(members)
		}
	}
	function report(members,    names, i, c, e, ab, set, line) {
		c = split(members, names, " ")
		line = ""
		for (i = 1; i <= c; i++) {
			set[names[i]] = 1
			line = line " " names[i] ".c"
		}
		print "cycle among" line ":"
		for (e in sym) {
			split(e, ab, " ")
			if ((ab[1] in set) && (ab[2] in set))
				print "  " ab[1] ".c -> " ab[2] ".c (" sym[e] ")"
		}
	}' > "$tmp"
[ -s "$tmp" ] || exit 0
cat "$tmp"
exit 1
