/* fitprob.c - variables, constraints, residuals and objective values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "fitprob.h"
#include "noise.h"
#include "poles.h"
#include "util.h"

static int
is_matrix_kind(int kind)
{
	return kind == PAR_K || kind == PAR_C;
}

/* Index of the [x,x] entry of the matrix parameter i belongs to. */
static int
matrix_base(const model *m, int i)
{
	const model_param *p = &m->par[i];
	const model_conn *c = &m->conn[p->owner];

	return p->kind == PAR_K ? c->k : c->c;
}

/* Cholesky of the symmetric part of the 3x3 matrix K (row-major) into L,
 * shifting the diagonal until it succeeds, so any start maps to a nearby
 * positive definite matrix.  Off-diagonal entries marked frozen-zero in
 * keep_zero stay zero. */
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

static void expand_L(const fitprob *fp, const double *x, double *p,
    double *L);
static double chain(const fitprob *fp, const double *jrow, size_t stride,
    const double *L, int v);
static double cap_penalty(const fitprob *fp, const double *p,
    const double *L, double *r, double *jac, double *row);

/* Keeps K - L L^T of the start in mat_E where it is round-off (within
 * 1e-12 of the matrix's largest entry), so that the start's variables
 * reproduce its K exactly: at x0, fl(L L^T) + fl(K - fl(L L^T)) = K,
 * the difference being exact between numbers this close (Sterbenz).
 * Elsewhere (a start that is not positive definite, or one whose L has a
 * diagonal entry below the floor) the correction is zero and the start
 * moves to L L^T. */
static void
roundoff_correction(fitprob *fp)
{
	double *x, *p, *L;
	int mat, j;

	if (fp->nmat == 0)
		return;
	x = malloc(sizeof *x * (size_t)(fp->n + 1));
	p = malloc(sizeof *p * (size_t)fp->m->np);
	L = malloc(sizeof *L * 9 * (size_t)fp->nmat);
	if (x != NULL && p != NULL && L != NULL) {
		fitprob_start(fp, x);
		expand_L(fp, x, p, L);
		for (mat = 0; mat < fp->nmat; mat++) {
			const double *k0 = fp->p0 + fp->mat_base[mat];
			const double *k1 = p + fp->mat_base[mat];
			double *e = fp->mat_E + 9 * mat, mx = 0.0;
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
	}
	free(x);
	free(p);
	free(L);
}

static int
add_var(fitprob *fp, fitvar v, double lo, double hi, int logscale)
{
	fp->var[fp->n] = v;
	fp->lo[fp->n] = lo;
	fp->hi[fp->n] = hi;
	fp->logscale[fp->n] = logscale;
	return fp->n++;
}

static int
setup_vars(fitprob *fp)
{
	const model *m = fp->m;
	int i, a, b;

	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];
		fitvar v = { 0, i, -1, -1, 0, 0 };

		if (is_matrix_kind(p->kind) && fp->constraint == FIT_PSD)
			continue;
		if (is_matrix_kind(p->kind) && fp->constraint == FIT_SYMMETRIC &&
		    p->row != p->col) {
			if (p->row > p->col || p->frozen)
				continue;
			v.kind = 1;
			v.q = matrix_base(m, i) + 3 * p->col + p->row;
		} else if (p->frozen)
			continue;
		add_var(fp, v, p->lo, p->hi, is_matrix_kind(p->kind));
	}
	if (fp->constraint != FIT_PSD)
		return BD_OK;
	for (i = 0; i < m->nconn; i++) {
		int bases[2] = { m->conn[i].k, m->conn[i].c }, t;

		for (t = 0; t < 2; t++) {
			int base = bases[t], any = 0, mat;

			for (a = 0; a < 9; a++)
				any |= !m->par[base + a].frozen;
			if (!any)
				continue;
			mat = fp->nmat++;
			fp->mat_base[mat] = base;
			start_cholesky(fp->p0 + base, fp->mat_L + 9 * mat);
			for (a = 0; a < 3; a++)
				for (b = 0; b <= a; b++) {
					fitvar v = { 2, -1, -1, mat, a, b };

					if (m->par[base + 3 * a + b].frozen &&
					    m->par[base + 3 * b + a].frozen)
						continue;
					/* A positive diagonal keeps L L^T
					 * positive definite, hence every mode
					 * damped and the model stable.  The
					 * diagonal is searched as log L_aa,
					 * the rest as L_ab / L_bb: both are
					 * scale-free, so the GA's linear box
					 * (x0 -/+ |x0|, and -/+ 1) is
					 * sensible.  The caps on K_aa are a
					 * penalty, not bounds of these. */
					if (a == b)
						add_var(fp, v, log(t == 0 ?
						    FITPROB_LK_MIN :
						    FITPROB_LC_MIN), HUGE_VAL, 0);
					else
						add_var(fp, v, -HUGE_VAL,
						    HUGE_VAL, 0);
				}
			for (a = 0; a < 3; a++)
				fp->mat_cap[3 * mat + a] = diag_cap(m, base, t,
				    a);
		}
	}
	roundoff_correction(fp);
	return BD_OK;
}

int
fitprob_objective_auto(const table *t)
{
	int ch, stht = 0, apms = 0, sd = 0;

	for (ch = 0; ch < CH_COUNT; ch++) {
		if (t == NULL || table_count(t, ch) == 0)
			continue;
		*(ch < CH_APMS_X ? &stht : &apms) = 1;
		sd |= t->sd[ch] != NULL || t->ph_sd[ch] != NULL;
		/* a channel whose noise cannot be told (too few values, or
		 * all of them zero) leaves the paper's sum */
		if (t->sd[ch] == NULL &&
		    isnan(noise_relative(t->freq, t->val[ch], t->n)))
			return FIT_OBJ_SUM;
	}
	return sd || (stht && apms) ? FIT_OBJ_NOISE : FIT_OBJ_SUM;
}

int
fitprob_weighted_check(const table *t, bd_error *err)
{
	char cols[CH_COUNT * 16] = "";
	int ch, n = 0;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0 && t->sd[ch] == NULL) {
			size_t len = strlen(cols);

			snprintf(cols + len, sizeof cols - len, "%s%s_sd",
			    n++ ? ", " : "", channel_name(ch));
		}
	if (n == 0)
		return BD_OK;
	return bd_fail(err, BD_ERR_INVAL, "objective weighted needs standard "
	    "deviations: the data have no %s column%s", cols, n > 1 ? "s" : "");
}

double
fitprob_phase_weight(double y, double ph, double ph_sd, double wy,
    int objective)
{
	if (isnan(ph) || isnan(y))
		return 0.0;
	if (ph_sd > 0.0 && objective != FIT_OBJ_SUM)
		return 180.0 / (M_PI * ph_sd);
	return y * wy;
}

/* Fills fp->wk, the weight of each measured value. */
static int
setup_weights(fitprob *fp, bd_error *err)
{
	const table *t = fp->t;
	const int nf = t->n;
	double *sigma = NULL;
	int ch, k;

	if (fp->objective == FIT_OBJ_NOISE) {
		sigma = malloc(sizeof *sigma * CH_COUNT * (size_t)nf);
		if (sigma == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		noise_sigma(t, sigma, fp->noise_c);
	} else
		for (ch = 0; ch < CH_COUNT; ch++)
			fp->noise_c[ch] = NAN;
	if (fp->objective == FIT_OBJ_WEIGHTED &&
	    fitprob_weighted_check(t, err) != BD_OK) {
		free(sigma);
		return BD_ERR_INVAL;
	}
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!fp->have[ch])
			continue;
		if (fp->objective == FIT_OBJ_NOISE && t->sd[ch] == NULL &&
		    isnan(fp->noise_c[ch])) {
			free(sigma);
			return bd_fail(err, BD_ERR_INVAL, "objective noise: "
			    "%s has too few values to estimate its noise "
			    "(give a %s_sd column, or use objective sum)",
			    channel_name(ch), channel_name(ch));
		}
		for (k = 0; k < nf; k++) {
			double w = 1.0, y = t->val[ch][k];

			if (isnan(y))
				w = 0.0;
			else if (fp->objective == FIT_OBJ_WEIGHTED)
				w = t->sd[ch][k] > 0.0 ? 1.0 / t->sd[ch][k] :
				    0.0;
			else if (fp->objective == FIT_OBJ_NOISE)
				w = sigma[ch * nf + k] > 0.0 ? 1.0 /
				    sigma[ch * nf + k] : 0.0;
			fp->wk[ch * nf + k] = w;
		}
	}
	free(sigma);
	/* the phases' (fitprob.h): 1 / phase sd, or |y| times the modulus
	 * weight */
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; fp->have_ph[ch] && k < nf; k++) {
			double w = fitprob_phase_weight(t->val[ch][k],
			    t->ph[ch][k], t->ph_sd[ch] ? t->ph_sd[ch][k] : NAN,
			    fp->wk[ch * nf + k], fp->objective);

			fp->wk[(CH_COUNT + ch) * nf + k] = w;
			fp->ph_meas[ch * nf + k] = w > 0.0 ? util_wrap_angle(
			    t->ph[ch][k] * (M_PI / 180.0)) : NAN;
		}
	return BD_OK;
}

static int
setup_residuals(fitprob *fp, bd_error *err)
{
	const table *t = fp->t;
	int ch, k, n = 0, rc;

	if ((rc = setup_weights(fp, err)) != BD_OK)
		return rc;
	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL && !(fp->jstar[ch] > 0.0))
			return bd_fail(err, BD_ERR_INVAL, "objective global "
			    "needs J* for %s", channel_name(ch));
		for (k = 0; k < t->n; k++)
			n += fp->wk[ch * t->n + k] > 0.0;
	}
	if (fp->objective == FIT_OBJ_GLOBAL) {
		n = 0;
		for (ch = 0; ch < CH_COUNT; ch++)
			n += fp->have[ch];
	}
	fp->res_ch = malloc(sizeof(int) * (size_t)(n + 1));
	fp->res_k = malloc(sizeof(int) * (size_t)(n + 1));
	fp->res_w = malloc(sizeof(double) * (size_t)(n + 1));
	if (!fp->res_ch || !fp->res_k || !fp->res_w)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	fp->nres = 0;
	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL) {
			fp->res_ch[fp->nres] = ch;
			fp->res_k[fp->nres] = -1;
			fp->res_w[fp->nres++] = 1.0 / fp->jstar[ch];
			continue;
		}
		for (k = 0; k < t->n; k++) {
			double w = fp->wk[ch * t->n + k];

			if (!(w > 0.0))
				continue;
			fp->res_ch[fp->nres] = ch;
			fp->res_k[fp->nres] = k;
			fp->res_w[fp->nres++] = w;
		}
	}
	return BD_OK;
}

int
fitprob_init(fitprob *fp, const model *m, const table *t, int constraint,
    int objective, int channel, const double *jstar, bd_error *err)
{
	int ch, i, nf, rc, any = 0;
	size_t np;

	memset(fp, 0, sizeof *fp);
	fp->m = m;
	fp->t = t;
	fp->constraint = constraint;
	fp->channel = channel;
	if (t == NULL || t->n == 0)
		return bd_fail(err, BD_ERR_NODATA, "no data loaded");
	if (objective == FIT_OBJ_AUTO)
		objective = fitprob_objective_auto(t);
	fp->objective = objective;
	for (ch = 0; ch < CH_COUNT; ch++) {
		fp->jstar[ch] = jstar ? jstar[ch] : 0.0;
		fp->have[ch] = table_count(t, ch) > 0 &&
		    (objective != FIT_OBJ_CHANNEL || ch == channel);
		fp->have_ph[ch] = fp->have[ch] && table_count_phase(t, ch) > 0
		    && objective != FIT_OBJ_CHANNEL &&
		    objective != FIT_OBJ_GLOBAL;
		fp->phmask |= fp->have_ph[ch] ? 1u << ch : 0;
		any |= fp->have[ch];
	}
	if (!any)
		return bd_fail(err, BD_ERR_NODATA, objective == FIT_OBJ_CHANNEL
		    ? "no data for %s" : "the data has no channel%s",
		    objective == FIT_OBJ_CHANNEL ? channel_name(channel) : "");
	np = (size_t)m->np;
	nf = t->n;
#ifdef _OPENMP
	fp->nthreads = omp_get_max_threads();
#else
	fp->nthreads = 1;
#endif
	fp->var = calloc(np, sizeof *fp->var);
	fp->lo = calloc(np, sizeof *fp->lo);
	fp->hi = calloc(np, sizeof *fp->hi);
	fp->logscale = calloc(np, sizeof *fp->logscale);
	fp->p0 = calloc(np, sizeof *fp->p0);
	fp->mat_base = calloc(2 * (size_t)m->nconn + 1, sizeof *fp->mat_base);
	fp->mat_L = calloc(18 * (size_t)m->nconn + 1, sizeof *fp->mat_L);
	fp->mat_E = calloc(18 * (size_t)m->nconn + 1, sizeof *fp->mat_E);
	fp->mat_cap = calloc(6 * (size_t)m->nconn + 1, sizeof *fp->mat_cap);
	fp->ws = calloc((size_t)fp->nthreads, sizeof *fp->ws);
	fp->scratch_p = calloc(np * (size_t)fp->nthreads, sizeof(double));
	fp->scratch_out = calloc((size_t)(CH_COUNT * nf * fp->nthreads),
	    sizeof(double));
	fp->scratch_ph = calloc((size_t)(CH_COUNT * nf * fp->nthreads),
	    sizeof(double));
	fp->scratch_L = calloc((18 * (size_t)m->nconn + 1) *
	    (size_t)fp->nthreads, sizeof(double));
	if (fp->phmask)
		fp->jac_ph = calloc((size_t)(CH_COUNT * nf) * np,
		    sizeof(double));
	fp->wk = calloc((size_t)(2 * CH_COUNT * nf), sizeof(double));
	fp->ph_meas = calloc((size_t)(CH_COUNT * nf), sizeof(double));
	if (!fp->var || !fp->lo || !fp->hi || !fp->logscale || !fp->p0 ||
	    !fp->mat_base || !fp->mat_L || !fp->mat_E || !fp->mat_cap ||
	    !fp->ws || !fp->scratch_p || !fp->scratch_out || !fp->scratch_L ||
	    !fp->scratch_ph || (fp->phmask && !fp->jac_ph) || !fp->wk ||
	    !fp->ph_meas) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	for (i = 0; i < fp->nthreads; i++)
		if ((fp->ws[i] = response_alloc(m, nf)) == NULL) {
			fitprob_free(fp);
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		}
	model_get_values(m, fp->p0);
	if (constraint == FIT_SYMMETRIC)
		/* Free pairs start from their mean. */
		for (i = 0; i < m->np; i++) {
			const model_param *p = &m->par[i];
			if (is_matrix_kind(p->kind) && p->row < p->col &&
			    !p->frozen) {
				int q = matrix_base(m, i) + 3 * p->col + p->row;
				fp->p0[i] = fp->p0[q] = 0.5 * (fp->p0[i] +
				    fp->p0[q]);
			}
		}
	setup_vars(fp);
	if (fp->n == 0) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_INVAL, "no free parameters "
		    "(see 'thaw')");
	}
	rc = setup_residuals(fp, err);
	if (rc != BD_OK) {
		fitprob_free(fp);
		return rc;
	}
	fp->ndata = fp->nres;
	fp->ncap = 3 * fp->nmat;
	fitprob_set_margin(fp, 0.0, 0);
	return BD_OK;
}

void
fitprob_set_margin(fitprob *fp, double zeta, int resolved)
{
	if (fp->constraint == FIT_STABLE && !(zeta > 0.0))
		zeta = FITPROB_STABLE_ZETA;
	fp->margin = zeta > 0.0 ? zeta : 0.0;
	fp->resolved = resolved && fp->t->n >= 2;
	fp->nstab = fp->margin > 0.0 || fp->resolved ? poles_count(fp->m) : 0;
	fp->nres = fp->ndata + fp->ncap + fp->nstab;
}

/* The decay rate that resolved asks of a mode of damped frequency f
 * (Hz): pi Delta(f) inside the band of the data (fitprob.h), into *ask,
 * and its derivative with respect to f into *dask. */
static void
resolved_ask(const fitprob *fp, double f, double *ask, double *dask)
{
	const double *x = fp->t->freq;
	int n = fp->t->n, i;
	double d, dd = 0.0, w = 1.0, dw = 0.0;
	double lo = x[0], hi = x[n - 1], d0 = x[1] - x[0];
	double d1 = x[n - 1] - x[n - 2];

	/* the spacing, linear between the middles of the intervals */
	if (n == 2 || f <= 0.5 * (x[0] + x[1]))
		d = d0;
	else if (f >= 0.5 * (x[n - 2] + x[n - 1]))
		d = d1;
	else {
		for (i = 1; i + 1 < n && f > 0.5 * (x[i] + x[i + 1]); i++)
			;
		{
			double m0 = 0.5 * (x[i - 1] + x[i]);
			double m1 = 0.5 * (x[i] + x[i + 1]);
			double s0 = x[i] - x[i - 1], s1 = x[i + 1] - x[i];

			dd = (s1 - s0) / (m1 - m0);
			d = s0 + dd * (f - m0);
		}
	}
	/* the ramps outside the band */
	if (f < lo - d0 || f > hi + d1)
		w = 0.0;
	else if (f < lo) {
		w = 1.0 - (lo - f) / d0;
		dw = 1.0 / d0;
	} else if (f > hi) {
		w = 1.0 - (f - hi) / d1;
		dw = -1.0 / d1;
	}
	*ask = M_PI * d * w;
	*dask = M_PI * (dd * w + d * dw);
}

/* The stability penalty at the parameters p: its residuals into r
 * (nstab), and, when jac is not NULL, their rows over the variables
 * (nstab x n) through the mapping of each variable (L is expand_L's).
 * Returns the sum of squares, or HUGE_VAL when the eigenvalues cannot be
 * computed. */
static double
stability_penalty(const fitprob *fp, const double *p, const double *L,
    double *r, double *jac)
{
	const int np = fp->m->np, ne = fp->nstab;
	double re[POLES_MAX], im[POLES_MAX], gap[POLES_MAX], ssq = 0.0;
	double dask[POLES_MAX];
	int byband[POLES_MAX];
	double *dre = NULL, *dim = NULL;
	int order[POLES_MAX], j, k, v, rc;

	if (jac != NULL) {
		dre = malloc(sizeof *dre * 2 * (size_t)ne * (size_t)np);
		if (dre == NULL)
			return HUGE_VAL;
		dim = dre + (size_t)ne * np;
	}
	rc = poles_sensitivity(fp->m, p, re, im, dre, dim);
	/* Residual j is the j-th largest: the order of LAPACK's eigenvalues
	 * may change from one point to the next, the sorted values are
	 * continuous. */
	for (k = 0; rc == BD_OK && k < ne; k++) {
		double ask = fp->margin * hypot(re[k], im[k]), band = 0.0;

		byband[k] = 0;
		dask[k] = 0.0;
		if (fp->resolved && im[k] != 0.0)
			resolved_ask(fp, fabs(im[k]) / (2.0 * M_PI), &band,
			    &dask[k]);
		if (band > ask) {
			ask = band;
			byband[k] = 1;
		}
		gap[k] = re[k] + ask + FITPROB_STABLE_RATE;
		order[k] = k;
	}
	for (k = 1; rc == BD_OK && k < ne; k++) {
		int j = k, t = order[k];

		for (; j > 0 && gap[order[j - 1]] < gap[t]; j--)
			order[j] = order[j - 1];
		order[j] = t;
	}
	for (j = 0; rc == BD_OK && j < ne; j++) {
		int k = order[j];
		double w = hypot(re[k], im[k]), g = gap[k], rk = 0.0;
		if (g > 0.0)
			rk = FITPROB_STABLE_W * g;
		if (r != NULL)
			r[j] = rk;
		ssq += rk * rk;
		if (jac == NULL)
			continue;
		for (v = 0; v < fp->n; v++) {
			double dr = 0.0;

			if (g > 0.0) {
				double drv = chain(fp, dre + (size_t)k * np, 1, L,
				    v);
				double div = chain(fp, dim + (size_t)k * np, 1, L,
				    v);

				if (byband[k])
					/* d ask = dask df, f = |im| / 2 pi */
					dr = drv + dask[k] * (im[k] > 0.0 ?
					    div : -div) / (2.0 * M_PI);
				else
					dr = drv + (w > 0.0 ? fp->margin *
					    (re[k] * drv + im[k] * div) / w :
					    0.0);
			}
			jac[(size_t)j * fp->n + v] = FITPROB_STABLE_W * dr;
		}
	}
	free(dre);
	return rc == BD_OK && isfinite(ssq) ? ssq : HUGE_VAL;
}

/* The caps on the diagonal of every matrix under FIT_PSD: residuals
 * FITPROB_CAP_W * max(0, K_aa / cap - 1) into r (ncap) and, when jac is
 * not NULL, their rows over the variables.  Returns their sum of
 * squares. */
static double
cap_penalty(const fitprob *fp, const double *p, const double *L, double *r,
    double *jac, double *row)
{
	double ssq = 0.0;
	int mat, a, v;

	for (mat = 0; mat < fp->nmat; mat++)
		for (a = 0; a < 3; a++) {
			int i = 3 * mat + a, q = fp->mat_base[mat] + 4 * a;
			double cap = fp->mat_cap[i], g = p[q] / cap - 1.0;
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
				    FITPROB_CAP_W / cap * chain(fp, row, 1, L, v) :
				    0.0;
			row[q] = 0.0;
		}
	return ssq;
}

void
fitprob_free(fitprob *fp)
{
	int i;

	if (fp->ws)
		for (i = 0; i < fp->nthreads; i++)
			response_free(fp->ws[i]);
	free(fp->ws);
	free(fp->var);
	free(fp->lo);
	free(fp->hi);
	free(fp->logscale);
	free(fp->p0);
	free(fp->mat_base);
	free(fp->mat_L);
	free(fp->mat_E);
	free(fp->mat_cap);
	free(fp->res_ch);
	free(fp->res_k);
	free(fp->res_w);
	free(fp->scratch_p);
	free(fp->scratch_out);
	free(fp->scratch_ph);
	free(fp->scratch_L);
	free(fp->jac_ph);
	free(fp->wk);
	free(fp->ph_meas);
	memset(fp, 0, sizeof *fp);
}

void
fitprob_search_box(const fitprob *fp, double *lo, double *hi)
{
	int i;

	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		lo[i] = fp->lo[i];
		hi[i] = fp->hi[i];
		if (v->kind != 2)
			continue;
		if (v->a != v->b) {
			lo[i] = -1.0;
			hi[i] = 1.0;
		} else
			hi[i] = 0.5 * log(fp->m->par[fp->mat_base[v->mat]].kind ==
			    PAR_K ? FITPROB_SEARCH_K : FITPROB_SEARCH_C);
		if (hi[i] < lo[i])
			hi[i] = lo[i];
	}
}

void
fitprob_start(const fitprob *fp, double *x)
{
	int i;

	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		if (v->kind == 2) {
			const double *l = fp->mat_L + 9 * v->mat;

			x[i] = v->a == v->b ? log(l[4 * v->a]) :
			    l[3 * v->a + v->b] / l[4 * v->b];
		}
		else
			x[i] = fp->p0[v->p];
		if (x[i] < fp->lo[i])
			x[i] = fp->lo[i];
		if (x[i] > fp->hi[i])
			x[i] = fp->hi[i];
	}
}

/* Expands x into p, leaving the current L matrices in L (nmat * 9). */
static void
expand_L(const fitprob *fp, const double *x, double *p, double *L)
{
	int i, mat, r, c, k;

	memcpy(p, fp->p0, sizeof *p * (size_t)fp->m->np);
	if (fp->nmat)
		memcpy(L, fp->mat_L, sizeof *L * 9 * (size_t)fp->nmat);
	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		if (v->kind == 0)
			p[v->p] = x[i];
		else if (v->kind == 1)
			p[v->p] = p[v->q] = x[i];
		else if (v->a == v->b)
			L[9 * v->mat + 4 * v->a] = exp(x[i]);
	}
	/* an off-diagonal variable is L_ab / L_bb */
	for (i = 0; i < fp->n; i++) {
		const fitvar *v = &fp->var[i];

		if (v->kind == 2 && v->a != v->b)
			L[9 * v->mat + 3 * v->a + v->b] = x[i] *
			    L[9 * v->mat + 4 * v->b];
	}
	for (mat = 0; mat < fp->nmat; mat++) {
		const double *l = L + 9 * mat, *e = fp->mat_E + 9 * mat;
		double *K = p + fp->mat_base[mat];

		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				double sum = 0.0;
				for (k = 0; k <= (r < c ? r : c); k++)
					sum += l[3 * r + k] * l[3 * c + k];
				K[3 * r + c] = sum + e[3 * r + c];
			}
	}
}

void
fitprob_expand(const fitprob *fp, const double *x, double *p)
{
	double L[18 * MODEL_MAX_CONN];

	expand_L(fp, x, p, L);
}

/* The error of measured value k of slot ch (a channel, or CH_COUNT + a
 * channel for its phase) from the moduli out and phases ph; NAN where
 * nothing was measured (or, for a phase, where it weighs nothing).  A
 * phase error is wrapped to (-pi, pi] (objective.h). */
static double
value_error(const fitprob *fp, const double *out, const double *ph, int ch,
    int k)
{
	int nf = fp->t->n;

	if (ch < CH_COUNT)
		return out[ch * nf + k] - fp->t->val[ch][k];
	ch -= CH_COUNT;
	return util_wrap_near(ph[ch * nf + k] - fp->ph_meas[ch * nf + k]);
}

/* The paper's J per channel (eqs. 16-21) from the moduli in out
 * (CH_COUNT * nf), then the phase errors from the phases ph (radians)
 * of the channels in have_ph (J has 2 CH_COUNT entries); and, when Jw is
 * not NULL, the same sums with each error weighted as the objective
 * weights it. */
static void
channel_errors(const fitprob *fp, const double *out, const double *ph,
    double *J, double *Jw)
{
	int ch, k, nf = fp->t->n;

	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		J[ch] = 0.0;
		if (Jw != NULL)
			Jw[ch] = 0.0;
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		for (k = 0; k < nf; k++) {
			double d = value_error(fp, out, ph, ch, k);
			double w = fp->wk[ch * nf + k];

			if (isnan(d))
				continue;
			J[ch] += d * d;
			if (Jw != NULL)
				Jw[ch] += w * w * d * d;
		}
	}
}

double
fitprob_value(fitprob *fp, const double *x, int thread,
    objective_result *r)
{
	const int nf = fp->t->n;
	double *p = fp->scratch_p + (size_t)thread * (size_t)fp->m->np;
	double *out = fp->scratch_out + (size_t)thread * CH_COUNT * nf;
	double *L = fp->scratch_L + (size_t)thread * (18 * (size_t)fp->m->nconn + 1);
	double *ph = fp->scratch_ph + (size_t)thread * CH_COUNT * nf;
	double J[2 * CH_COUNT], Jw[2 * CH_COUNT], value = 0.0;
	int ch, rc;

	expand_L(fp, x, p, L);
	rc = fp->phmask ? response_jacobian_phase(fp->m, p, fp->t->freq, nf, 0,
	    fp->phmask, out, NULL, ph, NULL, fp->ws[thread]) :
	    response_eval(fp->m, p, fp->t->freq, nf, out, fp->ws[thread]);
	if (rc != BD_OK)
		return HUGE_VAL;
	channel_errors(fp, out, ph, J, Jw);
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!fp->have[ch])
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL) {
			double g = (J[ch] - fp->jstar[ch]) / fp->jstar[ch];
			value += g * g;
		} else
			value += Jw[ch] + Jw[CH_COUNT + ch];
	}
	if (r != NULL) {
		r->total = 0.0;
		for (ch = 0; ch < CH_COUNT; ch++) {
			r->have[ch] = fp->have[ch];
			r->J[ch] = J[ch];
			r->Jw[ch] = fp->objective == FIT_OBJ_GLOBAL ? J[ch] :
			    Jw[ch];
			r->have_ph[ch] = fp->have_ph[ch];
			r->Jph[ch] = J[CH_COUNT + ch];
			r->Jwph[ch] = Jw[CH_COUNT + ch];
			r->total += J[ch];
		}
		r->global = objective_global(fp->have, J, fp->jstar);
	}
	if (fp->ncap > 0)
		value += cap_penalty(fp, p, L, NULL, NULL, NULL);
	if (fp->nstab > 0)
		value += stability_penalty(fp, p, L, NULL, NULL);
	return isfinite(value) ? value : HUGE_VAL;
}

/* d(row of the full Jacobian)/d L_ab of matrix mat, with
 * dK_rc/dL_ab = delta_ra L_cb + delta_ca L_rb.  The row's entry for
 * parameter i is jrow[i * stride]. */
static double
dk_dl(const fitprob *fp, const double *jrow, size_t stride, const double *L,
    int mat, int a, int b)
{
	const double *l = L + 9 * mat;
	size_t base = (size_t)fp->mat_base[mat];
	double d = 0.0;
	int k;

	for (k = 0; k < 3; k++)
		d += jrow[(base + 3 * a + k) * stride] * l[3 * k + b] +
		    jrow[(base + 3 * k + a) * stride] * l[3 * k + b];
	return d;
}

/* d(row of the full Jacobian)/d x_v under the variable's mapping: a
 * diagonal variable is log L_bb and also scales the off-diagonal
 * variables L_ab = x L_bb of its column.  The row's entry for parameter
 * i is jrow[i * stride]. */
static double
chain(const fitprob *fp, const double *jrow, size_t stride, const double *L,
    int v)
{
	const fitvar *fv = &fp->var[v];
	const double *l;
	int a, b, w;
	double d;

	if (fv->kind == 0)
		return jrow[fv->p * stride];
	if (fv->kind == 1)
		return jrow[fv->p * stride] + jrow[fv->q * stride];
	l = L + 9 * fv->mat;
	a = fv->a;
	b = fv->b;
	if (a != b)
		return dk_dl(fp, jrow, stride, L, fv->mat, a, b) * l[4 * b];
	d = dk_dl(fp, jrow, stride, L, fv->mat, b, b) * l[4 * b];
	for (w = 0; w < fp->n; w++) {
		const fitvar *o = &fp->var[w];
		if (o->kind == 2 && o->mat == fv->mat && o->b == b &&
		    o->a != b)
			d += dk_dl(fp, jrow, stride, L, o->mat, o->a, b) *
			    l[3 * o->a + b];
	}
	return d;
}

int
fitprob_residuals(fitprob *fp, const double *x, double *res, double *jac)
{
	const table *t = fp->t;
	const int nf = t->n, np = fp->m->np;
	double *p = fp->scratch_p, *out = fp->scratch_out, *L = fp->scratch_L;
	double *ph = fp->scratch_ph;
	const double *jc = NULL;
	int i, v, rc, ch;
	unsigned mask;

	expand_L(fp, x, p, L);
	for (ch = 0, mask = 0; ch < CH_COUNT; ch++)
		mask |= fp->have[ch] ? 1u << ch : 0;
	/* only the channels with data are read below; the Jacobian of the
	 * moduli is by columns, jc[(ch * np + i) * nf + k], in the
	 * workspace, and that of the phases by rows in fp->jac_ph */
	if (jac != NULL)
		rc = response_jacobian_cols_phase(fp->m, p, t->freq, nf, mask,
		    fp->phmask, out, &jc, ph, fp->jac_ph, fp->ws[0]);
	else if (fp->phmask)
		rc = response_jacobian_phase(fp->m, p, t->freq, nf, mask,
		    fp->phmask, out, NULL, ph, NULL, fp->ws[0]);
	else
		rc = response_eval(fp->m, p, t->freq, nf, out, fp->ws[0]);
	if (rc != BD_OK)
		return -1;
	if (fp->objective == FIT_OBJ_GLOBAL) {
		double J[2 * CH_COUNT];

		channel_errors(fp, out, ph, J, NULL);
		for (i = 0; i < fp->ndata; i++) {
			ch = fp->res_ch[i];
			res[i] = (J[ch] - fp->jstar[ch]) * fp->res_w[i];
			if (jac == NULL)
				continue;
			for (v = 0; v < fp->n; v++) {
				double d = 0.0;
				int k;
				for (k = 0; k < nf; k++) {
					double y = t->val[ch][k];
					if (isnan(y))
						continue;
					d += 2.0 * (out[ch * nf + k] - y) *
					    chain(fp, jc + (size_t)ch * np * nf +
					    k, nf, L, v);
				}
				jac[(size_t)i * fp->n + v] = d * fp->res_w[i];
			}
		}
	} else
		for (i = 0; i < fp->ndata; i++) {
			int ph_row = fp->res_ch[i] >= CH_COUNT;
			int c = fp->res_ch[i] - ph_row * CH_COUNT;
			/* a phase row by rows, a modulus row by columns */
			const double *jrow = ph_row ? fp->jac_ph +
			    ((size_t)c * nf + fp->res_k[i]) * np : jc +
			    (size_t)c * np * nf + fp->res_k[i];
			size_t stride = ph_row ? 1 : (size_t)nf;

			res[i] = value_error(fp, out, ph, fp->res_ch[i],
			    fp->res_k[i]) * fp->res_w[i];
			if (jac == NULL)
				continue;
			for (v = 0; v < fp->n; v++)
				jac[(size_t)i * fp->n + v] = fp->res_w[i] *
				    chain(fp, jrow, stride, L, v);
		}
	if (fp->ncap > 0) {
		/* a zero row over the parameters, for cap_penalty */
		double *row = jac ? calloc((size_t)np, sizeof *row) : NULL;

		if (jac != NULL && row == NULL)
			return -1;
		cap_penalty(fp, p, L, res + fp->ndata, jac ? jac +
		    (size_t)fp->ndata * fp->n : NULL, row);
		free(row);
	}
	if (fp->nstab > 0 && !isfinite(stability_penalty(fp, p, L,
	    res + fp->ndata + fp->ncap, jac ? jac + (size_t)(fp->ndata +
	    fp->ncap) * fp->n : NULL)))
		return -1;
	for (i = 0; i < fp->nres; i++)
		if (!isfinite(res[i]))
			return -1;
	return 0;
}

char *
fitprob_var_name(const fitprob *fp, int i, char *buf, size_t size)
{
	const fitvar *v = &fp->var[i];
	char a[64], b[64];

	if (v->kind == 0)
		model_param_name(fp->m, v->p, buf, size);
	else if (v->kind == 1)
		snprintf(buf, size, "%s=%s", model_param_name(fp->m, v->p, a,
		    sizeof a), model_param_name(fp->m, v->q, b, sizeof b));
	else {
		const model_param *p = &fp->m->par[fp->mat_base[v->mat]];
		snprintf(buf, size, "L(%c%d)[%c,%c]", p->kind == PAR_K ? 'K' :
		    'C', p->owner + 1, axis_letter[v->a], axis_letter[v->b]);
	}
	return buf;
}
