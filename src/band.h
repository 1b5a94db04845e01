/* band.h - confidence bands on a model's curves (plot ... band).
 *
 * At each frequency f of a grid, the band of a plotted value y(f) (a
 * channel's modulus, or its phase) is y +- z sqrt(g^T V g), the delta
 * method: V the covariance of the fit's free variables at the model's
 * values (fit_uncertainty_compute: from the residuals as the fit weighs
 * them, in noise units under noise and weighted, scaled by their own
 * variance), g the gradient of y(f) in those variables.  g is the
 * analytic Jacobian the fit uses (response_jacobian_phase through the
 * constraint's map and the ties, fitprob_residuals), evaluated on the
 * grid rather than at the data, so that ties, frozen entries and the
 * reparametrisation of psd and stable are those of the fit.  z is the
 * normal quantile of the level (1.96 for 95 %).
 *
 * Where J^T J is near singular (directions of the variables whose
 * singular values are negligible, the ones report calls unidentifiable),
 * V is the pseudo-inverse over the determined directions: the band then
 * says nothing of the undetermined ones, and is only local.  A model
 * with nothing free has a band of zero width.
 *
 * Pure computation: nothing here prints. */
#ifndef BIODYN_BAND_H
#define BIODYN_BAND_H

#include "model.h"
#include "status.h"
#include "table.h"

/* Levels a band may have, in percent. */
#define BAND_LEVEL_MIN 50.0
#define BAND_LEVEL_MAX 99.9
#define BAND_LEVEL_DEFAULT 95.0

typedef struct band_options {
	int constraint;		/* enum fit_constraint of the fit */
	int objective;		/* enum fit_objective of the fit (auto ok) */
	double level;		/* percent, BAND_LEVEL_MIN to _MAX */
	unsigned phases;	/* bit ch: also the band of channel ch's
				   phase */
} band_options;

/* band_options for level 95 %, constraint free, objective auto, no
 * phases. */
band_options band_default_options(void);

/* What band_compute gives, at nf frequencies.  Arrays are CH_COUNT * nf,
 * entry ch * nf + k for channel ch at the k-th frequency. */
typedef struct band_result {
	int nf;
	double z;		/* the normal quantile of the level */
	double *val;		/* the model's moduli */
	double *lo, *hi;	/* val -+ half */
	double *half;		/* half widths of the moduli's band */
	double *ph_half;	/* half widths of the phases' band (radians)
				   for the channels of o->phases, else 0 */
	int n;			/* the fit's free variables (K) */
	int nnull;		/* directions the data do not determine (N);
				   the band is local when N > 0 */
	int rank;		/* rank of the scaled Jacobian */
} band_result;

/* The normal quantile z with P(|Z| <= z) = level / 100. */
double band_z(double level);

/* The band of m, as fitted to the nt tables t[] under o, at the nf
 * increasing, positive frequencies freq, into *b (band_free releases
 * it, also after a failure).  With several tables (up to
 * JOINT_MAX_SETS) the covariance is that of one model fitted to all of
 * them at once: a joint fit with every entry shared (joint.h), their
 * residuals stacked, each table's weighed as the objective weighs it
 * (in its own noise units under noise), one variance over them all.
 * Returns BD_OK; BD_ERR_INVAL (a level out of range, or more tables
 * than a joint fit takes), BD_ERR_NODATA (no table, or an empty one),
 * BD_ERR_SINGULAR (the model cannot be solved at the data or at some
 * frequency of the grid), BD_ERR_NOMEM, or fit_uncertainty_compute's
 * or joint_init's status, with err filled. */
int band_compute(const model *m, const table *const *t, int nt,
    const band_options *o, const double *freq, int nf, band_result *b,
    bd_error *err);

/* As band_compute, with the covariance V (nv x nv, row-major) given:
 * variable j of m's own fit (fitprob_init under o->constraint) is
 * variable col[j] of V, or none (its row of V taken as zero) when
 * col[j] < 0.  ncol is the number of m's variables col covers; a
 * different count is BD_ERR_INVAL.  For a joint fit, whose covariance
 * spans every set's variables.  b->n, nnull and rank are left 0 for the
 * caller to fill. */
int band_compute_cov(const model *m, const band_options *o,
    const double *V, int nv, const int *col, int ncol, const double *freq,
    int nf, band_result *b, bd_error *err);

void band_free(band_result *b);

#endif
