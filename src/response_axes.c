/* response_axes.c - the decoupled-axes engine.
 *
 * When every off-diagonal K and C entry is 0, each Z_i is diagonal and so
 * are all the blocks of A (eqs. 4-8): the motion along x answers only to
 * the base moving along x, and likewise for y and z.  The system then
 * falls apart into three scalar problems on the segment tree, one an
 * axis, each with one unknown a segment (5 for the paper's model instead
 * of 15 coupled ones), solved by the same elimination as
 * response_tree.c with complex numbers in place of 3x3 blocks.
 *
 * The Jacobian is exact at such a point.  An off-diagonal entry K[r,c]
 * lets axis c drive axis r; an axis-a modulus changes only when a is
 * also driven back (K[c,r] too), so off-diagonal entries act through
 * products, at second order, and their first derivatives are 0.  An
 * axis-a output does not depend on the diagonal entries of the other
 * axes at all.  Those entries of the rows are written as 0; the rest
 * follow from the scalar adjoint.  The scalar A is symmetric, so the
 * adjoint reuses the factors as they are.
 *
 * A graph with a cycle is left to the coupled engine's dense solver.
 *
 * The engine works on up to AXL frequencies at once (response_int.h), in
 * sub-batches of LANES, and hands each sub-batch to the shared code for
 * its outputs. */
#include <float.h>
#include <math.h>
#include <stdint.h>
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

/* One bit a frequency of a batch. */
typedef unsigned long long axmask;
_Static_assert(AXL <= 64, "axmask holds a batch");

/* Whether v leaves the axes uncoupled: every off-diagonal K and C entry
 * is exactly 0 (or -0), and the graph is a forest.  Tested on the bits,
 * which a compiler keeps in vectors: without its sign bit a double is 0
 * only when it is 0, and a NAN is not. */
int
resp_axes_decoupled(const model *m, const double *v, const response_ws *ws)
{
	static const int offd[6] = { 1, 2, 3, 5, 6, 7 };
	uint64_t any = 0;
	int i, j;

	if (!ws->tree)
		return 0;
	for (i = 0; i < m->nconn; i++)
		for (j = 0; j < 6; j++) {
			uint64_t k, c;

			memcpy(&k, v + m->conn[i].k + offd[j], sizeof k);
			memcpy(&c, v + m->conn[i].c + offd[j], sizeof c);
			any |= (k | c) << 1;
		}
	return any == 0;
}

/* Sums, once a call, the diagonal K, eta K and C of the connections per
 * segment (xs), edge (xe) and right-hand side (xb). */
static void
axes_sum(const model *m, const double *v, response_ws *ws)
{
	int i, a;

	memset(ws->xs, 0, m->nseg * sizeof *ws->xs);
	memset(ws->xb, 0, m->nseg * sizeof *ws->xb);
	memset(ws->xe, 0, ws->nedge * sizeof *ws->xe);
	memset(ws->bnz, 0, m->nseg);
	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		double eta = c->eta >= 0 ? v[c->eta] : 0.0;
		double (*t[3])[3];
		int nt = 0, q;

		t[nt++] = ws->xs[c->to];
		if (c->from >= 0) {
			t[nt++] = ws->xs[c->from];
			t[nt++] = ws->xe[ws->conn_edge[i]];
		} else {
			t[nt++] = ws->xb[c->to];
			ws->bnz[c->to] = 1;
		}
		for (q = 0; q < nt; q++)
			for (a = 0; a < 3; a++) {
				double k = v[c->k + 4 * a];

				t[q][a][0] += k;
				t[q][a][1] += eta * k;
				t[q][a][2] += v[c->c + 4 * a];
			}
	}
}

/* AXL lanes of 1 and of 0: the base's motion and adjoint. */
#define AX_ONE8 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0
static const double ax_one[AXL] = { AX_ONE8, AX_ONE8, AX_ONE8, AX_ONE8,
    AX_ONE8 };
static const double ax_zero[AXL];
_Static_assert(AXL == 5 * 8, "ax_one holds AXL lanes");

/* ---------------------------------------------------------------- kernels */

/* The kernels work element by element on the first n lanes (a multiple
 * of LANES) of every axis of their blocks. */

/* z = K (1 + i eta) + i w C - shift on every axis and frequency from
 * the summed parts s (K, eta K, C an axis). */
LANE_INLINE void
ax_fill(xc *restrict z, double (*s)[3], const double *restrict w,
    const double *restrict shift, int n)
{
	int a, l;

	for (a = 0; a < 3; a++) {
		double k = s[a][0], ke = s[a][1], c = s[a][2];

		for (l = 0; l < n; l++) {
			z->re[a][l] = k - shift[l];
			z->im[a][l] = ke + w[l] * c;
		}
	}
}

/* c = a b, or c += sign a b with acc (a constant here). */
LANE_INLINE void
ax_mul_k(xc *restrict c, const xc *restrict a, const xc *restrict b,
    int acc, double sign, int n)
{
	int x, l;

	for (x = 0; x < 3; x++)
		for (l = 0; l < n; l++) {
			double ar = a->re[x][l], ai = a->im[x][l];
			double br = b->re[x][l], bi = b->im[x][l];
			double cr = c->re[x][l], ci = c->im[x][l];

			c->re[x][l] = (acc ? cr : 0.0) + sign * (ar * br - ai * bi);
			c->im[x][l] = (acc ? ci : 0.0) + sign * (ar * bi + ai * br);
		}
}

/* c = sign a b, or c += sign a b when acc; the test stays out of the
 * loops. */
LANE_INLINE void
ax_mul(xc *restrict c, const xc *restrict a, const xc *restrict b,
    int acc, double sign, int n)
{
	if (acc)
		ax_mul_k(c, a, b, 1, sign, n);
	else
		ax_mul_k(c, a, b, 0, sign, n);
}

/* c = dinv (c + z p), or dinv z p without acc: one step of the way back
 * of the adjoint, z the edge of summed parts e (as ax_fill) at w.  acc
 * is a constant here. */
LANE_INLINE void
ax_back_k(xc *restrict c, const xc *restrict dinv, double (*e)[3],
    const double *restrict w, const xc *restrict p, int acc, int n)
{
	int x, l;

	for (x = 0; x < 3; x++)
		for (l = 0; l < n; l++) {
			double zr = e[x][0], zi = e[x][1] + w[l] * e[x][2];
			double pr = p->re[x][l], pi = p->im[x][l];
			double ir = dinv->re[x][l], ii = dinv->im[x][l];
			double cr = c->re[x][l], ci = c->im[x][l];
			double tr = (acc ? cr : 0.0) + zr * pr - zi * pi;
			double ti = (acc ? ci : 0.0) + zr * pi + zi * pr;

			c->re[x][l] = ir * tr - ii * ti;
			c->im[x][l] = ir * ti + ii * tr;
		}
}

LANE_INLINE void
ax_back(xc *restrict c, const xc *restrict dinv, double (*e)[3],
    const double *restrict w, const xc *restrict p, int acc, int n)
{
	if (acc)
		ax_back_k(c, dinv, e, w, p, 1, n);
	else
		ax_back_k(c, dinv, e, w, p, 0, n);
}

/* c *= a. */
LANE_INLINE void
ax_scale(xc *restrict c, const xc *restrict a, int n)
{
	int x, l;

	for (x = 0; x < 3; x++)
		for (l = 0; l < n; l++) {
			double ar = a->re[x][l], ai = a->im[x][l];
			double cr = c->re[x][l], ci = c->im[x][l];

			c->re[x][l] = ar * cr - ai * ci;
			c->im[x][l] = ar * ci + ai * cr;
		}
}

/* x = 1 / a on every axis and frequency; returns a mask of the
 * frequencies where some axis is zero or not finite (their x is
 * garbage).  One division: |a|^2 is far from overflow for any model of a
 * body, and the rare call where it is not takes the scaled way. */
LANE_INLINE axmask
ax_inv(xc *restrict x, const xc *restrict a, int n)
{
	double lo[LANES], hi[LANES];
	axmask bad = 0;
	int y, o, l, odd = 0;

	for (l = 0; l < LANES; l++)
		lo[l] = hi[l] = 1.0;
	/* the lanes a vector at a time, that lo and hi stay one */
	for (y = 0; y < 3; y++)
		for (o = 0; o < n; o += LANES)
			for (l = 0; l < LANES; l++) {
				double ar = a->re[y][o + l], ai = a->im[y][o + l];
				double s = ar * ar + ai * ai, t = 1.0 / s;

				/* NAN sticks in lo */
				lo[l] = lo[l] < s ? lo[l] : s;
				hi[l] = hi[l] > s ? hi[l] : s;
				x->re[y][o + l] = ar * t;
				x->im[y][o + l] = -ai * t;
			}
	for (l = 0; l < LANES; l++)
		odd |= !(lo[l] >= DBL_MIN && hi[l] <= DBL_MAX);
	if (!odd)
		return 0;
	for (y = 0; y < 3; y++)
		for (l = 0; l < n; l++) {
			double ar = a->re[y][l], ai = a->im[y][l];
			double sc = fabs(ar) + fabs(ai), is, er, ei, t;

			if (!(sc > 0.0 && sc <= DBL_MAX)) {
				bad |= (axmask)1 << l;
				sc = 1.0;
			}
			is = 1.0 / sc;
			er = ar * is;
			ei = ai * is;
			t = is / (er * er + ei * ei);
			x->re[y][l] = er * t;
			x->im[y][l] = -ei * t;
		}
	return bad;
}

/* One step of the elimination, at child c of p, with dinv = 1 / d_c
 * known and z the edge of summed parts e (as ax_fill) at wv: h_c *= dinv
 * (when hc), w = z dinv, d_p -= z w and h_p (+)= z h_c (when hc; +=
 * when hp).  hc and hp are constants here. */
LANE_INLINE void
ax_step_k(const xc *restrict dinv, xc *restrict h, xc *restrict w,
    double (*e)[3], const double *restrict wv, xc *restrict dp,
    xc *restrict hp, int hc, int hpz, int n)
{
	int x, l;

	for (x = 0; x < 3; x++)
		for (l = 0; l < n; l++) {
			double ir = dinv->re[x][l], ii = dinv->im[x][l];
			double zr = e[x][0], zi = e[x][1] + wv[l] * e[x][2];
			double wr = zr * ir - zi * ii, wi = zr * ii + zi * ir;

			w->re[x][l] = wr;
			w->im[x][l] = wi;
			dp->re[x][l] -= zr * wr - zi * wi;
			dp->im[x][l] -= zr * wi + zi * wr;
			if (hc) {
				double h0 = h->re[x][l], h1 = h->im[x][l];
				double hr = h0 * ir - h1 * ii;
				double hi = h0 * ii + h1 * ir;
				double pr = hp->re[x][l], pi = hp->im[x][l];

				h->re[x][l] = hr;
				h->im[x][l] = hi;
				hp->re[x][l] = (hpz ? pr : 0.0) + zr * hr - zi * hi;
				hp->im[x][l] = (hpz ? pi : 0.0) + zr * hi + zi * hr;
			}
		}
}

LANE_INLINE void
ax_step(const xc *restrict dinv, xc *restrict h, xc *restrict w,
    double (*e)[3], const double *restrict wv, xc *restrict dp,
    xc *restrict hp, int hc, int hpz, int n)
{
	if (!hc)
		ax_step_k(dinv, h, w, e, wv, dp, hp, 0, 0, n);
	else if (hpz)
		ax_step_k(dinv, h, w, e, wv, dp, hp, 1, 1, n);
	else
		ax_step_k(dinv, h, w, e, wv, dp, hp, 1, 0, n);
}

/* ---------------------------------------------------------------- solver */

/* Fills, on every axis and frequency, the diagonals d_j, the right-hand
 * sides (in xh, where ws->hnz) and z of the force connections; the
 * kernels make the edges as they go. */
LANE_INLINE void
axes_assemble(const model *m, const double *v, const double *w, int n,
    response_ws *ws)
{
	double zs[3][3], mw2[AXL];
	int i, j, a, l;

	for (j = 0; j < m->nseg; j++) {
		double mj = v[m->seg[j].mass];

		/* a loop of its own: fused into the subtraction (one multiply-
		 * add), m w^2 would round once, not twice, and the results
		 * would change in their last bits */
		for (l = 0; l < n; l++)
			mw2[l] = mj * w[l] * w[l];
		ax_fill(&ws->xd[j], ws->xs[j], w, mw2, n);
		ws->hnz[j] = ws->bnz[j];
		if (ws->bnz[j])
			ax_fill(&ws->xh[j], ws->xb[j], w, ax_zero, n);
	}
	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		double eta = c->eta >= 0 ? v[c->eta] : 0.0;

		if (!ws->nfc[i])
			continue;
		for (a = 0; a < 3; a++) {
			zs[a][0] = v[c->k + 4 * a];
			zs[a][1] = eta * zs[a][0];
			zs[a][2] = v[c->c + 4 * a];
		}
		ax_fill(&ws->xz[i], zs, w, ax_zero, n);
	}
}

/* The elimination of response_tree.c on scalars: leaf to root d_p -=
 * z_e^2 / d_c, r_p += z_e r_c / d_c; root to leaf h_c = r_c / d_c + w_c
 * h_p with w_c = z_e / d_c.  Without full, the way back skips the
 * segments the outputs do not read.  Returns the mask of singular
 * frequencies. */
LANE_INLINE axmask
axes_solve(response_ws *ws, const double *w, int full, int n)
{
	int q, ns = ws->nseg;
	axmask bad = 0;

	for (q = 0; q < ns; q++) {
		int c = ws->order[q], p = ws->parent[c];

		bad |= ax_inv(&ws->xdinv[c], &ws->xd[c], n);
		if (p < 0) {
			if (ws->hnz[c])
				ax_scale(&ws->xh[c], &ws->xdinv[c], n);
			continue;
		}
		ax_step(&ws->xdinv[c], &ws->xh[c], &ws->xw[c],
		    ws->xe[ws->pedge[c]], w, &ws->xd[p], &ws->xh[p], ws->hnz[c],
		    ws->hnz[p], n);
		ws->hnz[p] |= ws->hnz[c];
	}
	for (q = ns - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];
		int read = full || ws->need[c] || c == ws->head;

		if (p >= 0 && read)
			ax_mul(&ws->xh[c], &ws->xw[c], &ws->xh[p], ws->hnz[c],
			    1.0, n);
		else if (!ws->hnz[c] && read)
			memset(&ws->xh[c], 0, sizeof ws->xh[c]);
		ws->hnz[c] = 1;
	}
	return bad;
}

/* The lanes of P (q < 0) or of lambda of kind q (0 STHT, 1 APMS) at node
 * along axis a: at the base P is 1 and lambda 0. */
LANE_INLINE const double *
ax_node_re(const response_ws *ws, int node, int q, int a)
{
	if (node < 0)
		return q < 0 ? ax_one : ax_zero;
	return q < 0 ? ws->xh[node].re[a] : ws->xlam[2 * node + q].re[a];
}

LANE_INLINE const double *
ax_node_im(const response_ws *ws, int node, int q, int a)
{
	if (node < 0)
		return ax_zero;
	return q < 0 ? ws->xh[node].im[a] : ws->xlam[2 * node + q].im[a];
}

/* yf[a] = sum_f z_f,a (P_from,a - P_to,a) in the sub-batch of LANES
 * frequencies from lane l0. */
LANE_INLINE void
axes_force(const model *m, const response_ws *ws, int l0, vc3 *yf)
{
	int a, q;

	/* a vector a sum: a memset of the block would be a slow call */
	for (a = 0; a < 3; a++) {
		double fr[LANES] = { 0 }, fi[LANES] = { 0 };

		for (q = 0; q < m->nforce; q++) {
			int i = m->force[q];
			const xc *z = &ws->xz[i];

			lane_force(fr, fi, z->re[a] + l0, z->im[a] + l0,
			    ax_node_re(ws, m->conn[i].from, -1, a) + l0,
			    ax_node_im(ws, m->conn[i].from, -1, a) + l0,
			    ax_node_re(ws, m->conn[i].to, -1, a) + l0,
			    ax_node_im(ws, m->conn[i].to, -1, a) + l0);
		}
		memcpy(yf->re[a], fr, sizeof fr);
		memcpy(yf->im[a], fi, sizeof fi);
	}
}

/* Copies the sub-batches of LANES of x (nb of them) out of or into vc3
 * blocks: the shared code works on one sub-batch at a time. */
LANE_INLINE void
ax_get(vc3 *restrict y, const xc *restrict x, int b)
{
	int a;

	for (a = 0; a < 3; a++) {
		memcpy(y->re[a], x->re[a] + b * LANES, sizeof y->re[a]);
		memcpy(y->im[a], x->im[a] + b * LANES, sizeof y->im[a]);
	}
}

LANE_INLINE void
ax_set(xc *restrict x, const vc3 *restrict y, int b)
{
	int a;

	for (a = 0; a < 3; a++) {
		memcpy(x->re[a] + b * LANES, y->re[a], sizeof y->re[a]);
		memcpy(x->im[a] + b * LANES, y->im[a], sizeof y->im[a]);
	}
}

/* The adjoint, from the weights of the sub-batches in br: right-hand
 * sides wS at the head (xlam[2 j]) and +-z_f wF at the ends of the force
 * connections (xlam[2 j + 1]), then the elimination again, r_p += w_c
 * r_c leaf to root, lambda_c = (r_c + z_e lambda_p) / d_c root to leaf.
 * Blocks not yet written are known to be zero (ws->lnz) and are not
 * read; only the kinds of the channels asked for are solved. */
LANE_INLINE void
axes_adjoint(const model *m, response_ws *ws, const batch_res *br,
    const double *w, int n)
{
	unsigned char *nz = ws->lnz;
	int q, k, s, b, ns = ws->nseg, nb = n / LANES;
	int want[2] = { (ws->chmask & CH_STHT_MASK) != 0,
	    (ws->chmask & CH_APMS_MASK) != 0 };
	xc *wf = &ws->xlam[2 * ns];	/* the scratch block past the ends */

	memset(nz, 0, 2 * (size_t)ns);
	if (want[0]) {
		for (b = 0; b < nb; b++)
			ax_set(&ws->xlam[2 * m->head], &br[b].wS, b);
		nz[2 * m->head] = 1;
	}
	for (b = 0; b < nb && want[1]; b++)
		ax_set(wf, &br[b].wF, b);
	for (q = 0; q < m->nforce && want[1]; q++) {
		int i = m->force[q];

		for (s = 0; s < 2; s++) {
			int end = s ? m->conn[i].to : m->conn[i].from;

			if (end < 0)
				continue;
			ax_mul(&ws->xlam[2 * end + 1], &ws->xz[i], wf,
			    nz[2 * end + 1], s ? -1.0 : 1.0, n);
			nz[2 * end + 1] = 1;
		}
	}
	for (q = 0; q < ns; q++) {
		int c = ws->order[q], p = ws->parent[c];

		for (k = 0; k < 2 && p >= 0; k++)
			if (nz[2 * c + k]) {
				ax_mul(&ws->xlam[2 * p + k], &ws->xw[c],
				    &ws->xlam[2 * c + k], nz[2 * p + k], 1.0, n);
				nz[2 * p + k] = 1;
			}
	}
	for (q = ns - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		for (k = 0; k < 2; k++) {
			xc *lc = &ws->xlam[2 * c + k];

			if (!want[k])
				continue;
			if (p >= 0)
				ax_back(lc, &ws->xdinv[c], ws->xe[ws->pedge[c]],
				    w, &ws->xlam[2 * p + k], nz[2 * c + k], n);
			else if (nz[2 * c + k])
				ax_scale(lc, &ws->xdinv[c], n);
			else
				memset(lc, 0, sizeof *lc);
			nz[2 * c + k] = 1;
		}
	}
}

/* The Jacobian rows of the nf frequencies of the batch from k0 (n
 * lanes), as batch_jac_rows of response_full.c with the entries that are
 * zero here left out: for connection i and channel axis a only
 * K_i[a,a], C_i[a,a] and eta_i.  An entry is computed for the whole
 * batch at once, which by columns is one stretch of its column; the
 * motion across a connection, P_from - P_to, serves the STHT and the
 * APMS channel of its axis. */
LANE_INLINE void
axes_jac_rows(const model *m, const double *v, const batch_res *br,
    const response_ws *ws, const double *w, int k0, int nf, int n,
    const batch_out *bo)
{
	double pr[AXL], pi[AXL], tk[AXL], tc[AXL], te[AXL], w2[AXL];
	double wfr[AXL], wfi[AXL];
	int a, q, i, j, b, l;

	for (l = 0; l < n; l++)
		w2[l] = w[l] * w[l];
	for (a = 0; a < 3; a++) {
		int want[2] = { ws->chmask >> a & 1, ws->chmask >> (3 + a) & 1 };

		if (!want[0] && !want[1])
			continue;
		for (b = 0; b < n / LANES && want[1]; b++)
			for (l = 0; l < LANES; l++) {
				wfr[b * LANES + l] = br[b].wF.re[a][l];
				wfi[b * LANES + l] = br[b].wF.im[a][l];
			}
		for (i = 0; i < m->nconn; i++) {
			const model_conn *cn = &m->conn[i];
			const double *ur = ax_node_re(ws, cn->from, -1, a);
			const double *ui = ax_node_im(ws, cn->from, -1, a);
			const double *vr = ax_node_re(ws, cn->to, -1, a);
			const double *vi = ax_node_im(ws, cn->to, -1, a);
			double eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			double kaa = v[cn->k + 4 * a];

			for (l = 0; l < n; l++) {
				pr[l] = ur[l] - vr[l];
				pi[l] = ui[l] - vi[l];
			}
			for (q = 0; q < 2; q++) {
				const double *fr = ax_node_re(ws, cn->from, q, a);
				const double *fi = ax_node_im(ws, cn->from, q, a);
				const double *tr = ax_node_re(ws, cn->to, q, a);
				const double *ti = ax_node_im(ws, cn->to, q, a);
				/* a force connection's direct term folds in */
				double nfc = q == 1 ? ws->nfc[i] : 0.0;
				int ch = 3 * q + a;

				if (!want[q])
					continue;
				for (l = 0; l < n; l++) {
					double lr = fr[l] - tr[l];
					double li = fi[l] - ti[l];
					double gr, gi;

					if (q == 1) {
						lr -= nfc * wfr[l];
						li -= nfc * wfi[l];
					}
					gr = -(lr * pr[l] - li * pi[l]);
					gi = -(lr * pi[l] + li * pr[l]);
					/* dZ/dK = 1 + i eta, dZ/dC = i w,
					 * dZ/deta = i K */
					tk[l] = gr - eta * gi;
					tc[l] = -w[l] * gi;
					te[l] = -kaa * gi;
				}
				jac_put_batch(bo, ch, cn->k + 4 * a, k0, nf, tk);
				jac_put_batch(bo, ch, cn->c + 4 * a, k0, nf, tc);
				if (cn->eta >= 0)
					jac_put_batch(bo, ch, cn->eta, k0, nf, te);
			}
		}
		/* dA/dm_j = s^2 at j */
		for (j = 0; j < m->nseg; j++)
			for (q = 0; q < 2; q++) {
				const xc *lb = &ws->xlam[2 * j + q], *h = &ws->xh[j];

				if (!want[q])
					continue;
				for (l = 0; l < n; l++)
					tk[l] = w2[l] * (lb->re[a][l] * h->re[a][l] -
					    lb->im[a][l] * h->im[a][l]);
				jac_put_batch(bo, 3 * q + a, m->seg[j].mass, k0, nf,
				    tk);
			}
		for (q = 0; q < 2; q++)
			for (b = 0; b < n / LANES && want[q]; b++)
				resp_batch_sensor_rows(m, &br[b], bo, 3 * q + a,
				    k0 + b * LANES, nf - b * LANES < LANES ?
				    nf - b * LANES : LANES);
	}
}

/* The phase rows of the channels of ws->phmask into bo->jph, after the
 * modulus rows of the batch: lambda and br turned into the phase's
 * weights (response_int.h), then the same row routine, by rows. */
LANE_INLINE void
axes_phase_rows(const model *m, const double *v, batch_res *br,
    const double *w, const batch_out *bo, int k0, int nf, int n,
    response_ws *ws)
{
	batch_out po = batch_phase_out(bo);
	unsigned keep = ws->chmask;
	int j, q, a, b, nb = n / LANES;

	for (b = 0; b < nb; b++)
		resp_batch_phase_mode(ws, &br[b]);
	for (j = 0; j < m->nseg; j++)
		for (q = 0; q < 2; q++)
			for (a = 0; a < 3; a++) {
				xc *lb = &ws->xlam[2 * j + q];

				if (!(ws->phmask >> (3 * q + a) & 1))
					continue;
				for (b = 0; b < nb; b++)
					lane_rot(lb->re[a] + b * LANES,
					    lb->im[a] + b * LANES,
					    br[b].ps[3 * q + a]);
			}
	ws->chmask = ws->phmask;
	axes_jac_rows(m, v, br, ws, w, k0, nf, n, &po);
	ws->chmask = keep;
}

/* One batch of up to AXL frequencies from k0.  Returns BD_OK or
 * BD_ERR_SINGULAR. */
LANE_CLONES static int
axes_batch(const model *m, const double *v, const batch_out *bo, int k0,
    response_ws *ws)
{
	double w[AXL];
	batch_res br[AXB];
	axmask bad;
	unsigned ok[AXB], any = 0;
	int b, l, nf = bo->nf - k0 < AXL ? bo->nf - k0 : AXL;
	int nb = (nf + LANES - 1) / LANES, n = nb * LANES, status = BD_OK;

	if (nf == AXL)
		for (l = 0; l < AXL; l++)
			w[l] = 2.0 * M_PI * bo->freq[k0 + l];
	else
		for (l = 0; l < AXL; l++)
			w[l] = 2.0 * M_PI * bo->freq[k0 + (l < nf ? l : nf - 1)];
	axes_assemble(m, v, w, n, ws);
	bad = axes_solve(ws, w, bo->jac != NULL, n);
	for (b = 0; b < nb; b++) {
		int nl = nf - b * LANES < LANES ? nf - b * LANES : LANES;
		vc3 ys, yf;

		ax_get(&ys, &ws->xh[m->head], b);
		axes_force(m, ws, b * LANES, &yf);
		ok[b] = resp_batch_outputs(m, v, bo, k0 + b * LANES, nl,
		    (unsigned)(bad >> (b * LANES)) & ((1u << LANES) - 1),
		    &ys, &yf, &br[b]);
		any |= ok[b];
	}
	if (bo->jac != NULL && any) {
		axes_adjoint(m, ws, br, w, n);
		axes_jac_rows(m, v, br, ws, w, k0, nf, n, bo);
		if (bo->jph != NULL)
			axes_phase_rows(m, v, br, w, bo, k0, nf, n, ws);
	}
	for (b = 0; b < nb; b++)
		if (resp_batch_nan(m, bo, k0 + b * LANES, nf - b * LANES < LANES ?
		    nf - b * LANES : LANES, ok[b]) != BD_OK)
			status = BD_ERR_SINGULAR;
	return status;
}

/* The decoupled engine over all frequencies of bo; the caller has
 * checked resp_axes_decoupled.  Returns BD_OK or BD_ERR_SINGULAR. */
int
resp_axes_run(const model *m, const double *v, const batch_out *bo,
    response_ws *ws)
{
	int k0, status = BD_OK;

	ws->used = RESPONSE_AXES;
	axes_sum(m, v, ws);
	for (k0 = 0; k0 < bo->nf; k0 += AXL)
		if (axes_batch(m, v, bo, k0, ws) != BD_OK)
			status = BD_ERR_SINGULAR;
	return status;
}
