/* joint_starts.c - the starts of a joint fit, run in parallel
 * (joint_fit_starts in joint.h), as search.c runs fit's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "joint.h"
#include "refine.h"
#include "search.h"
#include "util.h"

/* One thread's own copy of the joint problem, so that starts on
 * several threads share no scratch. */
typedef struct worker {
	model *m[JOINT_MAX_SETS];
	joint j;
	int ready;
} worker;

static void
worker_free(worker *w)
{
	int s;

	if (w->ready)
		joint_free(&w->j);
	for (s = 0; s < JOINT_MAX_SETS; s++)
		free(w->m[s]);
}

static int
worker_init(worker *w, const joint *j, const unsigned char *per,
    const fit_options *o, bd_error *err)
{
	const table *t[JOINT_MAX_SETS];
	int s, rc;

	memset(w, 0, sizeof *w);
	for (s = 0; s < j->nsets; s++) {
		if ((w->m[s] = malloc(sizeof *w->m[s])) == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		memcpy(w->m[s], j->set[s].m, sizeof *w->m[s]);
		t[s] = j->set[s].t;
	}
	rc = joint_init(&w->j, w->m, t, j->nsets, per, o, err);
	w->ready = rc == BD_OK;
	return rc;
}

/* What one start gave: its point, value and counts. */
typedef struct start_out {
	double v;
	int rc, gens, iters;
	bd_error err;
} start_out;

/* Start k on w from x0 (value f0): a GA of its own seed on one thread,
 * then a refine of at most o->screen_iter iterations.  A pure function
 * of k, so that the result does not depend on the thread count. */
static void
run_start(worker *w, const fit_options *o, int k, const double *x0,
    double f0, double *x, start_out *out, volatile sig_atomic_t *stop)
{
	ga_options go = o->ga;
	refine_options ro = o->refine;
	refine_summary sum;

	memset(out, 0, sizeof *out);
	memset(&sum, 0, sizeof sum);
	memcpy(x, x0, sizeof *x * (size_t)w->j.n);
	go.seed = search_seed(o->ga.seed, k);
	go.threads = 1;
	out->rc = joint_ga(&w->j, &go, x, f0, stop, &out->gens, &out->err);
	if (out->rc == BD_OK) {
		ro.threads = 1;
		ro.stop = stop;
		ro.progress = NULL;
		if (o->screen_iter < ro.max_iter)
			ro.max_iter = o->screen_iter;
		out->rc = refine_solve(&ro, w->j.n, x, w->j.lo, w->j.hi,
		    w->j.nres, joint_residuals, &w->j, &sum);
		out->iters = sum.iterations;
		if (out->rc == BD_ERR_SINGULAR)
			out->rc = BD_OK;	/* a lost start, not a failed fit */
		else if (out->rc != BD_OK && out->rc != BD_ERR_INTERRUPTED)
			bd_fail(&out->err, out->rc, "refine: %s",
			    sum.message[0] ? sum.message : bd_strerror(out->rc));
		refine_summary_free(&sum);
	}
	out->v = joint_value(x, &w->j, 0);
	if (!isfinite(out->v))
		out->v = HUGE_VAL;
}

/* The threads of the starts. */
static int
thread_count(const fit_options *o)
{
#ifdef _OPENMP
	return o->threads > 0 ? o->threads : omp_get_max_threads();
#else
	(void)o;
	return 1;
#endif
}

static int
thread_id(void)
{
#ifdef _OPENMP
	return omp_get_thread_num();
#else
	return 0;
#endif
}

/* Runs batches of nt starts from x0 until o->starts have run (or, with
 * a budget, until o->budget_s seconds have passed after the first),
 * keeping the best point in best (*fbest its value, lower index first
 * on ties; x0 until a start beats it). */
static int
run_batches(worker *wk, int nt, const fit_options *o, const double *x0,
    double *best, double *fbest, double *xs, start_out *outs,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err)
{
	int n = wk[0].j.n, max = o->starts > 0 ? o->starts : SEARCH_MAX_STARTS;
	int next, nb, i, rc = BD_OK;
	double t0 = util_now(), f0 = *fbest;

	for (next = 0; next < max && rc == BD_OK; next += nb) {
		if (next > 0 && o->budget_s > 0.0 &&
		    util_now() - t0 >= o->budget_s) {
			res->budget_hit = 1;
			break;
		}
		nb = max - next < nt ? max - next : nt;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
		for (i = 0; i < nb; i++)
			run_start(&wk[thread_id()], o, next + i, x0, f0,
			    xs + (size_t)i * (size_t)n, &outs[i], stop);
		for (i = 0; i < nb; i++) {
			const start_out *so = &outs[i];

			if (so->rc != BD_OK && so->rc != BD_ERR_INTERRUPTED) {
				*err = so->err;
				return so->rc;
			}
			res->nstarts++;
			res->ga_gens += so->gens;
			res->iterations += so->iters;
			if (so->v < *fbest) {
				*fbest = so->v;
				memcpy(best, xs + (size_t)i * (size_t)n,
				    sizeof *best * (size_t)n);
			}
			if (so->rc == BD_ERR_INTERRUPTED)
				rc = BD_ERR_INTERRUPTED;
		}
	}
	return rc;
}

int
joint_fit_starts(joint *j, const unsigned char *per, const fit_options *o,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err)
{
	int nt = thread_count(o), n = j->n, t, rc = BD_OK;
	worker *wk = calloc((size_t)nt, sizeof *wk);
	double *x0 = malloc(sizeof *x0 * (size_t)n);
	double *best = malloc(sizeof *best * (size_t)n);
	double *xs = malloc(sizeof *xs * (size_t)n * (size_t)nt);
	start_out *outs = malloc(sizeof *outs * (size_t)nt);
	double t0 = util_now(), fbest;
	joint_result fin;

	memset(res, 0, sizeof *res);
	if (wk == NULL || x0 == NULL || best == NULL || xs == NULL ||
	    outs == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	joint_start(j, x0);
	fbest = res->start_value = joint_value(x0, j, 0);
	if (!isfinite(fbest)) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "a set's model cannot be "
		    "evaluated at its current parameters");
		goto out;
	}
	memcpy(best, x0, sizeof *best * (size_t)n);
	for (t = 0; t < nt && rc == BD_OK; t++)
		rc = worker_init(&wk[t], j, per, o, err);
	if (rc == BD_OK)
		rc = run_batches(wk, nt, o, x0, best, &fbest, xs, outs, stop,
		    res, err);
	if (rc != BD_OK && rc != BD_ERR_INTERRUPTED)
		goto out;
	joint_store(j, best);
	res->final_value = fbest;
	snprintf(res->message, sizeof res->message, "interrupted");
	/* the best start refined in full, as fit's search does */
	if (rc == BD_OK) {
		rc = joint_refine_at(j, o, best, stop, &fin, err);
		if (rc == BD_OK || rc == BD_ERR_INTERRUPTED) {
			res->final_value = fin.final_value;
			res->iterations += fin.iterations;
			snprintf(res->message, sizeof res->message, "%s",
			    fin.message);
		}
	}
out:
	res->time_s = util_now() - t0;
	for (t = 0; wk != NULL && t < nt; t++)
		worker_free(&wk[t]);
	free(wk);
	free(x0);
	free(best);
	free(xs);
	free(outs);
	return rc;
}
