/* fitprob.h - a fitting problem: which numbers move, and what they cost.
 *
 * The optimisers (ga.h, refine.h) see a vector x of n free variables.  A
 * fitprob maps x to the model's full parameter vector p under a
 * constraint, and p to residuals and objective values against a table:
 *
 *   FIT_FREE       each free parameter is one variable;
 *   FIT_SYMMETRIC  K[r,c] and K[c,r] are tied (and C likewise): the entry
 *                  with r < c carries the pair, and its flags govern;
 *   FIT_PSD        each K and C is L L^T with L lower triangular, so every
 *                  fit is passive and, with positive masses, stable.  An
 *                  L entry is free when the K (or C) entries it touches
 *                  are; frozen off-diagonal entries stay zero.  The
 *                  variables are log L_aa for the diagonal and
 *                  L_ab / L_bb below it, so that they do not depend on
 *                  the matrix's scale.  Each diagonal entry of K and C
 *                  is kept below its upper bound (FITPROB_K_MAX,
 *                  FITPROB_C_MAX when it has none) by a penalty residual
 *                  FITPROB_CAP_W * max(0, K_aa / cap - 1), so that
 *                  |K_ab| <= sqrt(K_aa K_bb) stays below it too: beyond
 *                  such stiffnesses the response solve loses its digits
 *                  (response_check.h).  Re-entry is exact: the
 *                  round-off between a model's K and L L^T of its
 *                  Cholesky factor is kept as a constant correction, so
 *                  the variables of a model reproduce its K bit for bit
 *                  and a refinement of 0 iterations changes nothing.
 *
 *   FIT_STABLE     the variables of FIT_FREE, and a penalty that keeps the
 *                  model stable (below).
 *
 * Stability penalty.  Under FIT_STABLE, or under any constraint with a
 * margin > 0 (fitprob_set_margin), every eigenvalue lambda_k of the state
 * matrix (poles.h) adds a residual
 *   FITPROB_STABLE_W * max(0, re lambda_k + zeta |lambda_k| + sigma),
 * zero while the mode's damping ratio -re / |lambda| is at least zeta
 * and it decays at least at sigma = FITPROB_STABLE_RATE; zeta is the
 * margin (FITPROB_STABLE_ZETA by default under FIT_STABLE).  With
 * resolved, a mode whose damped frequency f lies in the band of the
 * data must also decay at least at pi Delta(f) (the larger of the two
 * asks counts), Delta(f) the spacing of the measured frequencies there:
 * its half-power band, sigma / pi wide in Hz, is then at least as wide
 * as the spacing, so no mode fits between two measured frequencies
 * unseen (response_peaks_check).  Delta(f) runs linearly between the
 * middles of the intervals, and the ask falls linearly to 0 over one
 * spacing below the lowest and above the highest frequency.  The
 * penalty is soft: a fit pays for a small violation with J, which
 * sigma absorbs.
 * Its derivatives come from the eigenvectors (poles_sensitivity).  The
 * penalty is part of the objective value and of the residuals, not of
 * the J_i reported.
 *
 * Objectives: FIT_OBJ_SUM is the plain sum of J_i (eqs. 16-21), with one
 * residual per measured value; FIT_OBJ_WEIGHTED weights each residual by
 * 1/sd; FIT_OBJ_NOISE weights it by 1/sd where the table has sd and by
 * 1/sigma elsewhere, sigma the noise estimated from the measured values
 * alone (noise.h), so that no channel dominates through its units;
 * FIT_OBJ_GLOBAL is eq. 22, with one residual (J_i - J_i*)/J_i* per
 * channel; FIT_OBJ_CHANNEL is one channel's J_i alone (used to find J_i*).
 * FIT_OBJ_AUTO, the default, is resolved by fitprob_objective_auto.
 * Whatever the objective, the J_i reported are the paper's (unweighted).
 *
 * Phase.  A channel whose table has phase values (table.h) adds one
 * residual per phase value, w_k wrap(phi_model - phi_measured) with the
 * difference in radians wrapped to (-pi, pi].  Its weight:
 *   - 1 / phase_sd (in radians) where the table has a phase sd and the
 *     objective is weighted or noise;
 *   - otherwise |y_k| w_mod,k, the measured modulus times the modulus
 *     value's own weight (1 under sum, 1/sd under weighted, 1/sigma
 *     under noise).  |y| dphi is the error across the complex value
 *     H, in the channel's own units, so that modulus and phase residuals
 *     together measure |H_model - H_measured| (to first order), and a
 *     noise sigma on the modulus is read as the same noise on H.
 * A phase beside a missing modulus weighs nothing.  Objectives global
 * and channel (eq. 22 and the J_i* behind it) use the moduli alone.
 * The phase errors are reported apart (objective.h), never in J_i.
 *
 * A fitprob keeps one response workspace per thread, so value() may be
 * called from several OpenMP threads at once with distinct thread
 * numbers. */
#ifndef BIODYN_FITPROB_H
#define BIODYN_FITPROB_H

#include "model.h"
#include "objective.h"
#include "response.h"
#include "table.h"

enum fit_constraint { FIT_FREE, FIT_SYMMETRIC, FIT_PSD, FIT_STABLE };

/* Under FIT_PSD the diagonal of L is kept at or above these (sqrt of
 * 1 N/m for K, of 0.1 N s/m for C): physically negligible, but L stays
 * nonsingular, so every K and C is positive definite and every mode is
 * damped. */
#define FITPROB_LK_MIN 1.0
#define FITPROB_LC_MIN 0.316227766016838
/* Physiological caps on a diagonal K (N/m) and C (N s/m) entry under
 * FIT_PSD when the entry itself has no finite upper bound. */
#define FITPROB_K_MAX 1e8
#define FITPROB_C_MAX 1e6
/* The GA's box under FIT_PSD (fitprob_search_box): a mode of a 5-20 kg
 * segment between 0.5 and 20 Hz needs some 50 to 3e5 N/m.  Over seed 1
 * of Table 1 this box ends at J 2.5 where the box around the default
 * start (K up to 4e8, C up to 4e4) ends at 5.8. */
#define FITPROB_SEARCH_K 2.5e5
#define FITPROB_SEARCH_C 400.0
/* Weight of that penalty: 10 % above the cap costs 1, some ten times
 * the J of a fair fit of Table 1. */
#define FITPROB_CAP_W 10.0
/* The stability penalty's weight (s), its decay rate sigma (1/s) and
 * FIT_STABLE's default margin: an excess of 0.01 1/s costs 0.09, the J
 * of a fair fit of Table 1, and a fit stops well short of that, so
 * every mode keeps decaying (a time constant of at most some 100 s). */
#define FITPROB_STABLE_W 30.0
/* The penalty's weight is FITPROB_STABLE_W times stab_scale.  Where
 * the data term is large (APMS in kg, a small noise) a fit may end with
 * a mode short of the constraint; fit_enforce then raises stab_scale
 * tenfold and refines again, so the constraint holds whatever the
 * data's units. */
/* A mode meets the constraint when it misses its asked decay rate by
 * at most this share of it (fitprob_stability_check). */
#define FITPROB_STABLE_TOL 0.01
#define FITPROB_STABLE_RATE 0.01
#define FITPROB_STABLE_ZETA 1e-3
enum fit_objective { FIT_OBJ_SUM, FIT_OBJ_WEIGHTED, FIT_OBJ_GLOBAL,
	FIT_OBJ_NOISE, FIT_OBJ_AUTO, FIT_OBJ_CHANNEL };

/* What FIT_OBJ_AUTO means for t: FIT_OBJ_NOISE when t has an sd column or
 * holds both STHT (dimensionless) and APMS (kg), whose squared errors
 * cannot be added as they are, and every channel without sd has a noise
 * that can be estimated; else FIT_OBJ_SUM, the paper's J. */
int fitprob_objective_auto(const table *t);

/* Whether objective weighted can weigh t: BD_OK when every measured
 * channel of t has an sd column, else BD_ERR_INVAL with a message in err
 * naming each missing column ("... the data have no stht_x_sd, stht_z_sd
 * column"), or naming the first measured value whose sd is missing
 * (nan).  `objective weighted` asks at once; fitprob_init asks again
 * for data loaded after it. */
int fitprob_weighted_check(const table *t, bd_error *err);

/* The weight of a measured phase ph (degrees) beside its modulus y, whose
 * own weight is wy, under objective: 1 / ph_sd in radians where the
 * phase has an sd (ph_sd > 0) and the objective is not the plain sum,
 * else y wy (the modulus noise read as noise on H); 0 when ph or y is
 * NaN. */
double fitprob_phase_weight(double y, double ph, double ph_sd, double wy,
    int objective);

/* How a variable maps onto the parameters. */
enum fitvar_kind {
	FITVAR_PARAM,	/* one parameter, p */
	FITVAR_PAIR,	/* FIT_SYMMETRIC: K[r,c] = K[c,r], p and q */
	FITVAR_L	/* FIT_PSD: an entry of L, mat, a and b */
};

typedef struct fitvar {
	enum fitvar_kind kind;
	int p, q;	/* param: p; pair: p (r<c) and q (c<r) */
	int mat;	/* L entry: which of the map's matrices */
	int a, b;	/* L entry: row a >= column b; the variable is
			 * log L_aa when a == b, else L_ab / L_bb */
} fitvar;

struct fit_map;		/* the constraint's mapping (fitmap.h) */

typedef struct fitprob {
	const model *m;
	const table *t;
	int constraint;		/* enum fit_constraint */
	const struct fit_map *map;	/* ... and its mapping */
	void *state;		/* the map's own, NULL if none */
	int objective;		/* enum fit_objective */
	int channel;		/* for FIT_OBJ_CHANNEL */
	double jstar[CH_COUNT];
	int have[CH_COUNT];	/* channels with data */
	int have_ph[CH_COUNT];	/* ... whose phases are fitted */
	unsigned phmask;	/* those, as bits */
	int n;			/* variables */
	fitvar *var;
	double *lo, *hi;	/* variable bounds */
	int *logscale;		/* 1 when a variable spans decades */
	double *p0;		/* parameter values with the frozen ones */
	int nres;		/* residuals: ndata, ncap, then nstab */
	int ndata;		/* residuals of the data */
	int ncap;		/* the map's penalty (FIT_PSD: caps on the
				   diagonals, 3 per matrix), 0 if none */
	int nstab;		/* stability penalty residuals, 0 if none */
	double margin;		/* the penalty's zeta */
	double stab_scale;	/* multiplies the penalty's weight; 1 */
	double stab_w;		/* the weight, FITPROB_STABLE_W * stab_scale */
	int resolved;		/* the penalty also asks every mode in the
				   data's band to decay at pi times the
				   data's spacing there */
	int *res_ch, *res_k;	/* per residual: channel (CH_COUNT + ch for
				 * a phase) and row (sum/weighted) */
	double *res_w;		/* per residual: weight */
	double *wk;		/* 2 CH_COUNT * nf: the weight of each measured
				 * value in the objective, 0 where skipped;
				 * the phases' from CH_COUNT * nf on */
	double *ph_meas;	/* CH_COUNT * nf: measured phases in radians,
				 * wrapped to (-pi, pi]; NAN where none */
	double noise_c[CH_COUNT];	/* FIT_OBJ_NOISE: relative noise
				 * estimated per channel, NAN where sd */
	int nthreads;
	response_ws **ws;	/* one per thread */
	double *scratch_p;	/* per thread: np */
	double *scratch_out;	/* per thread: CH_COUNT * nf */
	double *scratch_ph;	/* per thread: CH_COUNT * nf, phases */
	double *jac_ph;		/* the phases' rows, when fitted */
	double *scratch_L;	/* per thread: what the map's expansion of
				   a point leaves (FIT_PSD: its L) */
	double *jac_tied;	/* with ties: the moduli's Jacobian by
				   columns, folded (ties_fold) */
} fitprob;

/* Sets up the problem for m's free parameters against t.  jstar is
 * needed for FIT_OBJ_GLOBAL (every channel present must have J_i* > 0).
 * FIT_OBJ_AUTO is resolved here; fp->objective holds the result.
 * Ties (ties.h) hold at every point, their targets' derivatives folded
 * into their sources'.
 * Returns BD_OK, BD_ERR_NODATA (no data for the objective), BD_ERR_INVAL
 * (nothing free; weighted without sd; a tied K or C entry that the
 * constraint's mapping sets, under psd or symmetric), BD_ERR_NOMEM.  m and t must
 * outlive the problem. */
int fitprob_init(fitprob *fp, const model *m, const table *t,
    int constraint, int objective, int channel, const double *jstar,
    bd_error *err);
void fitprob_free(fitprob *fp);

/* Sets the stability margin zeta of the penalty (0: none, except under
 * FIT_STABLE, which keeps FITPROB_STABLE_ZETA), the residual count and
 * the penalty's weight, FITPROB_STABLE_W times fp->stab_scale (set it
 * first; 1 after fitprob_init). */
void fitprob_set_margin(fitprob *fp, double zeta, int resolved);

/* The mode that breaks the stability penalty's ask most (fitprob.h
 * top), or none. */
typedef struct fitprob_mode_check {
	int broken;		/* a mode misses its ask by more than
				   FITPROB_STABLE_TOL of it */
	double hz;		/* that mode's damped frequency */
	double rate;		/* its decay rate, -re lambda (1/s) */
	double ask;		/* the rate asked of it */
} fitprob_mode_check;

/* Checks every mode of the full parameter vector p against the
 * penalty's ask; c->broken 0 when there is no penalty.  Returns BD_OK
 * or poles_sensitivity's status. */
int fitprob_stability_check(const fitprob *fp, const double *p,
    fitprob_mode_check *c);

/* The box the GA searches (n values each): the variables' bounds, and
 * under FIT_PSD the region where the modes of a seated body in the
 * measured band lie: diagonal entries of K up to FITPROB_SEARCH_K, of C
 * up to FITPROB_SEARCH_C (lightly damped), |L_ab / L_bb| <= 1.  The
 * refinement after it keeps the full bounds. */
void fitprob_search_box(const fitprob *fp, double *lo, double *hi);

/* The variables that represent m's current values (n doubles).  Under
 * FIT_PSD a matrix that is not positive definite is replaced by the
 * nearest one found by shifting its diagonal. */
void fitprob_start(const fitprob *fp, double *x);

/* Full parameter vector for x (m->np doubles). */
void fitprob_expand(const fitprob *fp, const double *x, double *p);

/* Brings the full parameter vector p back within the bounds that the
 * constraint's soft penalty lets a fit pass: under FIT_PSD a diagonal
 * entry above its bound goes onto it, its row and column scaled so that
 * the matrix stays positive semidefinite.  Returns 1 when it changed p,
 * else 0. */
int fitprob_clamp(const fitprob *fp, double *p);

/* Objective value at x, using thread's workspace; fills r when not NULL
 * (J per channel of the expanded model).  HUGE_VAL when the model cannot
 * be evaluated there. */
double fitprob_value(fitprob *fp, const double *x, int thread,
    objective_result *r);

/* Residuals (nres) and, when jac is not NULL, their Jacobian (nres x n,
 * row-major) at x.  Returns 0, or -1 when the model is singular there.
 * Not thread-safe (uses thread 0's workspace and one Jacobian buffer). */
int fitprob_residuals(fitprob *fp, const double *x, double *r, double *jac);

/* Name of variable i ("K2[x,z]", "K2[x,z]=K2[z,x]", "L(K2)[z,x]"). */
char *fitprob_var_name(const fitprob *fp, int i, char *buf, size_t size);

#endif
