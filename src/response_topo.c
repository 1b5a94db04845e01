/* response_topo.c - the segment graph of a model, as the solvers read
 * it: connections merged into edges, whether the graph is a forest, an
 * elimination order with children before parents, and which segments
 * the outputs read.  Cached in the workspace and rebuilt only when the
 * model's connections or outputs change. */
#include <string.h>

/* a b + c may be one instruction (FMA): faster, and no less exact.  In
 * ISO C mode GCC keeps them apart unless told.  Above the includes
 * below, so that their inline functions are built the same way. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize ("fp-contract=fast")
#else
#pragma STDC FP_CONTRACT ON
#endif

#include "response_int.h"

/* Marks, on a forest, the segments whose whole H the outputs read: the
 * ends of the force connections and every segment between them and their
 * root, and the path from the head's parent to its root.  The head itself
 * needs only its diagonal unless it is marked on another account. */
static void
mark_needed(response_ws *ws, const model *m)
{
	int q, s, x;

	ws->head = m->head;
	ws->nforce = m->nforce;
	memset(ws->need, 0, m->nseg);
	memset(ws->nfc, 0, m->nconn * sizeof *ws->nfc);
	for (q = 0; q < m->nforce; q++) {
		int i = m->force[q];

		ws->force[q] = i;
		ws->nfc[i]++;
		for (s = 0; s < 2; s++) {
			x = s ? m->conn[i].to : m->conn[i].from;
			for (; x >= 0 && !ws->need[x]; x = ws->parent[x])
				ws->need[x] = 1;
		}
	}
	for (x = ws->parent[m->head]; x >= 0 && !ws->need[x];
	    x = ws->parent[x])
		ws->need[x] = 1;
}

/* Merges parallel connections into edges, then searches the segment graph
 * breadth first: a second way into a visited segment is a cycle.  The
 * reversed search order puts every child before its parent. */
static void
topo_build(response_ws *ws, const model *m)
{
	int i, e, s, head, tail;

	ws->nseg = m->nseg;
	ws->nconn = m->nconn;
	ws->nedge = 0;
	for (i = 0; i < m->nconn; i++) {
		int u = m->conn[i].from, v = m->conn[i].to;

		ws->from[i] = u;
		ws->to[i] = v;
		ws->conn_edge[i] = -1;
		if (u < 0)
			continue;
		if (u > v) {
			int t = u;
			u = v;
			v = t;
		}
		for (e = 0; e < ws->nedge; e++)
			if (ws->eu[e] == u && ws->ev[e] == v)
				break;
		if (e == ws->nedge) {
			ws->eu[e] = u;
			ws->ev[e] = v;
			ws->nedge++;
		}
		ws->conn_edge[i] = e;
	}
	ws->tree = 1;
	memset(ws->mark, 0, m->nseg);
	head = tail = 0;
	for (s = 0; s < m->nseg; s++) {
		if (ws->mark[s])
			continue;
		ws->mark[s] = 1;
		ws->parent[s] = ws->pedge[s] = -1;
		ws->order[tail++] = s;
		while (head < tail) {
			int x = ws->order[head++];

			for (e = 0; e < ws->nedge; e++) {
				int y;

				if (e == ws->pedge[x])
					continue;
				if (ws->eu[e] == x)
					y = ws->ev[e];
				else if (ws->ev[e] == x)
					y = ws->eu[e];
				else
					continue;
				if (ws->mark[y]) {
					ws->tree = 0;
					continue;
				}
				ws->mark[y] = 1;
				ws->parent[y] = x;
				ws->pedge[y] = e;
				ws->order[tail++] = y;
			}
		}
	}
	for (i = 0; i < tail / 2; i++) {
		int t = ws->order[i];
		ws->order[i] = ws->order[tail - 1 - i];
		ws->order[tail - 1 - i] = t;
	}
	mark_needed(ws, m);
	ws->topo_valid = 1;
}

/* Rebuilds the cached topology when m's connections differ from it. */
void
resp_topo_prepare(response_ws *ws, const model *m)
{
	int i, q;

	if (ws->topo_valid && ws->nseg == m->nseg && ws->nconn == m->nconn &&
	    ws->head == m->head && ws->nforce == m->nforce) {
		for (i = 0; i < m->nconn; i++)
			if (ws->from[i] != m->conn[i].from ||
			    ws->to[i] != m->conn[i].to)
				break;
		for (q = 0; i == m->nconn && q < m->nforce; q++)
			if (ws->force[q] != m->force[q])
				break;
		if (i == m->nconn && q == m->nforce)
			return;
	}
	topo_build(ws, m);
}
