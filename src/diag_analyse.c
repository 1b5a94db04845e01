/* diag_analyse.c - the model as given (diag_int.h, diag_analyse): its
 * residuals per channel and its physical checks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "diag_int.h"
#include "response.h"

int
diag_analyse(const model *m, const table *t, const diag_options *o,
    const double *sigma, diag_report *rep, bd_error *err)
{
	response_ws *ws = response_alloc(m, t->n);
	double *out = malloc(sizeof *out * CH_COUNT * (size_t)t->n);
	fit_uncertainty u;
	bd_error e2;
	int ch, i, rc = BD_OK, any = 0;

	if (ws == NULL || out == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto done;
	}
	if (response_eval(m, NULL, t->freq, t->n, out, ws) != BD_OK) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "diagnose: the model cannot "
		    "be evaluated at the data frequencies");
		goto done;
	}
	rep->total_mass = model_total_mass(m, NULL);
	for (ch = 0; ch < CH_COUNT; ch++) {
		diag_channel *dc = &rep->ch[ch];

		if (table_count(t, ch) < 4)
			continue;
		if (residual_analyse(t->freq, t->val[ch], out + ch * t->n,
		    sigma + ch * t->n, t->n, NULL, &dc->rep, &e2) != BD_OK)
			continue;
		dc->have = any = 1;
		dc->noise_c = rep->noise_c[ch];
		dc->have_lowfreq = residual_lowfreq_check(ch, t->freq,
		    t->val[ch], out + ch * t->n, dc->rep.sigma, t->n,
		    rep->total_mass, NULL, &dc->lf, &e2) == BD_OK;
	}
	if (!any) {
		rc = bd_fail(err, BD_ERR_NODATA, "diagnose: no channel has 4 "
		    "usable measured values");
		goto done;
	}
	rep->have_poles = poles_compute(m, NULL, &rep->poles, &e2) == BD_OK;
	for (i = 0; i < m->np && rep->nbound < DIAG_MAX_BOUND; i++) {
		const model_param *p = &m->par[i];
		double tol = 1e-6 * fmax(fabs(p->value), 1e-12);

		if (p->frozen)
			continue;
		if (p->value <= p->lo + tol || p->value >= p->hi - tol) {
			rep->bound_par[rep->nbound] = i;
			rep->bound_hi[rep->nbound++] = p->value >= p->hi - tol;
		}
	}
	rep->nnull = -1;
	if (diag_count_free(m) > 0 &&
	    fit_uncertainty_compute(m, t, o->constraint, FIT_OBJ_AUTO, &u,
	    &e2) == BD_OK) {
		rep->nnull = u.nnull;
		for (i = 0; i < u.nnull && i < 3; i++) {
			int j, best = 0;

			for (j = 1; j < u.n; j++)
				if (fabs(u.null[i * u.n + j]) >
				    fabs(u.null[i * u.n + best]))
					best = j;
			snprintf(rep->null_main[i], sizeof rep->null_main[i],
			    "%s", u.name[best]);
		}
		fit_uncertainty_free(&u);
	}
done:
	response_free(ws);
	free(out);
	return rc;
}
