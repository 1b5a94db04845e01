/* response.c - frequency responses and their derivatives (eqs. 4-15).
 *
 * At each frequency the segments obey A(s) P = B(s) P0 (eqs. 4-8).  A is
 * made of 3x3 complex blocks: D_j = m_j s^2 I + sum of Z_i over the
 * connections touching j on the diagonal, -Z_e between two segments joined
 * by e.  B's block j is the sum of Z_i over the base connections ending at
 * j.  The right-hand side is B itself (the three excitation axes at once),
 * so each segment's answer is a 3x3 block H_j whose column a is the motion
 * for P0 = e_a.
 *
 * When the segment graph is a forest (the paper's model is a tree) the
 * system is solved by block elimination from the leaves to the roots;
 * otherwise by a dense complex LU.  Parallel connections between the same
 * two segments are summed into one tree edge.  Derivatives use the adjoint
 * A^T lambda = c, solved with the same factorisation.
 *
 * Assembly and the tree elimination run on LANES frequencies at once;
 * the rest (outputs, adjoint, Jacobian rows, dense fallback) one frequency
 * at a time.  Complex arithmetic is written out on separate real and
 * imaginary parts in the block kernels: C99 complex multiplication calls
 * a library routine for its infinity rules, which is several times
 * slower. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "response.h"

/* The lane kernels are also built for AVX2, chosen at run time, where
 * the compiler and the loader support it: the default build stays
 * portable.  -DBIODYN_NO_CLONES builds the plain version alone. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__ELF__) && defined(__linux__) && !defined(BIODYN_NO_CLONES)
#define LANE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define LANE_CLONES
#endif
/* Lane kernels are inlined into their callers, so each clone gets its
 * own copy. */
#ifdef __GNUC__
#define LANE_INLINE static inline __attribute__((always_inline))
#else
#define LANE_INLINE static inline
#endif

#define CH_STHT_MASK (1u << CH_STHT_X | 1u << CH_STHT_Y | 1u << CH_STHT_Z)
#define CH_APMS_MASK (1u << CH_APMS_X | 1u << CH_APMS_Y | 1u << CH_APMS_Z)
#define CH_ALL_MASK (CH_STHT_MASK | CH_APMS_MASK)

/* A 3x3 complex block, row-major. */
typedef struct blk {
	double re[9], im[9];
} blk;

/* Real parts summed over connections: K, eta K and C. */
typedef struct rsum {
	double k[9], ke[9], c[9];
} rsum;

/* LANES frequencies of one block side by side: assembly and the tree
 * elimination run the same steps at every frequency, so the innermost
 * loops over lanes vectorise. */
#define LANES 4
typedef struct vblk {
	double re[9][LANES], im[9][LANES];
} vblk;

struct response_ws {
	int cap_seg, cap_conn;
	char *arena;		/* every array below lives in this block */

	/* topology, rebuilt when the model's connections change */
	int topo_valid;
	int nseg, nconn;
	int *from, *to;		/* copy of the connections it was built for */
	int nedge;
	int *eu, *ev;		/* segments of each edge */
	int *conn_edge;		/* edge of a connection, -1 from the base */
	int tree;		/* the segment graph is a forest */
	int *order;		/* elimination order, children first */
	int *parent, *pedge;	/* tree parent and the edge to it, or -1 */
	unsigned char *mark;
	int head, nforce;	/* outputs it was built for */
	int *force;
	unsigned char *need;	/* H_j is read by the outputs (tree only) */
	unsigned char *isforce;	/* connection i carries the measured force */

	/* per frequency */
	double *pv;		/* the model's own values when p is NULL */
	blk *z;			/* Z_i per connection */
	blk *ez;		/* summed Z per edge */
	blk *d, *dinv, *w;	/* diagonal blocks, inverses, D^-1 Z_e */
	blk *h;			/* right-hand side, then H_j */
	unsigned char *hnz;	/* h[j] is not known to be zero */
	blk *lam;		/* adjoint blocks, two per segment */
	vblk *vz, *vez, *vd, *vdinv, *vw, *vh;	/* the same, LANES at once */
	vblk *vlam;
	rsum *sd, *sez, *sb;	/* summed parts of D, the edges and B */
	unsigned chmask;	/* channels whose Jacobian rows are wanted */
	unsigned char *bnz;	/* sb[j] is not zero */
	double complex *da;	/* dense fallback: LU of A */
	double complex *db;	/* dense right-hand sides */
	int *piv;
};

/* ---------------------------------------------------------------- blocks */

static inline void
blk_zero(blk *a)
{
	memset(a, 0, sizeof *a);
}

/* c = acc * c + sign * op(a) b, op(a) = a^T when ta.  c must not alias a
 * or b. */
static inline void
blk_gemm(blk *restrict c, const blk *restrict a, int ta,
    const blk *restrict b, int acc, double sign)
{
	int i, j, k;

#pragma GCC unroll 3
	for (i = 0; i < 3; i++)
#pragma GCC unroll 3
		for (j = 0; j < 3; j++) {
			double sr = 0.0, si = 0.0;

#pragma GCC unroll 3
			for (k = 0; k < 3; k++) {
				int ia = ta ? 3 * k + i : 3 * i + k;
				double ar = a->re[ia], ai = a->im[ia];
				double br = b->re[3 * k + j], bi = b->im[3 * k + j];

				sr += ar * br - ai * bi;
				si += ar * bi + ai * br;
			}
			if (acc) {
				c->re[3 * i + j] += sign * sr;
				c->im[3 * i + j] += sign * si;
			} else {
				c->re[3 * i + j] = sign * sr;
				c->im[3 * i + j] = sign * si;
			}
		}
}

/* c = acc * c + sign * op(a) b on every lane, op(a) = a^T when ta; c
 * must not alias a or b. */
LANE_INLINE void
vblk_gemm_op(vblk *restrict c, const vblk *restrict a, int ta,
    const vblk *restrict b, int acc, double sign)
{
	int i, j, k, l;

#pragma GCC unroll 3
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			double sr[LANES] = { 0 }, si[LANES] = { 0 };

#pragma GCC unroll 3
			for (k = 0; k < 3; k++)
				for (l = 0; l < LANES; l++) {
					int ia = ta ? 3 * k + i : 3 * i + k;
					double ar = a->re[ia][l];
					double ai = a->im[ia][l];
					double br = b->re[3 * k + j][l];
					double bi = b->im[3 * k + j][l];

					sr[l] += ar * br - ai * bi;
					si[l] += ar * bi + ai * br;
				}
			for (l = 0; l < LANES; l++)
				if (acc) {
					c->re[3 * i + j][l] += sign * sr[l];
					c->im[3 * i + j][l] += sign * si[l];
				} else {
					c->re[3 * i + j][l] = sign * sr[l];
					c->im[3 * i + j][l] = sign * si[l];
				}
		}
}

LANE_INLINE void
vblk_gemm(vblk *restrict c, const vblk *restrict a, const vblk *restrict b,
    int acc, double sign)
{
	vblk_gemm_op(c, a, 0, b, acc, sign);
}

LANE_INLINE void
vblk_gemm_t(vblk *restrict c, const vblk *restrict a, const vblk *restrict b,
    int acc)
{
	vblk_gemm_op(c, a, 1, b, acc, 1.0);
}

/* The diagonal of c (+)= a b on every lane; the rest of c is left as
 * it is.  c must not alias a or b. */
LANE_INLINE void
vblk_diag_gemm(vblk *restrict c, const vblk *restrict a,
    const vblk *restrict b, int acc)
{
	int i, k, l;

	for (i = 0; i < 3; i++) {
		double sr[LANES] = { 0 }, si[LANES] = { 0 };

		for (k = 0; k < 3; k++)
			for (l = 0; l < LANES; l++) {
				double ar = a->re[3 * i + k][l];
				double ai = a->im[3 * i + k][l];
				double br = b->re[3 * k + i][l];
				double bi = b->im[3 * k + i][l];

				sr[l] += ar * br - ai * bi;
				si[l] += ar * bi + ai * br;
			}
		for (l = 0; l < LANES; l++) {
			c->re[4 * i][l] = (acc ? c->re[4 * i][l] : 0.0) + sr[l];
			c->im[4 * i][l] = (acc ? c->im[4 * i][l] : 0.0) + si[l];
		}
	}
}

/* x = a^-1 on every lane by the adjugate; returns a mask of the lanes
 * whose determinant is zero or not finite (their x is garbage). */
LANE_INLINE unsigned
vblk_inv(vblk *restrict x, const vblk *restrict a)
{
	double cr[9][LANES], ci[9][LANES], dr[LANES] = { 0 }, di[LANES] = { 0 };
	double ir[LANES], ii[LANES];
	unsigned bad = 0;
	int i, j, l;

#pragma GCC unroll 3
	for (i = 0; i < 3; i++)
#pragma GCC unroll 3
		for (j = 0; j < 3; j++) {
			int i1 = 3 * ((i + 1) % 3), i2 = 3 * ((i + 2) % 3);
			int j1 = (j + 1) % 3, j2 = (j + 2) % 3;

			for (l = 0; l < LANES; l++) {
				double pr = a->re[i1 + j1][l], pi = a->im[i1 + j1][l];
				double qr = a->re[i2 + j2][l], qi = a->im[i2 + j2][l];
				double ur = a->re[i1 + j2][l], ui = a->im[i1 + j2][l];
				double vr = a->re[i2 + j1][l], vi = a->im[i2 + j1][l];

				cr[3 * i + j][l] = (pr * qr - pi * qi) -
				    (ur * vr - ui * vi);
				ci[3 * i + j][l] = (pr * qi + pi * qr) -
				    (ur * vi + ui * vr);
			}
		}
	for (j = 0; j < 3; j++)
		for (l = 0; l < LANES; l++) {
			dr[l] += a->re[j][l] * cr[j][l] - a->im[j][l] * ci[j][l];
			di[l] += a->re[j][l] * ci[j][l] + a->im[j][l] * cr[j][l];
		}
	for (l = 0; l < LANES; l++) {
		double sc = fabs(dr[l]) + fabs(di[l]), nr, er, ei;

		if (!(sc > 0.0) || !isfinite(sc)) {
			bad |= 1u << l;
			sc = 1.0;
		}
		er = dr[l] / sc;
		ei = di[l] / sc;
		nr = (er * er + ei * ei) * sc;
		ir[l] = er / nr;
		ii[l] = -ei / nr;
	}
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++)
			for (l = 0; l < LANES; l++) {
				double pr = cr[3 * j + i][l], pi = ci[3 * j + i][l];

				x->re[3 * i + j][l] = pr * ir[l] - pi * ii[l];
				x->im[3 * i + j][l] = pr * ii[l] + pi * ir[l];
			}
	return bad;
}

/* Copies lane l of src into dst. */
static inline void
lane_get(blk *dst, const vblk *src, int l)
{
	int j;

	for (j = 0; j < 9; j++) {
		dst->re[j] = src->re[j][l];
		dst->im[j] = src->im[j][l];
	}
}

/* ------------------------------------------------------------- workspace */

/* Lays the workspace's arrays out in one block at base and returns its
 * size in bytes; with base NULL it only measures. */
static size_t
ws_layout(response_ws *ws, char *base)
{
	size_t off = 0;
	int ns = ws->cap_seg, nc = ws->cap_conn, n3 = 3 * ws->cap_seg;

#define CARVE(field, count) do {					\
	size_t sz_ = ((size_t)(count) * sizeof *ws->field + 63) & ~(size_t)63; \
	if (base)							\
		ws->field = (void *)(base + off);			\
	off += sz_;							\
} while (0)
	CARVE(from, nc);
	CARVE(to, nc);
	CARVE(eu, nc);
	CARVE(ev, nc);
	CARVE(conn_edge, nc);
	CARVE(order, ns);
	CARVE(parent, ns);
	CARVE(pedge, ns);
	CARVE(mark, 2 * ns);
	CARVE(force, nc);
	CARVE(need, ns);
	CARVE(isforce, nc);
	CARVE(pv, MODEL_MAX_PARAM);
	CARVE(z, nc);
	CARVE(ez, nc);
	CARVE(d, ns);
	CARVE(dinv, ns);
	CARVE(w, ns);
	CARVE(h, ns);
	CARVE(hnz, ns);
	CARVE(lam, 2 * ns);
	CARVE(vz, nc);
	CARVE(vez, nc);
	CARVE(vd, ns);
	CARVE(vdinv, ns);
	CARVE(vw, ns);
	CARVE(vh, ns);
	CARVE(vlam, 2 * ns);
	CARVE(sd, ns);
	CARVE(sez, nc);
	CARVE(sb, ns);
	CARVE(bnz, ns);
	CARVE(da, (size_t)n3 * n3);
	CARVE(db, (size_t)n3 * 6);
	CARVE(piv, n3);
#undef CARVE
	return off;
}

response_ws *
response_alloc(const model *m, int nfreq)
{
	response_ws *ws;

	if (m == NULL || nfreq < 0)
		return NULL;
	ws = calloc(1, sizeof *ws);
	if (ws == NULL)
		return NULL;
	ws->cap_seg = m->nseg > 0 ? m->nseg : 1;
	ws->cap_conn = m->nconn > 0 ? m->nconn : 1;
	ws->arena = calloc(1, ws_layout(ws, NULL));
	if (ws->arena == NULL) {
		free(ws);
		return NULL;
	}
	ws_layout(ws, ws->arena);
	return ws;
}

void
response_free(response_ws *ws)
{
	if (ws == NULL)
		return;
	free(ws->arena);
	free(ws);
}

/* -------------------------------------------------------------- topology */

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
	memset(ws->isforce, 0, m->nconn);
	for (q = 0; q < m->nforce; q++) {
		int i = m->force[q];

		ws->force[q] = i;
		ws->isforce[i] = 1;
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
static void
topo_prepare(response_ws *ws, const model *m)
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

/* -------------------------------------------------------------- assembly */

/* Sums, once a call, K, eta K and C of the connections into what each
 * diagonal block, edge block and right-hand side block adds up to. */
static void
sum_blocks(const model *m, const double *v, response_ws *ws)
{
	int i, j, q;

	memset(ws->sd, 0, m->nseg * sizeof *ws->sd);
	memset(ws->sb, 0, m->nseg * sizeof *ws->sb);
	memset(ws->sez, 0, ws->nedge * sizeof *ws->sez);
	memset(ws->bnz, 0, m->nseg);
	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		double eta = c->eta >= 0 ? v[c->eta] : 0.0;
		rsum *t[3];
		int nt = 0;

		t[nt++] = &ws->sd[c->to];
		if (c->from >= 0) {
			t[nt++] = &ws->sd[c->from];
			t[nt++] = &ws->sez[ws->conn_edge[i]];
		} else {
			t[nt++] = &ws->sb[c->to];
			ws->bnz[c->to] = 1;
		}
		for (q = 0; q < nt; q++)
			for (j = 0; j < 9; j++) {
				t[q]->k[j] += v[c->k + j];
				t[q]->ke[j] += eta * v[c->k + j];
				t[q]->c[j] += v[c->c + j];
			}
	}
}

/* z = K (1 + i eta) + i w_l C on every lane, from summed parts, less
 * shift_l on the diagonal when shift is not NULL. */
LANE_INLINE void
fill_block(vblk *restrict z, const double *restrict k,
    const double *restrict ke, const double *restrict c,
    const double *restrict w, const double *restrict shift)
{
	int j, l;

	for (j = 0; j < 9; j++)
		for (l = 0; l < LANES; l++) {
			z->re[j][l] = k[j];
			z->im[j][l] = ke[j] + w[l] * c[j];
		}
	if (shift)
		for (j = 0; j < 9; j += 4)
			for (l = 0; l < LANES; l++)
				z->re[j][l] -= shift[l];
}

/* Fills, on every lane l, the diagonal blocks D_j, the right-hand side B
 * (in vh) and the summed edge blocks at s = i w_l from the sums of
 * sum_blocks, and Z_i = K_i (1 + i eta_i) + i w_l C_i of the connections
 * that the rest reads: on a tree only the force connections. */
LANE_CLONES static void
assemble(const model *m, const double *v, const double *w, response_ws *ws)
{
	double mw2[LANES], ke[9];
	int i, j, e, l;

	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		double eta = c->eta >= 0 ? v[c->eta] : 0.0;

		if (ws->tree && !ws->isforce[i])
			continue;
		for (j = 0; j < 9; j++)
			ke[j] = eta * v[c->k + j];
		fill_block(&ws->vz[i], v + c->k, ke, v + c->c, w, NULL);
	}
	for (j = 0; j < m->nseg; j++) {
		const rsum *d = &ws->sd[j];

		for (l = 0; l < LANES; l++)
			mw2[l] = v[m->seg[j].mass] * w[l] * w[l];
		fill_block(&ws->vd[j], d->k, d->ke, d->c, w, mw2);
		ws->hnz[j] = ws->bnz[j];
		if (ws->bnz[j])
			fill_block(&ws->vh[j], ws->sb[j].k, ws->sb[j].ke,
			    ws->sb[j].c, w, NULL);
	}
	for (e = 0; e < ws->nedge; e++)
		fill_block(&ws->vez[e], ws->sez[e].k, ws->sez[e].ke,
		    ws->sez[e].c, w, NULL);
}

/* ----------------------------------------------------------- tree solver */

/* Block elimination leaf to root on every lane: D_p -= Z_e D_c^-1 Z_e,
 * R_p += Z_e D_c^-1 R_c; then P_c = D_c^-1 R_c + D_c^-1 Z_e P_p root to
 * leaf.  Keeps D_c^-1 and W_c = D_c^-1 Z_e for the adjoint.  Without
 * full, the way back computes only the blocks the outputs read (ws->need)
 * and the head's diagonal.  Returns the mask of lanes with a singular
 * block. */
LANE_CLONES static unsigned
tree_solve(response_ws *ws, int full)
{
	int q, n = ws->nseg;
	unsigned bad = 0;
	vblk t;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];
		const vblk *ez;

		bad |= vblk_inv(&ws->vdinv[c], &ws->vd[c]);
		if (ws->hnz[c]) {
			vblk_gemm(&t, &ws->vdinv[c], &ws->vh[c], 0, 1.0);
			ws->vh[c] = t;
		}
		if (p < 0)
			continue;
		ez = &ws->vez[ws->pedge[c]];
		vblk_gemm(&ws->vw[c], &ws->vdinv[c], ez, 0, 1.0);
		vblk_gemm(&ws->vd[p], ez, &ws->vw[c], 1, -1.0);
		if (ws->hnz[c]) {
			if (!ws->hnz[p])
				memset(&ws->vh[p], 0, sizeof ws->vh[p]);
			ws->hnz[p] = 1;
			vblk_gemm(&ws->vh[p], ez, &ws->vh[c], 1, 1.0);
		}
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		if (p < 0) {
			if (!ws->hnz[c])
				memset(&ws->vh[c], 0, sizeof ws->vh[c]);
		} else if (full || ws->need[c])
			vblk_gemm(&ws->vh[c], &ws->vw[c], &ws->vh[p],
			    ws->hnz[c], 1.0);
		else if (c == ws->head)
			vblk_diag_gemm(&ws->vh[c], &ws->vw[c], &ws->vh[p],
			    ws->hnz[c]);
		ws->hnz[c] = 1;
	}
	return bad;
}

/* Copies lane l of the blocks the rest of the work reads into the scalar
 * arrays: Z always; H, D^-1, W and the edges after a tree solve (the
 * latter two only when the adjoint follows); D and B otherwise, for the
 * dense solver. */
static void
lane_extract(const model *m, response_ws *ws, int l, int adjoint)
{
	int i, j;

	for (i = 0; i < m->nconn; i++)
		lane_get(&ws->z[i], &ws->vz[i], l);
	for (j = 0; j < m->nseg; j++) {
		if (ws->tree || ws->hnz[j])
			lane_get(&ws->h[j], &ws->vh[j], l);
		else
			blk_zero(&ws->h[j]);
		if (!ws->tree)
			lane_get(&ws->d[j], &ws->vd[j], l);
		else if (adjoint) {
			lane_get(&ws->dinv[j], &ws->vdinv[j], l);
			lane_get(&ws->w[j], &ws->vw[j], l);
		}
	}
	if (ws->tree && adjoint)
		for (i = 0; i < ws->nedge; i++)
			lane_get(&ws->ez[i], &ws->vez[i], l);
}

/* A^T lambda = c on the same tree, lambda in place (two blocks a
 * segment): R_p += W_c^T R_c leaf to root, then
 * lambda_c = D_c^-T (R_c + Z_e^T lambda_p) root to leaf. */
static void
tree_solve_adjoint(response_ws *ws)
{
	int q, k, n = ws->nseg;
	blk t;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];

		if (p < 0)
			continue;
		for (k = 0; k < 2; k++)
			blk_gemm(&ws->lam[2 * p + k], &ws->w[c], 1,
			    &ws->lam[2 * c + k], 1, 1.0);
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		for (k = 0; k < 2; k++) {
			if (p >= 0)
				blk_gemm(&ws->lam[2 * c + k],
				    &ws->ez[ws->pedge[c]], 1, &ws->lam[2 * p + k],
				    1, 1.0);
			blk_gemm(&t, &ws->dinv[c], 1, &ws->lam[2 * c + k], 0,
			    1.0);
			ws->lam[2 * c + k] = t;
		}
	}
}

/* ---------------------------------------------------------- dense solver */

static inline double
cabs1(double complex z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}

/* Factors the n x n row-major a in place as P a = L U (unit L) with
 * partial pivoting.  Returns 0 on a zero or non-finite pivot. */
static int
lu_factor(double complex *a, int n, int *piv)
{
	int i, j, k;

	for (k = 0; k < n; k++) {
		int best = k;
		double bmax = cabs1(a[k * n + k]);
		double complex inv;

		for (i = k + 1; i < n; i++)
			if (cabs1(a[i * n + k]) > bmax) {
				bmax = cabs1(a[i * n + k]);
				best = i;
			}
		if (!(bmax > 0.0) || !isfinite(bmax))
			return 0;
		piv[k] = best;
		if (best != k)
			for (j = 0; j < n; j++) {
				double complex t = a[k * n + j];
				a[k * n + j] = a[best * n + j];
				a[best * n + j] = t;
			}
		inv = 1.0 / a[k * n + k];
		for (i = k + 1; i < n; i++) {
			double complex l = a[i * n + k] * inv;

			a[i * n + k] = l;
			if (l != 0.0)
				for (j = k + 1; j < n; j++)
					a[i * n + j] -= l * a[k * n + j];
		}
	}
	return 1;
}

/* Solves a x = b (trans = 0) or a^T x = b (trans = 1) with the factors of
 * lu_factor; b is n x nr row-major and is overwritten by x. */
static void
lu_solve(const double complex *a, int n, const int *piv, int trans,
    double complex *b, int nr)
{
	int i, k, r;

	if (!trans) {
		for (k = 0; k < n; k++)
			if (piv[k] != k)
				for (r = 0; r < nr; r++) {
					double complex t = b[k * nr + r];
					b[k * nr + r] = b[piv[k] * nr + r];
					b[piv[k] * nr + r] = t;
				}
		for (i = 0; i < n; i++)
			for (k = 0; k < i; k++)
				for (r = 0; r < nr; r++)
					b[i * nr + r] -= a[i * n + k] * b[k * nr + r];
		for (i = n - 1; i >= 0; i--) {
			for (k = i + 1; k < n; k++)
				for (r = 0; r < nr; r++)
					b[i * nr + r] -= a[i * n + k] * b[k * nr + r];
			for (r = 0; r < nr; r++)
				b[i * nr + r] /= a[i * n + i];
		}
		return;
	}
	/* a^T = U^T L^T P: solve U^T, then L^T, then undo the swaps */
	for (i = 0; i < n; i++) {
		for (k = 0; k < i; k++)
			for (r = 0; r < nr; r++)
				b[i * nr + r] -= a[k * n + i] * b[k * nr + r];
		for (r = 0; r < nr; r++)
			b[i * nr + r] /= a[i * n + i];
	}
	for (i = n - 1; i >= 0; i--)
		for (k = i + 1; k < n; k++)
			for (r = 0; r < nr; r++)
				b[i * nr + r] -= a[k * n + i] * b[k * nr + r];
	for (k = n - 1; k >= 0; k--)
		if (piv[k] != k)
			for (r = 0; r < nr; r++) {
				double complex t = b[k * nr + r];
				b[k * nr + r] = b[piv[k] * nr + r];
				b[piv[k] * nr + r] = t;
			}
}

/* Copies nb blocks a segment between blk form and the dense n3 x (3 nb)
 * right-hand side (to_dense non-zero: blk -> dense). */
static void
dense_copy(response_ws *ws, blk *x, int nb, int to_dense)
{
	int nr = 3 * nb, j, k, r, c;

	for (j = 0; j < ws->nseg; j++)
		for (k = 0; k < nb; k++)
			for (r = 0; r < 3; r++)
				for (c = 0; c < 3; c++) {
					blk *b = &x[nb * j + k];
					double complex *t =
					    &ws->db[(3 * j + r) * nr + 3 * k + c];

					if (to_dense)
						*t = CMPLX(b->re[3 * r + c],
						    b->im[3 * r + c]);
					else {
						b->re[3 * r + c] = creal(*t);
						b->im[3 * r + c] = cimag(*t);
					}
				}
}

/* Assembles the dense A from the blocks, factors it and solves for H.
 * Returns 0 when singular. */
static int
dense_solve(const model *m, response_ws *ws)
{
	int n3 = 3 * m->nseg, i, j, r, c;
	double complex *a = ws->da;

	memset(a, 0, (size_t)n3 * n3 * sizeof *a);
	for (j = 0; j < m->nseg; j++) {
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++)
				a[(3 * j + r) * n3 + 3 * j + c] =
				    CMPLX(ws->d[j].re[3 * r + c],
				    ws->d[j].im[3 * r + c]);
	}
	for (i = 0; i < m->nconn; i++) {
		int u = m->conn[i].from, v = m->conn[i].to;
		const blk *z = &ws->z[i];

		if (u < 0)
			continue;
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				double complex zz = CMPLX(z->re[3 * r + c],
				    z->im[3 * r + c]);

				a[(3 * u + r) * n3 + 3 * v + c] -= zz;
				a[(3 * v + r) * n3 + 3 * u + c] -= zz;
			}
	}
	if (!lu_factor(a, n3, ws->piv))
		return 0;
	dense_copy(ws, ws->h, 1, 1);
	lu_solve(a, n3, ws->piv, 0, ws->db, 3);
	dense_copy(ws, ws->h, 1, 0);
	return 1;
}

static void
dense_solve_adjoint(response_ws *ws)
{
	dense_copy(ws, ws->lam, 2, 1);
	lu_solve(ws->da, 3 * ws->nseg, ws->piv, 1, ws->db, 6);
	dense_copy(ws, ws->lam, 2, 0);
}

/* --------------------------------------------------------------- outputs */

/* Sensor resonance gain 1 / |1 - r^2 + 2 i zeta r|, r = f / fs, of channel
 * ch (1 when it has none), and the derivatives of its logarithm with
 * respect to fs and zeta. */
static double
sensor_gain(const model *m, const double *v, int ch, double f,
    double *dlf, double *dlz)
{
	double fs, z, r, u, q;

	*dlf = *dlz = 0.0;
	if (m->sensor[ch].f < 0)
		return 1.0;
	fs = v[m->sensor[ch].f];
	z = v[m->sensor[ch].zeta];
	r = f / fs;
	u = 1.0 - r * r;
	q = u * u + 4.0 * z * z * r * r;
	/* dq/dr = -4 r u + 8 zeta^2 r, dr/dfs = -r / fs */
	*dlf = r * (-4.0 * r * u + 8.0 * z * z * r) / (2.0 * q * fs);
	*dlz = -4.0 * z * r * r / q;
	return 1.0 / sqrt(q);
}

/* The seat mass m.seat (model_add_seat_mass) moves with the base, which
 * pushes it with m.seat s^2 P0_a = -m.seat w^2 along every axis a: this
 * adds to the seat force F_a, and dF_a/dm.seat = -w^2.  0 without one. */
static inline double
seat_force(const model *m, const double *v, double w)
{
	return m->seatmass >= 0 ? -v[m->seatmass] * w * w : 0.0;
}

/* P_node column a, component r: the base moves as e_a. */
static inline void
node_p(const response_ws *ws, int node, int r, int a, double *pr, double *pi)
{
	if (node < 0) {
		*pr = r == a;
		*pi = 0.0;
	} else {
		*pr = ws->h[node].re[3 * r + a];
		*pi = ws->h[node].im[3 * r + a];
	}
}

/* The complex responses at one frequency: ys[a] = H_head[a][a] (eqs.
 * 10-12) and yf[a] = F_a = e_a^T sum_f Z_f (P_from - P_to) (eqs. 13-15). */
static void
responses(const model *m, const response_ws *ws, double complex *ys,
    double complex *yf)
{
	int a, q, c;

	for (a = 0; a < 3; a++) {
		double fr = 0.0, fi = 0.0;

		ys[a] = CMPLX(ws->h[m->head].re[4 * a],
		    ws->h[m->head].im[4 * a]);
		for (q = 0; q < m->nforce; q++) {
			int i = m->force[q];
			const blk *z = &ws->z[i];

			for (c = 0; c < 3; c++) {
				double ur, ui, vr, vi, dr, di;
				double zr = z->re[3 * a + c], zi = z->im[3 * a + c];

				node_p(ws, m->conn[i].from, c, a, &ur, &ui);
				node_p(ws, m->conn[i].to, c, a, &vr, &vi);
				dr = ur - vr;
				di = ui - vi;
				fr += zr * dr - zi * di;
				fi += zr * di + zi * dr;
			}
		}
		yf[a] = CMPLX(fr, fi);
	}
}

/* conj(y) / |y| * scale, or 0 when y = 0. */
static double complex
mod_weight(double complex y, double scale)
{
	double r = cabs(y);

	return r > 0.0 ? conj(y) * (scale / r) : 0.0;
}

/* Adjoint right-hand sides: lam[2j] column a = wS[a] e_a at the head;
 * lam[2j+1] column a = wF[a] dF_a/dP_j = wF[a] (+-Z_f^T e_a) at the ends
 * of each force connection. */
static void
adjoint_rhs(const model *m, response_ws *ws, const double complex *wS,
    const double complex *wF)
{
	int j, a, q, r;

	for (j = 0; j < 2 * m->nseg; j++)
		blk_zero(&ws->lam[j]);
	for (a = 0; a < 3; a++) {
		ws->lam[2 * m->head].re[4 * a] = creal(wS[a]);
		ws->lam[2 * m->head].im[4 * a] = cimag(wS[a]);
	}
	for (q = 0; q < m->nforce; q++) {
		int i = m->force[q], end[2], s;

		end[0] = m->conn[i].from;
		end[1] = m->conn[i].to;
		for (s = 0; s < 2; s++) {
			blk *l;
			double sign = s ? -1.0 : 1.0;

			if (end[s] < 0)
				continue;
			l = &ws->lam[2 * end[s] + 1];
			for (a = 0; a < 3; a++)
				for (r = 0; r < 3; r++) {
					double zr = ws->z[i].re[3 * a + r];
					double zi = ws->z[i].im[3 * a + r];
					double wr = creal(wF[a]), wi = cimag(wF[a]);

					l->re[3 * r + a] += sign * (zr * wr - zi * wi);
					l->im[3 * r + a] += sign * (zr * wi + zi * wr);
				}
		}
	}
}

/* Fills the six Jacobian rows of frequency k from H and lambda (weights
 * already folded into lambda): for connection i, dy/dZ_rc =
 * -dlam_r dP_c (+ the direct term of a force connection), dlam and dP
 * taken from end to end with the base at lambda = 0, P = e_a. */
static void
jac_rows(const model *m, const double *v, double w, const double *out,
    const double *dlf, const double *dlz, const double complex *wF,
    const response_ws *ws, int k, int nf, double *jac)
{
	int ch, i, j, r, c;

	for (ch = 0; ch < CH_COUNT; ch++) {
		int a = ch % 3, q = ch / 3;
		double *row = jac + (size_t)(ch * nf + k) * m->np;

		if (!(ws->chmask >> ch & 1))
			continue;
		memset(row, 0, m->np * sizeof *row);
		for (i = 0; i < m->nconn; i++) {
			const model_conn *cn = &m->conn[i];
			double lr[3], li[3], pr[3], pi[3], eta, deta = 0.0;
			int nfc = 0, f;

			eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			if (q == 1)
				for (f = 0; f < m->nforce; f++)
					nfc += m->force[f] == i;
			for (r = 0; r < 3; r++) {
				double ur, ui, vr, vi;

				node_p(ws, cn->from, r, a, &ur, &ui);
				node_p(ws, cn->to, r, a, &vr, &vi);
				pr[r] = ur - vr;
				pi[r] = ui - vi;
				lr[r] = li[r] = 0.0;
				if (cn->from >= 0) {
					lr[r] += ws->lam[2 * cn->from + q].re[3 * r + a];
					li[r] += ws->lam[2 * cn->from + q].im[3 * r + a];
				}
				lr[r] -= ws->lam[2 * cn->to + q].re[3 * r + a];
				li[r] -= ws->lam[2 * cn->to + q].im[3 * r + a];
			}
			for (r = 0; r < 3; r++)
				for (c = 0; c < 3; c++) {
					double gr = -(lr[r] * pr[c] - li[r] * pi[c]);
					double gi = -(lr[r] * pi[c] + li[r] * pr[c]);

					if (nfc && r == a) {
						gr += nfc * (creal(wF[a]) * pr[c] -
						    cimag(wF[a]) * pi[c]);
						gi += nfc * (creal(wF[a]) * pi[c] +
						    cimag(wF[a]) * pr[c]);
					}
					/* dZ/dK = 1 + i eta, dZ/dC = i w,
					 * dZ/deta = i K */
					row[cn->k + 3 * r + c] = gr - eta * gi;
					row[cn->c + 3 * r + c] = -w * gi;
					deta -= v[cn->k + 3 * r + c] * gi;
				}
			if (cn->eta >= 0)
				row[cn->eta] = deta;
		}
		/* dA/dm_j = s^2 I at (j, j) */
		for (j = 0; j < m->nseg; j++) {
			double s = 0.0;

			for (r = 0; r < 3; r++)
				s += ws->lam[2 * j + q].re[3 * r + a] *
				    ws->h[j].re[3 * r + a] -
				    ws->lam[2 * j + q].im[3 * r + a] *
				    ws->h[j].im[3 * r + a];
			row[m->seg[j].mass] = w * w * s;
		}
		if (q == 1 && m->seatmass >= 0)
			row[m->seatmass] = -w * w * creal(wF[a]);
		if (m->sensor[ch].f >= 0) {
			row[m->sensor[ch].f] = out[ch] * dlf[ch];
			row[m->sensor[ch].zeta] = out[ch] * dlz[ch];
		}
	}
}

static void put_nan(const model *m, int k, int nf, double *out,
    double *jac, double *cs, double *ca);

/* ------------------------------------------------------ batched outputs */

/* The outputs, the adjoint and the Jacobian rows of a tree, on every lane
 * of a batch straight from the lane blocks. */

/* One complex number per axis and lane. */
typedef struct vc3 {
	double re[3][LANES], im[3][LANES];
} vc3;

static const double lane_one[8] = { 1, 1, 1, 1, 1, 1, 1, 1 };
static const double lane_zero[8];
_Static_assert(LANES <= 8, "lane_one holds 8 lanes");

/* The lanes of P_node column a, component r: the base moves as e_a. */
LANE_INLINE void
vnode(const response_ws *ws, int node, int r, int a, const double **pr,
    const double **pi)
{
	if (node < 0) {
		*pr = r == a ? lane_one : lane_zero;
		*pi = lane_zero;
	} else {
		*pr = ws->vh[node].re[3 * r + a];
		*pi = ws->vh[node].im[3 * r + a];
	}
}

/* ys[a] = H_head[a][a] (eqs. 10-12) and yf[a] = F_a = e_a^T sum_f Z_f
 * (P_from - P_to) (eqs. 13-15) on every lane. */
LANE_INLINE void
batch_responses(const model *m, const response_ws *ws, vc3 *ys, vc3 *yf)
{
	int a, q, c, l;

	for (a = 0; a < 3; a++) {
		double fr[LANES] = { 0 }, fi[LANES] = { 0 };

		for (l = 0; l < LANES; l++) {
			ys->re[a][l] = ws->vh[m->head].re[4 * a][l];
			ys->im[a][l] = ws->vh[m->head].im[4 * a][l];
		}
		for (q = 0; q < m->nforce; q++) {
			int i = m->force[q];
			const vblk *z = &ws->vz[i];

			for (c = 0; c < 3; c++) {
				const double *ur, *ui, *vr, *vi;
				const double *zr = z->re[3 * a + c];
				const double *zi = z->im[3 * a + c];

				vnode(ws, m->conn[i].from, c, a, &ur, &ui);
				vnode(ws, m->conn[i].to, c, a, &vr, &vi);
				for (l = 0; l < LANES; l++) {
					double dr = ur[l] - vr[l];
					double di = ui[l] - vi[l];

					fr[l] += zr[l] * dr - zi[l] * di;
					fi[l] += zr[l] * di + zi[l] * dr;
				}
			}
		}
		for (l = 0; l < LANES; l++) {
			yf->re[a][l] = fr[l];
			yf->im[a][l] = fi[l];
		}
	}
}

/* Adjoint right-hand sides on every lane, as adjoint_rhs. */
LANE_INLINE void
batch_adjoint_rhs(const model *m, response_ws *ws, const vc3 *wS,
    const vc3 *wF)
{
	int a, q, r, s, l;

	memset(ws->mark, 0, 2 * (size_t)m->nseg);
	memset(&ws->vlam[2 * m->head], 0, sizeof ws->vlam[0]);
	ws->mark[2 * m->head] = 1;
	for (a = 0; a < 3 && (ws->chmask & CH_STHT_MASK); a++)
		for (l = 0; l < LANES; l++) {
			ws->vlam[2 * m->head].re[4 * a][l] = wS->re[a][l];
			ws->vlam[2 * m->head].im[4 * a][l] = wS->im[a][l];
		}
	for (q = 0; q < m->nforce && (ws->chmask & CH_APMS_MASK); q++) {
		int i = m->force[q];
		const vblk *z = &ws->vz[i];

		for (s = 0; s < 2; s++) {
			int end = s ? m->conn[i].to : m->conn[i].from;
			double sign = s ? -1.0 : 1.0;
			vblk *lb;

			if (end < 0)
				continue;
			lb = &ws->vlam[2 * end + 1];
			if (!ws->mark[2 * end + 1])
				memset(lb, 0, sizeof *lb);
			ws->mark[2 * end + 1] = 1;
			for (a = 0; a < 3; a++)
				for (r = 0; r < 3; r++)
					for (l = 0; l < LANES; l++) {
						double zr = z->re[3 * a + r][l];
						double zi = z->im[3 * a + r][l];
						double wr = wF->re[a][l];
						double wi = wF->im[a][l];

						lb->re[3 * r + a][l] += sign *
						    (zr * wr - zi * wi);
						lb->im[3 * r + a][l] += sign *
						    (zr * wi + zi * wr);
					}
		}
	}
}

/* A^T lambda = c on every lane, lambda in place, skipping the blocks
 * known to be zero (ws->mark, two a segment): R_p += W_c^T R_c leaf to
 * root, then lambda_c = D_c^-T (R_c + Z_e^T lambda_p) root to leaf. */
LANE_INLINE void
batch_solve_adjoint(const model *m, response_ws *ws)
{
	int q, k, n = ws->nseg;
	unsigned char *nz = ws->mark;
	vblk t;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];

		if (p < 0)
			continue;
		for (k = 0; k < 2; k++) {
			if (!nz[2 * c + k])
				continue;
			vblk_gemm_t(&ws->vlam[2 * p + k], &ws->vw[c],
			    &ws->vlam[2 * c + k], nz[2 * p + k]);
			nz[2 * p + k] = 1;
		}
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		for (k = 0; k < 2; k++) {
			vblk *lc = &ws->vlam[2 * c + k];

			if (!(ws->chmask & (k ? CH_APMS_MASK : CH_STHT_MASK)))
				continue;
			if (p >= 0) {
				vblk_gemm_t(lc, &ws->vez[ws->pedge[c]],
				    &ws->vlam[2 * p + k], nz[2 * c + k]);
				nz[2 * c + k] = 1;
			}
			if (nz[2 * c + k]) {
				vblk_gemm_t(&t, &ws->vdinv[c], lc, 0);
				*lc = t;
			} else
				memset(lc, 0, sizeof *lc);
		}
	}
	(void)m;
}

/* The Jacobian rows of the nl lanes of the batch at frequency k0, as
 * jac_rows. */
LANE_INLINE void
batch_jac_rows(const model *m, const double *v, const double *w,
    const double (*o)[LANES], const double (*dlf)[LANES],
    const double (*dlz)[LANES], const vc3 *wF, const response_ws *ws,
    int k0, int nl, int nf, double *jac)
{
	int ch, i, j, r, c, l;

	for (ch = 0; ch < CH_COUNT; ch++) {
		int a = ch % 3, q = ch / 3;
		double *row[LANES];

		if (!(ws->chmask >> ch & 1))
			continue;
		for (l = 0; l < nl; l++) {
			row[l] = jac + (size_t)(ch * nf + k0 + l) * m->np;
			memset(row[l], 0, m->np * sizeof *row[l]);
		}
		for (i = 0; i < m->nconn; i++) {
			const model_conn *cn = &m->conn[i];
			double pr[3][LANES], pi[3][LANES], lr[3][LANES];
			double li[3][LANES], deta[LANES] = { 0 }, eta;
			int nfc = 0, f;

			eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			if (q == 1)
				for (f = 0; f < m->nforce; f++)
					nfc += m->force[f] == i;
			for (r = 0; r < 3; r++) {
				const double *ur, *ui, *vr, *vi, *ar, *ai;
				const vblk *lt = &ws->vlam[2 * cn->to + q];

				vnode(ws, cn->from, r, a, &ur, &ui);
				vnode(ws, cn->to, r, a, &vr, &vi);
				if (cn->from >= 0) {
					ar = ws->vlam[2 * cn->from + q].re[3 * r + a];
					ai = ws->vlam[2 * cn->from + q].im[3 * r + a];
				} else
					ar = ai = lane_zero;
				for (l = 0; l < LANES; l++) {
					pr[r][l] = ur[l] - vr[l];
					pi[r][l] = ui[l] - vi[l];
					lr[r][l] = ar[l] - lt->re[3 * r + a][l];
					li[r][l] = ai[l] - lt->im[3 * r + a][l];
				}
			}
			/* a force connection's direct term wF dF/dZ folds
			 * into row a of dlam */
			for (l = 0; l < LANES && nfc; l++) {
				lr[a][l] -= nfc * wF->re[a][l];
				li[a][l] -= nfc * wF->im[a][l];
			}
			for (r = 0; r < 3; r++)
				for (c = 0; c < 3; c++) {
					double dk[LANES], dc[LANES];
					double vk = v[cn->k + 3 * r + c];

					for (l = 0; l < LANES; l++) {
						double gr = -(lr[r][l] * pr[c][l] -
						    li[r][l] * pi[c][l]);
						double gi = -(lr[r][l] * pi[c][l] +
						    li[r][l] * pr[c][l]);

						/* dZ/dK = 1 + i eta, dZ/dC = i w,
						 * dZ/deta = i K */
						dk[l] = gr - eta * gi;
						dc[l] = -w[l] * gi;
						deta[l] -= vk * gi;
					}
					for (l = 0; l < nl; l++) {
						row[l][cn->k + 3 * r + c] = dk[l];
						row[l][cn->c + 3 * r + c] = dc[l];
					}
				}
			if (cn->eta >= 0)
				for (l = 0; l < nl; l++)
					row[l][cn->eta] = deta[l];
		}
		/* dA/dm_j = s^2 I at (j, j) */
		for (j = 0; j < m->nseg; j++) {
			const vblk *lb = &ws->vlam[2 * j + q], *h = &ws->vh[j];
			double sm[LANES] = { 0 };

			for (r = 0; r < 3; r++)
				for (l = 0; l < LANES; l++)
					sm[l] += lb->re[3 * r + a][l] *
					    h->re[3 * r + a][l] -
					    lb->im[3 * r + a][l] *
					    h->im[3 * r + a][l];
			for (l = 0; l < nl; l++)
				row[l][m->seg[j].mass] = w[l] * w[l] * sm[l];
		}
		if (q == 1 && m->seatmass >= 0)
			for (l = 0; l < nl; l++)
				row[l][m->seatmass] = -w[l] * w[l] *
				    wF->re[a][l];
		if (m->sensor[ch].f >= 0)
			for (l = 0; l < nl; l++) {
				row[l][m->sensor[ch].f] = o[ch][l] * dlf[ch][l];
				row[l][m->sensor[ch].zeta] = o[ch][l] * dlz[ch][l];
			}
	}
}

/* conj(y) / |y| * scale, or 0 when y = 0, on one lane. */
static inline void
lane_weight(double yr, double yi, double scale, double *wr, double *wi)
{
	double r = sqrt(yr * yr + yi * yi);

	*wr = r > 0.0 ? yr * (scale / r) : 0.0;
	*wi = r > 0.0 ? -yi * (scale / r) : 0.0;
}

/* Finishes the nl frequencies freq[k0 ..] of a tree batch whose lanes in
 * the mask bad met a singular block: outputs, and with jac the adjoint
 * and the Jacobian rows.  Returns BD_OK or BD_ERR_SINGULAR. */
LANE_CLONES static int
tree_batch(const model *m, const double *v, const double *freq, int k0,
    int nl, int nf, unsigned bad, double *out, double *jac, double *cs,
    double *ca, response_ws *ws)
{
	double w[LANES], o[CH_COUNT][LANES], dlf[CH_COUNT][LANES];
	double dlz[CH_COUNT][LANES], g[CH_COUNT][LANES];
	vc3 ys, yf, wS, wF;
	unsigned ok = 0;
	int a, ch, l;

	batch_responses(m, ws, &ys, &yf);
	for (l = 0; l < nl; l++) {
		int fin = !(bad >> l & 1);

		w[l] = 2.0 * M_PI * freq[k0 + l];
		for (a = 0; a < 3; a++)
			yf.re[a][l] += seat_force(m, v, w[l]);
		for (a = 0; a < 3; a++)
			fin = fin && isfinite(ys.re[a][l]) &&
			    isfinite(ys.im[a][l]) && isfinite(yf.re[a][l]) &&
			    isfinite(yf.im[a][l]);
		if (fin)
			ok |= 1u << l;
	}
	for (; l < LANES; l++)
		w[l] = w[nl - 1];
	for (ch = 0; ch < CH_COUNT; ch++)
		for (l = 0; l < LANES; l++)
			g[ch][l] = sensor_gain(m, v, ch,
			    freq[k0 + (l < nl ? l : nl - 1)], &dlf[ch][l],
			    &dlz[ch][l]);
	for (a = 0; a < 3; a++)
		for (l = 0; l < LANES; l++) {
			double sr = ys.re[a][l], si = ys.im[a][l];
			double fr = yf.re[a][l], fi = yf.im[a][l];

			o[a][l] = sqrt(sr * sr + si * si) * g[a][l];
			o[3 + a][l] = sqrt(fr * fr + fi * fi) /
			    (w[l] * w[l]) * g[3 + a][l];
		}
	for (l = 0; l < nl; l++) {
		int k = k0 + l;

		if (!(ok >> l & 1))
			continue;
		for (a = 0; a < 3; a++) {
			if (cs) {
				cs[(a * nf + k) * 2] = ys.re[a][l];
				cs[(a * nf + k) * 2 + 1] = ys.im[a][l];
			}
			if (ca) {
				/* F / s^2 = -F / w^2 */
				ca[(a * nf + k) * 2] = -yf.re[a][l] /
				    (w[l] * w[l]);
				ca[(a * nf + k) * 2 + 1] = -yf.im[a][l] /
				    (w[l] * w[l]);
			}
		}
		if (out)
			for (ch = 0; ch < CH_COUNT; ch++)
				out[ch * nf + k] = o[ch][l];
	}
	if (jac != NULL && ok) {
		for (a = 0; a < 3; a++)
			for (l = 0; l < LANES; l++) {
				lane_weight(ys.re[a][l], ys.im[a][l], g[a][l],
				    &wS.re[a][l], &wS.im[a][l]);
				lane_weight(yf.re[a][l], yf.im[a][l],
				    g[3 + a][l] / (w[l] * w[l]), &wF.re[a][l],
				    &wF.im[a][l]);
			}
		batch_adjoint_rhs(m, ws, &wS, &wF);
		batch_solve_adjoint(m, ws);
		batch_jac_rows(m, v, w, (const double (*)[LANES])o,
		    (const double (*)[LANES])dlf, (const double (*)[LANES])dlz,
		    &wF, ws, k0, nl, nf, jac);
	}
	for (l = 0; l < nl; l++)
		if (!(ok >> l & 1))
			put_nan(m, k0 + l, nf, out, jac, cs, ca);
	return ok == (1u << nl) - 1 ? BD_OK : BD_ERR_SINGULAR;
}

/* ---------------------------------------------------------------- driver */

static int
check_args(const model *m, const double *freq, int nf, response_ws *ws)
{
	int k;

	if (m == NULL || ws == NULL || nf < 0 || (nf > 0 && freq == NULL))
		return BD_ERR_INVAL;
	if (m->nseg < 1 || m->nseg > ws->cap_seg || m->nconn > ws->cap_conn ||
	    m->np > MODEL_MAX_PARAM)
		return BD_ERR_INVAL;
	if (m->head < 0 || m->head >= m->nseg)
		return BD_ERR_INVAL;
	for (k = 0; k < m->nforce; k++)
		if (m->force[k] < 0 || m->force[k] >= m->nconn)
			return BD_ERR_INVAL;
	for (k = 0; k < nf; k++)
		if (!(freq[k] > 0.0) || !isfinite(freq[k]))
			return BD_ERR_INVAL;
	return BD_OK;
}

/* Marks frequency k as singular in every requested output. */
static void
put_nan(const model *m, int k, int nf, double *out, double *jac,
    double *cs, double *ca)
{
	int ch, a, i;

	for (ch = 0; ch < CH_COUNT; ch++) {
		if (out)
			out[ch * nf + k] = NAN;
		if (jac)
			for (i = 0; i < m->np; i++)
				jac[(size_t)(ch * nf + k) * m->np + i] = NAN;
	}
	for (a = 0; a < 3; a++) {
		if (cs)
			cs[(a * nf + k) * 2] = cs[(a * nf + k) * 2 + 1] = NAN;
		if (ca)
			ca[(a * nf + k) * 2] = ca[(a * nf + k) * 2 + 1] = NAN;
	}
}

/* Finishes frequency k (f Hz) from lane l of the batch: the dense solve
 * when the graph is not a forest, the outputs, and with jac the adjoint
 * and the Jacobian rows.  solved is zero when the tree solve met a
 * singular block.  Returns BD_OK or BD_ERR_SINGULAR. */
static int
one_freq(const model *m, const double *v, double f, int k, int nf,
    int solved, int l, double *out, double *jac, double *cs, double *ca,
    response_ws *ws)
{
	double w = 2.0 * M_PI * f, o[CH_COUNT];
	double dlf[CH_COUNT], dlz[CH_COUNT], g[CH_COUNT];
	double complex ys[3], yf[3], wS[3], wF[3];
	int a, ch, ok = solved;

	lane_extract(m, ws, l, jac != NULL);
	if (!ws->tree)
		ok = dense_solve(m, ws);
	if (ok) {
		responses(m, ws, ys, yf);
		for (a = 0; a < 3; a++)
			yf[a] += seat_force(m, v, w);
		for (a = 0; a < 3; a++)
			if (!isfinite(creal(ys[a])) ||
			    !isfinite(cimag(ys[a])) ||
			    !isfinite(creal(yf[a])) ||
			    !isfinite(cimag(yf[a])))
				ok = 0;
	}
	if (!ok) {
		put_nan(m, k, nf, out, jac, cs, ca);
		return BD_ERR_SINGULAR;
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		g[ch] = sensor_gain(m, v, ch, f, &dlf[ch], &dlz[ch]);
	for (a = 0; a < 3; a++) {
		o[a] = cabs(ys[a]) * g[a];
		o[3 + a] = cabs(yf[a]) / (w * w) * g[3 + a];
		if (cs) {
			cs[(a * nf + k) * 2] = creal(ys[a]);
			cs[(a * nf + k) * 2 + 1] = cimag(ys[a]);
		}
		if (ca) {
			/* F / s^2 = -F / w^2 */
			ca[(a * nf + k) * 2] = -creal(yf[a]) / (w * w);
			ca[(a * nf + k) * 2 + 1] = -cimag(yf[a]) / (w * w);
		}
	}
	if (out)
		for (ch = 0; ch < CH_COUNT; ch++)
			out[ch * nf + k] = o[ch];
	if (jac == NULL)
		return BD_OK;
	for (a = 0; a < 3; a++) {
		wS[a] = mod_weight(ys[a], g[a]);
		wF[a] = mod_weight(yf[a], g[3 + a] / (w * w));
	}
	adjoint_rhs(m, ws, wS, wF);
	if (ws->tree)
		tree_solve_adjoint(ws);
	else
		dense_solve_adjoint(ws);
	jac_rows(m, v, w, o, dlf, dlz, wF, ws, k, nf, jac);
	return BD_OK;
}

/* The one loop behind the three public functions: any of out, jac, cs
 * (complex STHT) and ca (complex APMS) may be NULL. */
static int
run(const model *m, const double *p, const double *freq, int nf,
    double *out, double *jac, unsigned chmask, double *cs, double *ca,
    response_ws *ws)
{
	const double *v;
	int k0, st, status = BD_OK;

	st = check_args(m, freq, nf, ws);
	if (st != BD_OK)
		return st;
	if (p == NULL) {
		model_get_values(m, ws->pv);
		v = ws->pv;
	} else
		v = p;
	topo_prepare(ws, m);
	sum_blocks(m, v, ws);
	ws->chmask = chmask;
	for (k0 = 0; k0 < nf; k0 += LANES) {
		double wl[LANES];
		unsigned bad = 0;
		int l;

		/* a short last batch repeats its last frequency */
		for (l = 0; l < LANES; l++)
			wl[l] = 2.0 * M_PI * freq[k0 + l < nf ? k0 + l : nf - 1];
		assemble(m, v, wl, ws);
		if (ws->tree) {
			bad = tree_solve(ws, jac != NULL);
			st = tree_batch(m, v, freq, k0,
			    nf - k0 < LANES ? nf - k0 : LANES, nf, bad, out, jac,
			    cs, ca, ws);
			if (st != BD_OK)
				status = st;
			continue;
		}
		for (l = 0; l < LANES && k0 + l < nf; l++) {
			st = one_freq(m, v, freq[k0 + l], k0 + l, nf,
			    !(bad >> l & 1), l, out, jac, cs, ca, ws);
			if (st != BD_OK)
				status = st;
		}
	}
	return status;
}

int
response_eval(const model *m, const double *p, const double *freq, int nf,
    double *out, response_ws *ws)
{
	return run(m, p, freq, nf, out, NULL, 0, NULL, NULL, ws);
}

int
response_jacobian(const model *m, const double *p, const double *freq,
    int nf, double *out, double *jac, response_ws *ws)
{
	return run(m, p, freq, nf, out, jac, CH_ALL_MASK, NULL, NULL, ws);
}

int
response_complex(const model *m, const double *p, const double *freq,
    int nf, double *stht, double *apms, response_ws *ws)
{
	return run(m, p, freq, nf, NULL, NULL, 0, stht, apms, ws);
}

int
response_jacobian_channels(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, double *out, double *jac,
    response_ws *ws)
{
	return run(m, p, freq, nf, out, jac, channels & CH_ALL_MASK, NULL,
	    NULL, ws);
}
