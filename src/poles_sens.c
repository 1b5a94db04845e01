/* poles_sens.c - how the eigenvalues of the state matrix move with the
 * parameters: every mode's derivatives (poles_sensitivity, through
 * dgeev's left and right vectors) and one mode's (poles_mode_sensitivity,
 * by inverse iteration), for the stability penalty and its Jacobian.
 * The state matrices come from poles.c (poles_int.h). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "poles.h"
#include "poles_hqr.h"
#include "poles_int.h"
#include "rotation.h"

extern void dgeev_(char *jobvl, char *jobvr, int *n, double *a, int *lda,
    double *wr, double *wi, double *vl, int *ldvl, double *vr, int *ldvr,
    double *work, int *lwork, int *info);

/* d lambda / d (entry row, col of the assembled K, or of C when
 * damping) for the eigenvalue with right vector v and left vector u
 * (n entries each, as pairs re, im), divided by u^H v (den). */
static double complex
entry_sens(const model *m, const double *p, const double complex *u,
    const double complex *v, double complex den, int row, int col,
    int damping)
{
	int n3 = 3 * m->nseg;

	/* dA / dK_tot[row, col] = -e_{n3+row} e_col^T / m_row */
	return -conj(u[n3 + row]) * v[col + (damping ? n3 : 0)] /
	    (p[m->seg[row / 3].mass] * den);
}

/* The derivatives of eigenvalue lam of a model with rotations, right
 * vector v and left vector u (n = 2 n3 entries each; n3 =
 * rot_ncoord(m)), u^H v = den, with respect to every parameter into dre
 * and dim (m->np each): d lam = -z^H (dK + lam dC + lam^2 dM) v1 / den
 * with v1 the upper half of v and z = M^-1 u2, u2 its lower half (for
 * the state matrix [0 I; -M^-1 K, -M^-1 C]).  Returns 0, or -1 (memory,
 * a singular M). */
static int
rot_sensitivity(const model *m, const double *p, const double complex *u,
    const double complex *v, double complex den, double complex lam,
    double *dre, double *dim)
{
	int n3 = rot_ncoord(m), i, j, e, nt, all[ROT_MAX_COORD];
	double *mm = malloc(sizeof *mm * (5 * (size_t)n3 * n3 + 2 * n3 + 1));
	double *cc = mm + (size_t)n3 * n3, *kk = cc + (size_t)n3 * n3;
	double *z = kk + (size_t)n3 * n3;
	rot_term t[ROT_MAX_PTERMS];

	if (mm == NULL)
		return -1;
	for (i = 0; i < n3; i++)
		all[i] = i;
	if (poles_rot_totals(m, p, all, n3, mm, cc, kk) != 0) {
		free(mm);
		return -1;
	}
	/* z = M^-1 u2, real and imaginary parts as two right-hand sides */
	for (i = 0; i < n3; i++) {
		z[2 * i] = creal(u[n3 + i]);
		z[2 * i + 1] = cimag(u[n3 + i]);
	}
	if (poles_real_solve(mm, z, n3, 2) != 0) {
		free(mm);
		return -1;
	}
	for (j = 0; j < m->np; j++) {
		double complex d = 0.0;

		nt = rot_param_terms(m, p, j, t);
		for (e = 0; e < nt; e++) {
			double complex zr;

			if (t[e].col >= n3)
				continue;
			zr = CMPLX(z[2 * t[e].row], z[2 * t[e].row + 1]);
			d -= conj(zr) * (t[e].k + lam * t[e].c + lam * lam *
			    t[e].m) * v[t[e].col];
		}
		d /= den;
		dre[j] = creal(d);
		dim[j] = cimag(d);
	}
	free(mm);
	return 0;
}

/* The derivatives of one eigenvalue with right vector v and left vector
 * u of the state matrix (u^H v = den) with respect to every parameter,
 * into dre and dim (np each; zero but for the K and C entries). */
static void
mode_derivatives(const model *m, const double *p, const double complex *u,
    const double complex *v, double complex den, double *dre, double *dim)
{
	int i, j;

	for (j = 0; j < m->np; j++) {
		dre[j] = 0.0;
		dim[j] = 0.0;
	}
	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		int fa = c->from, b = c->to, half, r, q;

		for (half = 0; half < 2; half++)
			for (r = 0; r < 3; r++)
				for (q = 0; q < 3; q++) {
					double complex d = entry_sens(m, p, u,
					    v, den, 3 * b + r, 3 * b + q, half);
					int pi = (half ? c->c : c->k) + 3 * r + q;

					if (fa >= 0)
						d += entry_sens(m, p, u, v, den,
						    3 * fa + r, 3 * fa + q, half) -
						    entry_sens(m, p, u, v, den,
						    3 * fa + r, 3 * b + q, half) -
						    entry_sens(m, p, u, v, den,
						    3 * b + r, 3 * fa + q, half);
					dre[pi] = creal(d);
					dim[pi] = cimag(d);
				}
	}
}

/* LU with partial pivoting of the n x n complex matrix b (row-major), in
 * place; piv gets the row swaps.  A zero pivot is replaced by a tiny
 * one, so that a singular b (the point of inverse iteration) still
 * solves. */
static void
clu(double complex *b, int n, int *piv, double tiny)
{
	int i, j, k;

	for (k = 0; k < n; k++) {
		double complex row[3 * MODEL_MAX_SEG];

		piv[k] = k;
		for (i = k + 1; i < n; i++)
			if (cabs(b[i * n + k]) > cabs(b[piv[k] * n + k]))
				piv[k] = i;
		if (piv[k] != k) {
			memcpy(row, b + k * n, sizeof row[0] * (size_t)n);
			memcpy(b + k * n, b + piv[k] * n, sizeof row[0] * (size_t)n);
			memcpy(b + piv[k] * n, row, sizeof row[0] * (size_t)n);
		}
		if (cabs(b[k * n + k]) < tiny)
			b[k * n + k] = tiny;
		for (i = k + 1; i < n; i++) {
			double complex l = b[i * n + k] / b[k * n + k];

			b[i * n + k] = l;
			for (j = k + 1; j < n; j++)
				b[i * n + j] -= l * b[k * n + j];
		}
	}
}

/* Solves B x = r (adj 0) or B^H x = r (adj 1) in place with clu's
 * factors of B. */
static void
clu_solve(const double complex *b, int n, const int *piv, double complex *r,
    int adj)
{
	int i, j;

	if (!adj) {
		for (i = 0; i < n; i++) {
			double complex t = r[piv[i]];

			r[piv[i]] = r[i];
			r[i] = t;
			for (j = 0; j < i; j++)
				r[i] -= b[i * n + j] * r[j];
		}
		for (i = n - 1; i >= 0; i--) {
			for (j = i + 1; j < n; j++)
				r[i] -= b[i * n + j] * r[j];
			r[i] /= b[i * n + i];
		}
		return;
	}
	/* B^H = U^H L^H P^T */
	for (i = 0; i < n; i++) {
		for (j = 0; j < i; j++)
			r[i] -= conj(b[j * n + i]) * r[j];
		r[i] /= conj(b[i * n + i]);
	}
	for (i = n - 1; i >= 0; i--)
		for (j = i + 1; j < n; j++)
			r[i] -= conj(b[j * n + i]) * r[j];
	for (i = n - 1; i >= 0; i--) {
		double complex t = r[piv[i]];

		r[piv[i]] = r[i];
		r[i] = t;
	}
}

static void
cnormalise(double complex *x, int n)
{
	double s = 0.0;
	int i;

	for (i = 0; i < n; i++)
		s += creal(x[i] * conj(x[i]));
	s = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
	for (i = 0; i < n; i++)
		x[i] *= s;
}

/* poles_mode_sensitivity for a model with rotations: every eigenvalue's
 * derivatives by poles_sensitivity, and the row of the one nearest
 * lre + i lim. */
static int
rot_mode_sensitivity(const model *m, const double *p, double lre,
    double lim, double *dre, double *dim)
{
	int n = poles_count(m), k, best = 0, st;
	double *re = malloc(sizeof *re * (size_t)n * (2 + 2 * (size_t)m->np));
	double *im, *dr, *di;

	if (re == NULL)
		return BD_ERR_NOMEM;
	im = re + n;
	dr = im + n;
	di = dr + (size_t)n * m->np;
	st = poles_sensitivity(m, p, re, im, dr, di);
	if (st == BD_OK) {
		for (k = 1; k < n; k++)
			if (hypot(re[k] - lre, im[k] - lim) <
			    hypot(re[best] - lre, im[best] - lim))
				best = k;
		memcpy(dre, dr + (size_t)best * m->np, sizeof *dre *
		    (size_t)m->np);
		memcpy(dim, di + (size_t)best * m->np, sizeof *dim *
		    (size_t)m->np);
	}
	free(re);
	return st;
}

int
poles_mode_sensitivity(const model *m, const double *p, double lre,
    double lim, double *dre, double *dim)
{
	int n3 = 3 * m->nseg, n = 2 * n3, i, j, it, piv[3 * MODEL_MAX_SEG];
	int all[3 * MODEL_MAX_SEG];
	double complex lam = CMPLX(lre, lim), den = 0.0;
	double complex b[9 * MODEL_MAX_SEG * MODEL_MAX_SEG];
	double complex u[POLES_MAX], v[POLES_MAX], x[3 * MODEL_MAX_SEG];
	double complex z[3 * MODEL_MAX_SEG];
	double *a, norm = 0.0;

	if (m->nrot > 0)
		return rot_mode_sensitivity(m, p, lre, lim, dre, dim);
	for (i = 0; i < n3; i++)
		all[i] = i;
	for (j = 0; j < m->nseg; j++)
		if (!(p[m->seg[j].mass] > 0.0) || !isfinite(p[m->seg[j].mass]))
			return BD_ERR_SINGULAR;
	a = calloc((size_t)n * n, sizeof *a);
	if (a == NULL)
		return BD_ERR_NOMEM;
	if (!poles_state_matrix(m, p, all, n3, a)) {
		free(a);
		return BD_ERR_SOLVER;
	}
	/* B(lam) = lam^2 I - lam A22 - A21 = M^-1 (lam^2 M + lam C + K):
	 * a right null vector x gives v = [x; lam x], a left one z gives
	 * u = [(lam I - A22)^H z; z] (poles.h) */
	for (i = 0; i < n3; i++)
		for (j = 0; j < n3; j++) {
			double a21 = a[n3 + i + (size_t)j * n];
			double a22 = a[n3 + i + (size_t)(n3 + j) * n];

			b[i * n3 + j] = (i == j ? lam * lam : 0.0) - lam * a22 -
			    a21;
			norm = fmax(norm, cabs(b[i * n3 + j]));
		}
	clu(b, n3, piv, 1e-300 + 1e-15 * norm);
	for (i = 0; i < n3; i++)
		x[i] = z[i] = 1.0 + 0.1 * i;	/* not orthogonal to either */
	for (it = 0; it < 2; it++) {	/* inverse iteration */
		clu_solve(b, n3, piv, x, 0);
		cnormalise(x, n3);
		clu_solve(b, n3, piv, z, 1);
		cnormalise(z, n3);
	}
	for (i = 0; i < n3; i++) {
		double complex s = conj(lam) * z[i];

		for (j = 0; j < n3; j++)
			s -= a[n3 + j + (size_t)(n3 + i) * n] * z[j];
		u[i] = s;
		u[n3 + i] = z[i];
		v[i] = x[i];
		v[n3 + i] = lam * x[i];
	}
	free(a);
	for (i = 0; i < n; i++)
		den += conj(u[i]) * v[i];
	if (cabs(den) == 0.0)
		return BD_ERR_SOLVER;
	mode_derivatives(m, p, u, v, den, dre, dim);
	return BD_OK;
}

int
poles_sensitivity(const model *m, const double *p, double *re, double *im,
    double *dre, double *dim)
{
	int n3 = rot_ncoord(m), n = 2 * n3, i, j, k, lwork, info, st = BD_OK;
	int all[ROT_MAX_COORD];
	double *a, *wr, *wi, *vl, *vr, *work, wq;
	double complex *u, *v;

	/* every coordinate, reached or not: 6 nseg eigenvalues (poles.h) */
	for (i = 0; i < n3; i++)
		all[i] = i;
	for (j = 0; j < m->nseg; j++)
		if (!(p[m->seg[j].mass] > 0.0) || !isfinite(p[m->seg[j].mass]))
			return BD_ERR_SINGULAR;
	a = calloc((size_t)n * n * 3 + 2 * n, sizeof *a);
	u = malloc(sizeof *u * 2 * (size_t)n);
	if (a == NULL || u == NULL) {
		free(a);
		free(u);
		return BD_ERR_NOMEM;
	}
	v = u + n;
	vl = a + (size_t)n * n;
	vr = vl + (size_t)n * n;
	wr = vr + (size_t)n * n;
	wi = wr + n;
	if (!(m->nrot > 0 ? poles_rot_state_matrix(m, p, all, n3, a) :
	    poles_state_matrix(m, p, all, n3, a))) {
		st = BD_ERR_SOLVER;
		goto out;
	}
	/* the eigenvalues alone by poles_hqr, LAPACK where it fails */
	if (dre == NULL) {
		if (poles_hqr(a, n, wr, wi) == 0) {
			for (k = 0; k < n; k++) {
				re[k] = wr[k];
				im[k] = wi[k];
			}
			goto out;
		}
		memset(a, 0, sizeof *a * (size_t)n * n);
		if (m->nrot > 0)
			poles_rot_state_matrix(m, p, all, n3, a);
		else
			poles_state_matrix(m, p, all, n3, a);
	}
	lwork = -1;
	dgeev_(dre ? "V" : "N", dre ? "V" : "N", &n, a, &n, wr, wi, vl, &n, vr,
	    &n, &wq, &lwork, &info);
	lwork = info == 0 && wq > 4.0 * n ? (int)wq : 4 * n;
	work = malloc(sizeof *work * (size_t)lwork);
	if (work == NULL) {
		st = BD_ERR_NOMEM;
		goto out;
	}
	dgeev_(dre ? "V" : "N", dre ? "V" : "N", &n, a, &n, wr, wi, vl, &n, vr,
	    &n, work, &lwork, &info);
	free(work);
	if (info != 0) {
		st = BD_ERR_SOLVER;
		goto out;
	}
	for (k = 0; k < n; k++) {
		re[k] = wr[k];
		im[k] = wi[k];
	}
	for (k = 0; dre != NULL && k < n; k++) {
		double complex den = 0.0;
		/* LAPACK stores a pair as columns k (real) and k+1
		 * (imaginary part) for the eigenvalue with wi > 0; its
		 * conjugate takes the conjugate vectors. */
		int c0 = k, pair = wi[k] != 0.0, sign = 1;

		if (pair && wi[k] < 0.0) {
			c0 = k - 1;
			sign = -1;
		}
		for (i = 0; i < n; i++) {
			double vli = pair ? vl[i + (size_t)(c0 + 1) * n] : 0.0;
			double vri = pair ? vr[i + (size_t)(c0 + 1) * n] : 0.0;

			u[i] = CMPLX(vl[i + (size_t)c0 * n], sign * vli);
			v[i] = CMPLX(vr[i + (size_t)c0 * n], sign * vri);
			den += conj(u[i]) * v[i];
		}
		if (cabs(den) == 0.0) {
			st = BD_ERR_SOLVER;	/* a defective eigenvalue */
			goto out;
		}
		if (m->nrot > 0) {
			if (rot_sensitivity(m, p, u, v, den, CMPLX(wr[k], wi[k]),
			    dre + (size_t)k * m->np, dim + (size_t)k * m->np) !=
			    0) {
				st = BD_ERR_SOLVER;
				goto out;
			}
			continue;
		}
		mode_derivatives(m, p, u, v, den, dre + (size_t)k * m->np,
		    dim + (size_t)k * m->np);
	}
out:
	free(a);
	free(u);
	return st;
}
