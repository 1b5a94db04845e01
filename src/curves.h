/* curves.h - model curves along frequency: the grids that plot, export
 * and view evaluate a model on, and the phase of a curve in degrees
 * (unwrapped, interpolated, and measured phases placed on its turn).
 *
 * Pure computation: nothing here prints, allocates or evaluates a
 * model.  Frequencies are in Hz and increase along a grid. */
#ifndef BIODYN_CURVES_H
#define BIODYN_CURVES_H

#include "status.h"
#include "table.h"

/* Frequencies used when there is no data: the span of the paper's
 * Table 1. */
#define CURVES_LO 0.5
#define CURVES_HI 20.0

/* How the points of a grid are spaced over [lo, hi]. */
enum curves_spacing {
	CURVES_LINEAR,		/* lo + (hi - lo) k / (n - 1); lo when n is 1 */
	CURVES_LOG,		/* lo (hi / lo)^(k / (n - 1)), the last hi */
	CURVES_FROM_ZERO	/* hi (k + 1) / n: from near zero to hi, for
				 * a linear axis drawn from 0 */
};

/* The frequency span of t in *lo, *hi: its first and last frequency, or
 * CURVES_LO to CURVES_HI when t is NULL or has no row.  With widen
 * non-zero a span that is not positive (one row) becomes [lo, 2 lo]. */
void curves_span(const table *t, int widen, double *lo, double *hi);

/* Fills f with n frequencies over [lo, hi] spaced as sp says.  Returns
 * BD_OK, or BD_ERR_INVAL (f untouched) when n < 1 or sp is unknown. */
int curves_grid(enum curves_spacing sp, double lo, double hi, int n,
    double *f);

/* Turns the n phases p (radians, in place) into degrees, unwrapped: no
 * step between neighbours larger than half a turn.  A NAN stays NAN and
 * the point after it keeps its own turn. */
void curves_unwrap_degrees(double *p, int n);

/* The curve y (n >= 1 points on the increasing grid g) at x: linearly
 * interpolated, held at the ends. */
double curves_at(const double *g, const double *y, int n, double x);

/* Places the n measured phases ph (degrees, any turn; NAN for a missing
 * one; ph may be NULL for none) at the frequencies f along the curve c
 * (degrees, nc points on grid g): y[k] is ph[k] moved by whole turns,
 * the first value onto the turn of the curve at f[k], each next one
 * onto the turn of the value before it, so that y is unwrapped along
 * frequency whatever turn the table wrote.  Missing values give NAN. */
void curves_place_phases(const double *f, const double *ph, int n,
    const double *g, const double *c, int nc, double *y);

#endif
