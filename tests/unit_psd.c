/* unit_psd.c - physical constraints: the caps of constrain psd, exact
 * re-entry of a passive model, eigenvalue derivatives, the stability
 * penalty of constrain stable, and the mode summary of a fit's report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fit.h"
#include "params.h"
#include "poles.h"
#include "tap.h"
#include "testdir.h"

#define NF 30

static model truth;
static table *data;

/* Noise-free STHT x, y, z of a coupled passive model at NF frequencies. */
static void
make_data(void)
{
	response_ws *ws;
	double out[CH_COUNT * NF];
	int ch, k;

	model_paper15(&truth);
	truth.par[model_param_find(&truth, "K1[z,z]")].value = 5e4;
	truth.par[model_param_find(&truth, "K2[x,z]")].value = 3e3;
	truth.par[model_param_find(&truth, "K2[z,x]")].value = 3e3;
	truth.par[model_param_find(&truth, "C3[y,y]")].value = 450;
	data = table_alloc(NF);
	for (k = 0; k < NF; k++)
		data->freq[k] = 0.5 + 0.65 * k;
	ws = response_alloc(&truth, NF);
	response_eval(&truth, NULL, data->freq, NF, out, ws);
	response_free(ws);
	for (ch = CH_STHT_X; ch <= CH_STHT_Z; ch++) {
		table_add_column(data, ch, 0);
		for (k = 0; k < NF; k++)
			data->val[ch][k] = out[ch * NF + k];
	}
}

static void
thaw_matrices(model *m)
{
	int i;

	for (i = 0; i < m->np; i++)
		if (m->par[i].kind == PAR_K || m->par[i].kind == PAR_C)
			m->par[i].frozen = 0;
}

/* The worst relative difference between rows r0 to r1 - 1 of jac (the
 * Jacobian of fp at x) and central differences, relative to |fd| +
 * floor.  A variable of the L of psd steps by h, another by rel max(|x|,
 * xmin): the eigenvalues carry round-off of 1e-16 of the stiffest mode
 * (some 1e3 rad/s), so the penalties' steps are at least 1e-2.  x is
 * left as it was. */
static double
fd_worst(fitprob *fp, double *x, const double *jac, int r0, int r1,
    double h, double rel, double xmin, double floor)
{
	double *r = malloc(sizeof *r * (size_t)fp->nres);
	double *r2 = malloc(sizeof *r2 * (size_t)fp->nres), worst = 0.0;
	int i, j;

	for (j = 0; j < fp->n; j++) {
		double keep = x[j], hj = fp->var[j].kind == FITVAR_L ? h :
		    rel * (fabs(keep) > xmin ? fabs(keep) : xmin);

		x[j] = keep + hj;
		fitprob_residuals(fp, x, r2, NULL);
		x[j] = keep - hj;
		fitprob_residuals(fp, x, r, NULL);
		x[j] = keep;
		for (i = r0; i < r1; i++) {
			double fd = (r2[i] - r[i]) / (2 * hj);
			double e = fabs(fd - jac[(size_t)i * fp->n + j]) /
			    (fabs(fd) + floor);
			if (e > worst)
				worst = e;
		}
	}
	free(r);
	free(r2);
	return worst;
}

/* Under constrain psd a diagonal entry of K or C above its cap (the
 * caps of fitprob.h, or a bound of the user's) costs a penalty with the
 * Jacobian of central differences, and one within costs nothing. */
static void
test_caps(void)
{
	static model m;
	fitprob fp;
	double *x, *r, *jac, worst = 0.0, v0, v1, pen = 0.0;
	int i, k = -1, ok;

	model_paper15(&m);
	thaw_matrices(&m);
	m.par[model_param_find(&m, "K4[y,y]")].hi = 2e5;
	ok = fitprob_init(&fp, &m, data, FIT_PSD, FIT_OBJ_SUM, 0, NULL,
	    NULL) == BD_OK;
	x = malloc(sizeof *x * (size_t)fp.n);
	r = malloc(sizeof *r * (size_t)fp.nres);
	jac = malloc(sizeof *jac * (size_t)fp.nres * fp.n);
	fitprob_start(&fp, x);
	v0 = fitprob_value(&fp, x, 0, NULL);
	fitprob_residuals(&fp, x, r, NULL);
	for (i = fp.ndata; i < fp.ndata + fp.ncap; i++)
		pen += r[i] * r[i];
	tap_ok(ok && fp.ncap == 36 && pen == 0.0, "constrain psd: 36 caps, "
	    "none active at the default start");
	/* K4[y,y] = L_yx^2 + L_yy^2: push L_yy to 1.5 times its cap */
	for (i = 0; i < fp.n; i++) {
		char name[64];

		if (strcmp(fitprob_var_name(&fp, i, name, sizeof name),
		    "L(K4)[y,y]") == 0)
			k = i;
	}
	x[k] = 0.5 * log(1.5 * 2e5);
	v1 = fitprob_value(&fp, x, 0, NULL);
	fitprob_residuals(&fp, x, r, jac);
	tap_ok(k >= 0 && v1 > v0 + 0.9 * 25.0, "K4[y,y] 50 %% above a bound "
	    "of 2e5 costs (10 * 0.5)^2 (objective %.4g -> %.4g)", v0, v1);
	worst = fd_worst(&fp, x, jac, fp.ndata, fp.ndata + fp.ncap, 1e-6, 1e-6,
	    1.0, 1e-6);
	tap_ok(worst < 1e-6, "the caps' Jacobian matches central differences "
	    "(worst rel err %.2g)", worst);
	free(x);
	free(r);
	free(jac);
	fitprob_free(&fp);
}

/* J of m under constrain psd at its own values, through the variables. */
static double
psd_value(const model *m)
{
	fitprob fp;
	double *x, v;

	if (fitprob_init(&fp, m, data, FIT_PSD, FIT_OBJ_SUM, 0, NULL,
	    NULL) != BD_OK)
		return NAN;
	x = malloc(sizeof *x * (size_t)fp.n);
	fitprob_start(&fp, x);
	v = fitprob_value(&fp, x, 0, NULL);
	free(x);
	fitprob_free(&fp);
	return v;
}

/* A passive fit saved, loaded into a fresh model and refined for 0
 * iterations keeps its J to 1e-10 (in fact exactly): the round-off
 * between K and L L^T of its Cholesky factor is not lost on re-entry. */
static void
test_reentry(void)
{
	static model m, back;
	fit_options o = fit_constraint_options(FIT_PSD);
	fit_result res, r0;
	objective_result direct;
	response_ws *ws = response_alloc(&truth, NF);
	bd_error err;
	double j_saved, j_loaded, j_start;
	int i, rc;

	model_paper15(&m);
	thaw_matrices(&m);
	/* a nearly singular start: rank-one K2 on top of its diagonal */
	for (i = 0; i < 9; i++)
		m.par[m.conn[1].k + i].value += 4e7;
	/* a few steps only, so that J stays well above round-off */
	o.ga.gens = 3;
	o.ga.pop = 20;
	o.refine.max_iter = 3;
	fit_ga(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	objective_eval(&m, NULL, data, NULL, &direct, ws);
	j_saved = direct.total;
	rc = params_write(&m, testdir_path("psd.par"), &err);
	model_paper15(&back);
	thaw_matrices(&back);
	if (rc == BD_OK)
		rc = params_read(&back, testdir_path("psd.par"), &err);
	tap_ok(rc == BD_OK && j_saved > 1e-4, "the passive fit (J %.3g) is "
	    "saved and loaded", j_saved);
	j_start = psd_value(&back);
	objective_eval(&back, NULL, data, NULL, &direct, ws);
	j_loaded = direct.total;
	o.refine.max_iter = 0;
	fit_refine(&back, data, NULL, &o, NULL, NULL, NULL, &r0, &err);
	tap_ok(j_loaded == j_saved && fabs(j_start - j_saved) <= 1e-10 *
	    j_saved && fabs(r0.r.total - j_saved) <= 1e-10 * j_saved,
	    "re-entry keeps J: saved %.17g, loaded %.17g, its L variables "
	    "%.17g, refined 0 iterations %.17g", j_saved, j_loaded, j_start,
	    r0.r.total);
	for (i = 0, rc = 0; i < m.np; i++)
		rc += back.par[i].value != m.par[i].value;
	tap_ok(rc == 0, "refine of 0 iterations leaves every entry as it was "
	    "(%d changed)", rc);
	response_free(ws);
}

/* d re(lambda) / d p and d im(lambda) / d p of poles_sensitivity against
 * central differences, on a model with full non-symmetric K and C. */
static void
test_sensitivity(void)
{
	static model m;
	double *p = malloc(sizeof *p * MODEL_MAX_PARAM);
	double *dre = malloc(sizeof *dre * POLES_MAX * MODEL_MAX_PARAM);
	double *dim = malloc(sizeof *dim * POLES_MAX * MODEL_MAX_PARAM);
	double re[POLES_MAX], im[POLES_MAX], re2[POLES_MAX], im2[POLES_MAX];
	double re3[POLES_MAX], im3[POLES_MAX], worst = 0.0;
	int i, k, n, rc, checked = 0;

	model_paper15(&m);
	for (i = 0; i < m.np; i++) {
		model_param *q = &m.par[i];

		if (q->kind == PAR_K)
			q->value = q->row == q->col ? 2e4 + 1e3 * (i % 7) :
			    700.0 * ((i % 5) - 2);
		else if (q->kind == PAR_C)
			q->value = q->row == q->col ? 150 + 10 * (i % 3) :
			    9.0 * ((i % 4) - 1.5);
	}
	model_get_values(&m, p);
	n = 6 * m.nseg;
	rc = poles_sensitivity(&m, p, re, im, dre, dim);
	tap_ok(rc == BD_OK, "poles_sensitivity succeeds");
	for (i = 0; rc == BD_OK && i < m.np; i += 5) {
		double h, keep = p[i];

		if (m.par[i].kind != PAR_K && m.par[i].kind != PAR_C)
			continue;
		h = 1e-6 * (fabs(keep) > 1.0 ? fabs(keep) : 1.0);
		p[i] = keep + h;
		poles_sensitivity(&m, p, re2, im2, NULL, NULL);
		p[i] = keep - h;
		poles_sensitivity(&m, p, re3, im3, NULL, NULL);
		p[i] = keep;
		for (k = 0; k < n; k++) {
			/* match eigenvalue k in the perturbed lists */
			int a = 0, b = 0, j;
			double sc, e;

			for (j = 1; j < n; j++) {
				if (hypot(re2[j] - re[k], im2[j] - im[k]) <
				    hypot(re2[a] - re[k], im2[a] - im[k]))
					a = j;
				if (hypot(re3[j] - re[k], im3[j] - im[k]) <
				    hypot(re3[b] - re[k], im3[b] - im[k]))
					b = j;
			}
			sc = hypot(re[k], im[k]) / fabs(keep > 1.0 ? keep :
			    1.0) + 1e-12;
			e = fabs((re2[a] - re3[b]) / (2 * h) -
			    dre[(size_t)k * m.np + i]) / sc;
			e += fabs((im2[a] - im3[b]) / (2 * h) -
			    dim[(size_t)k * m.np + i]) / sc;
			if (e > worst)
				worst = e;
			checked++;
		}
	}
	tap_ok(checked > 0 && worst < 1e-5, "eigenvalue derivatives match "
	    "central differences (%d checked, worst error %.2g of "
	    "|lambda| / |p|)", checked, worst);
	free(p);
	free(dre);
	free(dim);
}

/* The stability penalty's Jacobian against central differences, on an
 * unstable model (negative damping), and its value in the objective. */
static void
test_penalty_jacobian(void)
{
	static model m;
	fitprob fp;
	double *x, *r, *jac, worst = 0.0, pen = 0.0;
	int i, nr, rc;

	model_paper15(&m);
	thaw_matrices(&m);
	/* below the default bounds of a diagonal (model.c): unbound them */
	m.par[model_param_find(&m, "C3[x,x]")].lo = -HUGE_VAL;
	m.par[model_param_find(&m, "C5[y,y]")].lo = -HUGE_VAL;
	m.par[model_param_find(&m, "C3[x,x]")].value = -150.0;
	m.par[model_param_find(&m, "C5[y,y]")].value = -120.0;
	m.par[model_param_find(&m, "K2[x,y]")].value = 4e3;
	rc = fitprob_init(&fp, &m, data, FIT_STABLE, FIT_OBJ_SUM, 0, NULL,
	    NULL);
	nr = fp.nres;
	tap_ok(rc == BD_OK && fp.nstab == 6 * m.nseg && nr == fp.ndata +
	    fp.nstab, "constrain stable adds one residual per eigenvalue "
	    "(%d)", fp.nstab);
	x = malloc(sizeof *x * (size_t)fp.n);
	r = malloc(sizeof *r * (size_t)nr);
	jac = malloc(sizeof *jac * (size_t)nr * fp.n);
	fitprob_start(&fp, x);
	fitprob_residuals(&fp, x, r, jac);
	for (i = fp.ndata; i < nr; i++)
		pen += r[i] * r[i];
	worst = fd_worst(&fp, x, jac, fp.ndata, nr, 1e-5, 1e-5, 1e3, 1e-3);
	tap_ok(pen > 0.0 && worst < 1e-4, "the penalty of an unstable model "
	    "(%.3g) has the Jacobian of central differences (worst rel err "
	    "%.2g)", pen, worst);
	free(x);
	free(r);
	free(jac);
	fitprob_free(&fp);
}

/* resolved: a model with every damper near 5 N s/m has modes some 0.1
 * Hz wide, narrower than the data's 0.65 Hz spacing.  Their damping ratios
 * pass the default margin, so constrain stable alone costs nothing;
 * with resolved they cost, under stable and under psd, and the
 * penalty's Jacobian is that of central differences. */
static void
test_resolved(void)
{
	static const int cons[3] = { FIT_STABLE, FIT_PSD, FIT_STABLE };
	static const char *const what[3] = { "stable", "psd",
		"stable, frequencies 12 % apart" };
	static model m;
	table *geo = table_alloc(NF);
	int c, i, ch, k;

	/* frequencies in a geometric row: the spacing changes along the
	 * band and the ask with it */
	for (k = 0; k < NF; k++)
		geo->freq[k] = 0.5 * pow(1.12, k);
	for (ch = CH_STHT_X; ch <= CH_STHT_Z; ch++) {
		table_add_column(geo, ch, 0);
		for (k = 0; k < NF; k++)
			geo->val[ch][k] = data->val[ch][k];
	}

	model_paper15(&m);
	thaw_matrices(&m);
	/* distinct values on each axis and connection: no two modes may
	 * coincide in frequency or in their penalty, or the sorted residuals
	 * have no derivative */
	for (i = 0; i < m.np; i++)
		if (m.par[i].row == m.par[i].col && (m.par[i].kind == PAR_C ||
		    m.par[i].kind == PAR_K))
			m.par[i].value *= (m.par[i].kind == PAR_C ? 0.025 : 1.0) *
			    (1.0 + 0.37 * m.par[i].row + 0.29 * (i % 5));
	m.par[model_param_find(&m, "K2[x,y]")].value = 3e3;
	m.par[model_param_find(&m, "K2[y,x]")].value = 3e3;
	for (c = 0; c < 3; c++) {
		fitprob fp;
		double *x, *r, *jac, worst = 0.0, pen0 = 0.0, pen = 0.0;
		int nr;

		fitprob_init(&fp, &m, c < 2 ? data : geo, cons[c], FIT_OBJ_SUM,
		    0, NULL, NULL);
		fitprob_set_margin(&fp, 0.0, 0);
		x = malloc(sizeof *x * (size_t)fp.n);
		r = malloc(sizeof *r * (size_t)(fp.ndata + fp.ncap +
		    6 * m.nseg));
		jac = malloc(sizeof *jac * (size_t)(fp.ndata + fp.ncap +
		    6 * m.nseg) * fp.n);
		fitprob_start(&fp, x);
		fitprob_residuals(&fp, x, r, NULL);
		for (i = fp.ndata + fp.ncap; i < fp.nres; i++)
			pen0 += r[i] * r[i];
		fitprob_set_margin(&fp, 0.0, 1);
		nr = fp.nres;
		fitprob_residuals(&fp, x, r, jac);
		for (i = fp.ndata + fp.ncap; i < nr; i++)
			pen += r[i] * r[i];
		tap_ok(pen0 == 0.0 && pen > 1.0 && nr == fp.ndata + fp.ncap +
		    6 * m.nseg, "%s: modes narrower than the spacing cost "
		    "nothing without resolved, %.3g with it", what[c], pen);
		worst = fd_worst(&fp, x, jac, fp.ndata + fp.ncap, nr, 1e-4, 1e-5,
		    1e3, 1e-3);
		tap_ok(worst < 1e-4, "%s, resolved: the penalty's Jacobian is "
		    "that of central differences (worst rel err %.2g)", what[c],
		    worst);
		free(x);
		free(r);
			free(jac);
		fitprob_free(&fp);
	}
	table_free(geo);
}

/* constrain stable from an unstable start ends stable, with every mode
 * damped by at least about the margin, and a good fit. */
static void
test_stable_fit(void)
{
	static model m;
	fit_options o = fit_constraint_options(FIT_STABLE);
	fit_result res;
	poles_report pr;
	poles_summary ps;
	bd_error err;

	model_paper15(&m);
	thaw_matrices(&m);
	m.par[model_param_find(&m, "C3[x,x]")].value = -150.0;
	m.par[model_param_find(&m, "C5[y,y]")].value = -120.0;
	o.refine.max_iter = 300;
	poles_compute(&m, NULL, &pr, NULL);
	tap_ok(!pr.stable, "the start is unstable (%d unstable)", pr.nunstable);
	fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	poles_compute(&m, NULL, &pr, NULL);
	poles_summarise(&pr, &ps);
	tap_ok(pr.stable && ps.zeta_min > 0.5 * FITPROB_STABLE_ZETA,
	    "constrain stable: the refined model is stable (smallest damping "
	    "ratio %.3g)", ps.zeta_min);
	tap_ok(res.r.total < 1e-3 * res.start_value, "constrain stable: the "
	    "fit approaches the data (J %.3g -> %.3g)", res.start_value,
	    res.r.total);
}

/* One mass on a spring and damper from the seat: the damping ratio
 * c / (2 sqrt(k m)) and the decay rate c / (2 m) of poles_summarise. */
static void
test_summary(void)
{
	static model m;
	const double mass = 10.0, k = 4e4, c = 120.0;
	poles_report pr;
	poles_summary ps;
	int a;

	model_init(&m, "one");
	model_add_segment(&m, "body", mass, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	for (a = 0; a < 3; a++) {
		m.par[m.conn[0].k + 4 * a].value = k;
		m.par[m.conn[0].c + 4 * a].value = c;
	}
	m.head = 0;
	poles_compute(&m, NULL, &pr, NULL);
	poles_summarise(&pr, &ps);
	tap_ok(ps.cls == POLES_PASSIVE, "a diagonal spring-damper is passive");
	tap_close(ps.zeta_min, c / (2 * sqrt(k * mass)), 1e-12,
	    "smallest damping ratio c / (2 sqrt(k m))");
	tap_close(ps.slow_re, -c / (2 * mass), 1e-12,
	    "slowest mode decays at c / (2 m)");
	tap_close(ps.slow_hz, sqrt(k / mass - c * c / (4 * mass * mass)) /
	    (2 * M_PI), 1e-12, "at the damped natural frequency");
	m.par[m.conn[0].c].value = -c;
	poles_compute(&m, NULL, &pr, NULL);
	poles_summarise(&pr, &ps);
	tap_ok(ps.cls == POLES_UNSTABLE && ps.slow_re > 0.0, "negative "
	    "damping: unstable, its slowest mode grows (%.3g 1/s)", ps.slow_re);
}

int
main(void)
{
	(void)testdir_put;	/* testdir.h's writer is not needed here */
	testdir_make();
	make_data();
	test_caps();
	test_reentry();
	test_sensitivity();
	test_penalty_jacobian();
	test_resolved();
	test_stable_fit();
	test_summary();
	testdir_remove();
	table_free(data);
	return tap_done();
}
