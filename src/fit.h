/* fit.h - fitting a model to data: GA, Ceres refinement, J_i*, and the
 * uncertainty of the result.
 *
 * These functions sit between the optimisers (ga.h, refine.h), which know
 * nothing of models, and the front end, which renders.  They change the
 * model's parameter values only to a result at least as good as the start
 * (or the best point found when interrupted), never print, and report
 * progress through a callback. */
#ifndef BIODYN_FIT_H
#define BIODYN_FIT_H

#include <signal.h>

#include "fitprob.h"
#include "ga.h"
#include "refine.h"

typedef struct fit_options {
	int constraint;		/* enum fit_constraint */
	double margin;		/* smallest damping ratio of any mode, 0 none
				   (fitprob_set_margin) */
	int resolved;		/* every mode in the data's band at least as
				   wide as the data's spacing */
	int objective;		/* enum fit_objective */
	int channel;		/* for FIT_OBJ_CHANNEL */
	double stab_scale;	/* multiplies the stability penalty's weight
				   (fitprob.h); 1 */
	ga_options ga;
	refine_options refine;
	int starts;		/* fit_run: independent GA starts; 0 = as many
				 * as the budget allows */
	int screen_iter;	/* fit_run: refine iterations per start */
	int screen_stall;	/* fit_run: under a stability penalty
				   (margin, resolved or FIT_STABLE), a
				   start's refine ends when its cost fell
				   by less than screen_stall_rel over this
				   many iterations; 0 = never.  The full
				   refine of the best start never stalls. */
	double screen_stall_rel;
	double budget_s;	/* fit_run: wall seconds for launching
				 * starts; 0 = no limit */
	int threads;		/* fit_run: parallel starts; 0 = default */
	int from;		/* the fit command's start, enum fit_from;
				   fit_run starts from m as given */
} fit_options;

/* Where the fit command starts: every free entry at its start value
 * (model_param.start: the model file's), or at its current value. */
enum fit_from { FIT_FROM_START, FIT_FROM_CURRENT };

/* fit's defaults: this many starts, launched for at most this many
 * seconds.  On six-channel data with a diagonal base 8 starts find what
 * 64 find; on Table 1's 108 entries each doubling can still help (J
 * 0.498, 0.355, 0.355, 0.327, 0.223 for 8 to 128 starts), so the count
 * keeps such a fit to seconds and budget= buys more (bench/README). */
#define FIT_DEFAULT_STARTS 32
#define FIT_DEFAULT_BUDGET_S 60.0

/* fit_run raises the stability penalty's weight tenfold and refines
 * again at most this many times while a mode breaks it. */
#define FIT_ENFORCE_TRIES 3

/* The full refine of an anytime fit may run this many iterations per
 * second of budget, and as many seconds as the budget (at least the
 * defaults): about half the budget again on the 15-DoF model (fit.c). */
#define FIT_FINAL_ITER_PER_S 1000

/* Grows o's full refine with a budget of budget_s seconds: max_iter to
 * FIT_FINAL_ITER_PER_S per second of it, unless keep_iter, and the time
 * limit to budget_s, unless keep_time; neither ever shrinks. */
void fit_scale_final(fit_options *o, double budget_s, int keep_iter,
    int keep_time);

/* Defaults: no constraint, the plain sum objective (the session
 * chooses auto), GA and Ceres
 * defaults tuned for the 15-DoF model (see fit.c). */
fit_options fit_default_options(void);

/* The defaults with o.constraint = constraint and the starts tuned for
 * it: under FIT_PSD more starts with shorter screening. */
fit_options fit_constraint_options(int constraint);

typedef struct fit_progress {
	const char *stage;	/* "ga", "refine", or a channel name for J* */
	int step;		/* generation or iteration */
	int total;		/* planned steps, 0 if unknown */
	double best;		/* objective value so far */
	double elapsed_s;
	int have_J;		/* J below is filled (GA stages) */
	objective_result J;	/* J_i of the best point so far */
} fit_progress;

/* Returns non-zero to stop the run (the best result is kept). */
typedef int (*fit_progress_fn)(const fit_progress *p, void *ctx);

typedef struct fit_result {
	int status;		/* BD_OK, BD_ERR_INTERRUPTED, ... */
	double start_value;	/* objective at the start */
	double final_value;	/* objective at the end */
	objective_result r;	/* J per channel at the end */
	int steps;		/* generations or iterations */
	long evaluations;	/* GA objective calls */
	double time_s;
	int nvar, nres;		/* problem size */
	int objective;		/* the objective minimised (auto resolved) */
	double noise_c[CH_COUNT];	/* FIT_OBJ_NOISE: relative noise
				 * estimated per channel, NAN where sd */
	char message[256];	/* termination reason */
	fitprob_mode_check mode;	/* under a stability penalty: the
				   mode that breaks it most at the end */
} fit_result;

/* Runs the GA on m's free parameters, then stores the best point in m.
 * jstar is needed for the global objective (NULL otherwise).  stop may be
 * NULL.  Returns BD_OK, BD_ERR_INTERRUPTED (best kept), or an error with
 * err filled (m unchanged). */
int fit_ga(model *m, const table *t, const double *jstar,
    const fit_options *o, fit_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop, fit_result *res, bd_error *err);

/* Refines m's free parameters with Ceres from their current values. */
int fit_refine(model *m, const table *t, const double *jstar,
    const fit_options *o, fit_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop, fit_result *res, bd_error *err);

/* Where a mode of m, the result of a fit, still breaks the stability
 * penalty (res->mode), raises the penalty's weight tenfold and refines
 * m again from there, at most FIT_ENFORCE_TRIES times; res gets the
 * last refine's account, the steps and time of all added.  fit_run
 * does this after its full refine. */
void fit_enforce(model *m, const table *t, const double *jstar,
    const fit_options *o, volatile sig_atomic_t *stop, fit_result *res);

struct search_result;

/* The `fit` strategy, on the search of search.h (fit_run.c sits above
 * search.c, which runs fit_ga and fit_refine as its single start):
 * o->starts independent GA runs (seeds derived from o->ga.seed, run in
 * parallel), each refined for o->screen_iter iterations, the launching
 * stopped by o->budget_s; the best of them is refined in full
 * (o->refine).  Moduli-only fits of the matrix model have many local
 * minima, so many starts beat one long run.  Stores the result in m;
 * res->start_value is the objective of m as given.  sr, when not NULL,
 * receives the search's account (every start's objective, how many came
 * near the best; release it with search_result_free). */
int fit_run(model *m, const table *t, const double *jstar,
    const fit_options *o, fit_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop, fit_result *res, struct search_result *sr,
    bd_error *err);

/* J_i* of eq. 22: for each channel with data, fits a copy of m to that
 * channel alone (GA then refine) and stores the J_i reached in jstar[ch];
 * other channels get 0.  m itself is not changed. */
int fit_jstar(const model *m, const table *t, const fit_options *o,
    fit_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    double *jstar, bd_error *err);

/* Uncertainty at m's current values, from the residuals as objective
 * weighs them (in noise units under noise and weighted, plain under sum;
 * global and one channel's are read as sum) under the constraint.  The
 * standard errors scale the covariance by the residuals' own variance
 * (chi2 over the data rows less the rank), so that STHT and APMS in kg,
 * each in its noise units, pool into one.  The Jacobian's columns are scaled by each variable's
 * magnitude before the analysis, so the rank and the null directions are
 * about relative changes.  rss, aicc, bic and their n and k are
 * residual_criteria's under constraint and objective, the numbers that
 * compare and diagnose give for the same fit. */
typedef struct fit_uncertainty {
	int n;			/* variables */
	int nres;		/* residuals, the penalty rows included */
	int nvalues;		/* measured values weighed (residual_ic n) */
	int k;			/* free variables + 1 (residual_ic k) */
	double rss;		/* chi2 of residual_criteria */
	double aicc, bic;	/* least squares with unknown variance */
	int aicc_trust;		/* residual_aicc_trust of nvalues and k */
	int rank;		/* numerical rank of the scaled Jacobian */
	double cond;		/* largest over smallest singular value */
	double *value;		/* n: variable values */
	double *se;		/* n: standard errors; NAN where unidentifiable */
	double *corr;		/* n x n correlations (NAN unidentifiable) */
	double *cov;		/* n x n covariance in the variables' units
				   over the determined directions alone
				   (the pseudo-inverse): the delta method's
				   local covariance; NAN when the residuals
				   leave no degrees of freedom */
	int nnull;		/* unidentifiable directions */
	double *null;		/* nnull x n: unit vectors in scaled units */
	char (*name)[64];	/* n variable names */
} fit_uncertainty;

int fit_uncertainty_compute(const model *m, const table *t,
    int constraint, int objective, fit_uncertainty *u, bd_error *err);

/* The covariance part of fit_uncertainty_compute from a Jacobian of
 * one's own (a joint fit's, stacked over its sets): jac (nres x n,
 * row-major, the residuals as the fit weighs them) at the n variables
 * x, ss the sum of squares of the ndata residuals of the data (the
 * variance is ss / (ndata - rank)).  Fills n, nres, value, rank, cond,
 * null, nnull, se, corr and cov of u, which must be zeroed; name is
 * allocated with every name empty, and the criteria are left 0.
 * Returns BD_OK, or BD_ERR_NOMEM or BD_ERR_SOLVER with err filled (u
 * then freed). */
int fit_uncertainty_jacobian(const double *x, const double *jac, int nres,
    int n, double ss, int ndata, fit_uncertainty *u, bd_error *err);
void fit_uncertainty_free(fit_uncertainty *u);

#endif
