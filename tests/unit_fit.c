/* unit_fit.c - the fitting layer: chain-rule Jacobians, recovery of known
 * parameters, frozen entries and bounds, reproducibility across threads,
 * passive fits, summaries, and rank deficiency. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "fit.h"
#include "poles.h"
#include "search.h"
#include "tap.h"

#define NF 40

static model truth;
static table *data, *pdata;

/* Synthetic, noise-free data of all six channels from the truth model. */
static void
make_data(void)
{
	response_ws *ws;
	double out[CH_COUNT * NF];
	int ch, k;

	model_paper15(&truth);
	truth.par[model_param_find(&truth, "K1[z,z]")].value = 5e4;
	truth.par[model_param_find(&truth, "C1[z,z]")].value = 800;
	truth.par[model_param_find(&truth, "K6[x,x]")].value = 1.5e4;
	truth.par[model_param_find(&truth, "C3[y,y]")].value = 450;
	truth.par[model_param_find(&truth, "K2[x,z]")].value = 3e3;
	truth.par[model_param_find(&truth, "K2[z,x]")].value = 3e3;
	data = table_alloc(NF);
	for (k = 0; k < NF; k++)
		data->freq[k] = 0.5 * (k + 1);
	ws = response_alloc(&truth, NF);
	response_eval(&truth, NULL, data->freq, NF, out, ws);
	response_free(ws);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(data, ch, 0);
		for (k = 0; k < NF; k++)
			data->val[ch][k] = out[ch * NF + k];
	}
}

/* The same data with sd columns (3 %) and the truth's phases on three
 * channels: stht_z with a phase sd of 2 degrees, apms_x without one, and
 * apms_z unwrapped by a whole turn (+360 degrees). */
static void
make_phase_data(void)
{
	static const int chs[3] = { CH_STHT_Z, CH_APMS_X, CH_APMS_Z };
	response_ws *ws = response_alloc(&truth, NF);
	double ph[CH_COUNT * NF];
	int ch, k, q;

	pdata = table_copy(data);
	response_phase(&truth, NULL, pdata->freq, NF, NULL, ph, ws);
	response_free(ws);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(pdata, ch, 1);
		for (k = 0; k < NF; k++)
			pdata->sd[ch][k] = 0.03 * pdata->val[ch][k];
	}
	for (q = 0; q < 3; q++) {
		ch = chs[q];
		table_add_phase(pdata, ch, q == 0);
		for (k = 0; k < NF; k++) {
			pdata->ph[ch][k] = ph[ch * NF + k] * 180.0 / M_PI +
			    (q == 2 ? 360.0 : 0.0);
			if (q == 0)
				pdata->ph_sd[ch][k] = 2.0;
		}
	}
}

static void
freeze_all_but(model *m, const char *const *names)
{
	int i;

	for (i = 0; i < m->np; i++)
		m->par[i].frozen = 1;
	for (; *names; names++)
		m->par[model_param_find(m, *names)].frozen = 0;
}

/* The residual Jacobian of fitprob against central differences, on
 * table t. */
static void
test_chain_on(const table *t, int constraint, int objective,
    const char *what)
{
	static model m;
	fitprob fp;
	double *x, *r0, *r1, *r2, *jac, h, err = 0.0, scale = 0.0;
	double js[CH_COUNT];
	int i, j, ok;

	memcpy(&m, &truth, sizeof m);
	/* Perturb so that nothing sits at a symmetric optimum. */
	for (i = 0; i < m.np; i++)
		if (m.par[i].kind == PAR_K || m.par[i].kind == PAR_C)
			m.par[i].value *= 1.0 + 0.1 * sin(3.0 * i);
	m.par[model_param_find(&m, "K3[x,y]")].value = 2e3;
	m.par[model_param_find(&m, "C4[z,x]")].value = 30;
	for (i = 0; i < CH_COUNT; i++)
		js[i] = 0.01 * (i + 1);
	ok = fitprob_init(&fp, &m, t, constraint, objective, 0, js, NULL)
	    == BD_OK;
	if (!ok) {
		tap_ok(0, "%s: fitprob_init", what);
		return;
	}
	x = malloc(sizeof *x * fp.n);
	r0 = malloc(sizeof *r0 * fp.nres);
	r1 = malloc(sizeof *r1 * fp.nres);
	r2 = malloc(sizeof *r2 * fp.nres);
	jac = malloc(sizeof *jac * fp.nres * fp.n);
	fitprob_start(&fp, x);
	fitprob_residuals(&fp, x, r0, jac);
	for (j = 0; j < fp.n; j++) {
		double xj = x[j];

		h = 1e-6 * (fabs(xj) > 1.0 ? fabs(xj) : 1.0);
		x[j] = xj + h;
		fitprob_residuals(&fp, x, r1, NULL);
		x[j] = xj - h;
		fitprob_residuals(&fp, x, r2, NULL);
		x[j] = xj;
		for (i = 0; i < fp.nres; i++) {
			double fd = (r1[i] - r2[i]) / (2 * h);
			double a = jac[(size_t)i * fp.n + j];
			double d = fabs(fd - a) * (fabs(xj) > 1.0 ? fabs(xj) : 1.0);

			if (d > err)
				err = d;
			if (fabs(a) * (fabs(xj) > 1.0 ? fabs(xj) : 1.0) > scale)
				scale = fabs(a) * (fabs(xj) > 1.0 ? fabs(xj) : 1.0);
		}
	}
	tap_ok(err <= 1e-5 * scale, "%s: Jacobian matches central "
	    "differences (%d variables, rel err %.2g)", what, fp.n,
	    err / scale);
	free(x);
	free(r0);
	free(r1);
	free(r2);
	free(jac);
	fitprob_free(&fp);
}

static void
test_chain(int constraint, int objective, const char *what)
{
	test_chain_on(data, constraint, objective, what);
}

/* The phase residuals (fitprob.h): how many, their weights under each
 * objective, the wrap, and the phase errors reported. */
static void
test_phase_residuals(void)
{
	static model m;
	fitprob fp;
	objective_result r;
	response_ws *ws;
	double *x = malloc(sizeof *x * MODEL_MAX_PARAM), v;
	double wz = 0, wx = 0, ws_ = 0;
	int i, n = 0, ok;

	memcpy(&m, &truth, sizeof m);
	ok = fitprob_init(&fp, &m, pdata, FIT_FREE, FIT_OBJ_SUM, 0, NULL,
	    NULL) == BD_OK;
	if (ok) {
		fitprob_start(&fp, x);
		v = fitprob_value(&fp, x, 0, &r);
		ok = fp.ndata == 9 * NF && fp.phmask == (1u << CH_STHT_Z |
		    1u << CH_APMS_X | 1u << CH_APMS_Z) && v < 1e-18 &&
		    r.have_ph[CH_APMS_Z] && !r.have_ph[CH_STHT_X] &&
		    r.Jph[CH_APMS_Z] < 1e-20;
		for (i = 0; i < fp.ndata; i++)
			if (fp.res_ch[i] == CH_COUNT + CH_APMS_X)
				ok &= fabs(fp.res_w[i] - pdata->val[CH_APMS_X]
				    [fp.res_k[i]]) < 1e-15;
		fitprob_free(&fp);
	}
	tap_ok(ok, "phase, sum: one residual a phase value, weighed by the "
	    "measured modulus; the truth fits (a whole turn is no error)");
	ok = fitprob_init(&fp, &m, pdata, FIT_FREE, FIT_OBJ_WEIGHTED, 0, NULL,
	    NULL) == BD_OK;
	for (i = 0; ok && i < fp.ndata; i++) {
		if (fp.res_ch[i] == CH_COUNT + CH_STHT_Z)
			wz = fmax(wz, fabs(fp.res_w[i] - 90.0 / M_PI));
		if (fp.res_ch[i] == CH_COUNT + CH_APMS_X)
			wx = fmax(wx, fabs(fp.res_w[i] - 1.0 / 0.03));
		n += fp.res_ch[i] >= CH_COUNT;
	}
	if (ok)
		fitprob_free(&fp);
	tap_ok(ok && n == 3 * NF && wz < 1e-12 && wx < 1e-9, "phase, "
	    "weighted: 1 / phase sd (2 degrees), else |y| / sd");
	ok = fitprob_init(&fp, &m, pdata, FIT_FREE, FIT_OBJ_NOISE, 0, NULL,
	    NULL) == BD_OK;
	for (i = 0; ok && i < fp.ndata; i++)
		if (fp.res_ch[i] == CH_COUNT + CH_STHT_Z)
			ws_ = fmax(ws_, fabs(fp.res_w[i] - 90.0 / M_PI));
	if (ok)
		fitprob_free(&fp);
	tap_ok(ok && ws_ < 1e-12, "phase, noise: the phase sd weighs");
	ok = fitprob_init(&fp, &m, pdata, FIT_FREE, FIT_OBJ_GLOBAL, 0,
	    (const double[CH_COUNT]){ 1, 1, 1, 1, 1, 1 }, NULL) == BD_OK;
	tap_ok(ok && fp.ndata == CH_COUNT && fp.phmask == 0, "phase, global: "
	    "eq. 22 on the moduli alone");
	if (ok)
		fitprob_free(&fp);
	/* 10 degrees off at one frequency: that error, in rad^2 */
	pdata->ph[CH_STHT_Z][5] += 10.0;
	ws = response_alloc(&m, NF);
	ok = objective_eval(&m, NULL, pdata, NULL, &r, ws) == BD_OK;
	response_free(ws);
	pdata->ph[CH_STHT_Z][5] -= 10.0;
	tap_ok(ok && fabs(r.Jph[CH_STHT_Z] - pow(10 * M_PI / 180, 2)) < 1e-12
	    && r.Jph[CH_APMS_Z] < 1e-20 && r.J[CH_STHT_Z] < 1e-20 &&
	    !r.have_ph[CH_STHT_Y], "phase: objective_eval reports the phase "
	    "error in rad^2 apart from J_i");
	free(x);
	test_chain_on(pdata, FIT_FREE, FIT_OBJ_SUM, "phase, free, sum");
	test_chain_on(pdata, FIT_PSD, FIT_OBJ_WEIGHTED, "phase, psd, weighted");
	test_chain_on(pdata, FIT_STABLE, FIT_OBJ_NOISE, "phase, stable, noise");
}

static void
test_recovery(void)
{
	static const char *const free_names[] = {
		"K1[z,z]", "C1[z,z]", "K6[x,x]", "C3[y,y]", NULL
	};
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	objective_result direct;
	response_ws *ws;
	bd_error err;
	int i, moved = 0, rc;
	double rel = 0.0;

	memcpy(&m, &truth, sizeof m);
	freeze_all_but(&m, free_names);
	for (i = 0; free_names[i]; i++)
		m.par[model_param_find(&m, free_names[i])].value *= 1.4;
	rc = fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	tap_ok(rc == BD_OK, "refine from a 40%% error: status %d", rc);
	for (i = 0; free_names[i]; i++) {
		int p = model_param_find(&m, free_names[i]);
		double e = fabs(m.par[p].value / truth.par[p].value - 1.0);
		if (e > rel)
			rel = e;
	}
	tap_ok(rel < 1e-5, "recovers the four true values (worst rel err %.2g)",
	    rel);
	for (i = 0; i < m.np; i++)
		if (m.par[i].frozen && m.par[i].value != truth.par[i].value)
			moved++;
	tap_ok(moved == 0, "frozen entries never move (%d moved)", moved);
	/* The summary's final value is what a direct evaluation gives. */
	ws = response_alloc(&m, NF);
	objective_eval(&m, NULL, data, NULL, &direct, ws);
	response_free(ws);
	tap_close(res.final_value, direct.total, 1e-12,
	    "summary's final cost equals a direct evaluation");
	tap_ok(res.final_value < 1e-12 && res.start_value > 1e-3,
	    "cost fell from %.3g to %.3g", res.start_value, res.final_value);
}

static void
test_bounds(void)
{
	static const char *const free_names[] = { "K1[z,z]", "C1[z,z]", NULL };
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	bd_error err;
	int k = model_param_find(&truth, "K1[z,z]");
	int c = model_param_find(&truth, "C1[z,z]");

	memcpy(&m, &truth, sizeof m);
	freeze_all_but(&m, free_names);
	/* The truth (5e4) lies outside [1e4, 3e4]: the fit ends on a bound. */
	m.par[k].lo = 1e4;
	m.par[k].hi = 3e4;
	m.par[k].value = 2e4;
	m.par[c].lo = 100;
	m.par[c].hi = 2000;
	o.ga.gens = 30;
	o.ga.pop = 20;
	fit_ga(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	tap_ok(m.par[k].value >= 1e4 && m.par[k].value <= 3e4 &&
	    m.par[c].value >= 100 && m.par[c].value <= 2000,
	    "ga keeps the bounds");
	fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	tap_ok(m.par[k].value >= 1e4 && m.par[k].value <= 3e4 &&
	    m.par[c].value >= 100 && m.par[c].value <= 2000,
	    "refine keeps the bounds");
	tap_close(m.par[k].value, 3e4, 1e-9, "K1[z,z] ends on its upper bound");
}

static void
test_threads(void)
{
	static model a, b;
	fit_options o = fit_default_options();
	fit_result ra, rb;
	bd_error err;
	int i, same = 1;

	memcpy(&a, &truth, sizeof a);
	for (i = 0; i < a.np; i++)
		if (a.par[i].kind == PAR_MASS)
			a.par[i].frozen = 1;
	memcpy(&b, &a, sizeof b);
	o.ga.pop = 24;
	o.ga.gens = 15;
	o.ga.seed = 7;
	o.ga.threads = 1;
	fit_ga(&a, data, NULL, &o, NULL, NULL, NULL, &ra, &err);
	o.ga.threads = 2;
	fit_ga(&b, data, NULL, &o, NULL, NULL, NULL, &rb, &err);
	for (i = 0; i < a.np; i++)
		if (a.par[i].value != b.par[i].value)
			same = 0;
	tap_ok(same && ra.final_value == rb.final_value,
	    "same seed: identical GA result with 1 and 2 threads");
	memcpy(&b, &truth, sizeof b);
	for (i = 0; i < b.np; i++)
		if (b.par[i].kind == PAR_MASS)
			b.par[i].frozen = 1;
	o.ga.seed = 8;
	fit_ga(&b, data, NULL, &o, NULL, NULL, NULL, &rb, &err);
	tap_ok(rb.final_value != ra.final_value, "another seed differs");
}

static void
test_psd(void)
{
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	poles_report pr;
	bd_error err;
	int i;

	model_paper15(&m);
	/* An unstable, non-passive start: negative and asymmetric. */
	for (i = 0; i < m.np; i++)
		if (m.par[i].kind == PAR_K)
			m.par[i].value = (i % 3 ? -1.0 : 1.0) * 1e4 * (1 + i % 5);
	o.constraint = FIT_PSD;
	o.ga.gens = 20;
	o.ga.pop = 30;
	o.refine.max_iter = 200;
	fit_ga(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	poles_compute(&m, NULL, &pr, NULL);
	tap_ok(pr.passive && pr.stable, "constrain psd: the fit is passive "
	    "and stable");
	tap_ok(res.final_value < res.start_value, "constrain psd: the fit "
	    "improved (%.3g -> %.3g)", res.start_value, res.final_value);
}

static int ga_starts;

/* Stops the run once two batches of starts are done. */
static int
stop_in_third_start(const fit_progress *p, void *ctx)
{
	(void)ctx;
	if (strcmp(p->stage, "starts") == 0)
		ga_starts++;
	return ga_starts >= 2;
}

static void
test_interrupted_run(void)
{
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	objective_result direct;
	response_ws *ws;
	bd_error err;
	int rc;

	model_paper15(&m);
	o.starts = 4;
	o.screen_iter = 100;
	o.ga.pop = 20;
	o.ga.gens = 10;
	ga_starts = 0;
	rc = fit_run(&m, data, NULL, &o, stop_in_third_start, NULL, NULL,
	    &res, NULL, &err);
	tap_ok(rc == BD_ERR_INTERRUPTED, "fit_run stops when asked (%d)", rc);
	ws = response_alloc(&m, NF);
	objective_eval(&m, NULL, data, NULL, &direct, ws);
	response_free(ws);
	tap_close(res.final_value, direct.total, 1e-12,
	    "interrupted fit_run reports the model it kept");
}

/* Stops in the stage `cut_stage` once the starts done reach cut_after:
 * in the GA or the refine of start cut_after + 1, or (cut_after = all
 * starts, stage "refine") in the full refine. */
static const char *cut_stage;
static int cut_after;

static int
stop_in_stage(const fit_progress *p, void *ctx)
{
	(void)ctx;
	if (strcmp(p->stage, "starts") == 0)
		ga_starts++;
	return ga_starts == cut_after && strcmp(p->stage, cut_stage) == 0 &&
	    p->step >= 3;
}

/* The search says how each start ended: run in full, or cut in its GA
 * or its refine; or that the full refine was cut.  One thread, so that
 * the starts run one at a time and the cut is at a known start. */
static void
test_cut_starts(void)
{
	static const char *const stage[] = { "ga", "refine", "refine" };
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	search_result sr;
	bd_error err;
	int c, rc;

	for (c = 0; c < 3; c++) {
		model_paper15(&m);
		o.starts = 2;
		o.threads = 1;
		o.screen_iter = 8;	/* leaves the full refine work to do */
		o.ga.pop = 20;
		o.ga.gens = 10;
		ga_starts = 0;
		cut_stage = stage[c];
		cut_after = c < 2 ? 1 : 2;
		rc = fit_run(&m, data, NULL, &o, stop_in_stage, NULL, NULL,
		    &res, &sr, &err);
		tap_ok(rc == BD_ERR_INTERRUPTED && sr.nstarts == 2 &&
		    sr.start[0].cut == SEARCH_RAN && sr.start[0].ga_steps == 10 &&
		    sr.start[0].refine_steps > 0 &&
		    sr.start[0].refine_steps <= 8,
		    "cut %d: start 1 ran in full (%d generations, %d "
		    "iterations)", c, sr.start[0].ga_steps,
		    sr.start[0].refine_steps);
		if (c == 0)
			tap_ok(sr.ncut == 1 && !sr.final_cut &&
			    sr.start[1].cut == SEARCH_CUT_GA &&
			    sr.start[1].ga_steps >= 3 &&
			    sr.start[1].ga_steps < 10 &&
			    sr.start[1].refine_steps == 0 &&
			    isfinite(sr.value[1]), "start 2 cut in its GA at "
			    "generation %d", sr.start[1].ga_steps);
		else if (c == 1)
			tap_ok(sr.ncut == 1 && !sr.final_cut &&
			    sr.start[1].cut == SEARCH_CUT_REFINE &&
			    sr.start[1].ga_steps == 10 &&
			    sr.start[1].refine_steps >= 3 &&
			    isfinite(sr.value[1]), "start 2 cut in its refine "
			    "at iteration %d", sr.start[1].refine_steps);
		else
			tap_ok(sr.ncut == 0 && sr.final_cut &&
			    sr.start[1].cut == SEARCH_RAN && res.steps >= 3,
			    "the full refine cut at iteration %d", res.steps);
		search_result_free(&sr);
	}
}

static void
test_rank(void)
{
	static const char *const free_names[] = {
		"K1[z,z]", "K4[x,x]", "K4[y,y]", NULL
	};
	static model m;
	fit_uncertainty u;
	table *t;
	int i, bad = 0, which = -1;

	/* In a model without coupling between axes, STHT z alone cannot see
	 * the abdomen's horizontal stiffness. */
	memcpy(&m, &truth, sizeof m);
	m.par[model_param_find(&m, "K2[x,z]")].value = 0.0;
	m.par[model_param_find(&m, "K2[z,x]")].value = 0.0;
	freeze_all_but(&m, free_names);
	t = table_copy(data);
	for (i = 0; i < CH_COUNT; i++)
		if (i != CH_STHT_Z) {
			free(t->val[i]);
			t->val[i] = NULL;
		}
	fit_uncertainty_compute(&m, t, FIT_FREE, FIT_OBJ_SUM, &u, NULL);
	tap_ok(u.n == 3 && u.rank == 1 && u.nnull == 2,
	    "rank deficiency found (rank %d of %d)", u.rank, u.n);
	for (i = 0; i < u.n; i++) {
		if (strcmp(u.name[i], "K1[z,z]") == 0)
			which = i;
		else if (!isnan(u.se[i]))
			bad++;
	}
	tap_ok(which >= 0 && !isnan(u.se[which]) && bad == 0,
	    "unidentifiable entries get no standard error; K1[z,z] does");
	fit_uncertainty_free(&u);
	table_free(t);
}

/* fit_run's starts in parallel: the same seed gives the same result, bit
 * for bit, with one thread and with two; the search counts its starts. */
static void
test_parallel_starts(void)
{
	static model a, b;
	fit_options o = fit_default_options();
	fit_result ra, rb;
	search_result sa, sb;
	bd_error err;
	int i, same = 1;

	model_paper15(&a);
	for (i = 0; i < a.np; i++)
		if (a.par[i].kind == PAR_K || a.par[i].kind == PAR_C)
			a.par[i].frozen = a.par[i].row != a.par[i].col;
	memcpy(&b, &a, sizeof b);
	o.starts = 5;
	o.screen_iter = 40;
	o.refine.max_iter = 80;
	o.ga.pop = 20;
	o.ga.gens = 8;
	o.threads = 1;
	fit_run(&a, data, NULL, &o, NULL, NULL, NULL, &ra, &sa, &err);
	o.threads = 2;
	fit_run(&b, data, NULL, &o, NULL, NULL, NULL, &rb, &sb, &err);
	for (i = 0; i < a.np; i++)
		same &= a.par[i].value == b.par[i].value;
	tap_ok(same && ra.final_value == rb.final_value, "fit_run: 1 and 2 "
	    "threads give the same model (%.17g, %.17g)", ra.final_value,
	    rb.final_value);
	tap_ok(sa.nstarts == 5 && sb.nstarts == 5 && sa.best == sb.best,
	    "fit_run: 5 starts ran, the same best (%d)", sa.best);
	for (i = 0; i < 5; i++)
		same &= sa.value[i] == sb.value[i];
	tap_ok(same, "fit_run: every start's objective agrees");
	tap_ok(sa.near >= 1 && sa.near <= 5, "fit_run: %d starts near the "
	    "best", sa.near);
	search_result_free(&sa);
	search_result_free(&sb);
}

/* A budget alone launches starts until it is spent; a count with a
 * budget stops early and says so. */
static void
test_budget(void)
{
	static model m;
	fit_options o = fit_default_options();
	fit_result r;
	search_result sr;
	bd_error err;

	model_paper15(&m);
	o.starts = 0;
	o.budget_s = 0.5;
	o.screen_iter = 20;
	o.refine.max_iter = 20;
	o.ga.pop = 10;
	o.ga.gens = 3;
	fit_run(&m, data, NULL, &o, NULL, NULL, NULL, &r, &sr, &err);
	tap_ok(sr.nstarts >= 1 && isfinite(r.final_value), "budget alone: %d "
	    "starts in 0.5 s", sr.nstarts);
	search_result_free(&sr);
	model_paper15(&m);
	o.starts = 100000;
	o.budget_s = 0.3;
	fit_run(&m, data, NULL, &o, NULL, NULL, NULL, &r, &sr, &err);
	tap_ok(sr.budget_hit && sr.nstarts < 100000, "a count under a budget "
	    "stops at the budget (%d starts) and says so", sr.nstarts);
	search_result_free(&sr);
}

/* In a diagonal model the axes are separate problems: the search's
 * combination of the best start per axis is never worse than the best
 * start, and on the truth's data reaches the truth from poor starts. */
static void
test_recombine(void)
{
	static model m;
	fit_options o = fit_default_options();
	fit_result r;
	search_result sr;
	bd_error err;
	int i;

	model_paper15(&m);
	for (i = 0; i < m.np; i++)
		if (m.par[i].kind == PAR_K || m.par[i].kind == PAR_C)
			m.par[i].frozen = m.par[i].row != m.par[i].col;
	o.starts = 6;
	o.screen_iter = 30;
	o.refine.max_iter = 0;
	o.ga.pop = 12;
	o.ga.gens = 4;
	fit_run(&m, data, NULL, &o, NULL, NULL, NULL, &r, &sr, &err);
	for (i = 0; i < sr.nstarts; i++)
		if (sr.value[i] < r.final_value * (1.0 - 1e-12))
			break;
	tap_ok(i == sr.nstarts, "diagonal search: the result (%.6g) is no "
	    "worse than any start (recombined %d)", r.final_value,
	    sr.recombined);
	search_result_free(&sr);
}

/* fit_scale_final: the full refine grows with a budget, never shrinks,
 * and leaves what the user set. */
static void
test_scale_final(void)
{
	fit_options o = fit_default_options();
	int it0 = o.refine.max_iter;
	double t0 = o.refine.time_limit_s;

	fit_scale_final(&o, 1.0, 0, 0);
	tap_ok(o.refine.max_iter == it0 && o.refine.time_limit_s == t0,
	    "a short budget keeps the full refine's cap (%d, %g s)",
	    o.refine.max_iter, o.refine.time_limit_s);
	fit_scale_final(&o, 120.0, 0, 0);
	tap_ok(o.refine.max_iter == 120 * FIT_FINAL_ITER_PER_S &&
	    o.refine.time_limit_s == 120.0, "budget 120 s: cap %d, %g s",
	    o.refine.max_iter, o.refine.time_limit_s);
	o = fit_default_options();
	o.refine.max_iter = 300;
	o.refine.time_limit_s = 5.0;
	fit_scale_final(&o, 120.0, 1, 1);
	tap_ok(o.refine.max_iter == 300 && o.refine.time_limit_s == 5.0,
	    "max_iter= and refine_time= given: kept (%d, %g s)",
	    o.refine.max_iter, o.refine.time_limit_s);
}

int
main(void)
{
	make_data();
	test_chain(FIT_FREE, FIT_OBJ_SUM, "free, sum");
	test_chain(FIT_SYMMETRIC, FIT_OBJ_SUM, "symmetric, sum");
	test_chain(FIT_PSD, FIT_OBJ_SUM, "psd, sum");
	test_chain(FIT_FREE, FIT_OBJ_GLOBAL, "free, global (eq. 22)");
	test_chain(FIT_PSD, FIT_OBJ_CHANNEL, "psd, one channel");
	make_phase_data();
	test_phase_residuals();
	test_recovery();
	test_bounds();
	test_threads();
	test_psd();
	test_interrupted_run();
	test_cut_starts();
	test_parallel_starts();
	test_budget();
	test_scale_final();
	test_recombine();
	test_rank();
	table_free(data);
	table_free(pdata);
	return tap_done();
}
