/* resample.h - data sets drawn from a fitted model, for parametric
 * bootstraps (diagnose confidence=B, poles confidence=B): the draws and
 * the quantiles of what their refits give. */
#ifndef BIODYN_RESAMPLE_H
#define BIODYN_RESAMPLE_H

#include <stdint.h>

#include "model.h"
#include "table.h"

/* A copy of wt whose measured values are truth's responses plus Gaussian
 * noise of wt's sd (and its phases plus noise of the phase's weight in
 * a weighted fit, where wt has them); the values wt lacks stay missing.
 * The draws depend on seed alone, whatever thread runs it.  NULL when
 * out of memory or when truth cannot be evaluated.  The caller frees it
 * with table_free. */
table *resample_table(const model *truth, const table *wt, uint64_t seed);

/* The weight of the phase at row k of channel ch of wt in a weighted
 * fit (fitprob_phase_weight with wt's sd): the phase's residual in
 * radians times it is in noise units.  0 where there is no phase. */
double resample_phase_weight(const table *wt, int ch, int k);

/* A copy of t whose sd columns hold sigma (CH_COUNT * t->n, as
 * noise_sigma gives it), the noise that resample_table draws.  A channel
 * with a measured value whose sigma is not positive is emptied.  NULL
 * when out of memory. */
table *resample_noise_table(const table *t, const double *sigma);

/* The 2.5 and 97.5 % quantiles (R's type 7) of the n values x, which it
 * sorts, into *lo and *hi; NAN when n < 2. */
void resample_interval(double *x, int n, double *lo, double *hi);

#endif
