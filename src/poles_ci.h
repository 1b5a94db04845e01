/* poles_ci.h - intervals on each mode's fn and zeta (poles confidence=B).
 *
 * Two intervals for every mode of a fitted model (one eigenvalue of
 * each conjugate pair, im >= 0, as poles lists them):
 *
 *   resampled: B data sets drawn from the fitted model with the noise of
 *     the data (noise_sigma: the sd columns where the table has them,
 *     else the noise estimated from the measured values; resample.h;
 *     a channel with neither, all zero or too short, is left out),
 *     each refitted from the fitted values with the fit's objective and
 *     constraint, their poles computed and matched to the fit's; the 2.5
 *     and 97.5 % quantiles of the matched modes' fn and zeta.  This is
 *     diagnose confidence=B's parametric bootstrap.
 *   local: fn and zeta +- 1.96 standard errors by the delta method, from
 *     the eigenvalue derivatives (poles_mode_sensitivity) and the
 *     covariance of the fit's variables (fit_uncertainty_compute, as
 *     report gives it).  Undefined (NAN) where a variable the mode
 *     depends on is unidentifiable.
 *
 * Matching: the fit's modes and a refit's are paired by an optimal
 * assignment (Hungarian method) on the distance |ln lambda - ln mu|,
 * which weighs a ratio of frequencies and a change of damping angle
 * alike; a pair farther than POLES_CI_MATCH_MAX is left unmatched.  An
 * assignment, unlike each mode taking its nearest, never gives one
 * refit mode to two close modes of the fit. */
#ifndef BIODYN_POLES_CI_H
#define BIODYN_POLES_CI_H

#include <signal.h>

#include "poles.h"
#include "table.h"

/* The largest distance |ln lambda - ln mu| of a matched pair: a
 * frequency ratio of about 1.5, or a damping angle of 0.4 rad. */
#define POLES_CI_MATCH_MAX 0.4

/* The local interval is not to be trusted when its width is more than
 * this factor from the resampled one's (either way), or when its middle
 * lies more than half the resampled width from the resampled middle. */
#define POLES_CI_TRUST_RATIO 2.0

typedef struct poles_ci_options {
	int nb;			/* resamples, at least 2 */
	int constraint;		/* enum fit_constraint of the refits */
	int objective;		/* enum fit_objective (auto: resolved on the
				   data) */
	double margin;		/* as fit_options */
	int resolved;
	const double *jstar;	/* for the global objective, else NULL */
	int max_iter;		/* Ceres iterations of each refit: 2000 */
	unsigned long seed;	/* of the draws: 1 */
	int threads;		/* resamples refitted at once; 0: OpenMP's */
} poles_ci_options;

poles_ci_options poles_ci_default_options(void);

typedef struct poles_ci_mode {
	double re, im;		/* the fit's eigenvalue (rad/s), im >= 0 */
	double fn, zeta;	/* Hz, damping ratio */
	int n;			/* resamples in which it was matched */
	double fn_lo, fn_hi;	/* resampled 95 % interval; NAN when n < 2 */
	double zeta_lo, zeta_hi;
	double fn_se, zeta_se;	/* local standard errors; NAN undefined */
	int local_trust;	/* the local interval agrees with the
				   resampled one (POLES_CI_TRUST_RATIO); 0
				   also when either is undefined */
} poles_ci_mode;

typedef struct poles_ci_report {
	int nmode;
	poles_ci_mode mode[POLES_MAX];	/* sorted as poles_compute sorts */
	int nasked;		/* resamples asked */
	int nran;		/* refits that ran and gave poles */
	int local;		/* the covariance could be computed */
	unsigned left_out;	/* bit ch: a measured channel left out of the
				   draws and refits, its noise unknown (no
				   sd, and too few or only zero values) */
	double time_s;
} poles_ci_report;

/* The 1.96-standard-error half width of a local interval. */
#define POLES_CI_Z 1.959963984540054

/* Fills r for m, the model fitted to t, with o.  *stop (may be NULL)
 * ends the resamples early; what ran is kept.  Returns BD_OK,
 * BD_ERR_INTERRUPTED (r holds the resamples that ran), or with err
 * filled BD_ERR_INVAL (fewer than 2 resamples), BD_ERR_NODATA (no
 * channel whose noise can be had), BD_ERR_NOMEM, or the status of
 * poles_compute.  r is
 * the caller's (it is large: malloc it). */
int poles_ci_compute(const model *m, const table *t,
    const poles_ci_options *o, volatile sig_atomic_t *stop,
    poles_ci_report *r, bd_error *err);

/* Pairs the nf eigenvalues (fre, fim) with the nr eigenvalues (rre,
 * rim), all with im >= 0, by the assignment above: match[i] is the index
 * of fit mode i's partner, or -1.  Returns 0, or -1 when out of
 * memory. */
int poles_ci_match(const double *fre, const double *fim, int nf,
    const double *rre, const double *rim, int nr, int *match);

#endif
