/* resample.c - data sets drawn from a fitted model (resample.h). */
#include <math.h>
#include <stdlib.h>

#include "fitprob.h"
#include "resample.h"
#include "response.h"
#include "util.h"

/* A resample's own generator (64-bit LCG, Knuth's MMIX constants), so
 * that resample b draws the same noise whatever thread runs it. */
static double
resample_uniform(uint64_t *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}

static double
resample_gauss(uint64_t *s)
{
	double u = resample_uniform(s), v = resample_uniform(s);

	return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

double
resample_phase_weight(const table *wt, int ch, int k)
{
	if (wt->ph[ch] == NULL || wt->val[ch] == NULL)
		return 0.0;
	return fitprob_phase_weight(wt->val[ch][k], wt->ph[ch][k],
	    wt->ph_sd[ch] != NULL ? wt->ph_sd[ch][k] : NAN,
	    wt->sd[ch] != NULL && wt->sd[ch][k] > 0.0 ? 1.0 / wt->sd[ch][k] :
	    0.0, FIT_OBJ_WEIGHTED);
}

table *
resample_table(const model *truth, const table *wt, uint64_t seed)
{
	const int nf = wt->n, phase = table_has_phase(wt);
	table *tb = table_copy(wt);
	response_ws *ws = response_alloc(truth, nf);
	double *out = malloc(sizeof *out * 2 * CH_COUNT * (size_t)nf);
	double *ph = out != NULL ? out + CH_COUNT * nf : NULL;
	uint64_t s = seed * 0x9E3779B97F4A7C15ULL + 1;
	int ch, k, ok = 0;

	if (tb != NULL && ws != NULL && out != NULL)
		ok = (phase ? response_phase(truth, NULL, wt->freq, nf, out,
		    ph, ws) : response_eval(truth, NULL, wt->freq, nf, out,
		    ws)) == BD_OK;
	for (ch = 0; ok && ch < CH_COUNT; ch++)
		for (k = 0; wt->val[ch] != NULL && wt->sd[ch] != NULL &&
		    k < nf; k++) {
			double sd = wt->sd[ch][k], w;

			if (isnan(wt->val[ch][k]) || !(sd > 0.0))
				continue;
			tb->val[ch][k] = out[ch * nf + k] +
			    sd * resample_gauss(&s);
			if (phase && wt->ph[ch] != NULL &&
			    !isnan(wt->ph[ch][k]) &&
			    (w = resample_phase_weight(wt, ch, k)) > 0.0)
				tb->ph[ch][k] = (ph[ch * nf + k] +
				    resample_gauss(&s) / w) * (180.0 / M_PI);
		}
	response_free(ws);
	free(out);
	if (!ok) {
		table_free(tb);
		return NULL;
	}
	return tb;
}

table *
resample_noise_table(const table *t, const double *sigma)
{
	table *w = table_copy(t);
	int ch, k, bad;

	if (w == NULL)
		return NULL;
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (w->val[ch] == NULL)
			continue;
		for (k = bad = 0; k < w->n; k++)
			bad |= !isnan(w->val[ch][k]) &&
			    !(sigma[ch * w->n + k] > 0.0);
		if (!bad && w->sd[ch] == NULL &&
		    table_add_column(w, ch, 1) != BD_OK) {
			table_free(w);
			return NULL;
		}
		for (k = 0; k < w->n; k++) {
			if (bad)
				w->val[ch][k] = NAN;
			else
				w->sd[ch][k] = sigma[ch * w->n + k];
		}
	}
	return w;
}

/* The p quantile of the n sorted values x, interpolated (R's type 7). */
static double
quantile(const double *x, int n, double p)
{
	double h = (n - 1) * p;
	int i = (int)floor(h);

	if (i >= n - 1)
		return x[n - 1];
	return x[i] + (h - i) * (x[i + 1] - x[i]);
}

void
resample_interval(double *x, int n, double *lo, double *hi)
{
	*lo = *hi = NAN;
	if (n < 2)
		return;
	qsort(x, (size_t)n, sizeof *x, util_cmp_double);
	*lo = quantile(x, n, 0.025);
	*hi = quantile(x, n, 0.975);
}
