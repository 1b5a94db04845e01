/* response_dense.c - the fallback for segment graphs with cycles: the
 * whole 3n x 3n complex system A H = B of one lane, factored by LU with
 * partial pivoting.  The factors of every lane are kept for the adjoint
 * A^T lambda = c. */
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

/* Copies lane l of nb blocks a segment, x[nb j + b], between the lane
 * blocks and the dense n3 x (3 nb) right-hand side (to_dense non-zero:
 * lanes -> dense).  Blocks whose nz flag is 0 are read as zero. */
static void
dense_copy(response_ws *ws, vblk *x, const unsigned char *nz, int nb,
    int l, int to_dense)
{
	int nr = 3 * nb, j, k, r, c;

	for (j = 0; j < ws->nseg; j++)
		for (k = 0; k < nb; k++)
			for (r = 0; r < 3; r++)
				for (c = 0; c < 3; c++) {
					vblk *b = &x[nb * j + k];
					double complex *t =
					    &ws->db[(3 * j + r) * nr + 3 * k + c];

					if (!to_dense) {
						b->re[3 * r + c][l] = creal(*t);
						b->im[3 * r + c][l] = cimag(*t);
					} else if (nz[nb * j + k])
						*t = CMPLX(b->re[3 * r + c][l],
						    b->im[3 * r + c][l]);
					else
						*t = 0.0;
				}
}

/* Assembles lane l of A from the diagonal blocks ws->vd and the
 * connections ws->vz, factors it and overwrites lane l of ws->vh (B
 * where ws->hnz) with H.  Returns 0 when singular. */
int
resp_dense_solve(const model *m, response_ws *ws, int l)
{
	int n3 = 3 * m->nseg, i, j, r, c;
	double complex *a = ws->da + (size_t)l * n3 * n3;
	int *piv = ws->piv + (size_t)l * n3;

	memset(a, 0, (size_t)n3 * n3 * sizeof *a);
	for (j = 0; j < m->nseg; j++)
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++)
				a[(3 * j + r) * n3 + 3 * j + c] =
				    CMPLX(ws->vd[j].re[3 * r + c][l],
				    ws->vd[j].im[3 * r + c][l]);
	for (i = 0; i < m->nconn; i++) {
		int u = m->conn[i].from, v = m->conn[i].to;
		const vblk *z = &ws->vz[i];

		if (u < 0)
			continue;
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				double complex zz = CMPLX(z->re[3 * r + c][l],
				    z->im[3 * r + c][l]);

				a[(3 * u + r) * n3 + 3 * v + c] -= zz;
				a[(3 * v + r) * n3 + 3 * u + c] -= zz;
			}
	}
	if (!lu_factor(a, n3, piv))
		return 0;
	dense_copy(ws, ws->vh, ws->hnz, 1, l, 1);
	lu_solve(a, n3, piv, 0, ws->db, 3);
	dense_copy(ws, ws->vh, ws->hnz, 1, l, 0);
	return 1;
}

/* Solves A^T lambda = c on lane l with the factors of resp_dense_solve, in
 * place in lane l of ws->vlam (blocks where ws->lnz is 0 read as zero). */
void
resp_dense_solve_adjoint(response_ws *ws, int l)
{
	int n3 = 3 * ws->nseg;

	dense_copy(ws, ws->vlam, ws->lnz, 2, l, 1);
	lu_solve(ws->da + (size_t)l * n3 * n3, n3, ws->piv + (size_t)l * n3,
	    1, ws->db, 6);
	dense_copy(ws, ws->vlam, ws->lnz, 2, l, 0);
}
