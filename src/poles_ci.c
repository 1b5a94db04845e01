/* poles_ci.c - intervals on each mode's fn and zeta (poles_ci.h): the
 * resamples, their matching to the fit's modes, and the local interval
 * by the delta method. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "poles_ci.h"
#include "resample.h"
#include "noise.h"
#include "util.h"

poles_ci_options
poles_ci_default_options(void)
{
	poles_ci_options o;

	memset(&o, 0, sizeof o);
	o.nb = 20;
	o.constraint = FIT_FREE;
	o.objective = FIT_OBJ_AUTO;
	o.max_iter = 2000;
	o.seed = 1;
	return o;
}

/* The modes of r (im >= 0) into re and im, in r's order; returns how
 * many. */
static int
modes_of(const poles_report *r, double *re, double *im)
{
	int i, n = 0;

	for (i = 0; i < r->n; i++)
		if (r->im[i] >= 0.0) {
			re[n] = r->re[i];
			im[n++] = fabs(r->im[i]);
		}
	return n;
}

static double
fn_of(double re, double im)
{
	return hypot(re, im) / (2.0 * M_PI);
}

static double
zeta_of(double re, double im)
{
	double w = hypot(re, im);

	return w > 0.0 ? 0.0 - re / w : 0.0;
}

/* |ln a - ln b| for a = are + i aim and b likewise, im >= 0. */
static double
log_distance(double are, double aim, double bre, double bim)
{
	double dl = log(fmax(hypot(are, aim), 1e-12)) -
	    log(fmax(hypot(bre, bim), 1e-12));
	double da = atan2(fabs(aim), are) - atan2(fabs(bim), bre);

	return hypot(dl, da);
}

/* The Hungarian method on the n x n costs a (row-major): col[i] gets
 * the column of row i.  Returns 0, or -1 when out of memory. */
static int
assign(const double *a, int n, int *col)
{
	double *u = calloc((size_t)(n + 1), sizeof *u);
	double *v = calloc((size_t)(n + 1), sizeof *v);
	double *minv = malloc(sizeof *minv * (size_t)(n + 1));
	int *p = calloc((size_t)(n + 1), sizeof *p);
	int *way = calloc((size_t)(n + 1), sizeof *way);
	char *used = malloc((size_t)(n + 1));
	int i, j, rc = -1;

	if (u == NULL || v == NULL || minv == NULL || p == NULL ||
	    way == NULL || used == NULL)
		goto out;
	for (i = 1; i <= n; i++) {
		int j0 = 0;

		p[0] = i;
		for (j = 0; j <= n; j++) {
			minv[j] = HUGE_VAL;
			used[j] = 0;
		}
		do {
			int i0 = p[j0], j1 = 0;
			double delta = HUGE_VAL;

			used[j0] = 1;
			for (j = 1; j <= n; j++) {
				double cur;

				if (used[j])
					continue;
				cur = a[(size_t)(i0 - 1) * n + j - 1] - u[i0] -
				    v[j];
				if (cur < minv[j]) {
					minv[j] = cur;
					way[j] = j0;
				}
				if (minv[j] < delta) {
					delta = minv[j];
					j1 = j;
				}
			}
			for (j = 0; j <= n; j++)
				if (used[j]) {
					u[p[j]] += delta;
					v[j] -= delta;
				} else
					minv[j] -= delta;
			j0 = j1;
		} while (p[j0] != 0);
		do {
			int j1 = way[j0];

			p[j0] = p[j1];
			j0 = j1;
		} while (j0 != 0);
	}
	for (j = 1; j <= n; j++)
		col[p[j] - 1] = j - 1;
	rc = 0;
out:
	free(u);
	free(v);
	free(minv);
	free(p);
	free(way);
	free(used);
	return rc;
}

int
poles_ci_match(const double *fre, const double *fim, int nf,
    const double *rre, const double *rim, int nr, int *match)
{
	/* rows: the fit's modes, then one "unmatched" row a refit mode;
	 * columns: the refit's modes, then one "unmatched" column a fit
	 * mode.  Leaving a pair unmatched costs the bar. */
	const int n = nf + nr;
	double *a = malloc(sizeof *a * (size_t)n * (size_t)(n > 0 ? n : 1));
	int *col = malloc(sizeof *col * (size_t)(n > 0 ? n : 1));
	int i, j, rc = -1;

	if (a != NULL && col != NULL) {
		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++)
				a[(size_t)i * n + j] = i < nf && j < nr ?
				    fmin(log_distance(fre[i], fim[i], rre[j],
				    rim[j]), 1e6) : i < nf || j < nr ?
				    0.5 * POLES_CI_MATCH_MAX : 0.0;
		rc = assign(a, n, col);
		for (i = 0; rc == 0 && i < nf; i++)
			match[i] = col[i] < nr && a[(size_t)i * n + col[i]] <=
			    POLES_CI_MATCH_MAX ? col[i] : -1;
	}
	free(a);
	free(col);
	return rc;
}

/* Resample b: data drawn from m with wt's noise, m refitted with fo, and
 * fn and zeta of its modes matched to the fit's nf modes (fre, fim) into
 * fn and zeta (NAN where unmatched).  Returns 0, or -1 when it could not
 * run (out of memory, the refit failed or was interrupted, or its poles
 * could not be had). */
static int
one_resample(const model *m, const table *wt, const fit_options *fo,
    const double *jstar, uint64_t seed, volatile sig_atomic_t *stop,
    const double *fre, const double *fim, int nf, double *fn, double *zeta)
{
	table *tb = resample_table(m, wt, seed);
	model *mc = malloc(sizeof *mc);
	poles_report *pr = malloc(sizeof *pr);
	double *re = malloc(sizeof *re * 2 * POLES_MAX), *im;
	int *match = malloc(sizeof *match * (size_t)(nf > 0 ? nf : 1));
	fit_result res;
	bd_error err;
	int i, nr, rc = -1;

	for (i = 0; i < nf; i++)
		fn[i] = zeta[i] = NAN;
	if (tb == NULL || mc == NULL || pr == NULL || re == NULL ||
	    match == NULL)
		goto out;
	im = re + POLES_MAX;
	memcpy(mc, m, sizeof *mc);
	if (fit_refine(mc, tb, jstar, fo, NULL, NULL, stop, &res,
	    &err) != BD_OK || poles_compute(mc, NULL, pr, &err) != BD_OK)
		goto out;
	nr = modes_of(pr, re, im);
	if (poles_ci_match(fre, fim, nf, re, im, nr, match) != 0)
		goto out;
	for (i = 0; i < nf; i++)
		if (match[i] >= 0) {
			fn[i] = fn_of(re[match[i]], im[match[i]]);
			zeta[i] = zeta_of(re[match[i]], im[match[i]]);
		}
	rc = 0;
out:
	table_free(tb);
	free(mc);
	free(pr);
	free(re);
	free(match);
	return rc;
}

/* d p / d x of fp's variables at x (n of them) into dpdx (n * np, row j
 * for variable j), by central differences of fitprob_expand: exact for
 * the linear maps, and the chain rule through L L^T under FIT_PSD. */
static int
param_jacobian(const fitprob *fp, const double *x, double *dpdx)
{
	const int n = fp->n, np = fp->m->np;
	double *xs = malloc(sizeof *xs * (size_t)n);
	double *pp = malloc(sizeof *pp * 2 * (size_t)np), *pm;
	int j, k;

	if (xs == NULL || pp == NULL) {
		free(xs);
		free(pp);
		return -1;
	}
	pm = pp + np;
	memcpy(xs, x, sizeof *xs * (size_t)n);
	for (j = 0; j < n; j++) {
		double h = 1e-6 * fmax(fabs(x[j]), 1.0);

		xs[j] = x[j] + h;
		fitprob_expand(fp, xs, pp);
		xs[j] = x[j] - h;
		fitprob_expand(fp, xs, pm);
		xs[j] = x[j];
		for (k = 0; k < np; k++)
			dpdx[(size_t)j * np + k] = (pp[k] - pm[k]) / (2.0 * h);
	}
	free(xs);
	free(pp);
	return 0;
}

/* The variance g^T V g of a quantity whose gradient in the variables is
 * g, V the covariance of u; NAN when g reaches a variable without a
 * standard error.  A gradient entry below 1e-9 |q| per unit of the
 * variable's own size (q the quantity) counts as none. */
static double
delta_var(const fit_uncertainty *u, const double *g, double q)
{
	double v = 0.0;
	int i, j;

	for (i = 0; i < u->n; i++) {
		if (!(fabs(g[i]) * fmax(fabs(u->value[i]), 1e-6) >
		    1e-9 * fabs(q)))
			continue;
		if (isnan(u->se[i]))
			return NAN;
		for (j = 0; j < u->n; j++)
			if (!isnan(u->se[j]) && !isnan(u->corr[(size_t)i *
			    u->n + j]))
				v += g[i] * g[j] * u->corr[(size_t)i * u->n +
				    j] * u->se[i] * u->se[j];
	}
	return v;
}

/* The local standard errors of r's modes (fn_se, zeta_se) for m fitted
 * to t under constraint and objective; r->local says whether the
 * covariance could be had.  Undefined modes keep NAN. */
static void
local_errors(const model *m, const table *t, int constraint, int objective,
    poles_ci_report *r)
{
	const int np = m->np;
	fit_uncertainty u;
	fitprob fp;
	bd_error err;
	double *x = NULL, *dpdx = NULL, *dre = NULL, *dim = NULL, *g = NULL;
	int i, j, k;

	for (i = 0; i < r->nmode; i++)
		r->mode[i].fn_se = r->mode[i].zeta_se = NAN;
	r->local = 0;
	if (fit_uncertainty_compute(m, t, constraint, objective, &u,
	    &err) != BD_OK)
		return;
	if (fitprob_init(&fp, m, t, constraint, FIT_OBJ_SUM, 0, NULL,
	    &err) != BD_OK) {
		fit_uncertainty_free(&u);
		return;
	}
	x = malloc(sizeof *x * (size_t)(fp.n + 1));
	dpdx = malloc(sizeof *dpdx * (size_t)(fp.n + 1) * (size_t)np);
	dre = malloc(sizeof *dre * 3 * (size_t)np);
	g = malloc(sizeof *g * 2 * (size_t)(fp.n + 1));
	if (fp.n != u.n || x == NULL || dpdx == NULL || dre == NULL ||
	    g == NULL)
		goto out;
	dim = dre + np;
	model_get_values(m, dim + np);
	fitprob_start(&fp, x);
	if (param_jacobian(&fp, x, dpdx) != 0)
		goto out;
	r->local = 1;
	for (i = 0; i < r->nmode; i++) {
		poles_ci_mode *md = &r->mode[i];
		double re = md->re, im = md->im, w = hypot(re, im);
		double *gz = g + u.n;

		if (!(w > 0.0) || poles_mode_sensitivity(m, dim + np, re, im,
		    dre, dim) != BD_OK)
			continue;
		for (j = 0; j < u.n; j++) {
			double a = 0.0, b = 0.0;

			for (k = 0; k < np; k++) {
				double d = dpdx[(size_t)j * np + k];

				a += dre[k] * d;
				b += dim[k] * d;
			}
			/* fn = |lambda| / 2 pi, zeta = -re / |lambda| */
			g[j] = (re * a + im * b) / (w * 2.0 * M_PI);
			gz[j] = -a / w + re * (re * a + im * b) / (w * w * w);
		}
		md->fn_se = sqrt(delta_var(&u, g, md->fn));
		md->zeta_se = sqrt(delta_var(&u, gz, fmax(md->zeta, 1e-3)));
	}
out:
	free(x);
	free(dpdx);
	free(dre);
	free(g);
	fitprob_free(&fp);
	fit_uncertainty_free(&u);
}

/* Whether the local interval q +- POLES_CI_Z se agrees with [lo, hi]. */
static int
agrees(double q, double se, double lo, double hi)
{
	double wl = 2.0 * POLES_CI_Z * se, wr = hi - lo;

	if (!isfinite(wl) || !isfinite(wr))
		return 0;
	if (wr <= 0.0)
		return wl <= 1e-12 * fabs(q);
	return wl <= POLES_CI_TRUST_RATIO * wr &&
	    wr <= POLES_CI_TRUST_RATIO * wl &&
	    fabs(q - 0.5 * (lo + hi)) <= 0.5 * wr;
}

/* The refit options of o for t. */
static fit_options
refit_options(const poles_ci_options *o, const table *t)
{
	fit_options fo = fit_default_options();

	fo.objective = o->objective == FIT_OBJ_AUTO ?
	    fitprob_objective_auto(t) : o->objective;
	fo.constraint = o->constraint;
	fo.margin = o->margin;
	fo.resolved = o->resolved;
	fo.refine.max_iter = o->max_iter;
	fo.refine.threads = 1;
	return fo;
}

/* The resampled intervals of r's modes from fn and zeta (nb rows of
 * r->nmode, NAN where unmatched or not run), and their agreement with
 * the local ones. */
static void
intervals(poles_ci_report *r, const double *fn, const double *zeta, int nb)
{
	double *x = malloc(sizeof *x * 2 * (size_t)(nb > 0 ? nb : 1));
	double *y = x != NULL ? x + nb : NULL;
	int i, b, n;

	for (i = 0; i < r->nmode; i++) {
		poles_ci_mode *md = &r->mode[i];

		md->fn_lo = md->fn_hi = md->zeta_lo = md->zeta_hi = NAN;
		for (b = n = 0; x != NULL && b < nb; b++)
			if (!isnan(fn[(size_t)b * r->nmode + i])) {
				x[n] = fn[(size_t)b * r->nmode + i];
				y[n++] = zeta[(size_t)b * r->nmode + i];
			}
		md->n = n;
		if (x == NULL)
			continue;
		resample_interval(x, n, &md->fn_lo, &md->fn_hi);
		resample_interval(y, n, &md->zeta_lo, &md->zeta_hi);
		md->local_trust = agrees(md->fn, md->fn_se, md->fn_lo,
		    md->fn_hi) && agrees(md->zeta, md->zeta_se, md->zeta_lo,
		    md->zeta_hi);
	}
	free(x);
}

/* The noise table of t (resample.h) into *wt, and in *left the bits of
 * the measured channels it left out (no sd column, and a noise that
 * cannot be estimated: too few values, or all zero).  Returns BD_OK, or
 * BD_ERR_NODATA (no channel is left) or BD_ERR_NOMEM with err filled. */
static int
noise_table(const table *t, table **wt, unsigned *left, bd_error *err)
{
	double *sigma = malloc(sizeof *sigma * CH_COUNT * (size_t)t->n);
	int ch, kept = 0;

	*wt = NULL;
	*left = 0;
	if (sigma == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	noise_sigma(t, sigma, NULL);
	*wt = resample_noise_table(t, sigma);
	free(sigma);
	if (*wt == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0 && table_count(*wt, ch) == 0)
			*left |= 1u << ch;
		else
			kept += table_count(t, ch) > 0;
	if (kept == 0) {
		table_free(*wt);
		*wt = NULL;
		return bd_fail(err, BD_ERR_NODATA, "no measured channel has "
		    "a noise to draw from (no sd column, and too few or only "
		    "zero values)");
	}
	return BD_OK;
}

int
poles_ci_compute(const model *m, const table *t, const poles_ci_options *o,
    volatile sig_atomic_t *stop, poles_ci_report *r, bd_error *err)
{
	const int nb = o->nb;
	const fit_options fo = refit_options(o, t);
	poles_report *pr;
	table *wt;
	double t0 = util_now(), fre[POLES_MAX], fim[POLES_MAX], *fn, *zeta;
	int *ran, i, b, nt, rc;

	memset(r, 0, sizeof *r);
	r->nasked = nb;
	if (nb < 2)
		return bd_fail(err, BD_ERR_INVAL, "confidence needs at least "
		    "2 resamples");
	pr = malloc(sizeof *pr);
	if (pr == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	rc = poles_compute(m, NULL, pr, err);
	if (rc == BD_OK)
		r->nmode = modes_of(pr, fre, fim);
	free(pr);
	if (rc != BD_OK)
		return rc;
	for (i = 0; i < r->nmode; i++) {
		r->mode[i].re = fre[i];
		r->mode[i].im = fim[i];
		r->mode[i].fn = fn_of(fre[i], fim[i]);
		r->mode[i].zeta = zeta_of(fre[i], fim[i]);
	}
	if ((rc = noise_table(t, &wt, &r->left_out, err)) != BD_OK)
		return rc;
	local_errors(m, t, o->constraint, fo.objective, r);
	fn = malloc(sizeof *fn * 2 * (size_t)nb * (size_t)(r->nmode + 1));
	ran = malloc(sizeof *ran * (size_t)nb);
	if (fn == NULL || ran == NULL) {
		free(fn);
		free(ran);
		table_free(wt);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	zeta = fn + (size_t)nb * r->nmode;
	nt = o->threads > 0 ? o->threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (b = 0; b < nb; b++) {
		double *f = fn + (size_t)b * r->nmode;
		double *z = zeta + (size_t)b * r->nmode;

		ran[b] = 0;
		for (i = 0; i < r->nmode; i++)
			f[i] = z[i] = NAN;
		if (!(stop != NULL && *stop))
			ran[b] = one_resample(m, wt, &fo, o->jstar,
			    (uint64_t)o->seed * 1000003u + (uint64_t)b, stop,
			    fre, fim, r->nmode, f, z) == 0;
	}
	for (b = 0; b < nb; b++)
		r->nran += ran[b];
	intervals(r, fn, zeta, nb);
	free(fn);
	free(ran);
	table_free(wt);
	r->time_s = util_now() - t0;
	if (stop != NULL && *stop)
		return bd_fail(err, BD_ERR_INTERRUPTED, "poles: confidence "
		    "interrupted");
	return BD_OK;
}
