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
#include "poles_int.h"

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
int
poles_state_matrix(const model *m, const double *p, const int *idx, int n3,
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
int
poles_rot_totals(const model *m, const double *p, const int *idx, int nq,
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
int
poles_real_solve(double *a, double *b, int n, int nr)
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
int
poles_rot_state_matrix(const model *m, const double *p, const int *idx, int n3,
    double *a)
{
	int n = 2 * n3, i, j, ok = 1;
	double *mm = malloc(sizeof *mm * (5 * (size_t)n3 * n3 + 1));
	double *cc = mm + (size_t)n3 * n3, *kk = cc + (size_t)n3 * n3;
	double *x = kk + (size_t)n3 * n3;

	if (mm == NULL || poles_rot_totals(m, p, idx, n3, mm, cc, kk) != 0) {
		free(mm);
		return 0;
	}
	/* x = [K C], n3 x 2 n3; kk and cc are overwritten below */
	for (i = 0; i < n3; i++)
		for (j = 0; j < n3; j++) {
			x[i * n + j] = kk[i * n3 + j];
			x[i * n + n3 + j] = cc[i * n3 + j];
		}
	if (poles_real_solve(mm, x, n3, n) != 0)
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
	if (n3 > 0 && poles_rot_totals(m, p, idx, n3, mm, cc, kk) == 0) {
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
	if (!(m->nrot > 0 ? poles_rot_state_matrix(m, p, idx, n3, a) :
	    poles_state_matrix(m, p, idx, n3, a))) {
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
