/* noise.h - the noise of measured data, estimated from the data alone.
 *
 * A fit that weights its channels by the noise of its own residuals is
 * only as good as that fit: a poor local minimum inflates the noise and
 * every criterion after it.  These estimates look at the measured values
 * only.  Each point is predicted from its four nearest neighbours (two
 * on either side inside, four on one side at the ends) by the cubic in
 * ln f through their ln |y|; under independent relative noise of size c
 * the prediction error of ln |y| has variance c^2 (1 + sum w_i^2), with
 * w the prediction weights, and a smooth response adds only its third
 * derivative.  The median of the scaled errors, over 0.6745, is robust
 * to the few points where a sharp resonance bends the curve.
 *
 * Measured responses of the seated body span decades, and the noise of a
 * transfer-function estimate grows with the value, so the noise model is
 * relative: sigma_k = c max(|y_k|, floor), with floor = 5 % of the
 * channel's median |y|, so that a value near zero keeps a finite noise. */
#ifndef BIODYN_NOISE_H
#define BIODYN_NOISE_H

#include "model.h"
#include "table.h"

#define NOISE_MIN_POINTS 6	/* finite values a channel needs */
#define NOISE_REL_FLOOR 1e-4	/* smallest c reported */
#define NOISE_MAG_FLOOR 0.05	/* of the median |y| */

/* Relative noise c of one column: f (Hz, increasing), y (NAN where
 * missing), n entries.  Returns c > 0, or NAN with fewer than
 * NOISE_MIN_POINTS finite positive-frequency values. */
double noise_relative(const double *f, const double *y, int n);

/* Noise of every measured value of t: sigma[ch * t->n + k] is the
 * measured sd where t has one (an sd column for ch, and not nan in that
 * row), else c_ch max(|y|, floor) with c_ch = noise_relative of the
 * column; NAN where nothing was measured.  c (CH_COUNT, may be NULL)
 * receives c_ch, NAN for channels with an sd column or without an
 * estimate.  Returns the number of channels whose noise could not be had
 * for some measured value (no sd and too few values); there sigma is
 * NAN. */
int noise_sigma(const table *t, double *sigma, double *c);

#endif
