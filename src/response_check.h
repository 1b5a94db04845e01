/* response_check.h - how many digits a frequency response keeps.
 *
 * A model whose stiffnesses span many decades (a nearly singular K of
 * 1e12 N/m beside masses of a few kilograms) makes the system A(s) of
 * eqs. 4-8 so ill-conditioned that a double-precision solve returns
 * round-off: its J, its figures and its poles then describe no model.
 * This module solves the same equations a second way, by a dense LU with
 * partial pivoting in long double (64-bit mantissa, about 2000 times the
 * precision of double), and compares the engine's moduli (response.h)
 * with that reference at every frequency.
 *
 * The reference is slow (a dense 3n x 3n solve per frequency) and is
 * meant for checks after a fit or an evaluation, not inside a search. */
#ifndef BIODYN_RESPONSE_CHECK_H
#define BIODYN_RESPONSE_CHECK_H

#include "model.h"
#include "response.h"

/* Relative difference above which a response is not to be trusted. */
#define RESPONSE_CHECK_RTOL 1e-6

/* The six channel moduli of m with values p (NULL: the model's own) at
 * nf frequencies, solved densely in long double; out as in
 * response_eval.  Returns BD_OK, BD_ERR_SINGULAR (a zero pivot at some
 * frequency; its entries are NAN), BD_ERR_INVAL or BD_ERR_NOMEM. */
int response_reference(const model *m, const double *p, const double *freq,
    int nf, double *out);

typedef struct response_accuracy {
	double worst_rel;	/* largest |engine - reference| / |reference| */
	double worst_freq;	/* Hz, where it is reached */
	int worst_ch;		/* channel there */
	int nbad;		/* frequencies with a difference above the
				   tolerance */
} response_accuracy;

/* Compares the engine (ws, sized for m and nf) with the reference at the
 * nf frequencies for the channels whose bit (1u << ch) is set in
 * channels.  Returns BD_OK with acc filled, or the status of a solve that
 * failed.  A channel whose reference modulus is below 1e-300 counts
 * absolute differences. */
int response_check(const model *m, const double *p, const double *freq,
    int nf, unsigned channels, response_ws *ws, response_accuracy *acc);

/* Peaks between the measured frequencies.  J is taken at the measured
 * frequencies alone.  A mode whose half-power band (about 2 zeta fn
 * wide) is narrower than the spacing of the data can put a spike
 * between two of them that J never sees, and a fit can pass such a
 * spike's flank through a single measured value.  This check samples
 * the model inside every interval between neighbouring measured
 * frequencies of a channel (RESPONSE_PEAK_SUB points, and the damped
 * frequency of every mode that falls inside), and counts the intervals
 * where the model rises above RESPONSE_PEAK_RATIO times the larger of
 * its values at the interval's two ends. */
#define RESPONSE_PEAK_RATIO 2.0
#define RESPONSE_PEAK_SUB 16

typedef struct response_peaks {
	int npeak;		/* intervals, over the channels, above the
				   ratio */
	double ratio;		/* the largest ratio found (0: no interval) */
	double freq;		/* Hz, where the model peaks for it */
	double value;		/* the model's modulus there */
	double end_value;	/* the larger modulus at the two ends */
	double lo, hi;		/* the measured frequencies either side */
	int ch;			/* channel */
	double zeta;		/* damping ratio of the mode nearest freq
				   (NAN when the poles are not known) */
} response_peaks;

/* Checks m with values p (NULL: the model's own) between the nf
 * measured frequencies freq (ascending) of the channels whose bit is
 * set in channels; has[ch * nf + k] says whether channel ch was
 * measured at freq[k] (NULL: everywhere).  Returns BD_OK with pk
 * filled, BD_ERR_NOMEM, or the status of a solve that failed. */
int response_peaks_check(const model *m, const double *p, const double *freq,
    int nf, unsigned channels, const unsigned char *has,
    response_peaks *pk);

#endif
