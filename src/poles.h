/* poles.h - eigenvalues of the state matrix and physical checks.
 *
 * The state matrix of M x'' + C x' + K x = 0 (base fixed) is
 * [0 I; -M^-1 K, -M^-1 C] of size 6 * nseg, with K and C the assembled
 * totals.  Loss factors, sensor resonances and the seat mass are ignored
 * here.  Coordinates that no connection reaches (a segment along an axis
 * whose rows and columns are zero in every K and C: x and y of a
 * vertical-only model) are left out of the state matrix and listed as
 * unconstrained; the eigenvalues and the verdict are those of the rest.
 *
 * The verdict: a passive model (every K and C symmetric and positive
 * semidefinite) whose assembled K and C are positive definite is stable
 * by theorem, whatever the eigenvalue solver's rounding says of its
 * slowest modes.  Otherwise the eigenvalues decide: stable when every real
 * part is below minus the tolerance (1e-12 max|lambda|).  A model with
 * no constrained coordinate at all is not stable.
 *
 * A pole lambda has the undamped natural frequency |lambda| / 2 pi, the
 * damping ratio -re / |lambda| and the damped frequency |im| / 2 pi (a
 * real pole: damping ratio 1 when it decays). */
#ifndef BIODYN_POLES_H
#define BIODYN_POLES_H

#include "model.h"

#define POLES_MAX (6 * MODEL_MAX_SEG)

typedef struct poles_report {
	int n;				/* number of eigenvalues: twice
					   the constrained coordinates */
	double re[POLES_MAX], im[POLES_MAX];	/* rad/s, sorted by |im| */
	int stable;			/* every mode decays */
	int nunstable;			/* eigenvalues with re > tolerance */
	int nmarginal;			/* |re| within the tolerance */
	int certified;			/* stable because passive with K and C
					   positive definite (no tolerance) */
	int k_symmetric[MODEL_MAX_CONN];	/* per connection */
	int k_psd[MODEL_MAX_CONN];	/* symmetric part positive semidefinite */
	int c_symmetric[MODEL_MAX_CONN];
	int c_psd[MODEL_MAX_CONN];
	int passive;			/* every K and C symmetric and PSD */
	int nunconstrained;		/* coordinates no connection reaches */
	int unconstrained[3 * MODEL_MAX_SEG];	/* 3 * segment + axis */
} poles_report;

/* Computes the report for m with values p (or the model's if NULL).
 * Returns BD_OK, BD_ERR_SINGULAR (a zero mass) or BD_ERR_SOLVER. */
int poles_compute(const model *m, const double *p, poles_report *r,
    bd_error *err);

#endif
