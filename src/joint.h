/* joint.h - one model fitted to several data sets at once.
 *
 * A joint problem stacks one fitprob (fitprob.h) per data set over one
 * vector of variables.  Every set has its own copy of the model, and
 * each variable of a set's fitprob is either shared, one joint variable
 * for every set, or per set, a joint variable of that set alone.  Under
 * symmetric a pair is per set when either of its entries is; under psd
 * an entry L(K)[a,b] of a Cholesky factor is per set when K[a,b] is
 * (exact on a diagonal base, where L_aa = sqrt K_aa).
 *
 * The residuals are every set's residuals one after the other, and the
 * Jacobian's columns of a set's fitprob land on the joint variables
 * they map to, so refine_solve sees one least-squares problem with its
 * analytic Jacobian (joint_residuals is a refine_residual_fn) and the
 * GA one cost (joint_value, the sum of the sets' objective values).
 * Under the noise (or weighted) objective each set's residuals are in
 * its own noise units, so the sum weighs a set by its points and its
 * noise: chi2 adds up.
 *
 * The joint variables: the shared ones first, in the order of the first
 * set's fitprob, then the per-set ones, set by set. */
#ifndef BIODYN_JOINT_H
#define BIODYN_JOINT_H

#include <signal.h>

#include "fit.h"
#include "fitprob.h"
#include "model.h"
#include "residual.h"
#include "table.h"

#define JOINT_MAX_SETS 32

typedef struct joint_set {
	model *m;		/* the set's model: the caller's */
	const table *t;
	fitprob fp;
	int *col;		/* fp.n: the joint variable of each variable */
	double *x;		/* fp.n per thread: scratch */
	double *jac;		/* fp.nres x fp.n: scratch */
} joint_set;

typedef struct joint {
	int nsets;
	joint_set set[JOINT_MAX_SETS];
	int n;			/* joint variables */
	int nshared;		/* ... the first nshared shared */
	int nres;		/* residuals of every set */
	int *owner;		/* n: -1 shared, else the set of a per-set one */
	int *src;		/* n: the variable of owner's fitprob (set 0's
				   when shared) it stands for */
	double *lo, *hi;	/* n: bounds */
	int *logscale;		/* n */
	int nthreads;
} joint;

/* Sets up the joint problem of the models m[0..nsets-1] (copies of one
 * model, alike but for their values) against the tables t[], with the
 * parameters where per[i] != 0 per set, under o's constraint, margin,
 * resolved and objective.  m and t must outlive the problem; m's values
 * change only in joint_store.  Returns BD_OK, BD_ERR_INVAL (fewer than
 * two sets, more than JOINT_MAX_SETS, models that differ in their free
 * entries), fitprob_init's status for a set (err names the set by its
 * index, "set 2: ..."), or BD_ERR_NOMEM. */
int joint_init(joint *j, model *const *m, const table *const *t,
    int nsets, const unsigned char *per, const fit_options *o,
    bd_error *err);
void joint_free(joint *j);

/* The joint variables of the models' current values (n doubles). */
void joint_start(const joint *j, double *x);

/* The GA's box: each set's fitprob_search_box, on the joint variables
 * (a shared one takes the first set's). */
void joint_search_box(const joint *j, double *lo, double *hi);

/* The sum of every set's fitprob_value at x, with thread's workspaces;
 * HUGE_VAL when a set's model cannot be evaluated.  A ga_cost_fn with
 * ctx the joint. */
double joint_value(const double *x, void *ctx, int thread);

/* Every set's residuals at x, stacked, and their Jacobian (nres x n,
 * row-major) when jac is not NULL.  A refine_residual_fn with ctx the
 * joint; returns 0, or -1 when a set's model is singular there. */
int joint_residuals(const double *x, double *r, double *jac, void *ctx);

/* Puts x into every set's model (fitprob_expand, then fitprob_clamp). */
void joint_store(joint *j, const double *x);

/* The joint fit's criteria from the sets' models as they are: n and
 * chi2 the sums of residual_criteria's over the sets, k the joint
 * variables + 1.  Returns BD_OK or residual_criteria's status. */
int joint_criteria(const joint *j, residual_ic *ic, bd_error *err);

/* Standard errors of the joint variables at the models' current values
 * (se, n values): from (J^T J)^+ of the stacked Jacobian, its columns
 * scaled by each variable's magnitude, times chi2 / (n - k) of
 * joint_criteria's ic; NAN where the data cannot determine a variable
 * (an eigenvalue of the scaled J^T J below 1e-12 of the largest touches
 * it).  Returns BD_OK, BD_ERR_SINGULAR (no Jacobian there), BD_ERR_NOMEM
 * or BD_ERR_SOLVER. */
int joint_std_errors(joint *j, const residual_ic *ic, double *se,
    bd_error *err);

/* The GA (go) over joint_search_box from x, whose value is fx; x takes
 * its best point when that is better.  *gens the generations run.
 * Returns BD_OK, BD_ERR_INTERRUPTED (stop set; x as said) or
 * BD_ERR_NOMEM. */
int joint_ga(joint *j, const ga_options *go, double *x, double fx,
    volatile sig_atomic_t *stop, int *gens, bd_error *err);

/* What joint_fit did. */
typedef struct joint_result {
	double start_value, final_value;	/* joint_value */
	int ga_gens, iterations;	/* every start's, added */
	int nstarts;		/* starts run (joint_fit_starts); 0 */
	int budget_hit;		/* the budget stopped the launching */
	double time_s;
	char message[256];
} joint_result;

/* Fits the joint problem: a GA over joint_search_box from the start
 * when do_ga (o->ga), then Ceres (o->refine) from the GA's best, or
 * from the start without it, when do_refine.  The models keep the
 * best point found, never a worse one than the start.  Returns BD_OK,
 * BD_ERR_INTERRUPTED (stop set; the best point so far is kept),
 * BD_ERR_SINGULAR (the start cannot be evaluated) or the optimisers'
 * status. */
int joint_fit(joint *j, const fit_options *o, int do_ga, int do_refine,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err);

/* joint_fit's refine alone, from the joint variables x (n doubles, not
 * the models' values; the models keep the better of x and the refine's
 * end). */
int joint_refine_at(joint *j, const fit_options *o, const double *x,
    volatile sig_atomic_t *stop, joint_result *res, bd_error *err);

/* fit's strategy on the joint problem (joint_starts.c): o->starts
 * starts (o->starts 0: as many as o->budget_s allows; with a budget no
 * new one is launched once it is spent), each a GA of its own seed
 * (search_seed of o->ga.seed and its index) then a refine of at most
 * o->screen_iter iterations, run in parallel on o->threads threads
 * (0: all cores), each thread on its own copy of the problem built with
 * per and o as joint_init; then the best start refined in full by
 * joint_fit.  A start depends on its index alone and ties go to the
 * lower index, so the result does not depend on the thread count.  The
 * models keep the best point, never a worse one than the start.
 * Returns as joint_fit does; an interrupt skips the full refine. */
int joint_fit_starts(joint *j, const unsigned char *per,
    const fit_options *o, volatile sig_atomic_t *stop, joint_result *res,
    bd_error *err);

/* Cross-validation of the joint fit of the models m against the tables
 * t under per and o (as joint_init takes them), as diagnose does it:
 * each set's frequencies split into nfolds interleaved folds
 * (residual_cv_interleaved); for each fold, copies of the models are
 * refined (joint_fit's refine) to every set without that fold, and
 * their squared residuals in noise units on that fold of every set
 * (the full tables' fitting problems) are added into *cv_err.  m and t
 * are not changed.  Returns BD_OK, BD_ERR_INVAL (a set with fewer than
 * 2 nfolds frequencies), BD_ERR_INTERRUPTED or the refits' status. */
int joint_cv(model *const *m, const table *const *t, int nsets,
    const unsigned char *per, const fit_options *o, int nfolds,
    volatile sig_atomic_t *stop, double *cv_err, bd_error *err);

/* Which entries are per set, and the per-set values, by name, so that
 * they survive a change of model: "K1[z,z]" per set, and
 * K1[z,z]@A = 51000 for data set A.  Owned by the session. */
typedef struct joint_entry {
	char set[32];
	char par[64];
	double v;
} joint_entry;

typedef struct joint_state {
	int nper, capper;
	char (*per)[64];	/* names of the per-set entries */
	int nval, capval;
	joint_entry *val;
} joint_state;

/* Marks the entry name per set (on 1) or shared (on 0); a value it
 * had per set is kept.  Returns BD_OK or BD_ERR_NOMEM (js unchanged). */
int joint_state_mark(joint_state *js, const char *name, int on);
/* Whether name is marked per set. */
int joint_state_is_per(const joint_state *js, const char *name);
/* The value of entry par for data set set: 1 and *v when stored. */
int joint_state_get(const joint_state *js, const char *set, const char *par,
    double *v);
/* Stores it.  Returns BD_OK or BD_ERR_NOMEM (js unchanged). */
int joint_state_put(joint_state *js, const char *set, const char *par,
    double v);
/* Forgets the values of data set set (dropped). */
void joint_state_forget_set(joint_state *js, const char *set);
/* A copy of js (NULL for NULL), owned by the caller; NULL with *failed
 * set when out of memory. */
joint_state *joint_state_copy(const joint_state *js, int *failed);
/* Whether a and b hold the same marks and values, in the same order, to
 * the last bit (NULL is the same as empty). */
int joint_state_same(const joint_state *a, const joint_state *b);
/* Frees js itself too; NULL is fine. */
void joint_state_free(joint_state *js);

#endif
