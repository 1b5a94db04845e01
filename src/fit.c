/* fit.c - GA and Ceres on a model, J_i*, and uncertainty. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fit.h"
#include "residual.h"
#include "util.h"

extern void dsyev_(char *jobz, char *uplo, int *n, double *a, int *lda,
    double *w, double *work, int *lwork, int *info);

fit_options
fit_default_options(void)
{
	fit_options o;

	o.constraint = FIT_FREE;
	o.margin = 0.0;
	o.resolved = 0;
	o.objective = FIT_OBJ_SUM;
	o.channel = 0;
	o.from = FIT_FROM_START;
	o.stab_scale = 1.0;
	o.ga = ga_default_options();
	o.ga.pop = 80;
	o.ga.gens = 150;
	o.refine = refine_default_options();
	o.refine.max_iter = 20000;
	o.refine.time_limit_s = 60.0;
	o.starts = FIT_DEFAULT_STARTS;
	o.screen_iter = 1500;
	/* resolved, Table 1, seed 1: 11137 refine iterations of 8 starts
	 * become 6729, each start within 0.1 % of its objective at the
	 * cap (bench/README) */
	o.screen_stall = 100;
	o.screen_stall_rel = 1e-3;
	o.budget_s = FIT_DEFAULT_BUDGET_S;
	o.threads = 0;
	return o;
}

/* A full refine on the 15-DoF model runs about 2000 iterations a
 * second on one core (Table 1, all 108 entries free, bounds off: 20000
 * iterations in 10 s, and still not converged at J 0.083; 200000 reached
 * 0.0093).  So a budget of S seconds buys the full refine 1000 S
 * iterations, about S / 2 seconds, on top of the S spent on starts. */
void
fit_scale_final(fit_options *o, double budget_s, int keep_iter,
    int keep_time)
{
	double it = FIT_FINAL_ITER_PER_S * budget_s;

	if (!keep_iter && it > o->refine.max_iter)
		o->refine.max_iter = it < 1e7 ? (int)it : 10000000;
	if (!keep_time && budget_s > o->refine.time_limit_s)
		o->refine.time_limit_s = budget_s;
}

/* Passive fits of Table 1 end in one of many local minima, and which one
 * depends mostly on the GA start: 40 starts screened for 300 iterations
 * reach J of 3.5-6.9 over seeds 1-7 (4 starts of 1500: 5.5-10.5), and 80
 * starts found nothing better than 40.  The GA's box under FIT_PSD is
 * the soft, lightly damped region (fitprob_search_box), sampled whole
 * from the first generation on (init_local 0): seeds 1 and 2 end at 3.08
 * and 3.79, against 5.78 and 3.47 with half the first generation near
 * the default start, 5.34 and 4.21 with the box alone. */
fit_options
fit_constraint_options(int constraint)
{
	fit_options o = fit_default_options();

	o.constraint = constraint;
	if (constraint == FIT_PSD) {
		o.starts = 40;
		o.screen_iter = 300;
		o.ga.init_local = 0.0;
	}
	return o;
}

/* Clears res and sets up the problem of m against t under o; on failure
 * res->status holds the status. */
static int
start_problem(fitprob *fp, model *m, const table *t, const double *jstar,
    const fit_options *o, fit_result *res, bd_error *err)
{
	int rc;

	memset(res, 0, sizeof *res);
	rc = fitprob_init(fp, m, t, o->constraint, o->objective, o->channel,
	    jstar, err);
	if (rc != BD_OK)
		return res->status = rc;
	fp->stab_scale = o->stab_scale;
	fitprob_set_margin(fp, o->margin, o->resolved);
	res->nvar = fp->n;
	res->nres = fp->nres;
	res->objective = fp->objective;
	memcpy(res->noise_c, fp->noise_c, sizeof res->noise_c);
	return BD_OK;
}

/* GA callbacks ------------------------------------------------------ */

static double
ga_cost(const double *x, void *ctx, int thread)
{
	return fitprob_value(ctx, x, thread, NULL);
}

typedef struct relay {
	fit_progress_fn cb;
	void *ctx;
	const char *stage;
	int total;
	double t0;
	fitprob *fp;
	ga_workspace *ga;	/* GA stages: for the best point's J_i */
	double *x;		/* scratch, fp->n */
} relay;

static int
ga_relay(const ga_progress *p, void *ctx)
{
	relay *r = ctx;
	fit_progress fpg;

	if (r->cb == NULL)
		return 0;
	fpg.stage = r->stage;
	fpg.step = p->generation;
	fpg.total = r->total;
	fpg.best = p->best;
	fpg.elapsed_s = util_now() - r->t0;
	fpg.have_J = 0;
	if (r->ga != NULL && r->x != NULL && isfinite(p->best)) {
		ga_best(r->ga, r->x, NULL);
		fpg.have_J = isfinite(fitprob_value(r->fp, r->x, 0, &fpg.J));
	}
	return r->cb(&fpg, r->ctx);
}

/* Fills res's closing fields from the model at x and stores it in m.
 * An entry that a soft penalty let past its bound (fitprob_clamp) is
 * brought back onto it first, and the J_i are those of the model kept.
 * Returns BD_OK, or BD_ERR_NOMEM with err filled, res->message set and
 * m unchanged. */
static int
finish(fitprob *fp, model *m, const double *x, fit_result *res,
    bd_error *err)
{
	double *p = malloc(sizeof *p * (size_t)m->np);
	response_ws *ws = NULL;

	res->final_value = fitprob_value(fp, x, 0, &res->r);
	if (p != NULL) {
		fitprob_expand(fp, x, p);
		fitprob_stability_check(fp, p, &res->mode);
		if (!fitprob_clamp(fp, p)) {
			model_set_values(m, p);
			free(p);
			return BD_OK;
		}
		if ((ws = response_alloc(m, fp->t->n)) != NULL) {
			model_set_values(m, p);
			objective_eval(m, NULL, fp->t, fp->jstar, &res->r, ws);
			response_free(ws);
			free(p);
			return BD_OK;
		}
		free(p);
	}
	snprintf(res->message, sizeof res->message, "out of memory");
	return bd_fail(err, BD_ERR_NOMEM, "out of memory");
}

int
fit_ga(model *m, const table *t, const double *jstar, const fit_options *o,
    fit_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    fit_result *res, bd_error *err)
{
	fitprob fp;
	ga_workspace *w;
	double *x, *box;
	int *scale, i, rc, fr;
	relay rl;

	rc = start_problem(&fp, m, t, jstar, o, res, err);
	if (rc != BD_OK)
		return rc;
	box = malloc(sizeof *box * 2 * (size_t)fp.n);
	x = malloc(sizeof *x * (size_t)fp.n);
	scale = malloc(sizeof *scale * (size_t)fp.n);
	w = ga_alloc(fp.n, &o->ga);
	if (x == NULL || scale == NULL || w == NULL || box == NULL) {
		free(box);
		free(x);
		free(scale);
		ga_free(w);
		fitprob_free(&fp);
		return res->status = bd_fail(err, BD_ERR_NOMEM,
		    "out of memory, or bad GA options");
	}
	fitprob_start(&fp, x);
	for (i = 0; i < fp.n; i++)
		scale[i] = fp.logscale[i] ? GA_SCALE_LOG : GA_SCALE_LINEAR;
	res->start_value = fitprob_value(&fp, x, 0, NULL);
	rl.cb = cb;
	rl.ctx = ctx;
	rl.stage = "ga";
	rl.total = o->ga.gens;
	rl.t0 = util_now();
	rl.fp = &fp;
	rl.ga = w;
	rl.x = x;	/* ga_init copies x0, so x is free during the run */
	fitprob_search_box(&fp, box, box + fp.n);
	rc = ga_init(w, x, box, box + fp.n, scale, ga_cost, &fp);
	if (rc == BD_OK)
		rc = ga_run(w, ga_relay, &rl, stop);
	if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
		ga_progress gp;
		double best;

		ga_best(w, x, &best);
		ga_get_progress(w, &gp);
		res->steps = gp.generation;
		res->evaluations = gp.evaluations;
		snprintf(res->message, sizeof res->message, "%s",
		    rc == BD_ERR_INTERRUPTED ? "interrupted" :
		    ga_stop_reason(w) == GA_STOP_TIME ? "time limit" :
		    ga_stop_reason(w) == GA_STOP_TARGET ? "target reached" :
		    "generations done");
		if (!isfinite(best))
			res->final_value = res->start_value;
		else if ((fr = finish(&fp, m, x, res, err)) != BD_OK)
			rc = fr;
	} else
		bd_fail(err, rc, "ga: %s", bd_strerror(rc));
	res->time_s = util_now() - rl.t0;
	ga_free(w);
	free(box);
	free(x);
	free(scale);
	fitprob_free(&fp);
	return res->status = rc;
}

/* Ceres callbacks --------------------------------------------------- */

static int
ceres_residuals(const double *x, double *r, double *jac, void *ctx)
{
	return fitprob_residuals(ctx, x, r, jac);
}

static int
ceres_relay(int iteration, double cost, void *ctx)
{
	relay *r = ctx;
	fit_progress fpg;

	if (r->cb == NULL)
		return 0;
	fpg.stage = r->stage;
	fpg.step = iteration;
	fpg.total = r->total;
	fpg.best = 2.0 * cost;
	fpg.elapsed_s = util_now() - r->t0;
	fpg.have_J = 0;
	return r->cb(&fpg, r->ctx);
}

int
fit_refine(model *m, const table *t, const double *jstar,
    const fit_options *o, fit_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop, fit_result *res, bd_error *err)
{
	fitprob fp;
	refine_options ro = o->refine;
	refine_summary sum;
	double *x;
	int rc, fr;
	relay rl;

	memset(&sum, 0, sizeof sum);
	rc = start_problem(&fp, m, t, jstar, o, res, err);
	if (rc != BD_OK)
		return rc;
	x = malloc(sizeof *x * (size_t)fp.n);
	if (x == NULL) {
		fitprob_free(&fp);
		return res->status = bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	fitprob_start(&fp, x);
	res->start_value = fitprob_value(&fp, x, 0, NULL);
	rl.cb = cb;
	rl.ctx = ctx;
	rl.stage = "refine";
	rl.total = ro.max_iter;
	rl.t0 = util_now();
	rl.fp = &fp;
	rl.ga = NULL;
	rl.x = NULL;
	ro.stop = stop;
	ro.progress = ceres_relay;
	ro.progress_ctx = &rl;
	if (!isfinite(res->start_value)) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "refine: the model cannot be "
		    "evaluated at its current parameters");
	} else {
		rc = refine_solve(&ro, fp.n, x, fp.lo, fp.hi, fp.nres,
		    ceres_residuals, &fp, &sum);
		if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
			double v = fitprob_value(&fp, x, 0, NULL);

			res->steps = sum.iterations;
			snprintf(res->message, sizeof res->message, "%s",
			    rc == BD_ERR_INTERRUPTED ? "interrupted" :
			    sum.message);
			/* Keep the start if Ceres ended anywhere worse. */
			if (v > res->start_value) {
				fitprob_start(&fp, x);
				res->final_value = fitprob_value(&fp, x, 0,
				    &res->r);
			} else if ((fr = finish(&fp, m, x, res, err)) != BD_OK)
				rc = fr;
		} else
			bd_fail(err, rc, "refine: %s", sum.message[0] ?
			    sum.message : bd_strerror(rc));
	}
	res->time_s = util_now() - rl.t0;
	refine_summary_free(&sum);
	free(x);
	fitprob_free(&fp);
	return res->status = rc;
}

int
fit_jstar(const model *m, const table *t, const fit_options *o,
    fit_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    double *jstar, bd_error *err)
{
	model *copy = malloc(sizeof *copy);
	fit_options oc = *o;
	fit_result res;
	int ch, rc = BD_OK;

	if (copy == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	oc.objective = FIT_OBJ_CHANNEL;
	for (ch = 0; ch < CH_COUNT; ch++)
		jstar[ch] = 0.0;
	for (ch = 0; ch < CH_COUNT && rc == BD_OK; ch++) {
		if (table_count(t, ch) == 0)
			continue;
		memcpy(copy, m, sizeof *copy);
		oc.channel = ch;
		rc = fit_ga(copy, t, NULL, &oc, cb, ctx, stop, &res, err);
		if (rc == BD_OK)
			rc = fit_refine(copy, t, NULL, &oc, cb, ctx, stop, &res,
			    err);
		if (rc == BD_OK)
			jstar[ch] = res.r.J[ch];
	}
	free(copy);
	return rc;
}

/* Uncertainty ------------------------------------------------------- */

void
fit_uncertainty_free(fit_uncertainty *u)
{
	free(u->value);
	free(u->se);
	free(u->corr);
	free(u->cov);
	free(u->null);
	free(u->name);
	memset(u, 0, sizeof *u);
}

/* The covariance of u's n variables from the eigenvectors A (by
 * columns) and eigenvalues w of the scaled J^T J, over those above tol,
 * times s2 (u->cov), and the standard errors and correlations, NAN
 * where a variable takes part in a null direction of u. */
static void
covariance(fit_uncertainty *u, const double *A, const double *w,
    double tol, double s2, const double *scale)
{
	const int n = u->n;
	int i, j;

	/* Covariance in scaled units: V diag(1/w) V^T over the range. */
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double c = 0.0;
			int e;
			for (e = 0; e < n; e++)
				if (w[e] > tol)
					c += A[(size_t)e * n + i] *
					    A[(size_t)e * n + j] / w[e];
			u->corr[(size_t)i * n + j] = c;
			u->cov[(size_t)i * n + j] = c * s2 * scale[i] *
			    scale[j];
		}
	for (i = 0; i < n; i++) {
		int unid = 0, e;

		/* A variable that takes part in a null direction has no
		 * meaningful standard error. */
		for (e = 0; e < u->nnull; e++)
			if (fabs(u->null[(size_t)e * n + i]) > 0.05)
				unid = 1;
		u->se[i] = unid ? NAN :
		    sqrt(u->corr[(size_t)i * n + i] * s2) * scale[i];
	}
	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++) {
			double d = u->corr[(size_t)i * n + i] *
			    u->corr[(size_t)j * n + j];
			if (j == i)
				continue;
			u->corr[(size_t)i * n + j] = isnan(u->se[i]) ||
			    isnan(u->se[j]) || !(d > 0) ? NAN :
			    u->corr[(size_t)i * n + j] / sqrt(d);
		}
	for (i = 0; i < n; i++)
		u->corr[(size_t)i * n + i] = isnan(u->se[i]) ? NAN : 1.0;
}

int
fit_uncertainty_jacobian(const double *x, const double *jac, int nres,
    int n, double ss, int ndata, fit_uncertainty *u, bd_error *err)
{
	double *A = NULL, *w = NULL, *work = NULL, *scale = NULL, s2, tol;
	int i, j, k, rc = BD_OK, lwork = 8 * n + 8, info;
	char jobz = 'V', uplo = 'U';

	u->n = n;
	u->nres = nres;
	scale = malloc(sizeof *scale * (size_t)n);
	A = malloc(sizeof *A * (size_t)n * (size_t)n);
	w = malloc(sizeof *w * (size_t)n);
	work = malloc(sizeof *work * (size_t)lwork);
	u->value = malloc(sizeof *u->value * (size_t)n);
	u->se = malloc(sizeof *u->se * (size_t)n);
	u->corr = malloc(sizeof *u->corr * (size_t)n * (size_t)n);
	u->cov = malloc(sizeof *u->cov * (size_t)n * (size_t)n);
	u->null = malloc(sizeof *u->null * (size_t)n * (size_t)n);
	u->name = calloc((size_t)n, sizeof *u->name);
	if (!scale || !A || !w || !work || !u->value || !u->se || !u->corr ||
	    !u->cov || !u->null || !u->name) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	/* Scale each column by the variable's magnitude (relative changes). */
	for (j = 0; j < n; j++) {
		double cn = 0.0;

		u->value[j] = x[j];
		for (i = 0; i < nres; i++)
			cn += jac[(size_t)i * n + j] * jac[(size_t)i * n + j];
		scale[j] = fabs(x[j]) > 0.0 ? fabs(x[j]) :
		    (cn > 0.0 ? 1.0 / sqrt(cn) : 1.0);
	}
	/* A = (J S)^T (J S), column-major = row-major (symmetric). */
	for (j = 0; j < n; j++)
		for (k = j; k < n; k++) {
			double sum = 0.0;
			for (i = 0; i < nres; i++)
				sum += jac[(size_t)i * n + j] *
				    jac[(size_t)i * n + k];
			A[(size_t)j * n + k] = A[(size_t)k * n + j] =
			    sum * scale[j] * scale[k];
		}
	dsyev_(&jobz, &uplo, &n, A, &n, w, work, &lwork, &info);
	if (info != 0) {
		rc = bd_fail(err, BD_ERR_SOLVER, "eigenvalue solver failed "
		    "(info %d)", info);
		goto out;
	}
	/* w ascending; column k of A (column-major) is its eigenvector.
	 * Singular values of J S are sqrt(w); rank with a relative 1e-7. */
	tol = 1e-14 * (w[n - 1] > 0 ? w[n - 1] : 1.0);
	u->rank = 0;
	u->nnull = 0;
	for (k = 0; k < n; k++) {
		if (w[k] > tol)
			u->rank++;
		else {
			for (j = 0; j < n; j++)
				u->null[(size_t)u->nnull * n + j] =
				    A[(size_t)k * n + j];
			u->nnull++;
		}
	}
	u->cond = w[0] > 0 ? sqrt(w[n - 1] / w[0]) : HUGE_VAL;
	s2 = ndata > u->rank ? ss / (ndata - u->rank) : NAN;
	covariance(u, A, w, tol, s2, scale);
out:
	free(scale);
	free(A);
	free(w);
	free(work);
	if (rc != BD_OK)
		fit_uncertainty_free(u);
	return rc;
}

int
fit_uncertainty_compute(const model *m, const table *t, int constraint,
    int objective, fit_uncertainty *u, bd_error *err)
{
	residual_ic ic;
	fitprob fp;
	double *x = NULL, *r = NULL, *jac = NULL, ss;
	int i, j, rc;

	memset(u, 0, sizeof *u);
	rc = residual_criteria(m, t, constraint, objective, 0, &ic, err);
	if (rc != BD_OK)
		return rc;
	/* The residuals as the fit weighs them (in noise units under noise
	 * and weighted, so that STHT and APMS in kg pool into one variance
	 * of about 1), with global and one channel's objective read as sum,
	 * as residual_criteria reads them. */
	if (objective == FIT_OBJ_AUTO)
		objective = fitprob_objective_auto(t);
	if (objective == FIT_OBJ_GLOBAL || objective == FIT_OBJ_CHANNEL)
		objective = FIT_OBJ_SUM;
	rc = fitprob_init(&fp, m, t, constraint, objective, 0, NULL, err);
	if (rc != BD_OK)
		return rc;
	x = malloc(sizeof *x * (size_t)fp.n);
	r = malloc(sizeof *r * (size_t)fp.nres);
	jac = malloc(sizeof *jac * (size_t)fp.nres * (size_t)fp.n);
	if (!x || !r || !jac) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	fitprob_start(&fp, x);
	if (fitprob_residuals(&fp, x, r, jac) != 0) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "the model cannot be "
		    "evaluated at its current parameters");
		goto out;
	}
	for (ss = 0.0, i = 0; i < fp.ndata; i++)
		ss += r[i] * r[i];
	rc = fit_uncertainty_jacobian(x, jac, fp.nres, fp.n, ss, fp.ndata, u,
	    err);
	if (rc != BD_OK)
		goto out;
	for (j = 0; j < fp.n; j++)
		fitprob_var_name(&fp, j, u->name[j], sizeof u->name[j]);
	u->nvalues = ic.n;
	u->k = ic.k;
	u->rss = ic.chi2;
	u->aicc = ic.aicc;
	u->bic = ic.bic;
	u->aicc_trust = ic.trust;
out:
	free(x);
	free(r);
	free(jac);
	fitprob_free(&fp);
	if (rc != BD_OK)
		fit_uncertainty_free(u);
	return rc;
}
