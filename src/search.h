/* search.h - the multi-start search that serves fit, diagnose and the
 * benchmarks.
 *
 * Moduli-only fits of these models have many local minima, so one long
 * run loses to many short ones.  A search runs starts, each a local fit
 * (optionally after a GA) from a model that a start function prepares,
 * keeps every start's objective, and refines the best in full:
 *
 *   search_init(&s, base, t, jstar, &fit_opts, &search_opts, fn, ctx)
 *   while (search_iterate(&s) == BD_OK) ...   one batch of starts
 *   search_finish(&s, out_model, &res)        full refine of the best
 *   search_free(&s)
 *
 * or search_run, which does all of it.  The starts of one batch run in
 * parallel (OpenMP); each start is a pure function of its index (its own
 * derived seed, its own copies), and ties are broken by the lower index,
 * so the result does not depend on the number of threads.
 *
 * Budget.  With o->starts > 0 exactly that many starts run, except that
 * o->budget_s > 0 stops launching new ones once that much wall time has
 * passed (res->budget_hit says so).  With o->starts == 0 starts are
 * launched until the budget is spent: an anytime search, whose result
 * depends on the machine's speed.  Ctrl-C (*stop) ends the running
 * starts at their best point and skips the full refine; the best start
 * so far is kept.
 *
 * Decoupled axes.  When every off-diagonal K and C entry of the model is
 * zero, x, y and z are three separate problems: the objective is a sum
 * of per-axis parts, each depending on its own axis's entries (and on
 * shared numbers such as masses and loss factors).  The search then
 * keeps, besides the best start, the best start of each axis, and before
 * the full refine tries their combination: each axis's entries from the
 * start that fitted that axis best, the shared numbers from the best
 * start, refined.  N starts so act like N^3 for the separate parts.
 *
 * Under a stability penalty (a margin, resolved or FIT_STABLE) each
 * start climbs the penalty's weight: its GA weighs the penalty at
 * search_ladder[0] of its weight (fit_options.stab_scale), its refine
 * runs at each weight of search_ladder in turn and last at the full
 * weight, each stage for at most screen_iter iterations.  At the full
 * weight from the first generation the GA is led by the penalty alone
 * into corners where the data fit badly, and the refine crawls along
 * the constraint's edge: on Table 1 with 8 starts seed 1 ended at J
 * 0.220 so and at 0.157 with the ladder, seed 2 at 0.830 and 0.306
 * (bench/README).
 * The full refine of the best start runs at the full weight. */
#ifndef BIODYN_SEARCH_H
#define BIODYN_SEARCH_H

#include <signal.h>
#include <stdint.h>

#include "fit.h"

#define SEARCH_MAX_STARTS 4096
#define SEARCH_DONE 1		/* search_iterate: nothing more to run */

/* The weights below the full one that a start climbs under a stability
 * penalty, as fractions of it (above). */
#define SEARCH_LADDER_STEPS 2
extern const double search_ladder[SEARCH_LADDER_STEPS];

/* Prepares start k in m, a copy of the base model made for it.  Sets
 * *ga to 1 when the start should run the GA before its local fit.
 * Returns 0 to run the start, 1 when the start function has no start k
 * (the search then ends), or a negative status. */
typedef int (*search_start_fn)(int k, model *m, int *ga, void *ctx);

typedef struct search_options {
	int starts;		/* starts to run; 0 = until the budget */
	double budget_s;	/* wall seconds for launching starts; 0 none */
	int threads;		/* parallel starts; 0 = OpenMP default */
	int batch;		/* starts launched together; 0 = threads */
	int final_iter;		/* full refine of the best; 0 skips it */
	double near_rel;	/* a start is "near" the best within this: 0.01 */
} search_options;

search_options search_default_options(void);

/* How one start ended: run in full, or cut by Ctrl-C (*stop, or the
 * progress callback asking to stop) in its GA or in its local refine. */
enum { SEARCH_RAN, SEARCH_CUT_GA, SEARCH_CUT_REFINE };
typedef struct search_start {
	int cut;		/* SEARCH_RAN, SEARCH_CUT_GA, SEARCH_CUT_REFINE */
	int ga_steps;		/* GA generations run (0: no GA) */
	int refine_steps;	/* local refine iterations run, every
				   stage of the ladder added */
} search_start;

typedef struct search_result {
	int status;
	int nstarts;		/* starts that ran */
	int best;		/* index of the best start, -1 if none */
	double best_value;	/* its objective after the start's fit */
	int near;		/* starts within near_rel of the final value */
	int budget_hit;		/* the budget stopped the launching */
	int cap_hit;		/* the full refine stopped at its cap */
	int recombined;		/* the axes' combination beat the best */
	double *value;		/* nstarts objectives (owned; search_free) */
	search_start *start;	/* nstarts: how each ended (owned, likewise) */
	int ncut;		/* starts that Ctrl-C cut */
	int final_cut;		/* Ctrl-C cut the full refine of the best */
	fit_result final;	/* of the full refine, or of the best start */
	double time_s;
} search_result;

typedef struct search {
	const model *base;
	const table *t;
	const double *jstar;
	fit_options fo;		/* per start: its ga, and refine.max_iter =
				 * screen_iter */
	fit_options ffo;	/* the full refine */
	int ladder;		/* the starts climb search_ladder */
	search_options so;
	search_start_fn fn;
	void *ctx;
	fit_progress_fn cb;
	void *cbctx;
	volatile sig_atomic_t *stop;
	int nthreads;
	int next;		/* index of the next start */
	int done;		/* the start function has no more */
	volatile int halt;	/* the progress callback asked to stop */
	int cap;		/* room in value[] and in the models */
	model *best_model;
	int decoupled;		/* the base's axes are separate problems */
	double axis_best[AX_COUNT];	/* best per-axis objective ... */
	int axis_from[AX_COUNT];	/* ... the start it came from ... */
	model *axis_model;	/* ... and its model (AX_COUNT of them) */
	double t0;
	search_result res;
	bd_error err;
} search;

/* Sets up a search of base's free parameters against t under fo
 * (objective, constraint, ga, refine options: fo->screen_iter is each
 * start's local refine, fo->refine the full one).  fn prepares each
 * start; NULL means search_ga_starts.  cb may be NULL; it is called from
 * one thread at a time.  Returns BD_OK or BD_ERR_NOMEM. */
int search_init(search *s, const model *base, const table *t,
    const double *jstar, const fit_options *fo, const search_options *so,
    search_start_fn fn, void *ctx, fit_progress_fn cb, void *cbctx,
    volatile sig_atomic_t *stop);

/* Runs one batch of starts.  Returns BD_OK while more may run, SEARCH_DONE
 * when the count, the budget or the start function says stop,
 * BD_ERR_INTERRUPTED after Ctrl-C, or an error status (s->err). */
int search_iterate(search *s);

/* Refines the best start in full (unless interrupted or final_iter is
 * 0), stores it in out and fills res (which owns res->value and
 * res->start until search_result_free).  Returns BD_OK, BD_ERR_INTERRUPTED (the best start kept)
 * or an error with err filled; out is unchanged when no start ran. */
int search_finish(search *s, model *out, search_result *res,
    bd_error *err);

void search_free(search *s);

/* The whole search: init, iterate until done, finish.  res->value and
 * res->start must be released with search_result_free. */
int search_run(model *m, const table *t, const double *jstar,
    const fit_options *fo, const search_options *so, search_start_fn fn,
    void *ctx, fit_progress_fn cb, void *cbctx,
    volatile sig_atomic_t *stop, search_result *res, bd_error *err);
void search_result_free(search_result *res);

/* The start function of `fit`: every start runs the GA from the model's
 * current values; the GA's seed is derived from fo->ga.seed and k. */
int search_ga_starts(int k, model *m, int *ga, void *ctx);

/* The seed of start k: distinct and reproducible. */
uint64_t search_seed(uint64_t seed, int k);

#endif
