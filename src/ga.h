/* ga.h - a real-coded genetic algorithm over n bounded variables.
 *
 * The GA knows nothing of the model: it minimises f(x) through a callback.
 * Drive it step by step (ga_init, then ga_iterate once a generation, with
 * ga_best at any time) or let ga_run loop with a progress callback.
 *
 * Search space.  Each variable is searched on a coordinate u:
 *   GA_SCALE_LINEAR  u = x
 *   GA_SCALE_LOG     u = sign(x) * log10(1 + |x| / x_ref)
 * The signed log spreads values over decades (stiffnesses) while staying
 * continuous through zero.  x_ref = M * 10^-decades, where M is |x0| (1 if
 * x0 is zero); magnitudes well below x_ref are searched almost linearly.
 * The search box is [lo, hi] intersected with
 *   linear: x0 -/+ span * max(|x0|, 1) where a bound is infinite
 *   log:    -/+ M * 10^decades
 * so that a wide safety bound does not widen the search.  Every x handed to f lies
 * within [lo, hi] and within that search box.
 *
 * Reproducibility.  All random numbers come from the workspace's own
 * generator (xoshiro256** seeded from opts.seed) in the serial part; only
 * the objective calls run in parallel (OpenMP).  For a given seed and a
 * deterministic f the result is bit-identical whatever the thread count.
 */
#ifndef BIODYN_GA_H
#define BIODYN_GA_H

#include <signal.h>
#include <stdint.h>

#include "status.h"

enum ga_crossover {
	GA_CROSS_SBX,		/* simulated binary crossover (Deb), eta */
	GA_CROSS_BLX		/* blend crossover BLX-alpha */
};

enum ga_mutation {
	GA_MUT_POLYNOMIAL,	/* Deb's bounded polynomial mutation, eta */
	GA_MUT_GAUSSIAN		/* normal step, sigma * box width */
};

enum ga_scale {
	GA_SCALE_LINEAR,
	GA_SCALE_LOG
};

/* Why ga_run stopped. */
enum ga_stop {
	GA_STOP_NONE,		/* still running, or not run */
	GA_STOP_GENS,		/* opts.gens generations done */
	GA_STOP_TIME,		/* opts.time_limit_s reached */
	GA_STOP_TARGET,		/* best <= opts.target */
	GA_STOP_USER		/* stop flag or progress callback */
};

typedef struct ga_options {
	int pop;		/* population size, >= 4 */
	int gens;		/* generations for ga_run */
	uint64_t seed;
	int crossover;		/* enum ga_crossover */
	double crossover_rate;	/* probability a pair is crossed */
	double sbx_eta;		/* SBX distribution index */
	double blx_alpha;	/* BLX extension on each side */
	int mutation;		/* enum ga_mutation */
	double mutation_rate;	/* per variable; < 0 means 1/n */
	double mutation_eta;	/* polynomial distribution index */
	double mutation_sigma;	/* gaussian step, fraction of box width */
	int elite;		/* best individuals copied unchanged */
	int tournament;		/* tournament size, >= 1 */
	double init_spread;	/* perturbations of x0, fraction of width */
	double init_local;	/* fraction of the first population near x0 */
	double decades;		/* log scale reference and infinite bounds */
	double span;		/* linear scale, infinite bounds */
	double time_limit_s;	/* 0 = none */
	double target;		/* stop when best <= target; -HUGE_VAL = none */
	int threads;		/* 0 = OpenMP default */
} ga_options;

/* The objective: a value to minimise.  HUGE_VAL or NAN means infeasible
 * (NAN counts as +inf).  thread is the OpenMP thread number, in
 * [0, number of threads), so that the caller can keep a workspace per
 * thread; f is called from several threads at once with the same ctx. */
typedef double (*ga_objective_fn)(const double *x, void *ctx, int thread);

/* What ga_run reports after each generation. */
typedef struct ga_progress {
	int generation;		/* generations done since ga_init */
	double best;		/* best value so far */
	double mean;		/* mean over the finite values of this generation */
	double elapsed_s;	/* since ga_init */
	long evaluations;	/* objective calls since ga_init */
	int feasible;		/* individuals with a finite value */
} ga_progress;

/* Returns non-zero to stop the run. */
typedef int (*ga_progress_fn)(const ga_progress *p, void *ctx);

typedef struct ga_workspace ga_workspace;

/* Defaults: pop 60, gens 200, seed 1, SBX (rate 0.9, eta 15), polynomial
 * mutation (rate 1/n, eta 20; gaussian sigma 0.1), elite 2, tournament 3,
 * init_spread 0.1, init_local 0.5, decades 4, span 1, no time limit, no
 * target, default threads. */
ga_options ga_default_options(void);

/* Allocates a workspace for n >= 1 variables with options opts (defaults
 * if NULL; copied).  Returns NULL when out of memory or when n or the
 * options are not acceptable.  Free with ga_free. */
ga_workspace *ga_alloc(int n, const ga_options *opts);
void ga_free(ga_workspace *w);

/* Starts a run: x0 (n current values), bounds lo <= hi (either may be
 * +-HUGE_VAL), scale (n values of enum ga_scale, or NULL for all linear).
 * x0 is clipped into the bounds.  The first population holds x0 itself,
 * perturbations of it and uniform samples of the search box; it is
 * evaluated here.  Resets the generator from opts.seed, the counters and
 * the clock.  The arrays are copied.  Returns BD_OK, or BD_ERR_INVAL for
 * a NULL f, a non-finite x0, a NAN bound, lo > hi or an unknown scale. */
int ga_init(ga_workspace *w, const double *x0, const double *lo,
    const double *hi, const int *scale, ga_objective_fn f, void *ctx);

/* Breeds and evaluates one generation.  Returns BD_OK, or BD_ERR_INVAL
 * before ga_init. */
int ga_iterate(ga_workspace *w);

/* Copies the best point found so far into x (n values, if x is not NULL)
 * and its value into *fbest (if not NULL; HUGE_VAL when nothing feasible
 * was found). */
void ga_best(const ga_workspace *w, double *x, double *fbest);

/* Generations done since ga_init. */
int ga_generation(const ga_workspace *w);

/* The current state as ga_run reports it. */
void ga_get_progress(const ga_workspace *w, ga_progress *p);

/* Iterates until opts.gens generations since ga_init, the time limit,
 * the target, *stop becoming non-zero (stop may be NULL) or progress
 * returning non-zero.  progress (may be NULL) is called after each
 * generation.  Returns BD_OK, or BD_ERR_INTERRUPTED when stopped by the
 * flag or the callback; the best point is kept in either case. */
int ga_run(ga_workspace *w, ga_progress_fn progress, void *cb_ctx,
    volatile sig_atomic_t *stop);

/* Why the last ga_run stopped (enum ga_stop). */
int ga_stop_reason(const ga_workspace *w);

/* The search coordinate of x for variable i, and back (for tests and
 * reports).  Valid after ga_init. */
double ga_to_search(const ga_workspace *w, int i, double x);
double ga_from_search(const ga_workspace *w, int i, double u);

#endif
