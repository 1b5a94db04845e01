/* diag_int.h - what the files of diagnose share: the workspace, the
 * candidates and the fits in noise units.  Not for use outside
 * src/diag*.c.
 *
 * Files:
 *   diagnose.c    the stages (alloc, init, iterate, finish, free), the
 *                 analysis of the model as given, the budget, the verdict
 *   diag_score.c  fits and scores in noise units: chi2, refits,
 *                 cross-validation, the weighted table
 *   diag_cand.c   the candidates: their models, grids and starts, which
 *                 stay in the search, and what each found
 *   diag_analyse.c  the model as given: residuals, physical checks
 *   diag_conf.c   how sure the verdict is: resamples and intervals
 *   diag_flex.c   a base with more free entries than the data determine */
#ifndef BIODYN_DIAG_INT_H
#define BIODYN_DIAG_INT_H

#include "diagnose.h"
#include "fit.h"
#include "search.h"

#define KIND_BIT(k) (1u << (k))

/* After the first DIAG_FOCUS_AFTER rounds only the DIAG_FOCUS most
 * promising candidates, and those within DIAG_FOCUS_WINDOW of the best,
 * get more GA rounds (diag_focus). */
#define DIAG_FOCUS 4
#define DIAG_FOCUS_AFTER 4
#define DIAG_FOCUS_WINDOW 20.0

/* Feature frequencies per channel that guide the grids: the two largest
 * of the model as given and of the base refitted. */
#define FEAT_MAX 4
typedef struct diag_features {
	int n[CH_COUNT];
	double f[CH_COUNT][FEAT_MAX];
} diag_features;

/* One candidate: an extension of one kind at one place, its starts and
 * its search. */
typedef struct diag_cand {
	int kind;
	int attach, channel, conn;	/* where, by kind; -1 if none */
	int axes[2];			/* axis coupling: the pair a < b;
					 * rotation: axes[0] its axis */
	int tilt;			/* rotation: the sensor's tilt */
	int constraint;			/* of its fits: the session's, but
					 * symmetric for a coupling pair
					 * when that is free, so that the
					 * pair is tied */
	const model *base;		/* the base optimum it extends */
	int ngrid;			/* fixed starts after the nested one */
	int nheld;			/* the last nheld of them held starts
					 * (diag_cand_start) */
	double grid[16];		/* frequency, factor, eta or sign */
	int order[16];			/* grid points, best fixed start first */
	int ga_starts;			/* 0: no GA starts */
	model *seed;			/* best fixed start, for GA starts */
	search s;
	int live;			/* s is set up */
	int fixed_done;			/* its fixed starts have run */
	int dropped;			/* no more GA rounds (focus) */
	search_result res;
	model *m;			/* the fitted model */
	int npar;
	int par[64];			/* its new parameters */
} diag_cand;

/* The workspace of one diagnosis (diagnose.h). */
struct diag_work {
	diag_options o;
	diag_progress_fn cb;
	void *ctx;
	volatile sig_atomic_t *stop;
	int ready;		/* diag_init succeeded; iterate and finish may
				 * run */
	int done;		/* the GA rounds are over */
	int finished;		/* diag_finish ran */
	int interrupted;	/* Ctrl-C or the progress callback */
	int nt;			/* OpenMP threads */
	double t0;		/* when diag_init began */
	double deadline;	/* of the refits after the rounds; 0 none */
	int round;		/* GA rounds run */
	int u3, u5;		/* refit units of steps 3 and 5 (diag_finish) */
	int tail_done;		/* refit units done since the rounds ended */
	double *sigma;		/* the noise of every point, CH_COUNT * n */
	table *wt;		/* the weighted table (diag_noise_table) */
	int *block_of;		/* cross-validation block of each row */
	model *trial;		/* scratch for the base's share */
	search_result br;	/* the base's search */
	diag_cand *cs;		/* DIAG_MAX_CAND of them */
	int nc;			/* candidates searched */
	char skip[EXT_COUNT][128];	/* why a kind was not tried */
	diag_report rep;	/* filled stage by stage, handed over by
				 * diag_finish */
};

/* The model as given (diag_analyse.c): residuals per channel against t
 * with the noise sigma (CH_COUNT * t->n), their low-frequency check, the
 * poles, the parameters at bounds and the unidentifiable directions
 * (under o's constraint), into rep.  Returns BD_OK, or BD_ERR_NOMEM,
 * BD_ERR_SINGULAR or BD_ERR_NODATA (no channel has 4 values) with err
 * filled. */
int diag_analyse(const model *m, const table *t, const diag_options *o,
    const double *sigma, diag_report *rep, bd_error *err);

/* Fits and scores in noise units (diag_score.c) -------------------- */

/* Squared residuals in noise units of m against wt, per channel into
 * chi2 (may be NULL; its modulus and, where wt has them, its phases, as
 * the fits weigh them), over the rows whose block is b (all rows when
 * b < 0).  Returns their sum, or HUGE_VAL when the model cannot be
 * evaluated. */
double diag_chi2(const model *m, const table *wt, const int *block_of, int b,
    double *chi2);

/* The weight of the phase at row k of channel ch of wt, as a weighted
 * fit has it (fitprob_phase_weight): the phase's residual in radians
 * times it is in noise units.  0 where there is no phase. */
double diag_phase_weight(const table *wt, int ch, int k);

/* The free parameters of m. */
int diag_count_free(const model *m);

/* Fills df with the numbers of m against wt: rss and chi2 per channel,
 * and n, k, AICc and BIC counted as residual_criteria counts them under
 * constraint (k: the free variables + 1 + extra); ok when rss is
 * finite. */
void diag_score(const model *m, const table *wt, int constraint, int extra,
    diag_fit *df);

/* Refits m's free parameters to wt in noise units under o's constraint,
 * margin and resolved (at most max_iter Ceres
 * iterations, and time_s seconds when positive) and scores it into df
 * with k = free variables + 1; df->cut says whether the time limit
 * stopped it.  A model with nothing free is evaluated as it is.  Returns
 * BD_OK (also when *stop cut the refit) or the refine status. */
int diag_refit(model *m, const table *wt, const diag_options *o, int max_iter,
    double time_s, volatile sig_atomic_t *stop, diag_fit *df);

/* Held-out squared error of the model fitted as m on block b: refits a
 * copy to the other blocks (from m, which leaks a little; the block
 * itself pulls nothing) and returns its squared error in noise units on
 * the block, or HUGE_VAL.  time_s limits the refit (0: none); *cut says
 * whether it stopped there. */
double diag_cv_one(const model *m, const table *wt, const int *block_of,
    int b, const diag_options *o, int max_iter, double time_s, int *cut,
    volatile sig_atomic_t *stop);

/* A copy of t whose sd columns hold the noise every fit here uses,
 * sigma (CH_COUNT * t->n: t's own sd where present, else the noise
 * estimated from the measured values alone, so that a poor fit cannot
 * inflate it).  Channels that rep's analysis could not use are emptied.
 * NULL when out of memory. */
table *diag_noise_table(const table *t, const diag_report *rep,
    const double *sigma);

/* Fit options of every refit here: noise units, one thread a start,
 * each refine capped at o->refit_time_s when it is set. */
fit_options diag_fit_options(const diag_options *o, int max_iter);

/* Search options of the searches here: nt starts at a time, as many as
 * the start function gives, final_iter for the best. */
search_options diag_search_options(int nt, int final_iter);

/* The candidates (diag_cand.c) ------------------------------------- */

/* Adds the two largest features of r to ft's channel ch. */
void diag_add_features(diag_features *ft, int ch, const residual_report *r);

/* Adds the features of m's residuals against wt (noise as in wt). */
void diag_refit_features(const model *m, const table *wt, diag_features *ft);

/* Lists in cs (at most max) the candidates of every kind o asks for,
 * extending base, with their grids from ft and t's frequency range.
 * A kind that cannot be tried gets its reason in skip.  Returns how
 * many; their searches are not set up. */
int diag_make_cands(const model *base, const table *t, const diag_report *rep,
    const diag_features *ft, const diag_options *o, diag_cand *cs, int max,
    char skip[EXT_COUNT][128]);

/* The search's start function for a candidate (ctx): start 0 is the
 * extension switched off on the base optimum (a nested candidate can
 * then never end worse than the base); starts 1..ngrid its grid, the
 * last nheld of them held starts (the base refitted with the extension
 * held at its grid value, then all freed: a coupling's, whose plain
 * starts a base bent around the effect can hold at nothing, and whose
 * held starts can miss what a plain one finds, as on Table 1); later
 * starts run the GA over the whole extended model: one in four from the
 * best of those, the others fresh (the base's part neutral, the
 * extension at the grid points in the order their fixed starts ranked
 * them). */
int diag_cand_start(int k, model *m, int *ga, void *ctx);

/* Orders c's grid points by the objective their fixed starts reached
 * (start k is grid point k - 1), best first; ties keep the grid order. */
void diag_rank_grid(diag_cand *c);

/* Keeps GA rounds for the keep candidates whose best so far, with 2 per
 * added parameter (as AIC counts), is lowest, and for every candidate
 * within DIAG_FOCUS_WINDOW of the lowest; drops the others.  Ties go to
 * the earlier candidate.  The window keeps close rivals (a segment on
 * the pelvis or on the spine) in the search until one pulls away: after
 * four rounds their order is often still that of their first starts. */
void diag_focus(diag_cand *cs, int nc, int keep);

/* Coupling pairs are many (three a connection) and most fit no better
 * than the base: after their fixed starts only the DIAG_COUPLING_KEEP
 * whose best is lowest get GA starts, and the others keep their fixed
 * starts' best. */
#define DIAG_COUPLING_KEEP 3
void diag_prune_coupling(diag_cand *cs, int nc, int keep);

/* A mass scale is one number held fixed in each start; its best value
 * lies between grid points.  Refits the fitted candidate m at factors
 * around its own, fits a parabola in ln(factor) through the three best,
 * refits at its vertex and keeps whatever is best in m. */
void diag_mass_line_search(model *m, const table *wt, const diag_options *o,
    volatile sig_atomic_t *stop);

/* A fresh search of the whole model at the mass factor of m (the
 * candidate's best, after its line search), the way `fit` searches a
 * base: its starts share one factor, so the decoupled axes' best parts
 * combine (search.h), which the candidate's own starts, spread over the
 * grid's factors, cannot.  Keeps the result in m when it is better. */
void diag_mass_fresh_search(model *m, const model *base, const table *wt,
    const diag_options *o, volatile sig_atomic_t *stop);

/* Copies into base the values that the fitted candidate m found for the
 * base's own free parameters (the extension switched off, the masses as
 * in base), so that whatever a candidate's search found for the base's
 * part serves the base too. */
void diag_base_part(const model *m, model *base);

/* A candidate of fixed starts alone (a rotation) never met the base
 * that the other candidates' searches gave back (diag_base_part):
 * refits a copy of the fitted candidate m from base's values for the
 * base's own free entries, the extension as m found it (at most time_s
 * seconds when positive), and keeps it in m when it fits better. */
void diag_rebase(model *m, const model *base, const table *wt,
    const diag_options *o, double time_s, volatile sig_atomic_t *stop);

/* Fills the parameters and findings of dc (whose m, dchi2 are set) from
 * c and its fitted model. */
void diag_describe(const diag_cand *c, diag_candidate *dc);

#endif
