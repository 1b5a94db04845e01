/* response_full.c - the coupled engine: every K and C a full 3x3 block.
 *
 * At each frequency the segments obey A(s) P = B(s) P0 (eqs. 4-8).  A is
 * made of 3x3 complex blocks: D_j = m_j s^2 I + sum of Z_i over the
 * connections touching j on the diagonal, -Z_e between two segments joined
 * by e.  B's block j is the sum of Z_i over the base connections ending at
 * j.  The right-hand side is B itself (the three excitation axes at once),
 * so each segment's answer is a 3x3 block H_j whose column a is the motion
 * for P0 = e_a.  Parallel connections between the same two segments are
 * summed into one edge.
 *
 * This file assembles the blocks of a batch of LANES frequencies, hands
 * them to the tree solver (response_tree.c) or, when the graph has a
 * cycle, to the dense one (response_dense.c), and turns H into the
 * outputs.  Derivatives use the adjoint A^T lambda = c, solved with the
 * same factorisation, and one routine for the Jacobian rows. */
#include <math.h>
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

		if (ws->tree && !ws->nfc[i])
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

/* The lanes of P_node column a, component r: the base moves as e_a. */
LANE_INLINE const double *
vnode_re(const response_ws *ws, int node, int r, int a)
{
	if (node < 0)
		return r == a ? resp_lane_one : resp_lane_zero;
	return ws->vh[node].re[3 * r + a];
}

LANE_INLINE const double *
vnode_im(const response_ws *ws, int node, int r, int a)
{
	if (node < 0)
		return resp_lane_zero;
	return ws->vh[node].im[3 * r + a];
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

			for (c = 0; c < 3; c++)
				lane_force(fr, fi, z->re[3 * a + c], z->im[3 * a + c],
				    vnode_re(ws, m->conn[i].from, c, a),
				    vnode_im(ws, m->conn[i].from, c, a),
				    vnode_re(ws, m->conn[i].to, c, a),
				    vnode_im(ws, m->conn[i].to, c, a));
		}
		for (l = 0; l < LANES; l++) {
			yf->re[a][l] = fr[l];
			yf->im[a][l] = fi[l];
		}
	}
}

/* Adjoint right-hand sides on every lane: vlam[2 head] column a = wS[a]
 * e_a; vlam[2 j + 1] column a = wF[a] dF_a/dP_j = wF[a] (+-Z_f^T e_a) at
 * the ends of each force connection.  Sets ws->lnz for the blocks
 * written. */
LANE_INLINE void
batch_adjoint_rhs(const model *m, response_ws *ws, const vc3 *wS,
    const vc3 *wF)
{
	int a, q, r, s, l;

	memset(ws->lnz, 0, 2 * (size_t)m->nseg);
	if (ws->chmask & CH_STHT_MASK) {
		vblk *lb = &ws->vlam[2 * m->head];

		memset(lb, 0, sizeof *lb);
		ws->lnz[2 * m->head] = 1;
		for (a = 0; a < 3; a++)
			for (l = 0; l < LANES; l++) {
				lb->re[4 * a][l] = wS->re[a][l];
				lb->im[4 * a][l] = wS->im[a][l];
			}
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
			if (!ws->lnz[2 * end + 1])
				memset(lb, 0, sizeof *lb);
			ws->lnz[2 * end + 1] = 1;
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

/* The JT_CONN Jacobian entries of one connection on every lane, into t
 * (see batch_jac_rows): from P_from - P_to (u - v, component r in u[r])
 * and lambda_from - lambda_to (ar - tr), less fa[r] wF, with vk the
 * connection's K, eta its loss factor and w the angular frequencies.
 * t is restrict: nothing else the loop reads is in it, which lets the
 * loop run on vectors without a test. */
LANE_INLINE void
conn_entries(double (*restrict t)[LANES], const double *const *ur,
    const double *const *ui, const double *const *vr, const double *const *vi,
    const double *const *ar, const double *const *ai, const double *const *tr,
    const double *const *ti, const double *fa, const double *vk, double eta,
    const double *w, const double *wfr, const double *wfi)
{
	int r, c, l;

	for (l = 0; l < LANES; l++) {
		double pr[3], pi[3], lr[3], li[3], deta = 0.0;

#pragma GCC unroll 3
		for (r = 0; r < 3; r++) {
			pr[r] = ur[r][l] - vr[r][l];
			pi[r] = ui[r][l] - vi[r][l];
			lr[r] = ar[r][l] - tr[r][l] - fa[r] * wfr[l];
			li[r] = ai[r][l] - ti[r][l] - fa[r] * wfi[l];
		}
#pragma GCC unroll 3
		for (r = 0; r < 3; r++)
#pragma GCC unroll 3
			for (c = 0; c < 3; c++) {
				double gr = -(lr[r] * pr[c] - li[r] * pi[c]);
				double gi = -(lr[r] * pi[c] + li[r] * pr[c]);

				/* dZ/dK = 1 + i eta, dZ/dC = i w, dZ/deta = i K */
				t[3 * r + c][l] = gr - eta * gi;
				t[9 + 3 * r + c][l] = -w[l] * gi;
				deta -= vk[3 * r + c] * gi;
			}
		t[18][l] = deta;
	}
}

/* The Jacobian rows of the nl lanes of the batch at frequency k0 of nf,
 * from H and lambda (the weights already folded into lambda).  For
 * connection i, d y / d Z_rc = -dlam_r dP_c (+ the direct term of a
 * force connection), dlam and dP taken from end to end with the base at
 * lambda = 0, P = e_a.  A channel's entries are computed first, lanes
 * side by side in ws->jt (19 a connection: K, C, eta; then the masses),
 * and then copied row by row (reading a lane of a vector just stored
 * would wait for the store), or by columns an entry's lanes at once.
 * Every entry of K, C, eta and the masses is written, and the channel's
 * sensor entries. */
LANE_INLINE void
batch_jac_rows(const model *m, const double *v, const batch_res *br,
    const response_ws *ws, int k0, int nl, const batch_out *bo)
{
	double (*jt)[LANES] = ws->jt, (*jm)[LANES] = ws->jt + JT_CONN * m->nconn;
	int ch, i, j, r, l;

	for (ch = 0; ch < CH_COUNT; ch++) {
		int a = ch % 3, q = ch / 3;
		double *row[LANES];

		if (!(ws->chmask >> ch & 1))
			continue;
		for (i = 0; i < m->nconn; i++) {
			const model_conn *cn = &m->conn[i];
			const double *ur[3], *ui[3], *vr[3], *vi[3];
			const double *ar[3], *ai[3], *tr[3], *ti[3];
			double vk[9], fa[3], eta;
			int nfc = q == 1 ? ws->nfc[i] : 0;

			eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			for (j = 0; j < 9; j++)
				vk[j] = v[cn->k + j];
			for (r = 0; r < 3; r++) {
				ur[r] = vnode_re(ws, cn->from, r, a);
				ui[r] = vnode_im(ws, cn->from, r, a);
				vr[r] = vnode_re(ws, cn->to, r, a);
				vi[r] = vnode_im(ws, cn->to, r, a);
				tr[r] = ws->vlam[2 * cn->to + q].re[3 * r + a];
				ti[r] = ws->vlam[2 * cn->to + q].im[3 * r + a];
				fa[r] = r == a ? nfc : 0.0;
				ar[r] = ai[r] = resp_lane_zero;
				if (cn->from >= 0) {
					ar[r] = ws->vlam[2 * cn->from + q].re[3 * r + a];
					ai[r] = ws->vlam[2 * cn->from + q].im[3 * r + a];
				}
			}
			conn_entries(jt + JT_CONN * i, ur, ui, vr, vi, ar, ai, tr,
			    ti, fa, vk, eta, br->w, br->wF.re[a], br->wF.im[a]);
		}
		/* dA/dm_j = s^2 I at (j, j) */
		for (j = 0; j < m->nseg; j++) {
			const vblk *lb = &ws->vlam[2 * j + q], *h = &ws->vh[j];
			double t[LANES];

			for (l = 0; l < LANES; l++) {
				double sm = 0.0;

				for (r = 0; r < 3; r++)
					sm += lb->re[3 * r + a][l] * h->re[3 * r + a][l] -
					    lb->im[3 * r + a][l] * h->im[3 * r + a][l];
				t[l] = br->w2[l] * sm;
			}
			memcpy(jm[j], t, sizeof t);
		}
		if (bo->bycol) {
			for (i = 0; i < m->nconn; i++) {
				const model_conn *cn = &m->conn[i];
				double (*t)[LANES] = jt + JT_CONN * i;

				for (j = 0; j < 9; j++) {
					jac_put(bo, ch, cn->k + j, k0, nl, t[j]);
					jac_put(bo, ch, cn->c + j, k0, nl, t[9 + j]);
				}
				if (cn->eta >= 0)
					jac_put(bo, ch, cn->eta, k0, nl, t[18]);
			}
			for (j = 0; j < m->nseg; j++)
				jac_put(bo, ch, m->seg[j].mass, k0, nl, jm[j]);
			resp_batch_sensor_rows(m, br, bo, ch, k0, nl);
			continue;
		}
		resp_batch_rows(bo, ch, k0, nl, row);
		for (l = 0; l < nl; l++) {
			for (i = 0; i < m->nconn; i++) {
				const model_conn *cn = &m->conn[i];
				double (*t)[LANES] = jt + JT_CONN * i;

				for (j = 0; j < 9; j++) {
					row[l][cn->k + j] = t[j][l];
					row[l][cn->c + j] = t[9 + j][l];
				}
				if (cn->eta >= 0)
					row[l][cn->eta] = t[18][l];
			}
			for (j = 0; j < m->nseg; j++)
				row[l][m->seg[j].mass] = jm[j][l];
		}
		resp_batch_sensor_rows(m, br, bo, ch, k0, nl);
	}
}

/* The phase rows of the channels of ws->phmask into bo->jph, after the
 * modulus rows: lambda and br turned into the phase's weights
 * (response_int.h), then the same row routine, by rows. */
LANE_INLINE void
batch_phase_rows(const model *m, const double *v, batch_res *br,
    const batch_out *bo, int k0, int nl, response_ws *ws)
{
	batch_out po = batch_phase_out(bo);
	unsigned keep = ws->chmask;
	int j, q, a, r;

	resp_batch_phase_mode(ws, br);
	for (j = 0; j < m->nseg; j++)
		for (q = 0; q < 2; q++)
			for (a = 0; a < 3; a++) {
				vblk *lb = &ws->vlam[2 * j + q];

				if (!(ws->phmask >> (3 * q + a) & 1))
					continue;
				for (r = 0; r < 3; r++)
					lane_rot(lb->re[3 * r + a],
					    lb->im[3 * r + a], br->ps[3 * q + a]);
			}
	ws->chmask = ws->phmask;
	batch_jac_rows(m, v, br, ws, k0, nl, &po);
	ws->chmask = keep;
}

/* Finishes the nl frequencies from k0 of a batch whose lanes in the
 * mask bad met a singular block: outputs, and with a Jacobian the
 * adjoint and its rows.  Returns BD_OK or BD_ERR_SINGULAR. */
LANE_CLONES static int
full_batch(const model *m, const double *v, const batch_out *bo, int k0,
    int nl, unsigned bad, response_ws *ws)
{
	batch_res br;
	vc3 ys, yf;
	unsigned ok;
	int l;

	batch_responses(m, ws, &ys, &yf);
	ok = resp_batch_outputs(m, v, bo, k0, nl, bad, &ys, &yf, &br);
	if (bo->jac != NULL && ok) {
		batch_adjoint_rhs(m, ws, &br.wS, &br.wF);
		if (ws->tree)
			resp_tree_solve_adjoint(ws);
		else {
			for (l = 0; l < nl; l++)
				if (ok >> l & 1)
					resp_dense_solve_adjoint(ws, l);
			memset(ws->lnz, 1, 2 * (size_t)m->nseg);
		}
		batch_jac_rows(m, v, &br, ws, k0, nl, bo);
		if (bo->jph != NULL)
			batch_phase_rows(m, v, &br, bo, k0, nl, ws);
	}
	return resp_batch_nan(m, bo, k0, nl, ok);
}

/* The coupled engine over all frequencies of bo, LANES at a time.
 * Returns BD_OK or BD_ERR_SINGULAR. */
int
resp_full_run(const model *m, const double *v, const batch_out *bo,
    response_ws *ws)
{
	int k0, l, st, status = BD_OK, nf = bo->nf;

	sum_blocks(m, v, ws);
	ws->used = ws->tree ? RESPONSE_TREE : RESPONSE_DENSE;
	for (k0 = 0; k0 < nf; k0 += LANES) {
		int nl = nf - k0 < LANES ? nf - k0 : LANES;
		double w[LANES];
		unsigned bad = 0;

		resp_batch_omega(bo->freq, k0, nl, w);
		assemble(m, v, w, ws);
		if (ws->tree)
			bad = resp_tree_solve(ws, bo->jac != NULL);
		else {
			for (l = 0; l < nl; l++)
				if (!resp_dense_solve(m, ws, l))
					bad |= 1u << l;
			memset(ws->hnz, 1, m->nseg);
		}
		st = full_batch(m, v, bo, k0, nl, bad, ws);
		if (st != BD_OK)
			status = st;
	}
	return status;
}
