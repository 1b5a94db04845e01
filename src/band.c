/* band.c - confidence bands on a model's curves (band.h): the gradients
 * of the plotted values from the fit's own Jacobian on the grid, and the
 * delta method with the fit's covariance. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "fit.h"
#include "fitprob.h"
#include "joint.h"
#include "response.h"

/* Frequencies whose gradients are had at once: bounds the memory of
 * the Jacobian (2 CH_COUNT rows a frequency) whatever the grid. */
#define BAND_CHUNK 256

band_options
band_default_options(void)
{
	band_options o;

	memset(&o, 0, sizeof o);
	o.constraint = FIT_FREE;
	o.objective = FIT_OBJ_AUTO;
	o.level = BAND_LEVEL_DEFAULT;
	return o;
}

double
band_z(double level)
{
	double lo = 0.0, hi = 40.0, p = level / 100.0;
	int i;

	for (i = 0; i < 200; i++) {
		double mid = 0.5 * (lo + hi);

		if (erf(mid / M_SQRT2) < p)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

void
band_free(band_result *b)
{
	free(b->val);
	free(b->lo);
	free(b->hi);
	free(b->half);
	free(b->ph_half);
	memset(b, 0, sizeof *b);
}

/* Allocates b's arrays for nf frequencies, the moduli of m there in
 * b->val, half widths zero.  Returns BD_OK, BD_ERR_NOMEM or the
 * response's status, with err filled. */
static int
band_start(const model *m, const band_options *o, const double *freq,
    int nf, band_result *b, bd_error *err)
{
	const size_t sz = (size_t)CH_COUNT * (size_t)(nf > 0 ? nf : 1);
	response_ws *ws;
	int rc;

	memset(b, 0, sizeof *b);
	if (!(o->level >= BAND_LEVEL_MIN && o->level <= BAND_LEVEL_MAX))
		return bd_fail(err, BD_ERR_INVAL, "band: the level must lie "
		    "within %g and %g %%", BAND_LEVEL_MIN, BAND_LEVEL_MAX);
	if (nf < 1)
		return bd_fail(err, BD_ERR_INVAL, "band: no frequencies");
	b->nf = nf;
	b->z = band_z(o->level);
	b->val = malloc(sizeof *b->val * sz);
	b->lo = malloc(sizeof *b->lo * sz);
	b->hi = malloc(sizeof *b->hi * sz);
	b->half = calloc(sz, sizeof *b->half);
	b->ph_half = calloc(sz, sizeof *b->ph_half);
	ws = response_alloc(m, nf);
	if (!b->val || !b->lo || !b->hi || !b->half || !b->ph_half ||
	    ws == NULL) {
		response_free(ws);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	rc = response_eval(m, NULL, freq, nf, b->val, ws);
	response_free(ws);
	if (rc != BD_OK)
		return bd_fail(err, rc, "band: model %s cannot be solved at "
		    "every frequency from %g to %g Hz", m->name, freq[0],
		    freq[nf - 1]);
	memcpy(b->lo, b->val, sizeof *b->lo * sz);
	memcpy(b->hi, b->val, sizeof *b->hi * sz);
	return BD_OK;
}

/* A table at the nf frequencies freq with every modulus 1 and, for the
 * channels of phases, every phase 0: under the plain sum its residuals'
 * Jacobian rows are the derivatives of the moduli and phases
 * themselves (fitprob.h: weight 1, and |y| = 1 for a phase). */
static table *
grid_table(const double *freq, int nf, unsigned phases)
{
	table *t = table_alloc(nf);
	int ch, k;

	if (t == NULL)
		return NULL;
	memcpy(t->freq, freq, sizeof *freq * (size_t)nf);
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (table_add_column(t, ch, 0) != BD_OK ||
		    ((phases >> ch & 1u) && table_add_phase(t, ch, 0) !=
		    BD_OK)) {
			table_free(t);
			return NULL;
		}
		for (k = 0; k < nf; k++) {
			t->val[ch][k] = 1.0;
			if (phases >> ch & 1u)
				t->ph[ch][k] = 0.0;
		}
	}
	return t;
}

/* g^T V g over m's variables, g's entry j standing for V's col[j]. */
static double
quad(const double *g, int n, const double *V, int nv, const int *col)
{
	double v = 0.0;
	int i, j;

	for (i = 0; i < n; i++) {
		if (col[i] < 0 || g[i] == 0.0)
			continue;
		for (j = 0; j < n; j++)
			if (col[j] >= 0)
				v += g[i] * g[j] * V[(size_t)col[i] * nv +
				    col[j]];
	}
	return v;
}

/* The half widths of b at the nf frequencies freq (b's from first on)
 * from the Jacobian of m's variables there.  Returns BD_OK, or an error
 * with err filled. */
static int
band_chunk(const model *m, const band_options *o, const double *V, int nv,
    const int *col, int ncol, const double *freq, int nf, int first,
    band_result *b, bd_error *err)
{
	table *t = grid_table(freq, nf, o->phases);
	double *x = NULL, *r = NULL, *jac = NULL;
	fitprob fp;
	int i, rc;

	if (t == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	rc = fitprob_init(&fp, m, t, o->constraint, FIT_OBJ_SUM, 0, NULL, err);
	if (rc != BD_OK) {
		table_free(t);
		return rc;
	}
	if (fp.n != ncol) {
		rc = bd_fail(err, BD_ERR_INVAL, "band: %d variables, but the "
		    "covariance covers %d", fp.n, ncol);
		goto out;
	}
	x = malloc(sizeof *x * (size_t)fp.n);
	r = malloc(sizeof *r * (size_t)fp.nres);
	jac = malloc(sizeof *jac * (size_t)fp.nres * (size_t)fp.n);
	if (x == NULL || r == NULL || jac == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	fitprob_start(&fp, x);
	if (fitprob_residuals(&fp, x, r, jac) != 0) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "band: model %s cannot be "
		    "solved at every frequency from %g to %g Hz", m->name,
		    freq[0], freq[nf - 1]);
		goto out;
	}
	for (i = 0; i < fp.ndata; i++) {
		int ph = fp.res_ch[i] >= CH_COUNT;
		size_t e = (size_t)(fp.res_ch[i] - ph * CH_COUNT) * b->nf +
		    (size_t)(first + fp.res_k[i]);
		double v = quad(jac + (size_t)i * fp.n, fp.n, V, nv, col);
		double h = isnan(v) ? NAN : b->z * sqrt(v > 0.0 ? v : 0.0);

		if (ph)
			b->ph_half[e] = h;
		else {
			b->half[e] = h;
			b->lo[e] = b->val[e] - h;
			b->hi[e] = b->val[e] + h;
		}
	}
out:
	free(x);
	free(r);
	free(jac);
	fitprob_free(&fp);
	table_free(t);
	return rc;
}

int
band_compute_cov(const model *m, const band_options *o, const double *V,
    int nv, const int *col, int ncol, const double *freq, int nf,
    band_result *b, bd_error *err)
{
	int k, rc;

	if ((rc = band_start(m, o, freq, nf, b, err)) != BD_OK)
		return rc;
	for (k = 0; k < nf && rc == BD_OK; k += BAND_CHUNK)
		rc = band_chunk(m, o, V, nv, col, ncol, freq + k, nf - k <
		    BAND_CHUNK ? nf - k : BAND_CHUNK, k, b, err);
	return rc;
}

/* Whether m has a parameter a fit moves. */
static int
any_free(const model *m)
{
	int i;

	for (i = 0; i < m->np; i++)
		if (!m->par[i].frozen)
			return 1;
	return 0;
}

/* The covariance of m fitted to the nt tables t[] at once, every entry
 * shared (joint.h: their residuals stacked, each in its units as the
 * objective weighs it), into *u, and in col (m's fitprob variables) the
 * joint variable of each.  Returns BD_OK, or an error with err filled
 * (u freed). */
static int
stacked_covariance(const model *m, const table *const *t, int nt,
    const band_options *o, fit_uncertainty *u, int **col, bd_error *err)
{
	model *ms = malloc(sizeof *ms * (size_t)nt), *mp[JOINT_MAX_SETS];
	unsigned char per[MODEL_MAX_PARAM] = { 0 };
	fit_options fo = fit_default_options();
	double *x = NULL, *r = NULL, *jac = NULL, ss = 0.0;
	joint jp;
	int i, k, off = 0, ndata = 0, rc;

	memset(u, 0, sizeof *u);
	*col = NULL;
	if (ms == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	for (i = 0; i < nt; i++) {
		memcpy(&ms[i], m, sizeof *m);
		mp[i] = &ms[i];
	}
	fo.constraint = o->constraint;
	fo.objective = o->objective == FIT_OBJ_GLOBAL ||
	    o->objective == FIT_OBJ_CHANNEL ? FIT_OBJ_SUM : o->objective;
	if ((rc = joint_init(&jp, mp, t, nt, per, &fo, err)) != BD_OK) {
		free(ms);
		return rc;
	}
	x = malloc(sizeof *x * (size_t)jp.n);
	r = malloc(sizeof *r * (size_t)jp.nres);
	jac = malloc(sizeof *jac * (size_t)jp.nres * (size_t)jp.n);
	*col = malloc(sizeof **col * (size_t)jp.set[0].fp.n);
	if (x == NULL || r == NULL || jac == NULL || *col == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto out;
	}
	joint_start(&jp, x);
	if (joint_residuals(x, r, jac, &jp) != 0) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "band: model %s cannot be "
		    "evaluated at its current parameters", m->name);
		goto out;
	}
	/* each set's residuals: its data's, then its penalties' */
	for (i = 0; i < nt; i++) {
		for (k = 0; k < jp.set[i].fp.ndata; k++)
			ss += r[off + k] * r[off + k];
		ndata += jp.set[i].fp.ndata;
		off += jp.set[i].fp.nres;
	}
	rc = fit_uncertainty_jacobian(x, jac, jp.nres, jp.n, ss, ndata, u,
	    err);
	memcpy(*col, jp.set[0].col, sizeof **col * (size_t)jp.set[0].fp.n);
out:
	if (rc != BD_OK) {
		free(*col);
		*col = NULL;
	}
	free(x);
	free(r);
	free(jac);
	joint_free(&jp);
	free(ms);
	return rc;
}

int
band_compute(const model *m, const table *const *t, int nt,
    const band_options *o, const double *freq, int nf, band_result *b,
    bd_error *err)
{
	fit_uncertainty u;
	int *col = NULL, j, rc, ncol;

	for (j = 0; j < nt; j++)
		if (t[j] == NULL || t[j]->n == 0)
			break;
	if (nt < 1 || j < nt) {
		memset(b, 0, sizeof *b);
		return bd_fail(err, BD_ERR_NODATA, "band: no data: the band "
		    "comes from the fit's covariance against the data");
	}
	if (!any_free(m))	/* nothing moves: a band of zero width */
		return band_start(m, o, freq, nf, b, err);
	memset(b, 0, sizeof *b);
	if (nt > 1)
		rc = stacked_covariance(m, t, nt, o, &u, &col, err);
	else
		rc = fit_uncertainty_compute(m, t[0], o->constraint,
		    o->objective, &u, err);
	if (rc != BD_OK)
		return rc;
	ncol = u.n;	/* every entry shared: one variable each */
	if (col == NULL && (col = malloc(sizeof *col * (size_t)(u.n > 0 ?
	    u.n : 1))) == NULL) {
		fit_uncertainty_free(&u);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	for (j = 0; nt == 1 && j < u.n; j++)
		col[j] = j;
	rc = band_compute_cov(m, o, u.cov, u.n, col, ncol, freq, nf, b, err);
	b->n = u.n;
	b->nnull = u.nnull;
	b->rank = u.rank;
	free(col);
	fit_uncertainty_free(&u);
	return rc;
}
