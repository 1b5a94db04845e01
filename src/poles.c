/* poles.c - eigenvalues of the state matrix and passivity checks.
 *
 * With the base fixed, M x'' + C x' + K x = 0 where K and C are assembled
 * like A(s) in response.c (eqs. 4-8): each connection adds its matrix to
 * the diagonal blocks of the segments it touches and subtracts it from the
 * two off-diagonal blocks between them.  The state matrix
 * [0 I; -M^-1 K, -M^-1 C] goes to LAPACK dgeev.
 *
 * A coordinate (a segment along one axis) that no connection reaches, its
 * row and column zero in every connection's K and C, is left out of the
 * state matrix: it is a free mass decoupled from the rest, whose two zero
 * eigenvalues say nothing about the model (a vertical-only model leaves x
 * and y so).  The report names these coordinates instead.
 *
 * Tolerances: an eigenvalue counts as unstable when re > 1e-12 max|lambda|
 * (dgeev is accurate to about DBL_EPSILON times the matrix norm, so this
 * is some thousands of roundings; a looser tolerance would hide clearly
 * growing modes of a model whose stiffest mode is 1e10 rad/s)
 * and as marginal when |re| is within that; a model with a marginal mode
 * (a free mass, an undamped pair) is stable only when poles.h's passivity
 * theorem applies.  A
 * 3x3 matrix is symmetric when |K - K^T| <= 1e-9 max|K| entrywise, and
 * positive semidefinite when the eigenvalues of (K + K^T) / 2 are all
 * >= -1e-9 max|K|. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "poles.h"
#include "rotation.h"
#include "poles_hqr.h"

#define POLES_RTOL 1e-9
#define POLES_EIG_RTOL 1e-12

extern void dgeev_(char *jobvl, char *jobvr, int *n, double *a, int *lda,
    double *wr, double *wi, double *vl, int *ldvl, double *vr, int *ldvr,
    double *work, int *lwork, int *info);
extern void dsyev_(char *jobz, char *uplo, int *n, double *a, int *lda,
    double *w, double *work, int *lwork, int *info);

typedef struct eig {
	double re, im;
} eig;

/* By |im|, then re, then im, so the order is deterministic. */
static int
eig_cmp(const void *pa, const void *pb)
{
	const eig *a = pa, *b = pb;

	if (fabs(a->im) != fabs(b->im))
		return fabs(a->im) < fabs(b->im) ? -1 : 1;
	if (a->re != b->re)
		return a->re < b->re ? -1 : 1;
	if (a->im != b->im)
		return a->im < b->im ? -1 : 1;
	return 0;
}

/* Numbers the coordinates 3 * segment + axis that some connection reaches
 * (a nonzero K or C entry in that axis's row or column, at either end):
 * idx[q] is q's place among them, or -1.  Returns how many there are. */
static int
reached_coords(const model *m, const double *p, int *idx)
{
	int n3 = rot_ncoord(m), i, q, r, c, half, n = 0;

	for (q = 0; q < n3; q++)
		idx[q] = 0;
	/* an angle, and the axis its centre of mass moves along, are held
	 * by the joint (its inertia couples them) */
	for (i = 0; i < m->nrot; i++) {
		idx[3 * m->nseg + i] = 1;
		idx[3 * m->rot[i].seg + ROT_TRANS_AXIS(m->rot[i].axis)] = 1;
	}
	for (i = 0; i < m->nconn; i++) {
		const model_conn *cn = &m->conn[i];

		for (half = 0; half < 2; half++) {
			const double *x = p + (half ? cn->c : cn->k);

			for (r = 0; r < 3; r++)
				for (c = 0; c < 3; c++) {
					if (x[3 * r + c] == 0.0)
						continue;
					idx[3 * cn->to + r] = idx[3 * cn->to + c] = 1;
					if (cn->from >= 0)
						idx[3 * cn->from + r] =
						    idx[3 * cn->from + c] = 1;
				}
		}
	}
	for (q = 0; q < n3; q++)
		idx[q] = idx[q] ? n++ : -1;
	return n;
}

/* Whether the assembled total K (damping 0) or C (damping 1) of m, on the
 * n coordinates that idx numbers, is positive definite: a Cholesky
 * factorisation of its symmetric part succeeds with every pivot above
 * 1e-13 of the largest diagonal entry. */
static int definite(double *a, int n);

static int
assembled_definite(const model *m, const double *p, const int *idx, int n,
    int damping)
{
	int i, r, c, ok;
	double *a = calloc((size_t)n * n + 1, sizeof *a);

	if (a == NULL)
		return 0;
	for (i = 0; i < m->nconn; i++) {
		const model_conn *cn = &m->conn[i];
		const double *x = p + (damping ? cn->c : cn->k);
		int u = cn->from, b = cn->to;

		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				double v = 0.5 * (x[3 * r + c] + x[3 * c + r]);
				int br = idx[3 * b + r], bc = idx[3 * b + c];

				/* a nonzero entry joins reached coordinates */
				if (v == 0.0)
					continue;
				a[br * n + bc] += v;
				if (u < 0)
					continue;
				a[idx[3 * u + r] * n + idx[3 * u + c]] += v;
				a[idx[3 * u + r] * n + bc] -= v;
				a[br * n + idx[3 * u + c]] -= v;
			}
	}
	ok = definite(a, n);
	free(a);
	return ok && n > 0;
}

/* Whether the n x n symmetric a (row-major, overwritten) is positive
 * definite: a Cholesky factorisation succeeds with every pivot above
 * 1e-13 of the largest diagonal entry. */
static int
definite(double *a, int n)
{
	int i, j, k, ok = 1;
	double dmax = 0.0;

	for (i = 0; i < n; i++)
		if (a[i * n + i] > dmax)
			dmax = a[i * n + i];
	for (j = 0; j < n && ok; j++) {
		double d = a[j * n + j];

		for (k = 0; k < j; k++)
			d -= a[j * n + k] * a[j * n + k];
		if (!(d > 1e-13 * dmax)) {
			ok = 0;
			break;
		}
		d = sqrt(d);
		a[j * n + j] = d;
		for (i = j + 1; i < n; i++) {
			double v = a[i * n + j];
			for (k = 0; k < j; k++)
				v -= a[i * n + k] * a[j * n + k];
			a[i * n + j] = v / d;
		}
	}
	return ok;
}

/* Sets *sym and *psd for the row-major 3x3 matrix k (see the file
 * comment for the tolerances). */
static void
check_matrix(const double *k, int *sym, int *psd)
{
	double s[9], w[3], work[16], mx = 0.0;
	int i, j, n = 3, lwork = 16, info;

	for (i = 0; i < 9; i++)
		if (fabs(k[i]) > mx)
			mx = fabs(k[i]);
	*sym = 1;
	for (i = 0; i < 3; i++)
		for (j = 0; j < 3; j++) {
			if (fabs(k[3 * i + j] - k[3 * j + i]) > POLES_RTOL * mx)
				*sym = 0;
			s[3 * i + j] = 0.5 * (k[3 * i + j] + k[3 * j + i]);
		}
	if (!isfinite(mx)) {
		*sym = *psd = 0;
		return;
	}
	dsyev_("N", "U", &n, s, &n, w, work, &lwork, &info);
	*psd = info == 0 && w[0] >= -POLES_RTOL * mx;
}

/* Fills a (column-major, n = 2 n3, zeroed by the caller) with the
 * state matrix [0 I; -M^-1 K, -M^-1 C] of m at p on the n3 coordinates
 * that idx numbers (idx[q] < 0: left out).  Returns 0 when an entry is
 * not finite, else 1.  The masses must be positive. */
static int
state_matrix(const model *m, const double *p, const int *idx, int n3,
    double *a)
{
	int n = 2 * n3, i, j, q, rr, cc;

	/* column-major: a[row + col * n]; top right is I */
	for (i = 0; i < n3; i++)
		a[i + (size_t)(n3 + i) * n] = 1.0;
	for (i = 0; i < m->nconn; i++) {
		const model_conn *c = &m->conn[i];
		int u = c->from, b = c->to, half;

		for (half = 0; half < 2; half++) {
			const double *x = p + (half ? c->c : c->k);
			int off = half ? n3 : 0;

			for (rr = 0; rr < 3; rr++)
				for (cc = 0; cc < 3; cc++) {
					double val = x[3 * rr + cc];
					size_t br, bc, ur, uc;

					/* a nonzero entry joins reached
					 * coordinates */
					if (val == 0.0)
						continue;
					/* rows n3.. hold -K and -C (divided
					 * by the mass below) */
					br = n3 + idx[3 * b + rr];
					bc = off + idx[3 * b + cc];
					a[br + bc * n] -= val;
					if (u < 0)
						continue;
					ur = n3 + idx[3 * u + rr];
					uc = off + idx[3 * u + cc];
					a[ur + uc * n] -= val;
					a[ur + bc * n] += val;
					a[br + uc * n] += val;
				}
		}
	}
	for (q = 0; q < 3 * m->nseg; q++) {
		double mi = p[m->seg[q / 3].mass];

		if (idx[q] < 0)
			continue;
		for (j = 0; j < n; j++)
			a[n3 + idx[q] + (size_t)j * n] /= mi;
	}
	for (i = 0; i < n * n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

int
poles_count(const model *m)
{
	return 2 * rot_ncoord(m);
}

/* The total M, C and K of a model with rotations (rotation.h, the base
 * fixed, loss factors left out) on the nq coordinates that idx numbers,
 * into mm, cc, kk (nq x nq, row-major).  Returns 0, or -1 out of
 * memory. */
static int
rot_totals(const model *m, const double *p, const int *idx, int nq,
    double *mm, double *cc, double *kk)
{
	int nc = rot_ncoord(m), nt, i;
	rot_term *t = malloc(sizeof *t * (size_t)(rot_max_terms(m) + 1));

	if (t == NULL)
		return -1;
	memset(mm, 0, sizeof *mm * (size_t)nq * nq);
	memset(cc, 0, sizeof *cc * (size_t)nq * nq);
	memset(kk, 0, sizeof *kk * (size_t)nq * nq);
	nt = rot_system_terms(m, p, t);
	for (i = 0; i < nt; i++) {
		int r, c;

		if (t[i].col >= nc || (r = idx[t[i].row]) < 0 ||
		    (c = idx[t[i].col]) < 0)
			continue;
		mm[r * nq + c] += t[i].m;
		cc[r * nq + c] += t[i].c;
		kk[r * nq + c] += t[i].k;
	}
	free(t);
	return 0;
}

/* Solves a x = b in place for nr right-hand sides (a n x n, b n x nr,
 * both row-major) by Gaussian elimination with partial pivoting.
 * Returns 0, or -1 when a is singular. */
static int
real_solve(double *a, double *b, int n, int nr)
{
	int i, j, k;

	for (k = 0; k < n; k++) {
		int pv = k;

		for (i = k + 1; i < n; i++)
			if (fabs(a[i * n + k]) > fabs(a[pv * n + k]))
				pv = i;
		if (!(fabs(a[pv * n + k]) > 0.0))
			return -1;
		for (j = 0; j < n && pv != k; j++) {
			double t = a[k * n + j];
			a[k * n + j] = a[pv * n + j];
			a[pv * n + j] = t;
		}
		for (j = 0; j < nr && pv != k; j++) {
			double t = b[k * nr + j];
			b[k * nr + j] = b[pv * nr + j];
			b[pv * nr + j] = t;
		}
		for (i = k + 1; i < n; i++) {
			double f = a[i * n + k] / a[k * n + k];

			for (j = k + 1; j < n; j++)
				a[i * n + j] -= f * a[k * n + j];
			for (j = 0; j < nr; j++)
				b[i * nr + j] -= f * b[k * nr + j];
		}
	}
	for (k = n - 1; k >= 0; k--)
		for (j = 0; j < nr; j++) {
			double v = b[k * nr + j];

			for (i = k + 1; i < n; i++)
				v -= a[k * n + i] * b[i * nr + j];
			b[k * nr + j] = v / a[k * n + k];
		}
	return 0;
}

/* As state_matrix, for a model with rotations: M is not diagonal, so
 * the lower rows are -M^-1 [K C] from a solve.  Returns 1, or 0 when an
 * entry is not finite, M is singular or memory runs out. */
static int
rot_state_matrix(const model *m, const double *p, const int *idx, int n3,
    double *a)
{
	int n = 2 * n3, i, j, ok = 1;
	double *mm = malloc(sizeof *mm * (5 * (size_t)n3 * n3 + 1));
	double *cc = mm + (size_t)n3 * n3, *kk = cc + (size_t)n3 * n3;
	double *x = kk + (size_t)n3 * n3;

	if (mm == NULL || rot_totals(m, p, idx, n3, mm, cc, kk) != 0) {
		free(mm);
		return 0;
	}
	/* x = [K C], n3 x 2 n3; kk and cc are overwritten below */
	for (i = 0; i < n3; i++)
		for (j = 0; j < n3; j++) {
			x[i * n + j] = kk[i * n3 + j];
			x[i * n + n3 + j] = cc[i * n3 + j];
		}
	if (real_solve(mm, x, n3, n) != 0)
		ok = 0;
	for (i = 0; ok && i < n3; i++) {
		a[i + (size_t)(n3 + i) * n] = 1.0;
		for (j = 0; j < n; j++)
			a[n3 + i + (size_t)j * n] = -x[i * n + j];
	}
	for (i = 0; ok && i < n * n; i++)
		if (!isfinite(a[i]))
			ok = 0;
	free(mm);
	return ok;
}

/* Passivity and the theorem's definiteness for a model with rotations:
 * every Kr and Cr not negative and the total K, gravity included,
 * positive semidefinite (*psd); K and C positive definite (*def). */
static void
rot_passive(const model *m, const double *p, const int *idx, int n3,
    int *psd, int *def)
{
	double *mm = malloc(sizeof *mm * (3 * (size_t)n3 * n3 + 1) +
	    sizeof *mm * (size_t)(4 * n3 + 16));
	double *cc, *kk, *w, *work, mx = 0.0;
	int i, lwork = 3 * n3 + 16, info, n = n3;

	*psd = *def = 0;
	if (mm == NULL)
		return;
	cc = mm + (size_t)n3 * n3;
	kk = cc + (size_t)n3 * n3;
	w = kk + (size_t)n3 * n3;
	work = w + n3;
	if (n3 > 0 && rot_totals(m, p, idx, n3, mm, cc, kk) == 0) {
		*psd = 1;
		for (i = 0; i < m->nrot; i++)
			if (p[m->rot[i].kr] < 0.0 || p[m->rot[i].cr] < 0.0)
				*psd = 0;
		for (i = 0; i < n3 * n3; i++)
			mx = fmax(mx, fabs(kk[i]));
		/* mm: a copy of K for the eigenvalues */
		memcpy(mm, kk, sizeof *mm * (size_t)n3 * n3);
		dsyev_("N", "U", &n, mm, &n, w, work, &lwork, &info);
		if (info != 0 || w[0] < -POLES_RTOL * mx)
			*psd = 0;
		*def = definite(kk, n3) && definite(cc, n3);
	}
	free(mm);
}

int
poles_compute(const model *m, const double *p, poles_report *r,
    bd_error *err)
{
	double *v = NULL, *a = NULL, *wr, *wi, *work, wq, mx;
	int idx[ROT_MAX_COORD], rpsd = 1, rdef = 1;
	int n3, n, i, j, q, lwork, info, st = BD_OK;
	eig *e = NULL;

	memset(r, 0, sizeof *r);
	if (m->nseg < 1)
		return bd_fail(err, BD_ERR_INVAL, "the model has no segments");
	if (p == NULL) {
		v = malloc(MODEL_MAX_PARAM * sizeof *v);
		if (v == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		model_get_values(m, v);
		p = v;
	}
	for (j = 0; j < m->nseg; j++)
		if (!(p[m->seg[j].mass] > 0.0) || !isfinite(p[m->seg[j].mass])) {
			st = bd_fail(err, BD_ERR_SINGULAR,
			    "segment '%s' has mass %g: the mass matrix is "
			    "singular", m->seg[j].name, p[m->seg[j].mass]);
			goto out;
		}
	n3 = reached_coords(m, p, idx);
	for (q = 0; q < 3 * m->nseg; q++)
		if (idx[q] < 0)
			r->unconstrained[r->nunconstrained++] = q;
	n = 2 * n3;
	a = calloc((size_t)n * n + 2 * n + 1, sizeof *a);
	e = malloc((n + 1) * sizeof *e);
	if (a == NULL || e == NULL) {
		st = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	wr = a + (size_t)n * n;
	wi = wr + n;
	if (!(m->nrot > 0 ? rot_state_matrix(m, p, idx, n3, a) :
	    state_matrix(m, p, idx, n3, a))) {
		st = bd_fail(err, BD_ERR_SOLVER,
		    "the state matrix has non-finite entries");
		goto out;
	}
	if (n > 0) {
		lwork = -1;
		dgeev_("N", "N", &n, a, &n, wr, wi, NULL, &n, NULL, &n, &wq,
		    &lwork, &info);
		lwork = info == 0 && wq > 4.0 * n ? (int)wq : 4 * n;
		work = malloc(lwork * sizeof *work);
		if (work == NULL) {
			st = bd_fail(err, BD_ERR_NOMEM, "out of memory");
			goto out;
		}
		dgeev_("N", "N", &n, a, &n, wr, wi, NULL, &n, NULL, &n, work,
		    &lwork, &info);
		free(work);
		if (info != 0) {
			st = bd_fail(err, BD_ERR_SOLVER,
			    "the eigenvalue solver failed (dgeev info %d)",
			    info);
			goto out;
		}
	}
	mx = 0.0;
	for (i = 0; i < n; i++) {
		e[i].re = wr[i];
		e[i].im = wi[i];
		if (hypot(wr[i], wi[i]) > mx)
			mx = hypot(wr[i], wi[i]);
	}
	qsort(e, n, sizeof *e, eig_cmp);
	r->n = n;
	for (i = 0; i < n; i++) {
		r->re[i] = e[i].re;
		r->im[i] = e[i].im;
		if (e[i].re > POLES_EIG_RTOL * mx)
			r->nunstable++;
		else if (!(e[i].re < -POLES_EIG_RTOL * mx))
			r->nmarginal++;
	}
	r->passive = 1;
	for (i = 0; i < m->nconn; i++) {
		check_matrix(p + m->conn[i].k, &r->k_symmetric[i], &r->k_psd[i]);
		check_matrix(p + m->conn[i].c, &r->c_symmetric[i], &r->c_psd[i]);
		if (!(r->k_symmetric[i] && r->k_psd[i] && r->c_symmetric[i] &&
		    r->c_psd[i]))
			r->passive = 0;
	}
	/* A model that no connection holds at all is not stable: nothing
	 * in it is shown to come back to rest. */
	if (m->nrot > 0) {
		rot_passive(m, p, idx, n3, &rpsd, &rdef);
		r->passive = r->passive && rpsd;
	}
	r->certified = r->passive && r->nunstable == 0 && (m->nrot > 0 ?
	    rdef : assembled_definite(m, p, idx, n3, 0) &&
	    assembled_definite(m, p, idx, n3, 1));
	r->stable = n > 0 && (r->certified ||
	    (r->nunstable == 0 && r->nmarginal == 0));
out:
	free(v);
	free(a);
	free(e);
	return st;
}

const char *const poles_class_names[] = {
	"passive", "stable, not passive", "unstable"
};

void
poles_summarise(const poles_report *r, poles_summary *s)
{
	int i;

	s->cls = !r->stable ? POLES_UNSTABLE : r->passive ? POLES_PASSIVE :
	    POLES_STABLE;
	s->zeta_min = HUGE_VAL;
	s->zeta_min_hz = s->slow_hz = 0.0;
	s->slow_re = -HUGE_VAL;
	for (i = 0; i < r->n; i++) {
		double w = hypot(r->re[i], r->im[i]);
		double z = w > 0.0 ? 0.0 - r->re[i] / w : 0.0;

		if (z < s->zeta_min) {
			s->zeta_min = z;
			s->zeta_min_hz = fabs(r->im[i]) / (2.0 * M_PI);
		}
		if (r->re[i] > s->slow_re) {
			s->slow_re = r->re[i];
			s->slow_hz = fabs(r->im[i]) / (2.0 * M_PI);
		}
	}
}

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
	if (rot_totals(m, p, all, n3, mm, cc, kk) != 0) {
		free(mm);
		return -1;
	}
	/* z = M^-1 u2, real and imaginary parts as two right-hand sides */
	for (i = 0; i < n3; i++) {
		z[2 * i] = creal(u[n3 + i]);
		z[2 * i + 1] = cimag(u[n3 + i]);
	}
	if (real_solve(mm, z, n3, 2) != 0) {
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
	if (!state_matrix(m, p, all, n3, a)) {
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
	if (!(m->nrot > 0 ? rot_state_matrix(m, p, all, n3, a) :
	    state_matrix(m, p, all, n3, a))) {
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
			rot_state_matrix(m, p, all, n3, a);
		else
			state_matrix(m, p, all, n3, a);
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
