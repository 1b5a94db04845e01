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

/* A model with rotations (model.h) has 3 nseg + nrot coordinates, its
 * mass matrix the coupled one of rotation.h, and gravity in its
 * stiffness: its state matrix is [0 I; -M^-1 K, -M^-1 C] over those.
 * It is passive when besides its connections every Kr and Cr is not
 * negative and its total K, gravity included, is positive
 * semidefinite. */
#define POLES_MAX (2 * (3 * MODEL_MAX_SEG + 2 * MODEL_MAX_SEG))

/* The number of eigenvalues poles_sensitivity gives: twice 3 nseg +
 * nrot. */
int poles_count(const model *m);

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
	int passive;			/* every K and C symmetric and PSD
					   (and the rotations', above) */
	int nunconstrained;		/* coordinates no connection reaches */
	int unconstrained[3 * MODEL_MAX_SEG];	/* 3 * segment + axis */
} poles_report;

/* Which kind of model a report describes. */
enum poles_class {
	POLES_PASSIVE,		/* every K and C symmetric PSD, and stable */
	POLES_STABLE,		/* stable, but some K or C is not passive */
	POLES_UNSTABLE		/* not shown stable */
};

/* The modes that matter for a verdict.  The damping ratio of an
 * eigenvalue lambda is -re / |lambda|; its frequency |im| / (2 pi). */
typedef struct poles_summary {
	int cls;		/* enum poles_class */
	double zeta_min;	/* smallest damping ratio over all modes */
	double zeta_min_hz;	/* frequency of that mode */
	double slow_re;		/* largest real part (1/s): the slowest decay,
				   or the fastest growth when positive */
	double slow_hz;		/* frequency of that mode */
} poles_summary;

/* Fills s from r (a report of poles_compute with r->n > 0). */
void poles_summarise(const poles_report *r, poles_summary *s);
extern const char *const poles_class_names[];	/* by enum poles_class */

/* Computes the report for m with values p (or the model's if NULL).
 * Returns BD_OK, BD_ERR_SINGULAR (a zero mass) or BD_ERR_SOLVER. */
int poles_compute(const model *m, const double *p, poles_report *r,
    bd_error *err);

/* The eigenvalues of the state matrix of m at p (poles_count(m) of
 * them: 6 nseg without rotations, in LAPACK's order, not sorted) into
 * re and im, and, when dre is not NULL, their derivatives with respect
 * to every parameter: dre[k * m->np + j] = d re(lambda_k) / d p_j (dim
 * likewise), from the left and right eigenvectors (d lambda = u^H dA v
 * / u^H v).  Without rotations they are nonzero for the K and C entries
 * only; with rotations, for every parameter the system reads (masses,
 * I and h too).  re and im hold POLES_MAX values, dre
 * and dim POLES_MAX * m->np.  Returns BD_OK, BD_ERR_SINGULAR (a mass not
 * positive), BD_ERR_SOLVER (non-finite entries, dgeev failed, or a
 * defective eigenvalue) or BD_ERR_NOMEM. */
int poles_sensitivity(const model *m, const double *p, double *re,
    double *im, double *dre, double *dim);

/* The derivatives of one eigenvalue lre + i lim of the state matrix of m
 * at p (as poles_sensitivity gave it) with respect to every parameter,
 * into dre and dim (m->np each), from the null vectors of the quadratic
 * pencil lambda^2 M + lambda C + K (inverse iteration on its LU), so
 * that one mode costs a 3 nseg solve instead of every eigenvector of
 * the state matrix.  Returns BD_OK, BD_ERR_SINGULAR, BD_ERR_SOLVER or
 * BD_ERR_NOMEM. */
int poles_mode_sensitivity(const model *m, const double *p, double lre,
    double lim, double *dre, double *dim);

#endif
