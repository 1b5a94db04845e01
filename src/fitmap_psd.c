/* fitmap_psd.c - FIT_PSD: each K and C is L L^T (fitprob.h), the
 * diagonal of L searched as log L_aa and the rest as L_ab / L_bb; the
 * caps on the diagonals are a penalty. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fitmap.h"

/* The map's state (fp->state): the matrices written as L L^T. */
typedef struct psd_state {
	int nmat;
	int *base;	/* their [x,x] parameter index */
	double *L0;	/* their starting L, 9 each, row-major */
	double *E;	/* K - L L^T at the start when that is round-off,
			   else 0; 9 each */
	double *cap;	/* caps of their diagonal entries, 3 each */
	double *row;	/* np zeros: a row over the parameters, for the
			   caps' Jacobian */
} psd_state;

/* Cholesky of the symmetric part of the 3x3 matrix K (row-major) into L,
 * shifting the diagonal until it succeeds, so any start maps to a nearby
 * positive definite matrix. */
static void
start_cholesky(const double *K, double *L)
{
	double S[9], shift = 0.0, tr;
	int r, c, k, tries;

	for (r = 0; r < 3; r++)
		for (c = 0; c < 3; c++)
			S[3 * r + c] = 0.5 * (K[3 * r + c] + K[3 * c + r]);
	tr = fabs(S[0]) + fabs(S[4]) + fabs(S[8]);
	if (tr == 0.0)
		tr = 1.0;
	for (tries = 0; tries < 40; tries++) {
		int ok = 1;

		memset(L, 0, 9 * sizeof *L);
		for (c = 0; c < 3 && ok; c++) {
			double d = S[4 * c] + shift;
			for (k = 0; k < c; k++)
				d -= L[3 * c + k] * L[3 * c + k];
			if (!(d > 0.0)) {
				ok = 0;
				break;
			}
			L[4 * c] = sqrt(d);
			for (r = c + 1; r < 3; r++) {
				double v = S[3 * r + c];
				for (k = 0; k < c; k++)
					v -= L[3 * r + k] * L[3 * c + k];
				L[3 * r + c] = v / L[4 * c];
			}
		}
		if (ok)
			return;
		shift = shift == 0.0 ? 1e-9 * tr : shift * 10.0;
	}
	memset(L, 0, 9 * sizeof *L);
	L[0] = L[4] = L[8] = sqrt(tr / 3.0);
}

/* The upper bound of diagonal entry a of the matrix at base (t: 0 K,
 * 1 C): its own bound, or the cap of fitprob.h when it has none. */
static double
diag_cap(const model *m, int base, int t, int a)
{
	double hi = m->par[base + 4 * a].hi;

	return hi < HUGE_VAL ? hi : t == 0 ? FITPROB_K_MAX : FITPROB_C_MAX;
}

/* Expands x into p, leaving the current L matrices in L (nmat * 9). */
static void
psd_expand(const fitprob *fp, const double *x, double *p, double *L)
{
	const psd_state *s = fp->state;
	int i, mat, r, c, k;

	fitmap_param_expand(fp, x, p);
	if (s->nmat)
		memcpy(L, s->L0, sizeof *L * 9 * (size_t)s->nmat);
	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		if (v->kind == FITVAR_L && v->a == v->b)
			L[9 * v->mat + 4 * v->a] = exp(x[i]);
	}
	/* an off-diagonal variable is L_ab / L_bb */
	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		if (v->kind == FITVAR_L && v->a != v->b)
			L[9 * v->mat + 3 * v->a + v->b] = x[i] *
			    L[9 * v->mat + 4 * v->b];
	}
	for (mat = 0; mat < s->nmat; mat++) {
		const double *l = L + 9 * mat, *e = s->E + 9 * mat;
		double *K = p + s->base[mat];

		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				double sum = 0.0;
				for (k = 0; k <= (r < c ? r : c); k++)
					sum += l[3 * r + k] * l[3 * c + k];
				K[3 * r + c] = sum + e[3 * r + c];
			}
	}
}

/* Keeps K - L L^T of the start in E where it is round-off (within
 * 1e-12 of the matrix's largest entry), so that the start's variables
 * reproduce its K exactly: at x0, fl(L L^T) + fl(K - fl(L L^T)) = K,
 * the difference being exact between numbers this close (Sterbenz).
 * Elsewhere (a start that is not positive definite, or one whose L has a
 * diagonal entry below the floor) the correction is zero and the start
 * moves to L L^T.  Returns BD_OK or BD_ERR_NOMEM. */
static int
roundoff_correction(fitprob *fp)
{
	psd_state *s = fp->state;
	double *x, *p, *L;
	int mat, j, rc = BD_ERR_NOMEM;

	if (s->nmat == 0)
		return BD_OK;
	x = malloc(sizeof *x * (size_t)(fp->n + 1));
	p = malloc(sizeof *p * (size_t)fp->m->np);
	L = malloc(sizeof *L * 9 * (size_t)s->nmat);
	if (x != NULL && p != NULL && L != NULL) {
		fitmap_start(fp, x);
		psd_expand(fp, x, p, L);
		for (mat = 0; mat < s->nmat; mat++) {
			const double *k0 = fp->p0 + s->base[mat];
			const double *k1 = p + s->base[mat];
			double *e = s->E + 9 * mat, mx = 0.0;
			int ok = 1;

			for (j = 0; j < 9; j++)
				if (fabs(k0[j]) > mx)
					mx = fabs(k0[j]);
			for (j = 0; j < 9; j++) {
				e[j] = k0[j] - k1[j];
				ok &= fabs(e[j]) <= 1e-12 * mx;
			}
			if (!ok)
				memset(e, 0, 9 * sizeof *e);
		}
		rc = BD_OK;
	}
	free(x);
	free(p);
	free(L);
	return rc;
}

/* Adds the variables of the L of the matrix at base (t: 0 K, 1 C) as
 * matrix mat. */
static void
add_matrix(fitprob *fp, int base, int t)
{
	psd_state *s = fp->state;
	const model *m = fp->m;
	int mat = s->nmat++, a, b;

	s->base[mat] = base;
	start_cholesky(fp->p0 + base, s->L0 + 9 * mat);
	for (a = 0; a < 3; a++)
		for (b = 0; b <= a; b++) {
			fitvar v = { FITVAR_L, -1, -1, mat, a, b };

			if (m->par[base + 3 * a + b].frozen &&
			    m->par[base + 3 * b + a].frozen)
				continue;
			/* A positive diagonal keeps L L^T positive definite,
			 * hence every mode damped and the model stable.  The
			 * diagonal is searched as log L_aa, the rest as
			 * L_ab / L_bb: both are scale-free, so the GA's
			 * linear box (x0 -/+ |x0|, and -/+ 1) is sensible.
			 * The caps on K_aa are a penalty, not bounds of
			 * these. */
			if (a == b)
				fitmap_add_var(fp, v, log(t == 0 ?
				    FITPROB_LK_MIN : FITPROB_LC_MIN), HUGE_VAL,
				    0);
			else
				fitmap_add_var(fp, v, -HUGE_VAL, HUGE_VAL, 0);
		}
	for (a = 0; a < 3; a++)
		s->cap[3 * mat + a] = diag_cap(m, base, t, a);
}

static void
psd_free(fitprob *fp)
{
	psd_state *s = fp->state;

	if (s == NULL)
		return;
	free(s->base);
	free(s->L0);
	free(s->E);
	free(s->cap);
	free(s->row);
	free(s);
	fp->state = NULL;
}

static int
psd_alloc(fitprob *fp)
{
	const model *m = fp->m;
	size_t nc = (size_t)m->nconn;
	psd_state *s = calloc(1, sizeof *s);
	int i, a;

	if ((fp->state = s) == NULL)
		return BD_ERR_NOMEM;
	s->base = calloc(2 * nc + 1, sizeof *s->base);
	s->L0 = calloc(18 * nc + 1, sizeof *s->L0);
	s->E = calloc(18 * nc + 1, sizeof *s->E);
	s->cap = calloc(6 * nc + 1, sizeof *s->cap);
	s->row = calloc((size_t)m->np, sizeof *s->row);
	if (!s->base || !s->L0 || !s->E || !s->cap || !s->row)
		return BD_ERR_NOMEM;
	/* the parameters outside K and C as they are */
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];
		fitvar v = { FITVAR_PARAM, i, -1, -1, 0, 0 };

		if (!fitmap_is_matrix(p->kind) && !p->frozen)
			fitmap_add_var(fp, v, p->lo, p->hi, 0);
	}
	for (i = 0; i < m->nconn; i++) {
		int bases[2] = { m->conn[i].k, m->conn[i].c }, t;

		for (t = 0; t < 2; t++) {
			int any = 0;

			for (a = 0; a < 9; a++)
				any |= !m->par[bases[t] + a].frozen;
			if (any)
				add_matrix(fp, bases[t], t);
		}
	}
	fp->ncap = 3 * s->nmat;
	return roundoff_correction(fp);
}

static double
psd_start(const fitprob *fp, int i)
{
	const psd_state *s = fp->state;
	const fitvar *v = &fp->var[i];
	const double *l;

	if (v->kind != FITVAR_L)
		return fitmap_param_start(fp, i);
	l = s->L0 + 9 * v->mat;
	return v->a == v->b ? log(l[4 * v->a]) :
	    l[3 * v->a + v->b] / l[4 * v->b];
}

/* d(row of the full Jacobian)/d L_ab of matrix mat, with
 * dK_rc/dL_ab = delta_ra L_cb + delta_ca L_rb.  The row's entry for
 * parameter i is jrow[i * stride]. */
static double
dk_dl(const fitprob *fp, const double *jrow, size_t stride, const double *L,
    int mat, int a, int b)
{
	const psd_state *s = fp->state;
	const double *l = L + 9 * mat;
	size_t base = (size_t)s->base[mat];
	double d = 0.0;
	int k;

	for (k = 0; k < 3; k++)
		d += jrow[(base + 3 * a + k) * stride] * l[3 * k + b] +
		    jrow[(base + 3 * k + a) * stride] * l[3 * k + b];
	return d;
}

/* A diagonal variable is log L_bb and also scales the off-diagonal
 * variables L_ab = x L_bb of its column. */
static double
psd_chain(const fitprob *fp, const double *jrow, size_t stride,
    const double *L, int v)
{
	const fitvar *fv = &fp->var[v];
	const double *l;
	int a, b, w;
	double d;

	if (fv->kind != FITVAR_L)
		return fitmap_param_chain(fp, jrow, stride, L, v);
	l = L + 9 * fv->mat;
	a = fv->a;
	b = fv->b;
	if (a != b)
		return dk_dl(fp, jrow, stride, L, fv->mat, a, b) * l[4 * b];
	d = dk_dl(fp, jrow, stride, L, fv->mat, b, b) * l[4 * b];
	for (w = 0; w < fp->n; w++) {
		const fitvar *o = &fp->var[w];
		if (o->kind == FITVAR_L && o->mat == fv->mat && o->b == b &&
		    o->a != b)
			d += dk_dl(fp, jrow, stride, L, o->mat, o->a, b) *
			    l[3 * o->a + b];
	}
	return d;
}

/* The GA's box (fitprob_search_box): the soft, lightly damped region. */
static void
psd_box(const fitprob *fp, int i, double *lo, double *hi)
{
	const psd_state *s = fp->state;
	const fitvar *v = &fp->var[i];

	if (v->kind != FITVAR_L)
		return;
	if (v->a != v->b) {
		*lo = -1.0;
		*hi = 1.0;
	} else
		*hi = 0.5 * log(fp->m->par[s->base[v->mat]].kind == PAR_K ?
		    FITPROB_SEARCH_K : FITPROB_SEARCH_C);
	if (*hi < *lo)
		*hi = *lo;
}

/* The caps on the diagonal of every matrix: residuals
 * FITPROB_CAP_W * max(0, K_aa / cap - 1). */
static double
psd_penalty(const fitprob *fp, const double *p, const double *L, double *r,
    double *jac)
{
	const psd_state *s = fp->state;
	double ssq = 0.0, *row = s->row;
	int mat, a, v;

	for (mat = 0; mat < s->nmat; mat++)
		for (a = 0; a < 3; a++) {
			int i = 3 * mat + a, q = s->base[mat] + 4 * a;
			double cap = s->cap[i], g = p[q] / cap - 1.0;
			double ri = g > 0.0 ? FITPROB_CAP_W * g : 0.0;

			ssq += ri * ri;
			if (r != NULL)
				r[i] = ri;
			if (jac == NULL)
				continue;
			/* row: d K_aa / d p, a unit vector */
			row[q] = 1.0;
			for (v = 0; v < fp->n; v++)
				jac[(size_t)i * fp->n + v] = g > 0.0 ?
				    FITPROB_CAP_W / cap * psd_chain(fp, row, 1,
				    L, v) : 0.0;
			row[q] = 0.0;
		}
	return ssq;
}

static char *
psd_name(const fitprob *fp, int i, char *buf, size_t size)
{
	const psd_state *s = fp->state;
	const fitvar *v = &fp->var[i];
	const model_param *p;

	if (v->kind != FITVAR_L)
		return fitmap_param_name(fp, i, buf, size);
	p = &fp->m->par[s->base[v->mat]];
	snprintf(buf, size, "L(%c%d)[%c,%c]", p->kind == PAR_K ? 'K' : 'C',
	    p->owner + 1, axis_letter[v->a], axis_letter[v->b]);
	return buf;
}

/* The caps are a soft penalty, so a fit may end a little above a bound.
 * Brings every such entry back onto its bound by scaling its row and
 * column (D K D with D diagonal and positive keeps K positive
 * semidefinite). */
static int
psd_clamp(const fitprob *fp, double *p)
{
	const psd_state *s = fp->state;
	int mat, a, r, c, changed = 0;

	for (mat = 0; mat < s->nmat; mat++) {
		int base = s->base[mat];
		double d[3];

		for (a = 0; a < 3; a++) {
			double hi = fp->m->par[base + 4 * a].hi;

			d[a] = p[base + 4 * a] > hi && hi > 0.0 ?
			    sqrt(hi / p[base + 4 * a]) : 1.0;
			changed |= d[a] != 1.0;
		}
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++)
				p[base + 3 * r + c] *= d[r] * d[c];
		for (a = 0; a < 3; a++)	/* exactly on the bound */
			if (d[a] != 1.0)
				p[base + 4 * a] = fp->m->par[base + 4 * a].hi;
	}
	return changed;
}

const struct fit_map fitmap_psd = {
	.alloc = psd_alloc,
	.start = psd_start,
	.expand = psd_expand,
	.chain_row = psd_chain,
	.box = psd_box,
	.penalty = psd_penalty,
	.var_name = psd_name,
	.clamp = psd_clamp,
	.free = psd_free,
	.margin = 0.0,
};
