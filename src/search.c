/* search.c - multi-start search (see search.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "search.h"
#include "util.h"

const double search_ladder[SEARCH_LADDER_STEPS] = { 0.03, 0.3 };

search_options
search_default_options(void)
{
	search_options o;

	o.starts = 4;
	o.budget_s = 0.0;
	o.threads = 0;
	o.batch = 0;
	o.final_iter = 1;
	o.near_rel = 0.01;
	return o;
}

uint64_t
search_seed(uint64_t seed, int k)
{
	/* Knuth's multiplicative constant spreads consecutive starts. */
	return seed + (uint64_t)k * 2654435761u;
}

int
search_ga_starts(int k, model *m, int *ga, void *ctx)
{
	(void)k;
	(void)m;
	(void)ctx;
	*ga = 1;
	return 0;
}

int
search_init(search *s, const model *base, const table *t,
    const double *jstar, const fit_options *fo, const search_options *so,
    search_start_fn fn, void *ctx, fit_progress_fn cb, void *cbctx,
    volatile sig_atomic_t *stop)
{
	int k;

	memset(s, 0, sizeof *s);
	s->base = base;
	s->t = t;
	s->jstar = jstar;
	s->fo = *fo;
	s->ffo = *fo;
	s->so = so ? *so : search_default_options();
	s->fn = fn ? fn : search_ga_starts;
	s->ctx = ctx;
	s->cb = cb;
	s->cbctx = cbctx;
	s->stop = stop;
	/* Each start is one thread's work: its GA and its refine run on
	 * that thread alone. */
	s->fo.ga.threads = 1;
	s->fo.refine.threads = 1;
	s->fo.refine.max_iter = fo->screen_iter < fo->refine.max_iter ?
	    fo->screen_iter : fo->refine.max_iter;
	s->ladder = fo->margin > 0.0 || fo->resolved ||
	    fo->constraint == FIT_STABLE;
	if (s->ladder) {
		s->fo.refine.stall_iter = fo->screen_stall;
		s->fo.refine.stall_rel = fo->screen_stall_rel;
	}
#ifdef _OPENMP
	s->nthreads = s->so.threads > 0 ? s->so.threads : omp_get_max_threads();
#else
	s->nthreads = 1;
#endif
	if (s->so.batch <= 0)
		s->so.batch = s->nthreads;
	s->cap = 64;
	s->res.value = malloc(sizeof *s->res.value * (size_t)s->cap);
	s->res.start = malloc(sizeof *s->res.start * (size_t)s->cap);
	s->best_model = malloc(sizeof *s->best_model);
	s->res.best = -1;
	s->res.best_value = HUGE_VAL;
	s->t0 = util_now();
	s->decoupled = model_is_diagonal(base);
	for (k = 0; k < AX_COUNT; k++) {
		s->axis_best[k] = HUGE_VAL;
		s->axis_from[k] = -1;
	}
	if (s->decoupled)
		s->axis_model = malloc(sizeof *s->axis_model * AX_COUNT);
	if (s->res.value == NULL || s->res.start == NULL ||
	    s->best_model == NULL ||
	    (s->decoupled && s->axis_model == NULL)) {
		search_free(s);
		return BD_ERR_NOMEM;
	}
	return BD_OK;
}

void
search_free(search *s)
{
	free(s->res.value);
	free(s->res.start);
	free(s->best_model);
	free(s->axis_model);
	s->res.value = NULL;
	s->res.start = NULL;
	s->best_model = NULL;
	s->axis_model = NULL;
}

/* Whether parameter i of m belongs to axis a alone: a diagonal K or C
 * entry of that axis, or a sensor on one of that axis's channels. */
static int
axis_param(const model *m, int i, int a)
{
	const model_param *p = &m->par[i];

	if (p->kind == PAR_K || p->kind == PAR_C)
		return p->row == a && p->col == a;
	if (p->kind == PAR_SENSOR_F || p->kind == PAR_SENSOR_ZETA)
		return p->owner % AX_COUNT == a;
	return 0;
}

void
search_result_free(search_result *res)
{
	free(res->value);
	free(res->start);
	res->value = NULL;
	res->start = NULL;
}

/* Whether Ctrl-C (*stop) or the progress callback asked to stop. */
static int
stopped(const search *s)
{
	return (s->stop && *s->stop) || s->halt;
}

/* Whether another batch may be launched. */
static int
may_launch(const search *s)
{
	double el = util_now() - s->t0;

	if (s->done || s->next >= SEARCH_MAX_STARTS)
		return 0;
	if (s->so.starts > 0 && s->next >= s->so.starts)
		return 0;
	/* With a budget, at least one start runs. */
	if (s->so.budget_s > 0.0 && el >= s->so.budget_s && s->next > 0)
		return 0;
	return 1;
}

/* Progress of the starts as they run: the thread that runs the lowest
 * start of a batch speaks for all, so that the front end sees one
 * stream; every thread still obeys a stop request. */
typedef struct relay {
	search *s;
	int k;
	int speaker;
} relay;

static int
relay_progress(const fit_progress *p, void *ctx)
{
	relay *r = ctx;
	int stop = 0;

	if (r->speaker && r->s->cb != NULL) {
		fit_progress q = *p;

		q.elapsed_s = util_now() - r->s->t0;
#pragma omp critical(search_cb)
		stop = r->s->cb(&q, r->s->cbctx);
		if (stop)
			r->s->halt = 1;
	}
	return stop || r->s->halt;
}

/* One start: its model, its optional GA, its local refine.  Fills *v
 * with the objective reached, va with each axis's part of it, m with the
 * model and *st with how the start ended; returns 1 when the start
 * function has no start k, else the status. */
static int
run_one(search *s, int k, int speaker, model *m, double *v, double *va,
    search_start *st, bd_error *err)
{
	fit_options o = s->fo;
	fit_result r;
	relay rl = { s, k, speaker };
	int ga = 0, rc, a, step;

	memcpy(m, s->base, sizeof *m);
	*v = HUGE_VAL;
	for (a = 0; a < AX_COUNT; a++)
		va[a] = HUGE_VAL;
	memset(st, 0, sizeof *st);
	rc = s->fn(k, m, &ga, s->ctx);
	if (rc != 0)
		return rc;
	o.ga.seed = search_seed(s->fo.ga.seed, k);
	if (ga) {
		fit_options og = o;

		if (s->ladder)
			og.stab_scale *= search_ladder[0];
		rc = fit_ga(m, s->t, s->jstar, &og, relay_progress, &rl,
		    s->stop, &r, err);
		st->ga_steps = r.steps;
		if (rc == BD_ERR_INTERRUPTED) {
			*v = r.final_value;
			st->cut = SEARCH_CUT_GA;
		}
		if (rc != BD_OK)
			return rc;
	}
	/* the ladder's lower weights, then the full one (search.h) */
	for (step = 0; s->ladder && step < SEARCH_LADDER_STEPS; step++) {
		fit_options ol = o;

		ol.stab_scale *= search_ladder[step];
		rc = fit_refine(m, s->t, s->jstar, &ol, relay_progress, &rl,
		    s->stop, &r, err);
		st->refine_steps += r.steps;
		if (rc != BD_OK)
			break;
	}
	if (!s->ladder || rc == BD_OK) {
		rc = fit_refine(m, s->t, s->jstar, &o, relay_progress, &rl,
		    s->stop, &r, err);
		st->refine_steps += r.steps;
	} else if (rc == BD_ERR_INTERRUPTED) {
		/* cut on the ladder: the start's value at the full weight,
		 * as every other start's */
		o.refine.max_iter = 0;
		if (fit_refine(m, s->t, s->jstar, &o, NULL, NULL, NULL, &r,
		    err) != BD_OK)
			r.final_value = HUGE_VAL;
	}
	if (rc == BD_ERR_INTERRUPTED)
		st->cut = SEARCH_CUT_REFINE;
	/* A start where the model cannot be evaluated is a lost start, not
	 * a failed search. */
	if (rc == BD_ERR_SINGULAR)
		return BD_OK;
	if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
		*v = r.final_value;
		for (a = 0; a < AX_COUNT; a++)
			va[a] = objective_axis_share(&r.r, a);
	}
	return rc;
}

int
search_iterate(search *s)
{
	model *ms;
	double *vs, *vas;
	search_start *sts;
	int *rcs, n, i, a, rc = BD_OK;

	if (stopped(s))
		return BD_ERR_INTERRUPTED;
	if (!may_launch(s))
		return SEARCH_DONE;
	n = s->so.batch;
	if (s->so.starts > 0 && s->next + n > s->so.starts)
		n = s->so.starts - s->next;
	if (s->next + n > SEARCH_MAX_STARTS)
		n = SEARCH_MAX_STARTS - s->next;
	if (s->next + n > s->cap) {
		int cap = 2 * (s->next + n);
		double *nv = realloc(s->res.value, sizeof *nv * (size_t)cap);
		search_start *ns;

		if (nv == NULL)
			return bd_fail(&s->err, BD_ERR_NOMEM, "out of memory");
		s->res.value = nv;
		ns = realloc(s->res.start, sizeof *ns * (size_t)cap);
		if (ns == NULL)
			return bd_fail(&s->err, BD_ERR_NOMEM, "out of memory");
		s->res.start = ns;
		s->cap = cap;
	}
	ms = malloc(sizeof *ms * (size_t)n);
	vs = malloc(sizeof *vs * (size_t)n);
	vas = malloc(sizeof *vas * AX_COUNT * (size_t)n);
	rcs = malloc(sizeof *rcs * (size_t)n);
	sts = malloc(sizeof *sts * (size_t)n);
	if (ms == NULL || vs == NULL || vas == NULL || rcs == NULL ||
	    sts == NULL) {
		free(ms);
		free(vs);
		free(vas);
		free(rcs);
		free(sts);
		return bd_fail(&s->err, BD_ERR_NOMEM, "out of memory");
	}
#pragma omp parallel for schedule(dynamic, 1) num_threads(s->nthreads)
	for (i = 0; i < n; i++) {
		bd_error e;

		rcs[i] = run_one(s, s->next + i, i == 0, &ms[i], &vs[i],
		    vas + AX_COUNT * i, &sts[i], &e);
		if (rcs[i] < 0 && rcs[i] != BD_ERR_INTERRUPTED)
#pragma omp critical(search_err)
			s->err = e;
	}
	/* In index order, so that the result does not depend on which
	 * thread ran what. */
	for (i = 0; i < n; i++) {
		if (rcs[i] == 1) {
			s->done = 1;
			break;
		}
		if (rcs[i] < 0 && rcs[i] != BD_ERR_INTERRUPTED) {
			rc = rcs[i];
			break;
		}
		s->res.start[s->res.nstarts] = sts[i];
		s->res.ncut += sts[i].cut != SEARCH_RAN;
		s->res.value[s->res.nstarts++] = vs[i];
		if (vs[i] < s->res.best_value) {
			s->res.best_value = vs[i];
			s->res.best = s->next + i;
			memcpy(s->best_model, &ms[i], sizeof *s->best_model);
		}
		/* a start function may couple what the base did not */
		if (s->decoupled && !model_is_diagonal(&ms[i]))
			s->decoupled = 0;
		for (a = 0; s->decoupled && isfinite(vs[i]) && a < AX_COUNT;
		    a++)
			if (vas[AX_COUNT * i + a] < s->axis_best[a]) {
				s->axis_best[a] = vas[AX_COUNT * i + a];
				s->axis_from[a] = s->next + i;
				memcpy(&s->axis_model[a], &ms[i],
				    sizeof s->axis_model[a]);
			}
		if (rcs[i] == BD_ERR_INTERRUPTED)
			rc = BD_ERR_INTERRUPTED;
	}
	s->next += n;
	free(ms);
	free(vs);
	free(vas);
	free(rcs);
	free(sts);
	if (rc == BD_OK && s->cb != NULL) {
		fit_progress p;

		memset(&p, 0, sizeof p);
		p.stage = "starts";
		p.step = s->res.nstarts;
		p.total = s->so.starts;
		p.best = s->res.best_value;
		p.elapsed_s = util_now() - s->t0;
		if (s->cb(&p, s->cbctx)) {
			s->halt = 1;
			rc = BD_ERR_INTERRUPTED;
		}
	}
	if (rc == BD_OK && stopped(s))
		rc = BD_ERR_INTERRUPTED;
	if (rc == BD_OK && !may_launch(s)) {
		s->res.budget_hit = s->so.budget_s > 0.0 && !s->done &&
		    (s->so.starts == 0 || s->next < s->so.starts) &&
		    util_now() - s->t0 >= s->so.budget_s;
		return SEARCH_DONE;
	}
	return rc;
}

/* The decoupled axes' combination (see search.h): each axis's entries
 * from the start that fitted it best, refined like a start.  Replaces
 * the best start when it is better. */
static void
recombine(search *s)
{
	model *m = malloc(sizeof *m);
	fit_options o = s->fo;
	fit_result r;
	bd_error e;
	int a, i;

	if (m == NULL)
		return;
	memcpy(m, s->best_model, sizeof *m);
	for (a = 0; a < AX_COUNT; a++)
		for (i = 0; i < m->np; i++)
			if (axis_param(m, i, a))
				m->par[i].value = s->axis_model[a].par[i].value;
	if (fit_refine(m, s->t, s->jstar, &o, NULL, NULL, s->stop, &r, &e) ==
	    BD_OK && r.final_value < s->res.best_value) {
		s->res.best_value = r.final_value;
		memcpy(s->best_model, m, sizeof *m);
		s->res.recombined = 1;
	}
	free(m);
}

/* Gives the result, with its arrays, to the caller. */
static void
hand_over(search *s, search_result *res)
{
	*res = s->res;
	s->res.value = NULL;
	s->res.start = NULL;
}

int
search_finish(search *s, model *out, search_result *res, bd_error *err)
{
	int rc = BD_OK, k;

	if (s->decoupled && s->res.best >= 0 && !stopped(s) &&
	    (s->axis_from[0] != s->res.best || s->axis_from[1] !=
	    s->res.best || s->axis_from[2] != s->res.best))
		recombine(s);

	if (s->res.best < 0) {
		s->res.status = bd_fail(err, BD_ERR_SOLVER, "no start could be "
		    "fitted");
		hand_over(s, res);
		return res->status;
	}
	if (s->so.final_iter > 0 && !stopped(s)) {
		rc = fit_refine(s->best_model, s->t, s->jstar, &s->ffo, s->cb,
		    s->cbctx, s->stop, &s->res.final, err);
		if (rc != BD_OK && rc != BD_ERR_INTERRUPTED) {
			s->res.status = rc;
			hand_over(s, res);
			return rc;
		}
		s->res.cap_hit = rc == BD_OK &&
		    s->res.final.steps >= s->ffo.refine.max_iter;
		s->res.final_cut = rc == BD_ERR_INTERRUPTED;
	} else {
		/* The best start as it is: its numbers, without a refine. */
		fit_options o = s->ffo;

		o.refine.max_iter = 0;
		fit_refine(s->best_model, s->t, s->jstar, &o, NULL, NULL, NULL,
		    &s->res.final, err);
		if (stopped(s))
			rc = BD_ERR_INTERRUPTED;
	}
	memcpy(out, s->best_model, sizeof *out);
	s->res.near = 0;
	for (k = 0; k < s->res.nstarts; k++)
		s->res.near += s->res.value[k] <= s->res.final.final_value *
		    (1.0 + s->so.near_rel) + 1e-300;
	s->res.time_s = util_now() - s->t0;
	s->res.status = rc;
	hand_over(s, res);
	return rc;
}

int
search_run(model *m, const table *t, const double *jstar,
    const fit_options *fo, const search_options *so, search_start_fn fn,
    void *ctx, fit_progress_fn cb, void *cbctx,
    volatile sig_atomic_t *stop, search_result *res, bd_error *err)
{
	search s;
	int rc;

	memset(res, 0, sizeof *res);
	if (search_init(&s, m, t, jstar, fo, so, fn, ctx, cb, cbctx, stop) !=
	    BD_OK)
		return res->status = bd_fail(err, BD_ERR_NOMEM, "out of memory");
	while ((rc = search_iterate(&s)) == BD_OK)
		;
	if (rc < 0 && rc != BD_ERR_INTERRUPTED) {
		if (err != NULL)
			*err = s.err;
		search_free(&s);
		return res->status = rc;
	}
	rc = search_finish(&s, m, res, err);
	if (rc == BD_OK && stopped(&s))
		rc = BD_ERR_INTERRUPTED;
	search_free(&s);
	return res->status = rc;
}
