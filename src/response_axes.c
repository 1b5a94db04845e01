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
 * The Jacobian is exact at such a point: an off-diagonal entry couples
 * two axes, so it enters every modulus at second order and its first
 * derivative is zero; the derivative of an axis-a output with respect to
 * a diagonal entry of another axis is zero as well.  Those entries of the
 * rows are written as 0; the rest follow from the scalar adjoint.  The
 * scalar A is symmetric, so the adjoint reuses the factors as they are.
 *
 * A graph with a cycle is left to the coupled engine's dense solver.
 *
 * The engine works on AXL frequencies at once (response_int.h) and hands
 * the outputs to the shared code LANES at a time. */
#pragma GCC optimize ("fp-contract=fast")
#include <float.h>
#include <math.h>
#include <string.h>

#include "response_int.h"

#define AXN (3 * AXL)		/* the doubles of one part of an xc */

/* Whether v leaves the axes uncoupled: every off-diagonal K and C entry
 * is exactly 0, and the graph is a forest. */
int
axes_decoupled(const model *m, const double *v, const response_ws *ws)
{
	int i, j;

	if (!ws->tree)
		return 0;
	for (i = 0; i < m->nconn; i++) {
		const double *k = v + m->conn[i].k, *c = v + m->conn[i].c;

		for (j = 0; j < 9; j++)
			if (j % 4 != 0 && (k[j] != 0.0 || c[j] != 0.0))
				return 0;
	}
	return 1;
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

/* ---------------------------------------------------------------- kernels */

/* z = K (1 + i eta) + i w C on every axis and frequency from the summed
 * parts s, less shift_l. */
LANE_INLINE void
ax_fill(xc *restrict z, double (*s)[3], const double *restrict w,
    const double *restrict shift)
{
	int a, l;

	for (a = 0; a < 3; a++) {
		double k = s[a][0], ke = s[a][1], c = s[a][2];

		for (l = 0; l < AXL; l++) {
			z->re[a][l] = k - shift[l];
			z->im[a][l] = ke + w[l] * c;
		}
	}
}

/* c = a b on every axis and frequency. */
LANE_INLINE void
ax_mul(xc *restrict c, const xc *restrict a, const xc *restrict b)
{
	const double *ar = a->re[0], *ai = a->im[0];
	const double *br = b->re[0], *bi = b->im[0];
	double *cr = c->re[0], *ci = c->im[0];
	int l;

	for (l = 0; l < AXN; l++) {
		cr[l] = ar[l] * br[l] - ai[l] * bi[l];
		ci[l] = ar[l] * bi[l] + ai[l] * br[l];
	}
}

/* c *= a. */
LANE_INLINE void
ax_scale(xc *restrict c, const xc *restrict a)
{
	const double *ar = a->re[0], *ai = a->im[0];
	double *cr = c->re[0], *ci = c->im[0];
	int l;

	for (l = 0; l < AXN; l++) {
		double r = ar[l] * cr[l] - ai[l] * ci[l];

		ci[l] = ar[l] * ci[l] + ai[l] * cr[l];
		cr[l] = r;
	}
}

/* c += sign a b. */
LANE_INLINE void
ax_fma(xc *restrict c, const xc *restrict a, const xc *restrict b,
    double sign)
{
	const double *ar = a->re[0], *ai = a->im[0];
	const double *br = b->re[0], *bi = b->im[0];
	double *cr = c->re[0], *ci = c->im[0];
	int l;

	for (l = 0; l < AXN; l++) {
		cr[l] += sign * (ar[l] * br[l] - ai[l] * bi[l]);
		ci[l] += sign * (ar[l] * bi[l] + ai[l] * br[l]);
	}
}

/* c = a b, or c += a b when acc. */
LANE_INLINE void
ax_mul_acc(xc *restrict c, const xc *restrict a, const xc *restrict b,
    int acc)
{
	if (acc)
		ax_fma(c, a, b, 1.0);
	else
		ax_mul(c, a, b);
}

/* x = 1 / a on every axis and frequency; returns a mask of the
 * frequencies where some axis is zero or not finite (their x is
 * garbage).  One division: |a|^2 is far from overflow for any model of a
 * body, and the rare call where it is not takes the scaled way. */
LANE_INLINE unsigned
ax_inv(xc *restrict x, const xc *restrict a)
{
	const double *ar = a->re[0], *ai = a->im[0];
	double *xr = x->re[0], *xi = x->im[0], q[AXN];
	unsigned bad = 0;
	int l, odd = 0;

	for (l = 0; l < AXN; l++) {
		q[l] = ar[l] * ar[l] + ai[l] * ai[l];
		odd |= !((q[l] >= DBL_MIN) & (q[l] <= DBL_MAX));
	}
	if (!odd) {
		for (l = 0; l < AXN; l++) {
			double t = 1.0 / q[l];

			xr[l] = ar[l] * t;
			xi[l] = -ai[l] * t;
		}
		return 0;
	}
	for (l = 0; l < AXN; l++) {
		double sc = fabs(ar[l]) + fabs(ai[l]), is, er, ei, t;

		if (!(sc > 0.0 && sc <= DBL_MAX)) {
			bad |= 1u << l % AXL;
			sc = 1.0;
		}
		is = 1.0 / sc;
		er = ar[l] * is;
		ei = ai[l] * is;
		t = is / (er * er + ei * ei);
		xr[l] = er * t;
		xi[l] = -ei * t;
	}
	return bad;
}

/* ---------------------------------------------------------------- solver */

/* Fills, on every axis and frequency, the diagonals d_j, the right-hand
 * sides (in xh, where ws->hnz), the edges and z of the force
 * connections. */
LANE_INLINE void
axes_assemble(const model *m, const double *v, const double *w,
    response_ws *ws)
{
	double mw2[AXL], zs[3][3];
	int i, j, e, a, l;

	for (j = 0; j < m->nseg; j++) {
		double mj = v[m->seg[j].mass];

		for (l = 0; l < AXL; l++)
			mw2[l] = mj * w[l] * w[l];
		ax_fill(&ws->xd[j], ws->xs[j], w, mw2);
		ws->hnz[j] = ws->bnz[j];
		if (ws->bnz[j])
			ax_fill(&ws->xh[j], ws->xb[j], w, lane_zero);
	}
	for (e = 0; e < ws->nedge; e++)
		ax_fill(&ws->xez[e], ws->xe[e], w, lane_zero);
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
		ax_fill(&ws->xz[i], zs, w, lane_zero);
	}
}

/* The elimination of response_tree.c on scalars: leaf to root d_p -=
 * z_e^2 / d_c, r_p += z_e r_c / d_c; root to leaf h_c = r_c / d_c + w_c
 * h_p with w_c = z_e / d_c.  Returns the mask of singular frequencies. */
LANE_INLINE unsigned
axes_solve(response_ws *ws)
{
	int q, n = ws->nseg;
	unsigned bad = 0;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];
		const xc *ez;

		bad |= ax_inv(&ws->xdinv[c], &ws->xd[c]);
		if (ws->hnz[c])
			ax_scale(&ws->xh[c], &ws->xdinv[c]);
		if (p < 0)
			continue;
		ez = &ws->xez[ws->pedge[c]];
		ax_mul(&ws->xw[c], &ws->xdinv[c], ez);
		ax_fma(&ws->xd[p], ez, &ws->xw[c], -1.0);
		if (ws->hnz[c]) {
			ax_mul_acc(&ws->xh[p], ez, &ws->xh[c], ws->hnz[p]);
			ws->hnz[p] = 1;
		}
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		if (p >= 0)
			ax_mul_acc(&ws->xh[c], &ws->xw[c], &ws->xh[p], ws->hnz[c]);
		else if (!ws->hnz[c])
			memset(&ws->xh[c], 0, sizeof ws->xh[c]);
		ws->hnz[c] = 1;
	}
	return bad;
}

/* P_node along axis a from frequency o on: the base moves as 1. */
LANE_INLINE const double *
xnode_re(const response_ws *ws, int node, int a, int o)
{
	return node < 0 ? lane_one : ws->xh[node].re[a] + o;
}

LANE_INLINE const double *
xnode_im(const response_ws *ws, int node, int a, int o)
{
	return node < 0 ? lane_zero : ws->xh[node].im[a] + o;
}

/* The LANES frequencies from o of the solved batch: ys[a] = h_head,a and
 * yf[a] = sum_f z_f,a (P_from,a - P_to,a). */
LANE_INLINE void
axes_responses(const model *m, const response_ws *ws, int o, vc3 *ys,
    vc3 *yf)
{
	double fr[3][LANES] = { { 0 } }, fi[3][LANES] = { { 0 } };
	int a, q;

	for (q = 0; q < m->nforce; q++) {
		int i = m->force[q];
		const xc *z = &ws->xz[i];

		for (a = 0; a < 3; a++)
			lane_force(fr[a], fi[a], z->re[a] + o, z->im[a] + o,
			    xnode_re(ws, m->conn[i].from, a, o),
			    xnode_im(ws, m->conn[i].from, a, o),
			    xnode_re(ws, m->conn[i].to, a, o),
			    xnode_im(ws, m->conn[i].to, a, o));
	}
	for (a = 0; a < 3; a++) {
		memcpy(ys->re[a], ws->xh[m->head].re[a] + o, sizeof ys->re[a]);
		memcpy(ys->im[a], ws->xh[m->head].im[a] + o, sizeof ys->im[a]);
	}
	memcpy(yf->re, fr, sizeof fr);
	memcpy(yf->im, fi, sizeof fi);
}

/* The adjoint, from the weights of the batches in br: right-hand sides
 * wS at the head (xlam[2 j]) and +-z_f wF at the ends of the force
 * connections (xlam[2 j + 1]), then the elimination again, r_p += w_c r_c
 * leaf to root, lambda_c = (r_c + z_e lambda_p) / d_c root to leaf. */
LANE_INLINE void
axes_adjoint(const model *m, response_ws *ws, const batch_res *br)
{
	int q, k, s, b, a, n = ws->nseg;
	xc *wf = &ws->xlam[2 * n];	/* the scratch block past the ends */

	memset(ws->xlam, 0, 2 * (size_t)n * sizeof *ws->xlam);
	for (b = 0; b < AXB; b++)
		for (a = 0; a < 3; a++) {
			memcpy(ws->xlam[2 * m->head].re[a] + b * LANES,
			    br[b].wS.re[a], sizeof br[b].wS.re[a]);
			memcpy(ws->xlam[2 * m->head].im[a] + b * LANES,
			    br[b].wS.im[a], sizeof br[b].wS.im[a]);
			memcpy(wf->re[a] + b * LANES, br[b].wF.re[a],
			    sizeof br[b].wF.re[a]);
			memcpy(wf->im[a] + b * LANES, br[b].wF.im[a],
			    sizeof br[b].wF.im[a]);
		}
	for (q = 0; q < m->nforce; q++) {
		int i = m->force[q];

		for (s = 0; s < 2; s++) {
			int end = s ? m->conn[i].to : m->conn[i].from;

			if (end >= 0)
				ax_fma(&ws->xlam[2 * end + 1], &ws->xz[i], wf,
				    s ? -1.0 : 1.0);
		}
	}
	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];

		if (p >= 0)
			for (k = 0; k < 2; k++)
				ax_fma(&ws->xlam[2 * p + k], &ws->xw[c],
				    &ws->xlam[2 * c + k], 1.0);
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		for (k = 0; k < 2; k++) {
			xc *lc = &ws->xlam[2 * c + k];

			if (p >= 0)
				ax_fma(lc, &ws->xez[ws->pedge[c]],
				    &ws->xlam[2 * p + k], 1.0);
			ax_scale(lc, &ws->xdinv[c]);
		}
	}
}

/* The Jacobian rows of the nl frequencies from o of the solved batch
 * (k0 in the whole), as batch_jac_rows of response_full.c with the
 * entries that are zero here left at 0: for connection i and channel
 * axis a only K_i[a,a], C_i[a,a] and eta_i. */
LANE_INLINE void
axes_jac_rows(const model *m, const double *v, const batch_res *br,
    const response_ws *ws, int o, int k0, int nl, int nf, double *jac)
{
	int ch, i, j, l;

	for (ch = 0; ch < CH_COUNT; ch++) {
		int a = ch % 3, q = ch / 3;
		double *row[LANES];

		if (!(ws->chmask >> ch & 1))
			continue;
		batch_rows(m, jac, ch, k0, nl, nf, row);
		for (i = 0; i < m->nconn; i++) {
			const model_conn *cn = &m->conn[i];
			const double *ur = xnode_re(ws, cn->from, a, o);
			const double *ui = xnode_im(ws, cn->from, a, o);
			const double *vr = xnode_re(ws, cn->to, a, o);
			const double *vi = xnode_im(ws, cn->to, a, o);
			const double *tr = ws->xlam[2 * cn->to + q].re[a] + o;
			const double *ti = ws->xlam[2 * cn->to + q].im[a] + o;
			const double *fr = lane_zero, *fi = lane_zero;
			double tk[LANES], tc[LANES], te[LANES], eta, kaa;
			int nfc = q == 1 ? ws->nfc[i] : 0;

			if (cn->from >= 0) {
				fr = ws->xlam[2 * cn->from + q].re[a] + o;
				fi = ws->xlam[2 * cn->from + q].im[a] + o;
			}
			eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			kaa = v[cn->k + 4 * a];
			for (l = 0; l < LANES; l++) {
				double pr = ur[l] - vr[l], pi = ui[l] - vi[l];
				/* a force connection's direct term folds in */
				double lr = fr[l] - tr[l] - nfc * br->wF.re[a][l];
				double li = fi[l] - ti[l] - nfc * br->wF.im[a][l];
				double gr = -(lr * pr - li * pi);
				double gi = -(lr * pi + li * pr);

				/* dZ/dK = 1 + i eta, dZ/dC = i w, dZ/deta = i K */
				tk[l] = gr - eta * gi;
				tc[l] = -br->w[l] * gi;
				te[l] = -kaa * gi;
			}
			for (l = 0; l < nl; l++) {
				row[l][cn->k + 4 * a] = tk[l];
				row[l][cn->c + 4 * a] = tc[l];
				if (cn->eta >= 0)
					row[l][cn->eta] = te[l];
			}
		}
		/* dA/dm_j = s^2 at j */
		for (j = 0; j < m->nseg; j++) {
			const double *lr = ws->xlam[2 * j + q].re[a] + o;
			const double *li = ws->xlam[2 * j + q].im[a] + o;
			const double *hr = ws->xh[j].re[a] + o;
			const double *hi = ws->xh[j].im[a] + o;

			for (l = 0; l < nl; l++)
				row[l][m->seg[j].mass] = br->w2[l] *
				    (lr[l] * hr[l] - li[l] * hi[l]);
		}
		batch_sensor_rows(m, br, ch, row, nl);
	}
}

/* One batch of up to AXL frequencies from k0.  Returns BD_OK or
 * BD_ERR_SINGULAR. */
LANE_CLONES static int
axes_batch(const model *m, const double *v, const batch_out *bo, int k0,
    response_ws *ws)
{
	double w[AXL];
	batch_res br[AXB];
	unsigned bad, ok[AXB], any = 0;
	int b, l, n = bo->nf - k0 < AXL ? bo->nf - k0 : AXL;
	int status = BD_OK;

	for (l = 0; l < AXL; l++)
		w[l] = 2.0 * M_PI * bo->freq[k0 + (l < n ? l : n - 1)];
	axes_assemble(m, v, w, ws);
	bad = axes_solve(ws);
	for (b = 0; b < AXB; b++) {
		int nl = n - b * LANES;
		vc3 ys, yf;

		ok[b] = 0;
		if (nl <= 0) {
			/* past the end: the adjoint still reads finite weights */
			br[b] = br[0];
			continue;
		}
		nl = nl < LANES ? nl : LANES;
		axes_responses(m, ws, b * LANES, &ys, &yf);
		ok[b] = batch_outputs(m, v, bo, k0 + b * LANES, nl,
		    bad >> (b * LANES) & ((1u << LANES) - 1), &ys, &yf, &br[b]);
		any |= ok[b];
	}
	if (bo->jac != NULL && any) {
		axes_adjoint(m, ws, br);
		for (b = 0; b < AXB && b * LANES < n; b++)
			axes_jac_rows(m, v, &br[b], ws, b * LANES,
			    k0 + b * LANES, n - b * LANES < LANES ?
			    n - b * LANES : LANES, bo->nf, bo->jac);
	}
	for (b = 0; b < AXB && b * LANES < n; b++)
		if (batch_nan(m, bo, k0 + b * LANES, n - b * LANES < LANES ?
		    n - b * LANES : LANES, ok[b]) != BD_OK)
			status = BD_ERR_SINGULAR;
	return status;
}

/* The decoupled engine over all frequencies of bo; the caller has
 * checked axes_decoupled.  Returns BD_OK or BD_ERR_SINGULAR. */
int
axes_run(const model *m, const double *v, const batch_out *bo,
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
