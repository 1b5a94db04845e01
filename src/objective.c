/* objective.c - errors between a model and measured data (eqs. 16-22). */
#include <math.h>
#include <stdlib.h>

#include "objective.h"
#include "util.h"

double
objective_phase_error(double model_rad, double measured_deg)
{
	return util_wrap_angle(model_rad - measured_deg * (M_PI / 180.0));
}

double
objective_axis_share(const objective_result *r, int a)
{
	return r->Jw[a] + r->Jw[a + AX_COUNT] + r->Jwph[a] +
	    r->Jwph[a + AX_COUNT];
}

/* eq. 22: sum over the channels present of ((J_i - J_i*) / J_i*)^2. */
double
objective_global(const int *have, const double *J, const double *jstar)
{
	double sum = 0.0, d;
	int ch;

	if (jstar == NULL)
		return NAN;
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!have[ch])
			continue;
		if (!(jstar[ch] > 0.0))
			return NAN;
		d = (J[ch] - jstar[ch]) / jstar[ch];
		sum += d * d;
	}
	return sum;
}

/* Fills r for the channels of t, computing J_i by eqs. 16-21 from the
 * model moduli in out (out[ch * t->n + k]), and the phase errors from
 * the phases in ph (radians) when it is not NULL; Jwph weighs each
 * phase error by the measured modulus, as objective sum does
 * (fitprob.h).  Missing values are skipped. */
static void
sum_errors(const table *t, const double *out, const double *ph,
    objective_result *r)
{
	int ch, k;

	for (ch = 0; ch < CH_COUNT; ch++) {
		const double *v = t->val[ch];
		double sum = 0.0, d;

		if (!r->have[ch])
			continue;
		for (k = 0; k < t->n; k++)
			if (!isnan(v[k])) {
				d = v[k] - out[ch * t->n + k];
				sum += d * d;
			}
		r->J[ch] = r->Jw[ch] = sum;
		r->total += sum;
		for (k = 0; ph != NULL && r->have_ph[ch] && k < t->n; k++)
			if (!isnan(t->ph[ch][k]) && !isnan(v[k])) {
				d = objective_phase_error(ph[ch * t->n + k],
				    t->ph[ch][k]);
				r->Jph[ch] += d * d;
				r->Jwph[ch] += v[k] * v[k] * d * d;
			}
	}
}

/* Marks the channels of t in r and zeroes its sums.  Returns whether t
 * has a channel with a value. */
static int
start_result(const table *t, objective_result *r)
{
	int ch, any = 0;

	for (ch = 0; ch < CH_COUNT; ch++) {
		r->have[ch] = table_count(t, ch) > 0;
		r->have_ph[ch] = r->have[ch] && table_count_phase(t, ch) > 0;
		r->J[ch] = r->Jw[ch] = r->Jph[ch] = r->Jwph[ch] = 0.0;
		any |= r->have[ch];
	}
	r->total = 0.0;
	r->global = NAN;
	return any;
}

int
objective_of_values(const table *t, const double *out, const double *ph,
    const double *jstar, objective_result *r)
{
	if (!start_result(t, r))
		return BD_ERR_NODATA;
	sum_errors(t, out, ph, r);
	r->global = objective_global(r->have, r->J, jstar);
	return BD_OK;
}

/* The output buffer is allocated per call: its cost is small next to the
 * response itself, and response_ws is not ours to extend.  Returns
 * BD_ERR_NODATA when t has no channel with a value. */
int
objective_eval(const model *m, const double *p, const table *t,
    const double *jstar, objective_result *r, response_ws *ws)
{
	double *out, *ph = NULL;
	unsigned phmask = 0;
	int ch, st;

	if (!start_result(t, r))
		return BD_ERR_NODATA;
	for (ch = 0; ch < CH_COUNT; ch++)
		phmask |= r->have_ph[ch] ? 1u << ch : 0;
	out = malloc((size_t)CH_COUNT * (size_t)t->n * sizeof *out);
	if (phmask)
		ph = malloc((size_t)CH_COUNT * (size_t)t->n * sizeof *ph);
	if (out == NULL || (phmask && ph == NULL)) {
		free(out);
		return BD_ERR_NOMEM;
	}
	st = phmask ? response_jacobian_phase(m, p, t->freq, t->n, 0, phmask,
	    out, NULL, ph, NULL, ws) :
	    response_eval(m, p, t->freq, t->n, out, ws);
	if (st == BD_OK) {
		sum_errors(t, out, ph, r);
	} else {
		/* singular: the worst possible fit; otherwise unknown */
		double bad = st == BD_ERR_SINGULAR ? HUGE_VAL : NAN;

		for (ch = 0; ch < CH_COUNT; ch++) {
			if (r->have[ch])
				r->J[ch] = r->Jw[ch] = bad;
			if (r->have_ph[ch])
				r->Jph[ch] = r->Jwph[ch] = bad;
		}
		r->total = bad;
	}
	free(out);
	free(ph);
	r->global = objective_global(r->have, r->J, jstar);
	return st;
}
