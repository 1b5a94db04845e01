/* diag_score.c - fitting and scoring in noise units, the numbers
 * behind every comparison of diagnose (see diag_int.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "diag_int.h"
#include "resample.h"
#include "response.h"
#include "util.h"

double
diag_phase_weight(const table *wt, int ch, int k)
{
	return resample_phase_weight(wt, ch, k);
}

double
diag_chi2(const model *m, const table *wt, const int *block_of, int b,
    double *chi2)
{
	const int nf = wt->n, phase = table_has_phase(wt);
	response_ws *ws = response_alloc(m, nf);
	double *out = malloc(sizeof *out * 2 * CH_COUNT * (size_t)nf);
	double *ph = out != NULL ? out + CH_COUNT * nf : NULL;
	double sum = HUGE_VAL;
	int ch, k;

	if (ws != NULL && out != NULL && (phase ?
	    response_phase(m, NULL, wt->freq, nf, out, ph, ws) :
	    response_eval(m, NULL, wt->freq, nf, out, ws)) == BD_OK) {
		sum = 0.0;
		for (ch = 0; ch < CH_COUNT; ch++) {
			double c2 = 0.0;

			for (k = 0; wt->val[ch] != NULL && k < nf; k++) {
				double y = wt->val[ch][k], sd = wt->sd[ch][k];
				double z = (y - out[ch * nf + k]) / sd, w;

				if (isnan(y) || !(sd > 0.0) ||
				    (b >= 0 && block_of[k] != b))
					continue;
				c2 += z * z;
				if (phase && (w = diag_phase_weight(wt, ch,
				    k)) > 0.0) {
					z = w * util_wrap_angle(ph[ch * nf + k] -
					    wt->ph[ch][k] * (M_PI / 180.0));
					c2 += z * z;
				}
			}
			if (chi2 != NULL)
				chi2[ch] = c2;
			sum += c2;
		}
		if (!isfinite(sum))
			sum = HUGE_VAL;
	}
	response_free(ws);
	free(out);
	return sum;
}

int
diag_count_free(const model *m)
{
	int i, n = 0;

	for (i = 0; i < m->np; i++)
		n += !m->par[i].frozen;
	return n;
}

int
diag_refit(model *m, const table *wt, const diag_options *o, int max_iter,
    double time_s, volatile sig_atomic_t *stop, diag_fit *df)
{
	fit_options fo = diag_fit_options(o, max_iter);
	fit_result res;
	bd_error err;
	int rc = BD_OK;

	if (time_s > 0.0)
		fo.refine.time_limit_s = time_s;
	df->cut = 0;
	if (max_iter > 0 && diag_count_free(m) > 0) {
		rc = fit_refine(m, wt, NULL, &fo, NULL, NULL, stop, &res, &err);
		df->cut = rc == BD_OK && time_s > 0.0 && res.time_s >= time_s;
		if (rc == BD_ERR_INTERRUPTED)
			rc = BD_OK;
	}
	diag_score(m, wt, o->constraint, 0, df);
	df->ok = df->ok && rc == BD_OK;
	return rc;
}

double
diag_cv_one(const model *m, const table *wt, const int *block_of, int b,
    const diag_options *o, int max_iter, double time_s, int *cut,
    volatile sig_atomic_t *stop)
{
	table *tr = table_copy(wt);
	model *c = malloc(sizeof *c);
	diag_fit df;
	double e = HUGE_VAL;
	int ch, k;

	if (tr != NULL && c != NULL) {
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; tr->val[ch] != NULL && k < tr->n; k++)
				if (block_of[k] == b)
					tr->val[ch][k] = NAN;
		memcpy(c, m, sizeof *c);
		if (diag_refit(c, tr, o, max_iter, time_s, stop,
		    &df) == BD_OK)
			e = diag_chi2(c, wt, block_of, b, NULL);
		*cut = df.cut;
	}
	table_free(tr);
	free(c);
	return e;
}

table *
diag_noise_table(const table *t, const diag_report *rep, const double *sigma)
{
	table *w = table_copy(t);
	int ch, k;

	if (w == NULL)
		return NULL;
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (w->val[ch] == NULL)
			continue;
		if (!rep->ch[ch].have) {
			for (k = 0; k < w->n; k++)
				w->val[ch][k] = NAN;
			continue;
		}
		if (w->sd[ch] == NULL &&
		    table_add_column(w, ch, 1) != BD_OK) {
			table_free(w);
			return NULL;
		}
		for (k = 0; k < w->n; k++)
			w->sd[ch][k] = sigma[ch * w->n + k];
	}
	return w;
}

void
diag_score(const model *m, const table *wt, int constraint, int extra,
    diag_fit *df)
{
	residual_ic ic;
	bd_error err;

	df->rss = diag_chi2(m, wt, NULL, -1, df->chi2);
	df->ok = isfinite(df->rss) && residual_criteria(m, wt, constraint,
	    FIT_OBJ_WEIGHTED, extra, &ic, &err) == BD_OK;
	df->n = df->ok ? ic.n : 0;
	df->k = df->ok ? ic.k : 1 + extra;
	df->aicc = residual_aicc(df->rss, df->n, df->k);
	df->bic = residual_bic(df->rss, df->n, df->k);
}

fit_options
diag_fit_options(const diag_options *o, int max_iter)
{
	fit_options fo = fit_default_options();

	fo.objective = FIT_OBJ_WEIGHTED;
	fo.constraint = o->constraint;
	fo.margin = o->margin;
	fo.resolved = o->resolved;
	fo.screen_iter = o->start_iter;
	fo.refine.max_iter = max_iter;
	if (o->refit_time_s > 0.0)
		fo.refine.time_limit_s = o->refit_time_s;
	fo.refine.threads = 1;
	fo.ga.seed = o->seed;
	return fo;
}

search_options
diag_search_options(int nt, int final_iter)
{
	search_options so = search_default_options();

	so.starts = SEARCH_MAX_STARTS;
	so.threads = nt;
	so.final_iter = final_iter;
	return so;
}
