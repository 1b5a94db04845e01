/* fit_run.c - the `fit` strategy: many GA starts on the search of
 * search.h, the best refined in full.  It sits above both search.c and
 * the single start of fit.c, which knows nothing of searches. */
#include <stdio.h>
#include <string.h>

#include "fit.h"
#include "search.h"

void
fit_enforce(model *m, const table *t, const double *jstar, const fit_options *o,
    volatile sig_atomic_t *stop, fit_result *res)
{
	fit_options z = *o;
	int i;

	for (i = 0; i < FIT_ENFORCE_TRIES && res->mode.broken &&
	    res->status == BD_OK && !(stop != NULL && *stop); i++) {
		fit_result r2;
		bd_error e2;

		z.stab_scale *= 10.0;
		if (fit_refine(m, t, jstar, &z, NULL, NULL, stop, &r2, &e2) !=
		    BD_OK)
			break;
		r2.steps += res->steps;
		r2.time_s += res->time_s;
		*res = r2;
	}
}

int
fit_run(model *m, const table *t, const double *jstar, const fit_options *o,
    fit_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    fit_result *res, search_result *sr, bd_error *err)
{
	search_options so = search_default_options();
	search_result r;
	fit_options z = *o;
	fit_result r0;
	int rc;

	memset(res, 0, sizeof *res);
	/* The objective of m as given: a refine of no iterations. */
	z.refine.max_iter = 0;
	rc = fit_refine(m, t, jstar, &z, NULL, NULL, NULL, &r0, err);
	if (rc != BD_OK && rc != BD_ERR_SINGULAR)
		return res->status = rc;
	so.starts = o->starts;
	so.budget_s = o->budget_s;
	so.threads = o->threads;
	so.final_iter = o->refine.max_iter;
	rc = search_run(m, t, jstar, o, &so, search_ga_starts, NULL, cb, ctx,
	    stop, &r, err);
	if (r.best >= 0) {
		fit_enforce(m, t, jstar, o, stop, &r.final);
		*res = r.final;
		res->start_value = r0.start_value;
		res->time_s = r.time_s;
		if (rc == BD_ERR_INTERRUPTED)
			snprintf(res->message, sizeof res->message,
			    "interrupted");
	}
	res->status = rc;
	if (sr != NULL)
		*sr = r;
	else
		search_result_free(&r);
	return rc;
}
