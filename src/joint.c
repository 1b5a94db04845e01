/* joint.c - one model fitted to several data sets at once (joint.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "joint.h"
#include "util.h"

/* The parameter a variable of fp stands for when it is per set: its
 * entry, either entry of a pair, or under psd the entry K[a,b] of an
 * L(K)[a,b] (found by name); 1 when per marks it. */
static int
var_is_per(const fitprob *fp, int i, const unsigned char *per)
{
	const fitvar *v = &fp->var[i];
	char name[80], ent[80];
	const char *close;
	int p;

	if (v->kind == FITVAR_PARAM)
		return per[v->p] != 0;
	if (v->kind == FITVAR_PAIR)
		return per[v->p] != 0 || per[v->q] != 0;
	fitprob_var_name(fp, i, name, sizeof name);
	/* "L(K2)[z,x]" names K2[z,x] */
	if (strncmp(name, "L(", 2) != 0 || (close = strchr(name, ')')) == NULL)
		return 0;
	snprintf(ent, sizeof ent, "%.*s%s", (int)(close - name - 2),
	    name + 2, close + 1);
	p = model_param_find(fp->m, ent);
	return p >= 0 && per[p] != 0;
}

static int
alloc_vars(joint *j, int n)
{
	j->owner = malloc(sizeof *j->owner * (size_t)n);
	j->src = malloc(sizeof *j->src * (size_t)n);
	j->lo = malloc(sizeof *j->lo * (size_t)n);
	j->hi = malloc(sizeof *j->hi * (size_t)n);
	j->logscale = malloc(sizeof *j->logscale * (size_t)n);
	return j->owner != NULL && j->src != NULL && j->lo != NULL &&
	    j->hi != NULL && j->logscale != NULL;
}

/* Numbers the joint variables: set 0's shared ones, then each set's per
 * set ones. */
static void
map_vars(joint *j, const unsigned char *per)
{
	const fitprob *f0 = &j->set[0].fp;
	int s, i, n = 0;

	for (i = 0; i < f0->n; i++)
		if (!var_is_per(f0, i, per)) {
			for (s = 0; s < j->nsets; s++)
				j->set[s].col[i] = n;
			j->owner[n] = -1;
			j->src[n++] = i;
		}
	j->nshared = n;
	for (s = 0; s < j->nsets; s++)
		for (i = 0; i < f0->n; i++)
			if (var_is_per(f0, i, per)) {
				j->set[s].col[i] = n;
				j->owner[n] = s;
				j->src[n++] = i;
			}
	j->n = n;
	for (i = 0; i < n; i++) {
		const fitprob *fp = &j->set[j->owner[i] < 0 ? 0 :
		    j->owner[i]].fp;

		j->lo[i] = fp->lo[j->src[i]];
		j->hi[i] = fp->hi[j->src[i]];
		j->logscale[i] = fp->logscale[j->src[i]];
	}
}

static int
init_set(joint_set *js, model *m, const table *t, const fit_options *o,
    int k, bd_error *err)
{
	bd_error e;
	int rc;

	js->m = m;
	js->t = t;
	rc = fitprob_init(&js->fp, m, t, o->constraint, o->objective,
	    o->channel, NULL, &e);
	if (rc != BD_OK)
		return bd_fail(err, rc, "set %d: %s", k + 1, e.msg);
	js->fp.stab_scale = o->stab_scale;
	fitprob_set_margin(&js->fp, o->margin, o->resolved);
	return BD_OK;
}

int
joint_init(joint *j, model *const *m, const table *const *t, int nsets,
    const unsigned char *per, const fit_options *o, bd_error *err)
{
	int s, rc, nvar;

	memset(j, 0, sizeof *j);
	if (nsets < 2 || nsets > JOINT_MAX_SETS)
		return bd_fail(err, BD_ERR_INVAL, "a joint fit needs 2 to %d "
		    "data sets, not %d", JOINT_MAX_SETS, nsets);
	for (s = 0; s < nsets; s++) {
		if ((rc = init_set(&j->set[s], m[s], t[s], o, s, err)) != BD_OK) {
			j->nsets = s;
			joint_free(j);
			return rc;
		}
		j->nsets = s + 1;
		if (j->set[s].fp.n != j->set[0].fp.n) {
			joint_free(j);
			return bd_fail(err, BD_ERR_INVAL, "set %d: its model "
			    "has other free entries than set 1's", s + 1);
		}
	}
	j->nthreads = j->set[0].fp.nthreads;
	nvar = j->set[0].fp.n * nsets;
	if (!alloc_vars(j, nvar))
		goto nomem;
	for (s = 0; s < nsets; s++) {
		joint_set *js = &j->set[s];

		js->col = malloc(sizeof *js->col * (size_t)js->fp.n);
		js->x = malloc(sizeof *js->x * (size_t)js->fp.n *
		    (size_t)j->nthreads);
		js->jac = malloc(sizeof *js->jac * (size_t)js->fp.n *
		    (size_t)js->fp.nres);
		if (js->col == NULL || js->x == NULL || js->jac == NULL)
			goto nomem;
		j->nres += js->fp.nres;
	}
	map_vars(j, per);
	return BD_OK;
nomem:
	joint_free(j);
	return bd_fail(err, BD_ERR_NOMEM, "out of memory");
}

void
joint_free(joint *j)
{
	int s;

	for (s = 0; s < j->nsets; s++) {
		fitprob_free(&j->set[s].fp);
		free(j->set[s].col);
		free(j->set[s].x);
		free(j->set[s].jac);
	}
	free(j->owner);
	free(j->src);
	free(j->lo);
	free(j->hi);
	free(j->logscale);
	memset(j, 0, sizeof *j);
}

void
joint_start(const joint *j, double *x)
{
	int s, i;

	for (s = j->nsets - 1; s >= 0; s--) {
		const joint_set *js = &j->set[s];

		fitprob_start(&js->fp, js->x);
		for (i = 0; i < js->fp.n; i++)
			if (s == 0 || j->owner[js->col[i]] == s)
				x[js->col[i]] = js->x[i];
	}
}

void
joint_search_box(const joint *j, double *lo, double *hi)
{
	int s, i, n;

	for (s = 0; s < j->nsets; s++) {
		const joint_set *js = &j->set[s];

		n = js->fp.n;
		fitprob_search_box(&js->fp, js->x, js->x + n);
		for (i = 0; i < n; i++)
			if (s == 0 || j->owner[js->col[i]] == s) {
				lo[js->col[i]] = js->x[i];
				hi[js->col[i]] = js->x[n + i];
			}
	}
}

/* Set js's variables from the joint x, into its thread's scratch. */
static double *
gather(const joint_set *js, const double *x, int thread)
{
	double *xs = js->x + (size_t)thread * (size_t)js->fp.n;
	int i;

	for (i = 0; i < js->fp.n; i++)
		xs[i] = x[js->col[i]];
	return xs;
}

double
joint_value(const double *x, void *ctx, int thread)
{
	joint *j = ctx;
	double v = 0.0;
	int s;

	for (s = 0; s < j->nsets && isfinite(v); s++) {
		joint_set *js = &j->set[s];

		v += fitprob_value(&js->fp, gather(js, x, thread), thread,
		    NULL);
	}
	return isfinite(v) ? v : HUGE_VAL;
}

int
joint_residuals(const double *x, double *r, double *jac, void *ctx)
{
	joint *j = ctx;
	size_t row = 0;
	int s, a, b;

	if (jac != NULL)
		memset(jac, 0, sizeof *jac * (size_t)j->nres * (size_t)j->n);
	for (s = 0; s < j->nsets; s++) {
		joint_set *js = &j->set[s];
		const int n = js->fp.n;

		if (fitprob_residuals(&js->fp, gather(js, x, 0), r + row,
		    jac != NULL ? js->jac : NULL) != 0)
			return -1;
		if (jac != NULL)
			for (a = 0; a < js->fp.nres; a++)
				for (b = 0; b < n; b++)
					jac[(row + (size_t)a) * (size_t)j->n +
					    (size_t)js->col[b]] +=
					    js->jac[(size_t)a * (size_t)n +
					    (size_t)b];
		row += (size_t)js->fp.nres;
	}
	return 0;
}

void
joint_store(joint *j, const double *x)
{
	double p[MODEL_MAX_PARAM];
	int s;

	for (s = 0; s < j->nsets; s++) {
		joint_set *js = &j->set[s];

		fitprob_expand(&js->fp, gather(js, x, 0), p);
		fitprob_clamp(&js->fp, p);
		model_set_values(js->m, p);
	}
}

int
joint_criteria(const joint *j, residual_ic *ic, bd_error *err)
{
	residual_ic one;
	int s, rc;

	memset(ic, 0, sizeof *ic);
	for (s = 0; s < j->nsets; s++) {
		const joint_set *js = &j->set[s];

		rc = residual_criteria(js->m, js->t, js->fp.constraint,
		    js->fp.objective, 0, &one, err);
		if (rc != BD_OK)
			return rc;
		ic->n += one.n;
		ic->chi2 += one.chi2;
	}
	ic->k = j->n + 1;
	ic->aicc = residual_aicc(ic->chi2, ic->n, ic->k);
	ic->bic = residual_bic(ic->chi2, ic->n, ic->k);
	ic->trust = residual_aicc_trust(ic->n, ic->k);
	return BD_OK;
}

int
joint_ga(joint *j, const ga_options *go, double *x, double fx,
    volatile sig_atomic_t *stop, int *gens, bd_error *err)
{
	ga_workspace *w = ga_alloc(j->n, go);
	double *box = malloc(sizeof *box * 2 * (size_t)j->n);
	double *xb = malloc(sizeof *xb * (size_t)j->n), best;
	int *scale = malloc(sizeof *scale * (size_t)j->n), i, rc;
	ga_progress gp;

	if (w == NULL || box == NULL || xb == NULL || scale == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory, or bad GA "
		    "options");
		goto out;
	}
	for (i = 0; i < j->n; i++)
		scale[i] = j->logscale[i] ? GA_SCALE_LOG : GA_SCALE_LINEAR;
	joint_search_box(j, box, box + j->n);
	rc = ga_init(w, x, box, box + j->n, scale, joint_value, j);
	if (rc == BD_OK)
		rc = ga_run(w, NULL, NULL, stop);
	if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
		ga_best(w, xb, &best);
		ga_get_progress(w, &gp);
		*gens = gp.generation;
		if (isfinite(best) && best < fx)
			memcpy(x, xb, sizeof *x * (size_t)j->n);
	} else
		bd_fail(err, rc, "ga: %s", bd_strerror(rc));
out:
	ga_free(w);
	free(box);
	free(xb);
	free(scale);
	return rc;
}

/* joint_fit from x0 (NULL: the models' current values). */
static int
fit_from(joint *j, const fit_options *o, const double *x0, int do_ga,
    int do_refine, volatile sig_atomic_t *stop, joint_result *res,
    bd_error *err)
{
	double *x = malloc(sizeof *x * (size_t)j->n), t0 = util_now(), v;
	refine_options ro = o->refine;
	refine_summary sum;
	int rc = BD_OK;

	memset(res, 0, sizeof *res);
	memset(&sum, 0, sizeof sum);
	if (x == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	if (x0 != NULL)
		memcpy(x, x0, sizeof *x * (size_t)j->n);
	else
		joint_start(j, x);
	res->start_value = joint_value(x, j, 0);
	if (!isfinite(res->start_value)) {
		free(x);
		return bd_fail(err, BD_ERR_SINGULAR, "a set's model cannot be "
		    "evaluated at its current parameters");
	}
	if (do_ga)
		rc = joint_ga(j, &o->ga, x, res->start_value, stop,
		    &res->ga_gens, err);
	if (rc == BD_OK && do_refine) {
		ro.stop = stop;
		ro.progress = NULL;
		rc = refine_solve(&ro, j->n, x, j->lo, j->hi, j->nres,
		    joint_residuals, j, &sum);
		res->iterations = sum.iterations;
		snprintf(res->message, sizeof res->message, "%s",
		    sum.message);
		if (rc != BD_OK && rc != BD_ERR_INTERRUPTED)
			bd_fail(err, rc, "refine: %s", sum.message[0] ?
			    sum.message : bd_strerror(rc));
	} else if (rc == BD_OK)
		snprintf(res->message, sizeof res->message,
		    "generations done");
	if (rc == BD_ERR_INTERRUPTED)
		snprintf(res->message, sizeof res->message, "interrupted");
	if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
		v = joint_value(x, j, 0);
		if (v <= res->start_value) {
			joint_store(j, x);
			res->final_value = v;
		} else
			res->final_value = res->start_value;	/* kept */
	}
	res->time_s = util_now() - t0;
	refine_summary_free(&sum);
	free(x);
	return rc;
}

int
joint_fit(joint *j, const fit_options *o, int do_ga, int do_refine,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err)
{
	return fit_from(j, o, NULL, do_ga, do_refine, stop, res, err);
}

int
joint_refine_at(joint *j, const fit_options *o, const double *x,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err)
{
	return fit_from(j, o, x, 0, 1, stop, res, err);
}

/* Per-set marks and values ------------------------------------------- */

/* Grows *a (of *cap elements of size sz) to hold n + 1. */
static int
grow(void **a, int *cap, int n, size_t sz)
{
	void *b;
	int c = *cap ? 2 * *cap : 8;

	if (n < *cap)
		return BD_OK;
	if ((b = realloc(*a, sz * (size_t)c)) == NULL)
		return BD_ERR_NOMEM;
	*a = b;
	*cap = c;
	return BD_OK;
}

int
joint_state_is_per(const joint_state *js, const char *name)
{
	int i;

	for (i = 0; js != NULL && i < js->nper; i++)
		if (strcmp(js->per[i], name) == 0)
			return 1;
	return 0;
}

int
joint_state_mark(joint_state *js, const char *name, int on)
{
	void *a = js->per;
	int i;

	for (i = 0; i < js->nper; i++)
		if (strcmp(js->per[i], name) == 0)
			break;
	if (!on) {
		if (i < js->nper)
			memmove(js->per[i], js->per[i + 1], sizeof js->per[0] *
			    (size_t)(js->nper-- - i - 1));
		return BD_OK;
	}
	if (i < js->nper)
		return BD_OK;
	if (grow(&a, &js->capper, js->nper, sizeof js->per[0]) != BD_OK)
		return BD_ERR_NOMEM;
	js->per = a;
	snprintf(js->per[js->nper++], sizeof js->per[0], "%s", name);
	return BD_OK;
}

static joint_entry *
find_entry(const joint_state *js, const char *set, const char *par)
{
	int i;

	for (i = 0; js != NULL && i < js->nval; i++)
		if (strcmp(js->val[i].set, set) == 0 &&
		    strcmp(js->val[i].par, par) == 0)
			return &js->val[i];
	return NULL;
}

int
joint_state_get(const joint_state *js, const char *set, const char *par,
    double *v)
{
	const joint_entry *e = find_entry(js, set, par);

	if (e != NULL)
		*v = e->v;
	return e != NULL;
}

int
joint_state_put(joint_state *js, const char *set, const char *par,
    double v)
{
	joint_entry *e = find_entry(js, set, par);
	void *a = js->val;

	if (e == NULL) {
		if (grow(&a, &js->capval, js->nval, sizeof *js->val) != BD_OK)
			return BD_ERR_NOMEM;
		js->val = a;
		e = &js->val[js->nval++];
		snprintf(e->set, sizeof e->set, "%s", set);
		snprintf(e->par, sizeof e->par, "%s", par);
	}
	e->v = v;
	return BD_OK;
}

void
joint_state_forget_set(joint_state *js, const char *set)
{
	int i, n = 0;

	for (i = 0; js != NULL && i < js->nval; i++)
		if (strcmp(js->val[i].set, set) != 0)
			js->val[n++] = js->val[i];
	if (js != NULL)
		js->nval = n;
}

void
joint_state_free(joint_state *js)
{
	if (js == NULL)
		return;
	free(js->per);
	free(js->val);
	free(js);
}

joint_state *
joint_state_copy(const joint_state *js, int *failed)
{
	joint_state *c;

	*failed = 0;
	if (js == NULL)
		return NULL;
	if ((c = calloc(1, sizeof *c)) == NULL)
		goto fail;
	c->nper = c->capper = js->nper;
	c->nval = c->capval = js->nval;
	if ((js->nper > 0 && (c->per = malloc(sizeof *c->per *
	    (size_t)js->nper)) == NULL) || (js->nval > 0 && (c->val =
	    malloc(sizeof *c->val * (size_t)js->nval)) == NULL))
		goto fail;
	if (js->nper > 0)
		memcpy(c->per, js->per, sizeof *c->per * (size_t)js->nper);
	if (js->nval > 0)
		memcpy(c->val, js->val, sizeof *c->val * (size_t)js->nval);
	return c;
fail:
	joint_state_free(c);
	*failed = 1;
	return NULL;
}

int
joint_state_same(const joint_state *a, const joint_state *b)
{
	int i;

	if ((a ? a->nper : 0) != (b ? b->nper : 0) ||
	    (a ? a->nval : 0) != (b ? b->nval : 0))
		return 0;
	for (i = 0; a != NULL && i < a->nper; i++)
		if (strcmp(a->per[i], b->per[i]) != 0)
			return 0;
	for (i = 0; a != NULL && i < a->nval; i++)
		if (strcmp(a->val[i].set, b->val[i].set) != 0 ||
		    strcmp(a->val[i].par, b->val[i].par) != 0 ||
		    memcmp(&a->val[i].v, &b->val[i].v, sizeof a->val[i].v) != 0)
			return 0;
	return 1;
}

extern void dsyev_(char *jobz, char *uplo, int *n, double *a, int *lda,
    double *w, double *work, int *lwork, int *info);

/* se from the eigen-decomposition of the scaled J^T J in A (n x n,
 * overwritten by its eigenvectors), w its eigenvalues. */
static void
se_from_eigen(int n, const double *A, const double *w, const double *scale,
    double s2, double *se)
{
	double tol = 1e-12 * w[n - 1], v;
	int i, k;

	for (i = 0; i < n; i++) {
		v = 0.0;
		for (k = 0; k < n; k++) {
			double e = A[(size_t)k * (size_t)n + (size_t)i];

			if (w[k] <= tol) {
				if (fabs(e) > 1e-6) {
					v = NAN;
					break;
				}
				continue;
			}
			v += e * e / w[k];
		}
		se[i] = isnan(v) ? NAN : sqrt(s2 * v) * scale[i];
	}
}

int
joint_std_errors(joint *j, const residual_ic *ic, double *se, bd_error *err)
{
	const size_t n = (size_t)j->n, m = (size_t)j->nres;
	/* one block: x, scale, w (n each), r (m), jac (m n), A (n n) */
	double *x = malloc(sizeof *x * (3 * n + m + m * n + n * n));
	double *scale = x + n, *w = x + 2 * n, *r = x + 3 * n;
	double *jac = r + m, *A = jac + m * n, *work = NULL, q;
	int a, b, i, lwork = -1, info = 0, rc = BD_OK, nn = j->n;

	if (x == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	joint_start(j, x);
	if (joint_residuals(x, r, jac, j) != 0) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "the models cannot be "
		    "evaluated at their current values");
		goto out;
	}
	for (b = 0; b < nn; b++)
		scale[b] = fabs(x[b]) > 0.0 ? fabs(x[b]) : 1.0;
	for (a = 0; a < nn; a++)
		for (b = 0; b < nn; b++) {
			double sum = 0.0;

			for (i = 0; i < j->nres; i++)
				sum += jac[(size_t)i * n + (size_t)a] *
				    jac[(size_t)i * n + (size_t)b];
			A[(size_t)a * n + (size_t)b] = sum * scale[a] * scale[b];
		}
	dsyev_("V", "U", &nn, A, &nn, w, &q, &lwork, &info);
	lwork = info == 0 ? (int)q : 3 * nn;
	if ((work = malloc(sizeof *work * (size_t)(lwork > 1 ? lwork : 1))) ==
	    NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	dsyev_("V", "U", &nn, A, &nn, w, work, &lwork, &info);
	if (info != 0 || !(w[nn - 1] > 0.0)) {
		rc = bd_fail(err, BD_ERR_SOLVER, "the Jacobian has no rank");
		goto out;
	}
	se_from_eigen(nn, A, w, scale, ic->n > ic->k ? ic->chi2 /
	    (ic->n - ic->k) : NAN, se);
out:
	free(x);
	free(work);
	return rc;
}
