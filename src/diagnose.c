/* diagnose.c - the stages of a diagnosis (diagnose.h): the analysis of
 * the model as given, the base's search, the candidates' rounds, the
 * refits and the cross-validation, and the time budget that binds
 * them.  Fits and scores are in diag_score.c, the candidates
 * in diag_cand.c, the verdict from the scores in diag_decide.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "diag_int.h"
#include "noise.h"
#include "response.h"
#include "util.h"

diag_options
diag_default_options(void)
{
	diag_options o;

	o.kinds = KIND_BIT(EXT_MISSING_SEGMENT) | KIND_BIT(EXT_MASS_MISMATCH) |
	    KIND_BIT(EXT_SENSOR_RESONANCE) | KIND_BIT(EXT_HYSTERETIC_DAMPING) |
	    KIND_BIT(EXT_SEAT_CUSHION) | KIND_BIT(EXT_AXIS_COUPLING) |
	    KIND_BIT(EXT_ROTATION);
	o.constraint = FIT_FREE;
	o.margin = 0.0;
	o.resolved = 0;
	o.max_iter = 2000;
	o.start_iter = 200;
	o.base_starts = 8;
	o.budget_s = 90.0;
	o.search_share = 0.75;
	o.min_rounds = 1;
	o.rounds = 0;
	o.seed = 1;
	o.nblocks = 5;
	o.aicc_max = -10.0;
	o.bic_max = -10.0;
	o.cv_min = 0.1;
	o.cv_share = 0.25;
	o.tie_aicc = 4.0;
	o.threads = 0;
	o.refit_time_s = 0.0;
	return o;
}

void
diag_model_name(const char *base, int kind, char *buf, size_t size)
{
	snprintf(buf, size, "%.*s+%s", (int)(MODEL_NAME_MAX - 2 -
	    strlen(extend_kind_name(kind))), base, extend_kind_name(kind));
}

/* The base's start function: start 0 is the model as given, refined;
 * the others run the GA from it. */
static int
base_start(int k, model *m, int *ga, void *ctx)
{
	(void)m;
	(void)ctx;
	*ga = k > 0;
	return 0;
}

/* The stages ------------------------------------------------------- */

static int
report_progress(const diag_work *w, const char *stage, int done, int total)
{
	return w->cb != NULL && w->cb(stage, done, total, w->ctx);
}

/* The budget: every rule of the time budget is here. */

/* Under a budget, the shares of it that the base's search and the
 * candidates' fixed starts may take (from the start) before they launch
 * no more starts, and the cap of each start's refine.  On a diagonal
 * base they never bind; on all 108 entries the base and the fixed
 * starts alone took the whole budget. */
#define DIAG_BASE_SHARE 0.15
#define DIAG_FIXED_SHARE 0.45

/* Whether the search share of the budget is spent (never under
 * rounds=). */
static int
share_spent(const diag_work *w)
{
	return w->o.rounds == 0 &&
	    util_now() - w->t0 > w->o.search_share * w->o.budget_s;
}

/* The GA rounds run exactly o.rounds when that is set; else at least
 * o.min_rounds, then while the search share of the budget lasts; no
 * GA batch is launched after it (diag_iterate), so that the rounds end
 * near it even where one round takes half the budget. */
static int
rounds_over(const diag_work *w)
{
	if (w->o.rounds > 0)
		return w->round >= w->o.rounds;
	return w->round >= w->o.min_rounds && share_spent(w);
}

/* Caps fo's refines and so's launching at share of the budget from the
 * start, when there is a budget. */
static void
budget_search(const diag_work *w, double share, fit_options *fo,
    search_options *so)
{
	double b = w->o.budget_s;

	if (w->o.rounds > 0)
		return;
	fo->refine.time_limit_s = fmin(fo->refine.time_limit_s,
	    DIAG_BASE_SHARE * b);
	so->budget_s = fmax(1e-3, w->t0 + share * b - util_now());
}

/* Whether the whole budget is spent (never under rounds=). */
static int
budget_spent(const diag_work *w)
{
	return w->o.rounds == 0 && util_now() - w->t0 > w->o.budget_s;
}

/* The time the next refit after the rounds may take, when units refits
 * in a row (or nt at a time) are left before the deadline and the
 * w->tail_done units run since the rounds ended took their average so
 * far: what the others leave at that rate, and at least an equal share
 * of what remains (never below DIAG_TAIL_MIN_S).  0 (no limit) without a
 * deadline, as under rounds=, so that nothing is cut.  On a diagonal
 * base that never binds; on all 108 entries it keeps the diagnosis
 * within its budget. */
#define DIAG_TAIL_MIN_S 0.05

/* Whether the deadline of the refits has passed: the full refits of
 * step 3 then keep their best start as it is, and the base takes no
 * share (step 4). */
static int
budget_past(const diag_work *w)
{
	return w->deadline > 0.0 && util_now() > w->deadline;
}

static double
diag_time_left(const diag_work *w, int units)
{
	double avg, rem;

	if (!(w->deadline > 0.0))
		return 0.0;
	avg = (util_now() - w->t0 - w->rep.rounds_end_s) / w->tail_done;
	rem = w->deadline - util_now();
	if (units < 1)
		units = 1;
	return fmax(DIAG_TAIL_MIN_S, fmax(rem / units, rem - avg *
	    (units - 1)));
}

diag_work *
diag_alloc(const diag_options *o)
{
	diag_work *w = calloc(1, sizeof *w);

	if (w == NULL)
		return NULL;
	w->o = o != NULL ? *o : diag_default_options();
	w->cs = calloc(DIAG_MAX_CAND, sizeof *w->cs);
	w->trial = malloc(sizeof *w->trial);
	if (w->cs == NULL || w->trial == NULL) {
		diag_free(w);
		return NULL;
	}
	return w;
}

void
diag_set_progress(diag_work *w, diag_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop)
{
	w->cb = cb;
	w->ctx = ctx;
	w->stop = stop;
}

/* Step 1: the base's own multi-start search in noise units, from the
 * model m as given and from GA starts. */
static int
init_base(diag_work *w, const model *m, bd_error *err)
{
	diag_report *rep = &w->rep;
	fit_options fo = diag_fit_options(&w->o, w->o.max_iter);
	search_options so = diag_search_options(w->nt, w->o.max_iter);
	int rc;

	report_progress(w, "base", 0, w->o.base_starts);
	memcpy(rep->base_model, m, sizeof *m);
	so.starts = w->o.base_starts;
	budget_search(w, DIAG_BASE_SHARE, &fo, &so);
	rc = search_run(rep->base_model, w->wt, NULL, &fo, &so, base_start,
	    NULL, NULL, NULL, w->stop, &w->br, err);
	if (rc != BD_OK && rc != BD_ERR_INTERRUPTED)
		return bd_prefix(err, rc, "diagnose: the base model could not "
		    "be refitted: ");
	w->interrupted |= rc == BD_ERR_INTERRUPTED;
	rep->base_starts = w->br.nstarts;
	rep->base_near = w->br.near;
	diag_score(rep->base_model, w->wt, w->o.constraint, 0, &rep->base);
	rep->nres = rep->base.n;
	if (!rep->base.ok)
		return bd_fail(err, BD_ERR_SOLVER, "diagnose: the base model "
		    "could not be refitted");
	return BD_OK;
}

/* Step 2: the candidates, each with its own search from the base
 * optimum.  Sets the searches up and runs their fixed starts: the
 * extension switched off, then its grid.  The GA starts run in rounds
 * (diag_iterate). */
static int
init_cands(diag_work *w, const table *t, bd_error *err)
{
	diag_report *rep = &w->rep;
	fit_options fo = diag_fit_options(&w->o, w->o.max_iter);
	diag_features ft;
	int i, ch, rc;

	memset(&ft, 0, sizeof ft);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (rep->ch[ch].have)
			diag_add_features(&ft, ch, &rep->ch[ch].rep);
	diag_refit_features(rep->base_model, w->wt, &ft);
	w->nc = diag_make_cands(rep->base_model, t, rep, &ft, &w->o, w->cs,
	    DIAG_MAX_CAND, w->skip);
	for (i = 0; i < w->nc; i++) {
		search_options so = diag_search_options(w->nt, w->o.max_iter);

		so.starts = w->cs[i].ngrid + 1;	/* the fixed starts first */
		fo.constraint = w->cs[i].constraint;
		budget_search(w, DIAG_FIXED_SHARE, &fo, &so);
		if (search_init(&w->cs[i].s, rep->base_model, w->wt, NULL, &fo,
		    &so, diag_cand_start, &w->cs[i], NULL, NULL, w->stop) !=
		    BD_OK)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		w->cs[i].live = 1;
	}
	if (report_progress(w, "candidates", 0, w->nc))
		w->interrupted = 1;
	for (i = 0; i < w->nc && !w->interrupted; i++) {
		diag_cand *c = &w->cs[i];

		/* past the fixed starts' share only the nested start runs */
		if (w->o.rounds == 0 && util_now() - w->t0 >
		    DIAG_FIXED_SHARE * w->o.budget_s)
			c->s.so.starts = 1;
		while ((rc = search_iterate(&c->s)) == BD_OK)
			;
		if (rc == BD_ERR_INTERRUPTED)
			w->interrupted = 1;
		else if (rc < 0) {
			if (err != NULL)
				*err = c->s.err;
			return rc;
		}
		c->fixed_done = 1;
		c->s.so.budget_s = 0.0;	/* the GA rounds keep their own */
		diag_rank_grid(c);
		if (c->ga_starts)
			c->s.so.starts = SEARCH_MAX_STARTS;
		if (c->s.res.best >= 0) {
			c->seed = malloc(sizeof *c->seed);
			if (c->seed != NULL)
				memcpy(c->seed, c->s.best_model,
				    sizeof *c->seed);
		}
	}
	if (!w->interrupted)
		diag_prune_coupling(w->cs, w->nc, DIAG_COUPLING_KEEP);
	return BD_OK;
}

int
diag_init(diag_work *w, const model *m, const table *t, bd_error *err)
{
	diag_report *rep = &w->rep;
	int rc;

	if (w->t0 != 0.0)
		return bd_fail(err, BD_ERR_INVAL, "diagnose: the workspace "
		    "has served a diagnosis already");
	w->t0 = util_now();
	if (t == NULL || t->n < 2 * w->o.nblocks)
		return bd_fail(err, BD_ERR_NODATA, "diagnose: need data with "
		    "at least %d frequencies", 2 * w->o.nblocks);
	w->sigma = malloc(sizeof *w->sigma * CH_COUNT * (size_t)t->n);
	if (w->sigma == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	noise_sigma(t, w->sigma, rep->noise_c);
	rc = diag_analyse(m, t, &w->o, w->sigma, rep, err);
	if (rc != BD_OK)
		return rc;
	w->wt = diag_noise_table(t, rep, w->sigma);
	w->block_of = malloc(sizeof *w->block_of * (size_t)t->n);
	rep->base_model = malloc(sizeof *rep->base_model);
	if (w->wt == NULL || w->block_of == NULL || rep->base_model == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	residual_cv_interleaved(t->n, w->o.nblocks, w->block_of);
#ifdef _OPENMP
	w->nt = w->o.threads > 0 ? w->o.threads : omp_get_max_threads();
#else
	w->nt = 1;
#endif
	rc = init_base(w, m, err);
	if (rc == BD_OK || rc == BD_ERR_INTERRUPTED)
		rc = init_cands(w, t, err);
	if (rc != BD_OK)
		return rc;
	w->ready = 1;
	return w->interrupted ? BD_ERR_INTERRUPTED : BD_OK;
}

/* One GA round: a batch of GA starts for each candidate still in the
 * search.  After the first DIAG_FOCUS_AFTER rounds only the DIAG_FOCUS
 * most promising candidates go on: the verdict is decided among them,
 * and a poor candidate made good would have shown by then. */
int
diag_iterate(diag_work *w, bd_error *err)
{
	int i, rc, any = 0;

	if (!w->ready || w->finished)
		return bd_fail(err, BD_ERR_INVAL, "diagnose: no diagnosis "
		    "under way");
	if (w->interrupted)
		return BD_ERR_INTERRUPTED;
	if (w->done)
		return DIAG_DONE;
	if (w->round >= DIAG_FOCUS_AFTER)
		diag_focus(w->cs, w->nc, DIAG_FOCUS);
	if (rounds_over(w) || w->round >= 1000) {
		w->done = 1;
		return DIAG_DONE;
	}
	if (report_progress(w, "round", w->round + 1, w->nc))
		w->interrupted = 1;
	for (i = 0; i < w->nc && !w->interrupted; i++) {
		diag_cand *c = &w->cs[i];

		if (c->ga_starts == 0 || c->seed == NULL || c->dropped ||
		    share_spent(w))
			continue;
		rc = search_iterate(&c->s);
		if (rc == BD_ERR_INTERRUPTED)
			w->interrupted = 1;
		else if (rc < 0) {
			if (err != NULL)
				*err = c->s.err;
			w->ready = 0;
			return rc;
		}
		any |= rc == BD_OK;
	}
	w->rep.rounds = ++w->round;
	if (w->interrupted)
		return BD_ERR_INTERRUPTED;
	w->done = !any;
	return w->done ? DIAG_DONE : BD_OK;
}

/* Step 3: the full refit of each candidate's best start, nt at a time;
 * a mass scale also gets its line search and a fresh search. */
static void
refit_cands(diag_work *w)
{
	diag_cand *cs = w->cs;
	int i;

	double tl = w->deadline > 0.0 ? fmax(DIAG_TAIL_MIN_S, 0.5 *
	    (w->deadline - util_now()) / w->u3) : 0.0;

	if (report_progress(w, "refits", 0, w->nc))
		w->interrupted = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(w->nt)
	for (i = 0; i < w->nc; i++) {
		cs[i].m = malloc(sizeof *cs[i].m);
		if (cs[i].m == NULL)
			continue;
		/* under a budget the full refits may take half of what
		 * is left, the base's share and the cross-validation the
		 * rest */
		if (tl > 0.0)
			cs[i].s.ffo.refine.time_limit_s = fmin(
			    cs[i].s.ffo.refine.time_limit_s, tl);
		if (budget_past(w))	/* the best start as it is */
			cs[i].s.so.final_iter = 0;
		if (search_finish(&cs[i].s, cs[i].m, &cs[i].res, NULL) !=
		    BD_OK && cs[i].res.best < 0) {
			free(cs[i].m);
			cs[i].m = NULL;
		} else if (cs[i].kind == EXT_MASS_MISMATCH &&
		    !(w->stop && *w->stop) && !budget_past(w)) {
			diag_options om = w->o;

			/* its refits may each take a quarter of what is
			 * left: on a diagonal base that never binds */
			if (w->deadline > 0.0)
				om.refit_time_s = fmax(DIAG_TAIL_MIN_S, 0.25 *
				    (w->deadline - util_now()));
			diag_mass_line_search(cs[i].m, w->wt, &om, w->stop);
			/* a fresh search launches starts for at least 5 s */
			if (tl == 0.0 || w->deadline - util_now() > fmax(5.0,
			    0.1 * w->o.budget_s))
				diag_mass_fresh_search(cs[i].m,
				    w->rep.base_model, w->wt, &om, w->stop);
			diag_mass_line_search(cs[i].m, w->wt, &om, w->stop);
		}
	}
}

/* Step 4: the base takes whatever a candidate's search found for the
 * base's own part, one candidate at a time: switched off and refined, a
 * candidate that only found a better base is no longer better than the
 * base. */
static void
base_share(diag_work *w)
{
	diag_report *rep = &w->rep;
	int i;

	for (i = 0; i < w->nc && !w->interrupted && !budget_past(w); i++) {
		diag_fit df;

		if (w->cs[i].m == NULL)
			continue;
		w->tail_done = w->u3 + i;
		memcpy(w->trial, rep->base_model, sizeof *w->trial);
		diag_base_part(w->cs[i].m, w->trial);
		diag_refit(w->trial, w->wt, &w->o, w->o.max_iter,
		    diag_time_left(w, w->nc - i + w->u5), w->stop, &df);
		rep->tail_cut += df.cut;
		if (df.ok && df.rss < rep->base.rss * (1.0 - 1e-9)) {
			memcpy(rep->base_model, w->trial, sizeof *w->trial);
			diag_score(rep->base_model, w->wt, w->o.constraint,
			    0, &rep->base);
			rep->base_improved++;
		}
	}
}

/* Step 4b: the rotations, which run fixed starts alone, start again
 * from the base that step 4 improved. */
static void
rebase_fixed(diag_work *w)
{
	int i;

	for (i = 0; i < w->nc && !w->interrupted && w->rep.base_improved; i++)
		if (w->cs[i].m != NULL && w->cs[i].kind == EXT_ROTATION)
			diag_rebase(w->cs[i].m, w->rep.base_model, w->wt, &w->o,
			    diag_time_left(w, w->u5 + 1), w->stop);
}

/* The report's candidates: cand i is cs[i], scored; the kinds skipped
 * follow. */
static void
report_cands(diag_work *w)
{
	diag_report *rep = &w->rep;
	int i, kind;

	for (i = 0; i < w->nc; i++) {
		diag_candidate *dc = &rep->cand[rep->ncand++];
		diag_cand *c = &w->cs[i];

		dc->kind = c->kind;
		dc->starts = c->res.nstarts;
		dc->near = c->res.near;
		snprintf(dc->label, sizeof dc->label, "%s",
		    extend_kind_name(c->kind));
		if (c->m == NULL) {
			snprintf(dc->skip, sizeof dc->skip,
			    "no start could be fitted");
			continue;
		}
		dc->m = c->m;
		c->m = NULL;
		/* the scale is one fitted number, not a parameter */
		diag_score(dc->m, w->wt, c->constraint,
		    dc->kind == EXT_MASS_MISMATCH, &dc->fit);
	}
	for (kind = 0; kind < EXT_COUNT; kind++)
		if ((w->o.kinds & KIND_BIT(kind)) && w->skip[kind][0] != '\0' &&
		    rep->ncand < DIAG_MAX_CAND) {
			diag_candidate *dc = &rep->cand[rep->ncand++];

			dc->kind = kind;
			snprintf(dc->label, sizeof dc->label, "%s",
			    extend_kind_name(kind));
			memcpy(dc->skip, w->skip[kind], sizeof dc->skip);
		}
}

/* Step 5: cross-validation of the base and every candidate, block by
 * block, nt at a time.  Returns BD_OK or BD_ERR_NOMEM. */
static int
cross_validate(diag_work *w, bd_error *err)
{
	diag_report *rep = &w->rep;
	const int nb = w->o.nblocks, ncv = (rep->ncand + 1) * nb;
	double *cv = malloc(sizeof *cv * (size_t)ncv), tlim;
	int i;

	if (cv == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	if (report_progress(w, "cross-validation", 0, ncv))
		w->interrupted = 1;
	w->tail_done = w->u3 + w->nc;
	tlim = diag_time_left(w, (ncv + w->nt - 1) / w->nt);
#pragma omp parallel for schedule(dynamic, 1) num_threads(w->nt)
	for (i = 0; i < ncv; i++) {
		int j = i / nb, b = i % nb, cut = 0;
		const model *mm = j == 0 ? rep->base_model : rep->cand[j - 1].m;
		int ok = j == 0 || rep->cand[j - 1].fit.ok;
		diag_options oc = w->o;

		/* each model refitted under its own constraint */
		if (j > 0)
			oc.constraint = w->cs[j - 1].constraint;
		cv[i] = HUGE_VAL;
		if (mm != NULL && ok && !(w->stop && *w->stop))
			cv[i] = diag_cv_one(mm, w->wt, w->block_of, b,
			    &oc, w->o.max_iter, tlim, &cut, w->stop);
		if (cut) {
#pragma omp atomic
			rep->tail_cut++;
		}
	}
	for (i = 0; i <= rep->ncand; i++) {
		diag_fit *f = i == 0 ? &rep->base : &rep->cand[i - 1].fit;
		int b;

		f->cv_err = 0.0;
		for (b = 0; b < nb; b++)
			f->cv_err += cv[i * nb + b];
	}
	free(cv);
	return BD_OK;
}

/* Each fitted candidate against the base: the deltas, what it found,
 * and the verdict. */
static void
compare_cands(diag_work *w)
{
	diag_report *rep = &w->rep;
	int i, ch;

	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *dc = &rep->cand[i];

		if (i >= w->nc || dc->m == NULL || !dc->fit.ok)
			continue;
		dc->daicc = dc->fit.aicc - rep->base.aicc;
		dc->dbic = dc->fit.bic - rep->base.bic;
		dc->cv_gain = isfinite(dc->fit.cv_err) ? 1.0 - dc->fit.cv_err /
		    rep->base.cv_err : -HUGE_VAL;
		for (ch = 0; ch < CH_COUNT; ch++)
			dc->dchi2[ch] = dc->fit.chi2[ch] - rep->base.chi2[ch];
		diag_describe(&w->cs[i], dc);
	}
	diag_decide(rep, &w->o);
}

/* Steps 3 to 5 refit each candidate, give the base its share of each
 * and cross-validate.  Under a budget (o.rounds == 0) the refits of
 * steps 4 and 5 may each take what the rest leave at the rate seen so
 * far (diag_time_left). */
int
diag_finish(diag_work *w, diag_report *rep, bd_error *err)
{
	int rc;

	memset(rep, 0, sizeof *rep);
	if (!w->ready || w->finished)
		return bd_fail(err, BD_ERR_INVAL, "diagnose: no diagnosis "
		    "under way");
	w->finished = 1;
	w->rep.budget_hit = budget_spent(w);
	w->rep.rounds_end_s = util_now() - w->t0;
	w->deadline = w->o.rounds == 0 ? w->t0 + w->o.budget_s : 0.0;
	w->u3 = (w->nc + w->nt - 1) / w->nt;
	w->u5 = ((w->nc + 1) * w->o.nblocks + w->nt - 1) / w->nt;
	refit_cands(w);
	base_share(w);
	rebase_fixed(w);
	report_cands(w);
	rc = cross_validate(w, err);
	if (rc != BD_OK) {
		diag_report_free(&w->rep);
		return rc;
	}
	compare_cands(w);
	w->rep.tail_s = util_now() - w->t0 - w->rep.rounds_end_s;
	rc = w->stop && *w->stop ? BD_ERR_INTERRUPTED : BD_OK;
	if (w->interrupted)
		rc = BD_ERR_INTERRUPTED;
	if (rc == BD_ERR_INTERRUPTED)
		bd_fail(err, rc, "diagnose: interrupted");
	w->rep.time_s = util_now() - w->t0;
	*rep = w->rep;
	memset(&w->rep, 0, sizeof w->rep);
	return rc;
}

void
diag_free(diag_work *w)
{
	int i;

	if (w == NULL)
		return;
	for (i = 0; w->cs != NULL && i < w->nc; i++) {
		if (w->cs[i].live)
			search_free(&w->cs[i].s);
		search_result_free(&w->cs[i].res);
		free(w->cs[i].seed);
		free(w->cs[i].m);
	}
	search_result_free(&w->br);
	free(w->cs);
	free(w->trial);
	free(w->sigma);
	free(w->block_of);
	table_free(w->wt);
	diag_report_free(&w->rep);
	free(w);
}

const diag_report *
diag_partial(const diag_work *w)
{
	return &w->rep;
}

int
diag_ncand(const diag_work *w)
{
	return w->nc;
}

double
diag_cand_best(const diag_work *w, int i)
{
	return i >= 0 && i < w->nc && w->cs[i].live ?
	    w->cs[i].s.res.best_value : HUGE_VAL;
}

/* The driver ------------------------------------------------------- */

int
diag_run(const model *m, const table *t, const diag_options *o,
    diag_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    diag_report *rep, bd_error *err)
{
	diag_work *w = diag_alloc(o);
	int rc;

	memset(rep, 0, sizeof *rep);
	if (w == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	diag_set_progress(w, cb, ctx, stop);
	rc = diag_init(w, m, t, err);
	while (rc == BD_OK)
		rc = diag_iterate(w, err);
	if (rc == DIAG_DONE || rc == BD_ERR_INTERRUPTED)
		rc = diag_finish(w, rep, err);
	diag_free(w);
	return rc;
}

void
diag_report_free(diag_report *rep)
{
	int ch, i;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (rep->ch[ch].have)
			residual_report_free(&rep->ch[ch].rep);
	for (i = 0; i < rep->ncand; i++)
		free(rep->cand[i].m);
	free(rep->base_model);
	memset(rep, 0, sizeof *rep);
}
