/* diag_conf.c - how sure a verdict is (diagnose.h, diag_confidence): a
 * parametric bootstrap of the verdict against its nearest rival, and
 * intervals for its key values from the same resamples. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "diag_int.h"
#include "resample.h"
#include "util.h"

/* The key values of candidate dc (fitted as m) in the order of
 * diag_conf_keys; returns how many. */
static int
key_values(const diag_candidate *dc, const model *m, const model *base,
    double *v)
{
	switch (dc->kind) {
	case EXT_MISSING_SEGMENT: {
		const model_conn *cn = &m->conn[m->nconn - 1];
		double mass = m->par[m->seg[m->nseg - 1].mass].value;

		v[0] = dc->axis >= 0 ? extend_segment_hz(m->par[cn->k + 4 *
		    dc->axis].value, mass) : NAN;
		v[1] = mass;
		return 2;
	}
	case EXT_MASS_MISMATCH:
		v[0] = model_total_mass(m, NULL) / model_total_mass(base,
		    NULL);
		return 1;
	case EXT_SENSOR_RESONANCE:
		v[0] = m->par[m->sensor[dc->channel].f].value;
		return 1;
	}
	return 0;
}

void
diag_conf_keys(int kind, const char **names)
{
	names[0] = names[1] = NULL;
	if (kind == EXT_MISSING_SEGMENT) {
		names[0] = "freq_hz";
		names[1] = "mass_kg";
	} else if (kind == EXT_MASS_MISMATCH)
		names[0] = "mass_factor";
	else if (kind == EXT_SENSOR_RESONANCE)
		names[0] = "freq_hz";
}

/* The nearest rival of the verdict v: the fitted candidate of lowest
 * dAICc other than v (any, when v < 0), or -1. */
static int
rival_of(const diag_report *rep, int v)
{
	int i, best = -1;

	for (i = 0; i < rep->ncand; i++)
		if (i != v && rep->cand[i].m != NULL && rep->cand[i].fit.ok &&
		    (best < 0 || rep->cand[i].daicc < rep->cand[best].daicc))
			best = i;
	return best;
}

/* Refits a copy of candidate i (or of the base, i < 0) to tb, as the
 * diagnosis fitted it, into df; the fitted copy goes to *keep when keep
 * is not NULL (else it is freed).  Returns 0, or -1 when out of memory. */
static int
refit_one(const diag_work *w, const diag_report *rep, int i, const table *tb,
    diag_fit *df, model **keep)
{
	model *m = malloc(sizeof *m);
	diag_options oc = w->o;
	int kind = i >= 0 ? rep->cand[i].kind : -1;

	if (m == NULL)
		return -1;
	memcpy(m, i >= 0 ? rep->cand[i].m : rep->base_model, sizeof *m);
	if (i >= 0 && i < w->nc)
		oc.constraint = w->cs[i].constraint;
	diag_refit(m, tb, &oc, w->o.max_iter, 0.0, w->stop, df);
	if (kind == EXT_MASS_MISMATCH) {
		/* the scale is held in each refit: its own line search */
		diag_mass_line_search(m, tb, &oc, w->stop);
		diag_score(m, tb, oc.constraint, 1, df);
	}
	if (keep != NULL)
		*keep = m;
	else
		free(m);
	return 0;
}

/* One resample b: the data drawn, the base, the verdict and its rival
 * refitted, who won, and the verdict's key values into keys.  Returns 1
 * when the verdict's cause won, 0 when it did not, -1 when a refit
 * could not run. */
static int
one_resample(const diag_work *w, const diag_report *rep, int v, int r, int b,
    double *keys, int *rival_won)
{
	const model *truth = v >= 0 ? rep->cand[v].m : rep->base_model;
	table *tb = resample_table(truth, w->wt, (uint64_t)w->o.seed * 1000003u +
	    (uint64_t)b);
	diag_fit fb, fv, fr;
	model *mv = NULL;
	int won = -1;

	*rival_won = 0;
	if (tb == NULL)
		return -1;
	if (refit_one(w, rep, -1, tb, &fb, NULL) != 0 ||
	    (v >= 0 && refit_one(w, rep, v, tb, &fv, &mv) != 0) ||
	    (r >= 0 && refit_one(w, rep, r, tb, &fr, NULL) != 0) ||
	    !fb.ok || (v >= 0 && !fv.ok))
		goto out;
	if (r >= 0 && !fr.ok)
		fr.aicc = fr.bic = HUGE_VAL;
	if (v < 0) {
		/* none holds while the best rival stays short of the bar */
		won = r < 0 || !(fr.aicc - fb.aicc < w->o.aicc_max &&
		    fr.bic - fb.bic < w->o.bic_max);
		*rival_won = !won;
	} else {
		won = fv.aicc - fb.aicc < w->o.aicc_max &&
		    fv.bic - fb.bic < w->o.bic_max &&
		    (r < 0 || fv.aicc < fr.aicc);
		*rival_won = r >= 0 && fr.aicc < fv.aicc &&
		    fr.aicc - fb.aicc < w->o.aicc_max &&
		    fr.bic - fb.bic < w->o.bic_max;
		key_values(&rep->cand[v], mv, rep->base_model, keys);
	}
out:
	free(mv);
	table_free(tb);
	return won;
}

/* Fills the intervals of cf from the resamples' key values keys[b *
 * DIAG_CONF_KEYS + j] of the resamples that ran (ran[b]). */
static void
intervals(diag_conf *cf, double *keys, const int *ran, int nb)
{
	double *x = malloc(sizeof *x * (size_t)(nb > 0 ? nb : 1));
	int j, b, n;

	for (j = 0; j < cf->nkey; j++) {
		cf->lo[j] = cf->hi[j] = NAN;
		for (b = n = 0; x != NULL && b < nb; b++)
			if (ran[b] && isfinite(keys[b * DIAG_CONF_KEYS + j]))
				x[n++] = keys[b * DIAG_CONF_KEYS + j];
		resample_interval(x, n, &cf->lo[j], &cf->hi[j]);
	}
	free(x);
}

int
diag_confidence(diag_work *w, const diag_report *rep, int nb, diag_conf *cf,
    bd_error *err)
{
	const int v = rep->verdict, r = rival_of(rep, v);
	double t0 = util_now(), *keys;
	int *won, *rwon, b, j;

	memset(cf, 0, sizeof *cf);
	cf->verdict = v;
	cf->rival = r;
	cf->nasked = nb;
	if (!w->finished || w->wt == NULL)
		return bd_fail(err, BD_ERR_INVAL, "diagnose: confidence needs "
		    "a finished diagnosis");
	if (nb < 1)
		return BD_OK;
	keys = malloc(sizeof *keys * DIAG_CONF_KEYS * (size_t)nb);
	won = malloc(sizeof *won * 2 * (size_t)nb);
	if (keys == NULL || won == NULL) {
		free(keys);
		free(won);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	rwon = won + nb;
	if (v >= 0) {
		const char *names[DIAG_CONF_KEYS];

		cf->nkey = key_values(&rep->cand[v], rep->cand[v].m,
		    rep->base_model, cf->value);
		diag_conf_keys(rep->cand[v].kind, names);
		for (j = 0; j < cf->nkey; j++)
			cf->key[j] = names[j];
	}
	for (b = 0; b < nb * DIAG_CONF_KEYS; b++)
		keys[b] = NAN;
#pragma omp parallel for schedule(dynamic, 1) num_threads(w->nt)
	for (b = 0; b < nb; b++) {
		won[b] = -1;
		rwon[b] = 0;
		if (!(w->stop && *w->stop))
			won[b] = one_resample(w, rep, v, r, b,
			    keys + b * DIAG_CONF_KEYS, &rwon[b]);
	}
	for (b = 0; b < nb; b++) {
		cf->n += won[b] >= 0;
		cf->same += won[b] > 0;
		cf->rival_wins += won[b] >= 0 && rwon[b];
		won[b] = won[b] >= 0;
	}
	intervals(cf, keys, won, nb);
	free(keys);
	free(won);
	cf->time_s = util_now() - t0;
	if (w->stop && *w->stop)
		return bd_fail(err, BD_ERR_INTERRUPTED, "diagnose: "
		    "confidence interrupted");
	return BD_OK;
}
