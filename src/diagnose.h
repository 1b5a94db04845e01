/* diagnose.h - what a fitted model gets wrong, and which extension fixes it.
 *
 * diag_run takes a model fitted to a table and does three things:
 *
 * 1. Residual analysis per channel (residual.h): randomness, peaks and
 *    dips, trends, low-frequency asymptotes; and physical checks of the
 *    model (poles, passivity, parameters at bounds, unidentifiable
 *    directions).
 * 2. A global search of the base and of every candidate cause
 *    (extend.h), each with the search of search.h: the base from the
 *    model as given and from GA starts; each candidate from the base
 *    optimum with its extension switched off (so that a nested candidate
 *    cannot end worse than the base), from a grid over the extension's
 *    own parameters (attachment, frequency, mass factor, loss factor),
 *    and from GA starts over the whole extended model, in rounds while
 *    the time budget lasts.  Whatever a candidate's search finds for the
 *    base's own parameters is given back to the base.
 * 3. It compares each candidate with the base by delta AICc and delta BIC
 *    (k = free variables + 1, n = measured values, residuals in noise
 *    units) and by cross-validation on held-out frequencies (every fifth,
 *    interleaved), and
 *    names a cause only when all three agree clearly.
 *
 * All fits minimise the squared residuals in noise units: the measured sd
 * where the table has it, else the noise estimated from the measured
 * values alone (noise.h), which no poor fit can inflate.  The numerical
 * core never prints; the report is a struct and progress goes through a
 * callback. */
#ifndef BIODYN_DIAGNOSE_H
#define BIODYN_DIAGNOSE_H

#include <signal.h>

#include "extend.h"
#include "model.h"
#include "poles.h"
#include "residual.h"
#include "table.h"

#define DIAG_MAX_CAND 48	/* candidates kept in a report */
#define DIAG_MAX_EXTPAR 24	/* extension parameters listed per candidate */
#define DIAG_MAX_BOUND 16	/* parameters at bounds listed */

typedef struct diag_options {
	unsigned kinds;		/* bit (1u << kind) for each cause tried */
	int constraint;		/* enum fit_constraint of the refits */
	double margin;		/* and their fit_options margin, */
	int resolved;		/* and resolved (fit.h) */
	int max_iter;		/* Ceres iterations of a full refit: 2000 */
	int start_iter;		/* iterations of a start's refit: 200 */
	int base_starts;	/* starts of the base's search: 8 */
	double budget_s;	/* wall seconds for the whole diagnosis: 90 */
	double search_share;	/* of it for the candidates' GA rounds: 0.75 */
	int min_rounds;		/* GA rounds at least, while the search
				 * share of the budget lasts: 1 */
	int rounds;		/* exactly this many rounds; 0 = budget */
	unsigned long seed;	/* of the GA starts: 1 */
	int nblocks;		/* cross-validation blocks: 5 */
	double aicc_max;	/* significant: delta AICc below this: -10 */
	double bic_max;		/* ... and delta BIC below this: -10 */
	double cv_min;		/* ... and cv gain above this: 0.1, */
	double cv_share;	/* or a held-out chi2 gain above 0 and at
				 * least this share of its in-sample
				 * chi2 gain: 0.25 */
	double tie_aicc;	/* two candidates within this AICc: 4 */
	int threads;		/* OpenMP threads, 0 = default */
	double refit_time_s;	/* cap of each refine of the fits here, 0
				 * none (diagnose sets it for the refits
				 * after the rounds under a budget) */
} diag_options;

diag_options diag_default_options(void);

/* Progress: stage name, work done and planned.  Returns non-zero to stop. */
typedef int (*diag_progress_fn)(const char *stage, int done, int total,
    void *ctx);

typedef struct diag_channel {
	int have;
	double noise_c;		/* relative noise estimated from the data,
				 * NAN where the table has sd */
	residual_report rep;	/* of the model as given */
	int have_lowfreq;
	residual_lowfreq lf;
} diag_channel;

/* One fitted model, base or extended. */
typedef struct diag_fit {
	int ok;			/* the fit ran */
	int k;			/* free variables + 1 */
	int n;			/* measured values */
	double rss;		/* sum of squared residuals in noise units */
	double chi2[CH_COUNT];	/* the same per channel */
	double aicc, bic;
	double cv_err;		/* held-out squared error, summed */
	int cut;		/* the refit stopped at its time limit */
} diag_fit;

typedef struct diag_candidate {
	int kind;		/* enum extend_kind */
	char label[64];		/* e.g. "missing-segment@pelvis" */
	char skip[128];		/* why it was not tried, or "" */
	diag_fit fit;
	double daicc, dbic;	/* candidate minus base */
	double dchi2[CH_COUNT];	/* per channel, candidate minus base */
	double cv_gain;		/* 1 - cv_err / base cv_err; > 0 is better */
	int significant;
	int starts;		/* starts tried */
	int near;		/* of them, within 1 % of the best */
	/* what the extension found */
	int attach;		/* missing-segment: segment index or base node;
				 * rotation: the segment */
	int axis;		/* its main axis (AX_*), -1 if none;
				 * rotation: its axis (enum rot_axis) */
	int tilt;		/* rotation: the sensor's tilt counted */
	double freq_hz;		/* its resonance on that axis, or the sensor's,
				 * or the rotation's on a fixed joint */
	double mass_kg;		/* mass-mismatch: total mass; segment: its mass */
	int channel;		/* sensor-resonance: the channel, else -1 */
	int conn;		/* axis-coupling: the connection, else -1 */
	int axes[2];		/* ... and its axis pair */
	int npar;
	char parname[DIAG_MAX_EXTPAR][48];
	double parval[DIAG_MAX_EXTPAR];
	model *m;		/* the fitted extended model (owned) */
} diag_candidate;

typedef struct diag_report {
	int nres;		/* measured values used */
	diag_channel ch[CH_COUNT];
	/* physical checks of the model as given */
	int have_poles;
	poles_report poles;
	int nbound;		/* free parameters at a bound */
	int bound_par[DIAG_MAX_BOUND];
	int bound_hi[DIAG_MAX_BOUND];	/* 1 at the upper bound */
	int nnull;		/* unidentifiable directions (-1 unknown) */
	char null_main[3][64];	/* largest component of the first ones */
	double total_mass;	/* of the model, kg */
	/* the comparison */
	diag_fit base;
	model *base_model;	/* the base refitted (owned) */
	double noise_c[CH_COUNT];	/* relative noise from the data */
	int base_starts;	/* starts of the base's search */
	int base_near;		/* of them, within 1 % of the best */
	int base_improved;	/* times a candidate's search bettered it */
	int rounds;		/* GA rounds the candidates got */
	double rounds_end_s;	/* when they ended, from the start */
	double tail_s;		/* what the refits and the cross-validation
				 * after them took */
	int tail_cut;		/* of those refits, cut by the budget */
	int budget_hit;		/* the time budget was spent */
	int ncand;
	diag_candidate cand[DIAG_MAX_CAND];
	int verdict;		/* index into cand, or -1 for none */
	int tie;		/* a significant candidate of another kind
				 * this close, or -1 */
	int where;		/* missing-segment: another attachment point
				 * within tie_aicc, or -1 */
	int alt;		/* sensor-resonance or axis-coupling: the
				 * same kind on another channel, or another
				 * connection or axis pair, within
				 * tie_aicc, or -1 */
	int over;		/* the candidate of lowest dAICc when the
				 * verdict went to a near-equal with the
				 * better held-out gain or, of another size,
				 * the lower BIC; or -1 */
	double time_s;
} diag_report;

/* The verdict from rep's scored candidates (fit, daicc, dbic, cv_gain,
 * kind, channel, conn, axes): marks each significant (dAICc below
 * aicc_max, dBIC below bic_max, and CV gain above cv_min or a held-out
 * chi2 gain above 0 and at least cv_share of the in-sample one: the
 * relative gain falls with the noise, the share does not), and among the
 * significant ones within tie_aicc of the lowest dAICc chooses: between
 * two of the same size (fit.k), the one with the better CV gain, since
 * near-equals in AICc are told apart best by how they predict held-out
 * frequencies; between two of different sizes, the one with the lower
 * BIC (a mass scale of 1 parameter beside a segment of 7 that fits
 * about as well: the scale).  Then fills tie, where and
 * alt: the nearest rival of another kind, at another attachment, or of
 * the same kind elsewhere, within tie_aicc of the verdict.  Sets
 * verdict, tie, where, alt and over (-1 where none). */
void diag_decide(diag_report *rep, const diag_options *o);

/* Diagnoses m against t.  m should be fitted already; it is not changed.
 * o may be NULL for the defaults; cb may be NULL; stop may be NULL.  On
 * success (and on BD_ERR_INTERRUPTED, with what was done) rep owns the
 * fitted models: release with diag_report_free.  Returns BD_OK,
 * BD_ERR_NODATA, BD_ERR_INTERRUPTED, BD_ERR_NOMEM or the status of a
 * failing step with err filled; on error rep holds nothing to free. */
int diag_run(const model *m, const table *t, const diag_options *o,
    diag_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    diag_report *rep, bd_error *err);
void diag_report_free(diag_report *rep);

/* The same step by step, as search.h runs a search:
 *
 *   w = diag_alloc(o);                  NULL when out of memory
 *   diag_set_progress(w, cb, ctx, stop);
 *   rc = diag_init(w, m, t, err);       analysis, base, candidates
 *   while (rc == BD_OK)
 *           rc = diag_iterate(w, err);  one GA round
 *   if (rc == DIAG_DONE || rc == BD_ERR_INTERRUPTED)
 *           rc = diag_finish(w, rep, err);  refits, cross-validation,
 *                                           the verdict
 *   diag_free(w);
 *
 * A workspace serves one diagnosis.  m and t must stay as they are until
 * diag_finish returns. */
#define DIAG_DONE 1		/* diag_iterate: the rounds are over */
typedef struct diag_work diag_work;

/* A workspace with options o (NULL: the defaults), or NULL. */
diag_work *diag_alloc(const diag_options *o);

/* cb may be NULL and is called from one thread at a time; stop may be
 * NULL.  Call before diag_init. */
void diag_set_progress(diag_work *w, diag_progress_fn cb, void *ctx,
    volatile sig_atomic_t *stop);

/* Analyses m against t (residuals, physical checks, the noise), makes
 * the weighted table, searches the base and sets up the candidates with
 * their fixed starts.  Returns BD_OK, BD_ERR_INTERRUPTED (diag_finish
 * then reports what was done), or BD_ERR_NODATA, BD_ERR_NOMEM or the
 * status of a failing step with err filled; after an error only
 * diag_free is left to call. */
int diag_init(diag_work *w, const model *m, const table *t, bd_error *err);

/* Runs one GA round of every candidate still in the search.  Returns
 * BD_OK while more rounds may run, DIAG_DONE when o->rounds rounds have
 * run, the search share of the budget is spent or no candidate has
 * starts left, BD_ERR_INTERRUPTED, or an error status with err filled
 * (then only diag_free is left to call). */
int diag_iterate(diag_work *w, bd_error *err);

/* Refits every candidate's best start, gives the base what their
 * searches found for its part, cross-validates, compares and decides.
 * Fills rep as diag_run does and returns the same statuses; on error
 * rep holds nothing to free.  Runs once. */
int diag_finish(diag_work *w, diag_report *rep, bd_error *err);

/* Releases w and whatever it holds; w may be NULL. */
void diag_free(diag_work *w);

/* What diag_init and the rounds have found so far: the analysis, the
 * noise, the base and the rounds run (no candidates yet). */
const diag_report *diag_partial(const diag_work *w);

/* The candidates under search, and the best objective candidate i has
 * reached (HUGE_VAL when none). */
int diag_ncand(const diag_work *w);
double diag_cand_best(const diag_work *w, int i);

/* The name under which a candidate's model is kept: "BASE+KIND". */
void diag_model_name(const char *base, int kind, char *buf, size_t size);

/* How sure the verdict is (diag_conf.c) ----------------------------- */

#define DIAG_CONF_KEYS 2	/* key values of a verdict, at most */

typedef struct diag_conf {
	int nasked;		/* resamples asked */
	int n;			/* resamples whose refits all ran */
	int same;		/* of them, those the verdict's cause won */
	int verdict;		/* the verdict, index into rep->cand, or -1 */
	int rival;		/* its nearest rival, or -1 */
	int rival_wins;		/* resamples the rival won */
	int nkey;		/* key values with intervals */
	const char *key[DIAG_CONF_KEYS];	/* freq_hz, mass_kg, mass_factor */
	double value[DIAG_CONF_KEYS];	/* the verdict's own */
	double lo[DIAG_CONF_KEYS], hi[DIAG_CONF_KEYS];	/* 95 % interval of
				 * the resamples, NAN when fewer than 2 */
	double time_s;
} diag_conf;

/* The names of the key values of a verdict of kind (names[0..1], NULL
 * past the last): a missing segment's freq_hz (along its main axis) and
 * mass_kg, a mass mismatch's mass_factor, a sensor resonance's freq_hz;
 * none for the other kinds. */
void diag_conf_keys(int kind, const char **names);

/* A parametric bootstrap of rep's verdict, after diag_finish filled rep
 * from w (and before diag_free): nb data sets drawn from the verdict's
 * fitted model (the base when the verdict is none) with the noise every
 * fit of w used, and on each the base, the verdict and its nearest
 * rival (the other fitted candidate of lowest dAICc) refitted from
 * their fits, nt resamples at a time.  The verdict's cause wins a
 * resample when it passes the AICc and BIC bars against the base and
 * has a lower AICc than the rival; a verdict of none wins when the
 * rival does not pass them.  The key values' 95 % intervals are the
 * resamples' 2.5 and 97.5 % quantiles; since each refit starts from the
 * diagnosis's own fit, they leave out other optima.  Resample b's noise
 * depends on o.seed and b only.  Returns BD_OK, BD_ERR_INTERRUPTED (cf
 * holds the resamples that ran), BD_ERR_INVAL before diag_finish, or
 * BD_ERR_NOMEM, with err filled. */
int diag_confidence(diag_work *w, const diag_report *rep, int nb,
    diag_conf *cf, bd_error *err);

/* A base with more free entries than the data determine (diag_flex.c) */

typedef struct diag_flex {
	int nfree;		/* free parameters */
	int noffdiag;		/* of them, off-diagonal K and C entries */
	int nvar;		/* variables of the constraint */
	int nnull;		/* directions the data do not determine: the
				 * variables less the rank of the scaled
				 * Jacobian at m; -1 when not computed */
	int flexible;		/* nnull > 0 */
} diag_flex;

/* Counts m's free entries and, when some free off-diagonal K or C entry
 * is not 0 (as after a fit of them; at 0 the moduli do not change with
 * one to first order, whether the data determine it or not), the
 * directions its Jacobian against t (under constraint) leaves
 * undetermined.  Such a base can absorb a missing cause, so that a
 * diagnosis of it alone reads "nothing is missing".  Returns BD_OK, or
 * the status of fit_uncertainty_compute with err filled. */
int diag_base_flex(const model *m, const table *t, int constraint,
    diag_flex *fx, bd_error *err);

/* The diagonal base: a copy of m into out with every off-diagonal K and
 * C entry 0 and frozen. */
void diag_diagonal_base(const model *m, model *out);

#endif
