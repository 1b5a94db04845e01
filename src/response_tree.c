/* response_tree.c - block elimination on a forest of segments, LANES
 * frequencies at once.
 *
 * A is made of 3x3 complex blocks: D_j on the diagonal, -Z_e between two
 * segments joined by edge e (eqs. 4-8).  On a forest the system A H = B
 * is solved leaf to root, D_p -= Z_e D_c^-1 Z_e and R_p += Z_e D_c^-1
 * R_c, then root to leaf, H_c = D_c^-1 R_c + D_c^-1 Z_e H_p.  The adjoint
 * A^T lambda = c reuses D_c^-1 and W_c = D_c^-1 Z_e.
 *
 * Complex arithmetic is written out on separate real and imaginary
 * parts: C99 complex multiplication calls a library routine for its
 * infinity rules, which is several times slower. */
#include <float.h>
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

/* The kernels loop over lanes outermost, with the 3x3 loops unrolled
 * inside: the sums are then plain scalars, which the compiler keeps in
 * registers whatever its vector width. */

/* c = op(a) b, or c += sign op(a) b with acc, on every lane; op(a) =
 * a^T when ta.  c must be neither a nor b.  acc is constant here: see
 * vblk_mul. */
LANE_INLINE void
vblk_mul_k(vblk *restrict c, const vblk *restrict a, int ta,
    const vblk *restrict b, int acc, double sign)
{
	int i, j, k, l;

	for (l = 0; l < LANES; l++)
#pragma GCC unroll 3
		for (i = 0; i < 3; i++)
#pragma GCC unroll 3
			for (j = 0; j < 3; j++) {
				double sr = 0.0, si = 0.0;
				double cr = c->re[3 * i + j][l];
				double ci = c->im[3 * i + j][l];

#pragma GCC unroll 3
				for (k = 0; k < 3; k++) {
					int ia = ta ? 3 * k + i : 3 * i + k;
					double ar = a->re[ia][l], ai = a->im[ia][l];
					double br = b->re[3 * k + j][l];
					double bi = b->im[3 * k + j][l];

					sr += ar * br - ai * bi;
					si += ar * bi + ai * br;
				}
				c->re[3 * i + j][l] = (acc ? cr : 0.0) + sign * sr;
				c->im[3 * i + j][l] = (acc ? ci : 0.0) + sign * si;
			}
}

/* As vblk_mul_k; a test of acc outside the loops keeps them branch-free
 * (which they must be to run on vectors) when acc is a variable. */
LANE_INLINE void
vblk_mul(vblk *restrict c, const vblk *restrict a, int ta,
    const vblk *restrict b, int acc, double sign)
{
	if (acc)
		vblk_mul_k(c, a, ta, b, 1, sign);
	else
		vblk_mul_k(c, a, ta, b, 0, sign);
}

/* b = op(a) b on every lane, through the scratch block t. */
LANE_INLINE void
vblk_lmul(vblk *restrict b, const vblk *restrict a, int ta,
    vblk *restrict t)
{
	vblk_mul(t, a, ta, b, 0, 1.0);
	memcpy(b, t, sizeof *b);
}

/* The diagonal of c (+)= a b on every lane; the rest of c is left as
 * it is.  c must not be a or b.  acc is constant, as in vblk_mul_k. */
LANE_INLINE void
vblk_mul_diag_k(vblk *restrict c, const vblk *restrict a,
    const vblk *restrict b, int acc)
{
	int i, k, l;

	for (l = 0; l < LANES; l++)
#pragma GCC unroll 3
		for (i = 0; i < 3; i++) {
			double sr = 0.0, si = 0.0;
			double cr = c->re[4 * i][l], ci = c->im[4 * i][l];

#pragma GCC unroll 3
			for (k = 0; k < 3; k++) {
				double ar = a->re[3 * i + k][l];
				double ai = a->im[3 * i + k][l];
				double br = b->re[3 * k + i][l];
				double bi = b->im[3 * k + i][l];

				sr += ar * br - ai * bi;
				si += ar * bi + ai * br;
			}
			c->re[4 * i][l] = (acc ? cr : 0.0) + sr;
			c->im[4 * i][l] = (acc ? ci : 0.0) + si;
		}
}

LANE_INLINE void
vblk_mul_diag(vblk *restrict c, const vblk *restrict a,
    const vblk *restrict b, int acc)
{
	if (acc)
		vblk_mul_diag_k(c, a, b, 1);
	else
		vblk_mul_diag_k(c, a, b, 0);
}

/* x = a^-1 on every lane by the adjugate; returns a mask of the lanes
 * whose determinant is zero or not finite (their x is garbage). */
LANE_INLINE unsigned
vblk_inv(vblk *restrict x, const vblk *restrict a)
{
	double dr[LANES], di[LANES], ir[LANES], ii[LANES];
	unsigned bad = 0;
	int i, j, l;

	for (l = 0; l < LANES; l++) {
		double sr = 0.0, si = 0.0;

		/* cofactor (i, j) goes to x[j][i] */
#pragma GCC unroll 3
		for (i = 0; i < 3; i++)
#pragma GCC unroll 3
			for (j = 0; j < 3; j++) {
				int i1 = 3 * ((i + 1) % 3), i2 = 3 * ((i + 2) % 3);
				int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
				double pr = a->re[i1 + j1][l], pi = a->im[i1 + j1][l];
				double qr = a->re[i2 + j2][l], qi = a->im[i2 + j2][l];
				double ur = a->re[i1 + j2][l], ui = a->im[i1 + j2][l];
				double vr = a->re[i2 + j1][l], vi = a->im[i2 + j1][l];
				double cr = (pr * qr - pi * qi) - (ur * vr - ui * vi);
				double ci = (pr * qi + pi * qr) - (ur * vi + ui * vr);

				x->re[3 * j + i][l] = cr;
				x->im[3 * j + i][l] = ci;
				if (i == 0) {
					sr += a->re[j][l] * cr - a->im[j][l] * ci;
					si += a->re[j][l] * ci + a->im[j][l] * cr;
				}
			}
		dr[l] = sr;
		di[l] = si;
	}
	/* 1 / det, scaled so that neither square overflows */
	for (l = 0; l < LANES; l++) {
		double sc = fabs(dr[l]) + fabs(di[l]), is, er, ei, t;

		sc = ((sc > 0.0) & (sc <= DBL_MAX)) ? sc : 1.0;
		is = 1.0 / sc;
		er = dr[l] * is;
		ei = di[l] * is;
		t = is / (er * er + ei * ei);
		ir[l] = er * t;
		ii[l] = -ei * t;
	}
	for (l = 0; l < LANES; l++) {
		double sc = fabs(dr[l]) + fabs(di[l]);

		if (!(sc > 0.0 && sc <= DBL_MAX))
			bad |= 1u << l;
	}
	for (l = 0; l < LANES; l++)
#pragma GCC unroll 9
		for (j = 0; j < 9; j++) {
			double pr = x->re[j][l], pi = x->im[j][l];

			x->re[j][l] = pr * ir[l] - pi * ii[l];
			x->im[j][l] = pr * ii[l] + pi * ir[l];
		}
	return bad;
}

/* Solves A H = B on every lane of the batch: ws->vd holds the D_j, ws->vh
 * the blocks of B (where ws->hnz), ws->vez the edges; afterwards ws->vh
 * holds H.  Keeps D_c^-1 and W_c for the adjoint.  Without full, the way
 * back computes only the blocks the outputs read (ws->need) and the
 * head's diagonal.  Returns the mask of lanes with a singular block. */
LANE_CLONES unsigned
resp_tree_solve(response_ws *ws, int full)
{
	int q, n = ws->nseg;
	unsigned bad = 0;
	vblk t;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];
		const vblk *ez;

		bad |= vblk_inv(&ws->vdinv[c], &ws->vd[c]);
		if (ws->hnz[c])
			vblk_lmul(&ws->vh[c], &ws->vdinv[c], 0, &t);
		if (p < 0)
			continue;
		ez = &ws->vez[ws->pedge[c]];
		vblk_mul(&ws->vw[c], &ws->vdinv[c], 0, ez, 0, 1.0);
		vblk_mul(&ws->vd[p], ez, 0, &ws->vw[c], 1, -1.0);
		if (ws->hnz[c]) {
			vblk_mul(&ws->vh[p], ez, 0, &ws->vh[c], ws->hnz[p], 1.0);
			ws->hnz[p] = 1;
		}
	}
	for (q = n - 1; q >= 0; q--) {
		int c = ws->order[q], p = ws->parent[c];

		if (p < 0) {
			if (!ws->hnz[c])
				memset(&ws->vh[c], 0, sizeof ws->vh[c]);
		} else if (full || ws->need[c])
			vblk_mul(&ws->vh[c], &ws->vw[c], 0, &ws->vh[p],
			    ws->hnz[c], 1.0);
		else if (c == ws->head)
			vblk_mul_diag(&ws->vh[c], &ws->vw[c], &ws->vh[p],
			    ws->hnz[c]);
		ws->hnz[c] = 1;
	}
	return bad;
}

/* A^T lambda = c on every lane after resp_tree_solve(ws, 1), lambda in place
 * in ws->vlam (two blocks a segment, the STHT and the APMS right-hand
 * sides), skipping the blocks known to be zero (ws->lnz): R_p += W_c^T
 * R_c leaf to root, then lambda_c = D_c^-T (R_c + Z_e^T lambda_p) root to
 * leaf.  Only the kinds whose channels ws->chmask asks for are solved. */
LANE_CLONES void
resp_tree_solve_adjoint(response_ws *ws)
{
	int q, k, n = ws->nseg;
	unsigned char *nz = ws->lnz;
	vblk t;

	for (q = 0; q < n; q++) {
		int c = ws->order[q], p = ws->parent[c];

		if (p < 0)
			continue;
		for (k = 0; k < 2; k++) {
			if (!nz[2 * c + k])
				continue;
			vblk_mul(&ws->vlam[2 * p + k], &ws->vw[c], 1,
			    &ws->vlam[2 * c + k], nz[2 * p + k], 1.0);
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
				vblk_mul(lc, &ws->vez[ws->pedge[c]], 1,
				    &ws->vlam[2 * p + k], nz[2 * c + k], 1.0);
				nz[2 * c + k] = 1;
			}
			if (nz[2 * c + k])
				vblk_lmul(lc, &ws->vdinv[c], 1, &t);
			else
				memset(lc, 0, sizeof *lc);
			nz[2 * c + k] = 1;
		}
	}
}
