/* objective.h - errors between a model and measured data.
 *
 * J_i (eqs. 16-21) is the sum over the measured frequencies of the squared
 * difference of moduli for channel i; missing values are skipped.  The
 * global criterion (eq. 22) is sum_i ((J_i - J_i*) / J_i*)^2 over the
 * channels present, where J_i* is the best J_i of a fit to channel i
 * alone.
 *
 * Phase (table.h): a channel with phase values also has a phase error,
 * the sum of squared differences of model and measured phase in
 * radians, each wrapped to (-pi, pi] (so an unwrapped or a wrapped
 * measured phase give the same error).  It is reported beside J_i as
 * "J stht_x_phase" and is not part of J_i, the total or eq. 22. */
#ifndef BIODYN_OBJECTIVE_H
#define BIODYN_OBJECTIVE_H

#include "model.h"
#include "response.h"
#include "table.h"

typedef struct objective_result {
	int have[CH_COUNT];	/* channel has data */
	double J[CH_COUNT];	/* eqs. 16-21; 0 where !have */
	double Jw[CH_COUNT];	/* each channel's share of the objective
				 * minimised (weighted as it weighs); the
				 * same as J for the plain sum */
	int have_ph[CH_COUNT];	/* channel has phase data */
	double Jph[CH_COUNT];	/* phase errors, rad^2; 0 where !have_ph */
	double Jwph[CH_COUNT];	/* their share of the objective minimised */
	double total;		/* plain sum of the J_i present */
	double global;		/* eq. 22, NAN when the J_i* are unknown */
} objective_result;

/* Evaluates m (values p, or the model's if NULL) against t.  jstar may be
 * NULL or hold J_i* per channel (<= 0 meaning unknown).  ws must be sized
 * for t->n frequencies.  A singular system gives J = HUGE_VAL and returns
 * BD_ERR_SINGULAR. */
int objective_eval(const model *m, const double *p, const table *t,
    const double *jstar, objective_result *r, response_ws *ws);

/* Fills r as objective_eval does, from model values already computed at
 * t's frequencies: out[ch * t->n + k] the moduli of every channel and,
 * when ph is not NULL, ph[ch * t->n + k] the phases in radians (NULL
 * leaves the phase errors 0).  jstar as for objective_eval.  Returns
 * BD_OK, or BD_ERR_NODATA when t has no channel with a value. */
int objective_of_values(const table *t, const double *out, const double *ph,
    const double *jstar, objective_result *r);

/* The phase error of one value: model phase (radians) less measured
 * phase (degrees), wrapped to (-pi, pi]. */
double objective_phase_error(double model_rad, double measured_deg);

/* What axis a (AX_X ...) adds to the objective minimised: the Jw and
 * Jwph of its STHT and APMS channels. */
double objective_axis_share(const objective_result *r, int a);

/* eq. 22 from J and J*, over the channels in have. NAN if any J* <= 0. */
double objective_global(const int *have, const double *J,
    const double *jstar);

#endif
