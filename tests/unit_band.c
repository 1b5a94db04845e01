/* unit_band.c - the confidence band of band.h against a propagation of
 * the same covariance by central differences: the band's half width at
 * a few frequencies off the data's grid, for the moduli and the phases,
 * under the free variables, under psd's reparametrisation (L of
 * K = L L^T) and with a tie (K2[z,z] = 0.8 K3[z,z], its derivative
 * folded into its source's), equals z sqrt(g^T V g) with g by central differences of
 * fitprob_expand and response_phase.  Two copies of one table stacked
 * (one model fitted to both, every entry shared) narrow it by
 * sqrt((n - r) / (2 n - r)), n data residuals, rank r: half the
 * covariance, and a variance over twice the residuals.  A model with
 * nothing free has a band of zero width, and the level's z is the
 * normal quantile. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "fit.h"
#include "fitprob.h"
#include "model.h"
#include "response.h"
#include "table.h"
#include "ties.h"
#include "util.h"
#include "tap.h"

#define NDATA 24
#define NGRID 5

/* The paper's model on a diagonal base (off-diagonal entries 0 and
 * frozen), its diagonal stiffnesses moved off the default start. */
static void
diagonal_model(model *m)
{
	int i;

	model_paper15(m);
	for (i = 0; i < m->np; i++) {
		model_param *q = &m->par[i];

		if ((q->kind == PAR_K || q->kind == PAR_C) && q->row != q->col) {
			q->value = 0.0;
			q->frozen = 1;
		} else if (q->kind == PAR_K)
			q->value *= 1.0 + 0.3 * sin(1.7 * i);
	}
}

/* Six channels of m at NDATA frequencies with a deterministic 3 %
 * "noise", sd columns the true 3 %. */
static table *
data_of(const model *m)
{
	table *t = table_alloc(NDATA);
	response_ws *ws = response_alloc(m, NDATA);
	double out[CH_COUNT * NDATA];
	int ch, k;

	for (k = 0; k < NDATA; k++)
		t->freq[k] = 0.5 + 19.5 * k / (NDATA - 1);
	response_eval(m, NULL, t->freq, NDATA, out, ws);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(t, ch, 1);
		for (k = 0; k < NDATA; k++) {
			double y = out[ch * NDATA + k];

			t->val[ch][k] = y * (1.0 + 0.03 * sin(3.1 * k + 7.3 *
			    ch));
			t->sd[ch][k] = 0.03 * y;
		}
	}
	response_free(ws);
	return t;
}

/* The largest relative difference between band b's half widths and
 * z sqrt(g^T V g), g by central differences in the fit's variables. */
static double
check_band(const model *m, const table *t, int constraint,
    const band_result *b, const double *f, double *phase_err)
{
	fit_uncertainty u;
	fitprob fp;
	bd_error err;
	response_ws *ws = response_alloc(m, NGRID);
	double *x, *p, *gm, *gp, om[CH_COUNT * NGRID], pm[CH_COUNT * NGRID];
	double op[CH_COUNT * NGRID], pp[CH_COUNT * NGRID], worst = 0.0;
	int i, j, e, n;

	*phase_err = 0.0;
	if (fit_uncertainty_compute(m, t, constraint, FIT_OBJ_AUTO, &u,
	    &err) != BD_OK || fitprob_init(&fp, m, t, constraint, FIT_OBJ_AUTO,
	    0, NULL, &err) != BD_OK)
		return HUGE_VAL;
	n = fp.n;
	x = malloc(sizeof *x * (size_t)n);
	p = malloc(sizeof *p * (size_t)m->np);
	gm = calloc((size_t)CH_COUNT * NGRID * n, sizeof *gm);
	gp = calloc((size_t)CH_COUNT * NGRID * n, sizeof *gp);
	fitprob_start(&fp, x);
	for (j = 0; j < n; j++) {
		double x0 = x[j], h = 1e-5 * fmax(fabs(x0), 1e-3);

		x[j] = x0 + h;
		fitprob_expand(&fp, x, p);
		response_phase(m, p, f, NGRID, op, pp, ws);
		x[j] = x0 - h;
		fitprob_expand(&fp, x, p);
		response_phase(m, p, f, NGRID, om, pm, ws);
		x[j] = x0;
		for (e = 0; e < CH_COUNT * NGRID; e++) {
			gm[(size_t)e * n + j] = (op[e] - om[e]) / (2 * h);
			gp[(size_t)e * n + j] = util_wrap_angle(pp[e] - pm[e]) /
			    (2 * h);
		}
	}
	for (e = 0; e < CH_COUNT * NGRID; e++) {
		double vm = 0.0, vp = 0.0, hm, hp;

		for (i = 0; i < n; i++)
			for (j = 0; j < n; j++) {
				double c = u.cov[(size_t)i * n + j];

				vm += gm[(size_t)e * n + i] * gm[(size_t)e * n +
				    j] * c;
				vp += gp[(size_t)e * n + i] * gp[(size_t)e * n +
				    j] * c;
			}
		hm = b->z * sqrt(vm);
		hp = b->z * sqrt(vp);
		worst = fmax(worst, fabs(b->half[e] - hm) / fmax(hm, 1e-12));
		*phase_err = fmax(*phase_err, fabs(b->ph_half[e] - hp) /
		    fmax(hp, 1e-12));
	}
	free(x);
	free(p);
	free(gm);
	free(gp);
	response_free(ws);
	fitprob_free(&fp);
	fit_uncertainty_free(&u);
	return worst;
}

int
main(void)
{
	static const double f[NGRID] = { 0.8, 3.3, 5.05, 9.7, 17.2 };
	static const int constraints[] = { FIT_FREE, FIT_PSD };
	static const char *const cname[] = { "free", "psd" };
	model *m = malloc(sizeof *m);
	table *t;
	band_options o = band_default_options();
	band_result b;
	bd_error err;
	int c, i, e, zero;

	tap_close(band_z(95.0), 1.959963984540054, 1e-12, "z of 95 % is "
	    "1.95996");
	tap_close(band_z(68.2689492137), 1.0, 1e-9, "z of 68.27 % is 1");
	diagonal_model(m);
	t = data_of(m);
	/* the values a little off the data's, as after a fit */
	for (i = 0; i < m->np; i++)
		if (m->par[i].kind == PAR_C && !m->par[i].frozen)
			m->par[i].value *= 1.1;
	o.phases = (1u << CH_COUNT) - 1;
	for (c = 0; c < 2; c++) {
		double dm, dp;
		int rc;

		o.constraint = constraints[c];
		rc = band_compute(m, (const table *const *)&t, 1, &o, f, NGRID,
		    &b, &err);
		tap_ok(rc == BD_OK, "%s: band_compute runs (%s)", cname[c],
		    rc == BD_OK ? "ok" : err.msg);
		if (rc != BD_OK)
			continue;
		dm = check_band(m, t, o.constraint, &b, f, &dp);
		tap_ok(dm < 1e-4, "%s: moduli: the half widths are z sqrt(g^T V "
		    "g) by central differences (worst relative difference "
		    "%.2g)", cname[c], dm);
		tap_ok(dp < 1e-4, "%s: phases: likewise (worst %.2g)", cname[c],
		    dp);
		for (e = 0, zero = 0; e < CH_COUNT * NGRID; e++)
			zero += !(b.half[e] > 0.0) ||
			    fabs(b.lo[e] + b.half[e] - b.val[e]) > 1e-9 *
			    b.val[e] || fabs(b.hi[e] - b.half[e] - b.val[e]) >
			    1e-9 * b.val[e];
		tap_ok(zero == 0, "%s: every half width is positive, and lo, hi "
		    "lie half of it from the model (%d not)", cname[c], zero);
		tap_ok(b.nnull == 0 && b.n > 0, "%s: a diagonal base on six "
		    "channels is determined (%d of %d directions undetermined)",
		    cname[c], b.nnull, b.n);
		band_free(&b);
	}
	{	/* the same table twice */
		const table *two[2] = { t, t };
		band_result b1, b2;
		double worst = 0.0, want;
		int ok;

		o.constraint = FIT_FREE;
		ok = band_compute(m, two, 1, &o, f, NGRID, &b1, &err) == BD_OK &&
		    band_compute(m, two, 2, &o, f, NGRID, &b2, &err) == BD_OK;
		tap_ok(ok, "two tables stacked: band_compute runs (%s)", ok ?
		    "ok" : err.msg);
		want = sqrt((6.0 * NDATA - b1.rank) / (12.0 * NDATA - b1.rank));
		for (e = 0; ok && e < CH_COUNT * NGRID; e++)
			worst = fmax(worst, fmax(fabs(b2.half[e] / b1.half[e] -
			    want), fabs(b2.ph_half[e] / b1.ph_half[e] - want)));
		tap_ok(ok && worst < 1e-6 && b2.n == b1.n && b2.rank == b1.rank,
		    "... narrows the band by sqrt((n - r) / (2 n - r)) = %.4f "
		    "(worst difference %.2g)", want, worst);
		band_free(&b1);
		band_free(&b2);
	}
	{	/* a tie: the target follows its source */
		double dm, dp;
		int rc = ties_add(m, model_param_find(m, "K2[z,z]"),
		    model_param_find(m, "K3[z,z]"), -1, 0.8, &err);

		tap_ok(rc == BD_OK && band_compute(m, (const table *const *)&t,
		    1, &o, f, NGRID, &b, &err) == BD_OK, "tied: band_compute "
		    "runs (%s)", rc == BD_OK ? "ok" : err.msg);
		dm = check_band(m, t, FIT_FREE, &b, f, &dp);
		tap_ok(dm < 1e-4 && dp < 1e-4 && b.n == 35, "tied: the half "
		    "widths are z sqrt(g^T V g) over the 35 variables left "
		    "(worst relative difference %.2g, phases %.2g)", dm, dp);
		band_free(&b);
	}
	for (i = 0; i < m->np; i++)
		m->par[i].frozen = 1;
	o.constraint = FIT_FREE;
	tap_ok(band_compute(m, (const table *const *)&t, 1, &o, f, NGRID, &b,
	    &err) == BD_OK, "a frozen model has a band");
	for (e = 0, zero = 0; e < CH_COUNT * NGRID; e++)
		zero += b.half[e] == 0.0 && b.ph_half[e] == 0.0 &&
		    b.lo[e] == b.val[e] && b.hi[e] == b.val[e];
	tap_ok(zero == CH_COUNT * NGRID && b.n == 0, "... of zero width "
	    "everywhere (%d of %d)", zero, CH_COUNT * NGRID);
	band_free(&b);
	o.level = 99.95;
	tap_ok(band_compute(m, (const table *const *)&t, 1, &o, f, NGRID, &b,
	    &err) == BD_ERR_INVAL, "a level above 99.9 %% is refused");
	band_free(&b);
	table_free(t);
	free(m);
	return tap_done();
}
