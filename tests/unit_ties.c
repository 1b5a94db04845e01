/* unit_ties.c - ties between parameters (ties.h): the values they hold,
 * the Jacobian through them against central differences (moduli,
 * phases, the global objective, the stability penalty), a Rayleigh
 * factor recovered by a fit, the refusals, and model files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fit.h"
#include "modelfile.h"
#include "ties.h"
#include "tap.h"

#define NF 40
#define ALPHA 0.0137	/* the truth's Rayleigh factor on connection 1 */

static model truth;
static table *data, *pdata;

static int
find(const model *m, const char *name)
{
	int i = model_param_find(m, name);

	if (i < 0) {
		fprintf(stderr, "no parameter %s\n", name);
		abort();
	}
	return i;
}

/* Six channels of the truth, a diagonal paper15 whose C1 is ALPHA K1;
 * pdata adds 3 % sd columns and the phases of stht_z and apms_x. */
static void
make_data(void)
{
	response_ws *ws;
	double out[CH_COUNT * NF], ph[CH_COUNT * NF];
	int ch, k, a;

	model_paper15(&truth);
	truth.par[find(&truth, "K1[z,z]")].value = 6.1e4;
	truth.par[find(&truth, "K1[x,x]")].value = 3.3e4;
	truth.par[find(&truth, "K1[y,y]")].value = 2.6e4;
	for (a = 0; a < 3; a++)
		truth.par[truth.conn[0].c + 4 * a].value = ALPHA *
		    truth.par[truth.conn[0].k + 4 * a].value;
	truth.par[find(&truth, "K6[x,x]")].value = 1.4e4;
	truth.par[find(&truth, "C3[y,y]")].value = 430;
	data = table_alloc(NF);
	for (k = 0; k < NF; k++)
		data->freq[k] = 0.5 * (k + 1);
	ws = response_alloc(&truth, NF);
	response_eval(&truth, NULL, data->freq, NF, out, ws);
	response_phase(&truth, NULL, data->freq, NF, NULL, ph, ws);
	response_free(ws);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(data, ch, 0);
		for (k = 0; k < NF; k++)
			data->val[ch][k] = out[ch * NF + k];
	}
	pdata = table_copy(data);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(pdata, ch, 1);
		for (k = 0; k < NF; k++)
			pdata->sd[ch][k] = 0.03 * pdata->val[ch][k];
	}
	table_add_phase(pdata, CH_STHT_Z, 0);
	table_add_phase(pdata, CH_APMS_X, 0);
	for (k = 0; k < NF; k++) {
		pdata->ph[CH_STHT_Z][k] = ph[CH_STHT_Z * NF + k] * 180 / M_PI;
		pdata->ph[CH_APMS_X][k] = ph[CH_APMS_X * NF + k] * 180 / M_PI;
	}
}

/* The truth perturbed, with three kinds of tie: a number (K2[y,x] =
 * 0.5 K2[x,y]), a whole matrix (C2 = 0.8 C3, entry by entry) and a
 * factor (C1 = alpha K1). */
static void
tied_model(model *m)
{
	static char *w1[] = { "K2[y,x]", "=", "0.5*K2[x,y]" };
	static char *w2[] = { "C2", "=", "0.8", "*", "C3" };
	static char *w3[] = { "C1", "=", "alpha*K1" };
	bd_error err;
	int i;

	memcpy(m, &truth, sizeof *m);
	for (i = 0; i < m->np; i++)
		if (m->par[i].kind == PAR_K || m->par[i].kind == PAR_C)
			m->par[i].value *= 1.0 + 0.1 * sin(3.0 * i);
	m->par[find(m, "K2[x,y]")].value = 2e3;
	m->par[find(m, "C3[z,x]")].value = 40;
	tap_ok(ties_parse(m, 3, w1, &err) == 1, "tie K2[y,x] = 0.5*K2[x,y]");
	tap_ok(ties_parse(m, 5, w2, &err) == 9, "tie C2 = 0.8 * C3: 9 ties");
	tap_ok(ties_parse(m, 3, w3, &err) == 9, "tie C1 = alpha*K1: 9 ties");
}

/* fitprob's Jacobian against central differences on table t. */
static void
check_chain(const model *m, const table *t, int constraint, int objective,
    double margin, const char *what)
{
	fitprob fp;
	double *x, *r1, *r2, *jac, err = 0.0, scale = 0.0, js[CH_COUNT];
	int i, j;

	for (i = 0; i < CH_COUNT; i++)
		js[i] = 0.01 * (i + 1);
	if (fitprob_init(&fp, m, t, constraint, objective, 0, js, NULL) !=
	    BD_OK) {
		tap_ok(0, "%s: fitprob_init", what);
		return;
	}
	if (margin > 0.0)
		fitprob_set_margin(&fp, margin, 0);
	x = malloc(sizeof *x * fp.n);
	r1 = malloc(sizeof *r1 * fp.nres);
	r2 = malloc(sizeof *r2 * fp.nres);
	jac = malloc(sizeof *jac * fp.nres * fp.n);
	fitprob_start(&fp, x);
	fitprob_residuals(&fp, x, r1, jac);
	for (j = 0; j < fp.n; j++) {
		double xj = x[j], s = fabs(xj) > 1.0 ? fabs(xj) : 1.0;
		double h = 1e-6 * s;

		x[j] = xj + h;
		fitprob_residuals(&fp, x, r1, NULL);
		x[j] = xj - h;
		fitprob_residuals(&fp, x, r2, NULL);
		x[j] = xj;
		for (i = 0; i < fp.nres; i++) {
			double a = jac[(size_t)i * fp.n + j];
			double d = fabs((r1[i] - r2[i]) / (2 * h) - a) * s;

			err = d > err ? d : err;
			scale = fabs(a) * s > scale ? fabs(a) * s : scale;
		}
	}
	tap_ok(scale > 0.0 && err <= 1e-5 * scale, "%s: Jacobian through the "
	    "ties matches central differences (%d variables, rel err %.2g)",
	    what, fp.n, err / scale);
	free(x);
	free(r1);
	free(r2);
	free(jac);
	fitprob_free(&fp);
}

static void
test_values(void)
{
	static model m;
	double p[MODEL_MAX_PARAM];
	int a = find(&truth, "K2[x,y]");

	tied_model(&m);
	tap_close(m.par[find(&m, "K2[y,x]")].value, 0.5 * m.par[a].value,
	    1e-15, "a tie sets its target at once");
	tap_ok(m.par[find(&m, "C1[z,z]")].frozen && !m.par[find(&m,
	    "alpha")].frozen, "targets are frozen, the new factor free");
	model_get_values(&m, p);
	p[find(&m, "alpha")] = 0.5;
	p[find(&m, "K1[x,x]")] = 100.0;
	ties_apply(&m, p);
	tap_close(p[find(&m, "C1[x,x]")], 50.0, 1e-12,
	    "ties_apply: C1[x,x] = alpha K1[x,x]");
	tap_close(p[find(&m, "C2[z,x]")], 0.8 * p[find(&m, "C3[z,x]")], 1e-15,
	    "a matrix tie pairs entry with entry");
}

static void
test_refusals(void)
{
	static model m;
	static char *chain[] = { "K3[x,x]", "=", "K2[y,x]" };
	static char *self[] = { "K3[x,x]", "=", "2*K3[x,x]" };
	static char *count[] = { "K2", "=", "K3[x,x]", "*", "K4" };
	static char *neg[] = { "K4[z,z]", "=", "-1*K3[z,z]" };
	bd_error err;
	model before;

	tied_model(&m);
	memcpy(&before, &m, sizeof m);
	tap_ok(ties_parse(&m, 3, chain, &err) == BD_ERR_INVAL &&
	    strstr(err.msg, "chain") != NULL, "a tie to a target is refused: "
	    "%s", err.msg);
	tap_ok(ties_parse(&m, 3, self, &err) == BD_ERR_INVAL,
	    "a tie to itself is refused: %s", err.msg);
	tap_ok(ties_parse(&m, 5, count, &err) < 0, "two sources are "
	    "refused: %s", err.msg);
	tap_ok(ties_parse(&m, 3, neg, &err) == BD_ERR_RANGE,
	    "a value the target cannot hold is refused: %s", err.msg);
	tap_ok(memcmp(&before, &m, sizeof m) == 0, "a refused tie changes "
	    "nothing");
	tap_ok(fitprob_init(&(fitprob){ 0 }, &m, data, FIT_PSD, FIT_OBJ_SUM,
	    0, NULL, &err) == BD_ERR_INVAL && strstr(err.msg, "psd"),
	    "psd refuses a tied K or C entry: %s", err.msg);
}

/* Rayleigh damping on connection 1 with alpha free, from alpha = 0.03
 * and K1 40 % off: the fit finds the truth's alpha. */
static void
test_recovery(void)
{
	static char *w[] = { "C1", "=", "alpha*K1" };
	static const char *const names[] = { "K1[x,x]", "K1[y,y]", "K1[z,z]",
	    "K6[x,x]", NULL };
	static model m;
	fit_options o = fit_default_options();
	fit_result res;
	bd_error err;
	int i, k, rc;

	memcpy(&m, &truth, sizeof m);
	for (i = 0; i < m.np; i++)
		m.par[i].frozen = 1;
	for (k = 0; names[k]; k++) {
		i = find(&m, names[k]);
		m.par[i].frozen = 0;
		m.par[i].value *= 1.4;
	}
	for (i = 0; i < 9; i++)
		m.par[m.conn[0].c + i].value = 0.03 * m.par[m.conn[0].k +
		    i].value;
	tap_ok(ties_parse(&m, 3, w, &err) == 9, "C1 = alpha*K1");
	tap_close(m.par[find(&m, "alpha")].value, 0.03, 1e-12,
	    "a new factor starts at the mean ratio (0.03)");
	rc = fit_refine(&m, data, NULL, &o, NULL, NULL, NULL, &res, &err);
	tap_ok(rc == BD_OK, "refine with a tie: status %d", rc);
	tap_ok(fabs(m.par[find(&m, "alpha")].value / ALPHA - 1.0) < 1e-5,
	    "the fit finds alpha %.6g (true %.4g)",
	    m.par[find(&m, "alpha")].value, ALPHA);
	tap_close(m.par[find(&m, "C1[z,z]")].value / (ALPHA *
	    truth.par[find(&truth, "K1[z,z]")].value), 1.0, 1e-5,
	    "and C1[z,z] = alpha K1[z,z] with it");
}

static void
test_modelfile(void)
{
	static model m, back;
	char path[] = "/tmp/unit_ties.XXXXXX";
	bd_error err;
	int fd = mkstemp(path), t, same = 1;
	FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;

	tied_model(&m);
	m.par[find(&m, "alpha")].value = 0.021;
	ties_refresh(&m);
	if (fp == NULL) {
		tap_ok(0, "temporary file");
		return;
	}
	modelfile_print(&m, fp);
	fclose(fp);
	tap_ok(modelfile_read(&back, path, &err) == BD_OK, "a tied model "
	    "reads back: %s", err.msg);
	unlink(path);
	same = back.ntie == m.ntie && back.np == m.np;
	for (t = 0; same && t < m.ntie; t++)
		same = back.tie[t].target == m.tie[t].target &&
		    back.tie[t].source == m.tie[t].source &&
		    back.tie[t].factor == m.tie[t].factor &&
		    back.tie[t].c == m.tie[t].c;
	tap_ok(same, "with the same %d ties", m.ntie);
	tap_close(back.par[find(&back, "C1[y,y]")].value,
	    m.par[find(&m, "C1[y,y]")].value, 1e-15,
	    "and the same tied values");
}

int
main(void)
{
	static model m;

	make_data();
	test_values();
	tied_model(&m);
	check_chain(&m, data, FIT_FREE, FIT_OBJ_SUM, 0.0, "free, sum");
	check_chain(&m, data, FIT_FREE, FIT_OBJ_GLOBAL, 0.0, "free, global");
	check_chain(&m, pdata, FIT_FREE, FIT_OBJ_WEIGHTED, 0.0,
	    "phases, weighted");
	check_chain(&m, data, FIT_STABLE, FIT_OBJ_SUM, 0.45,
	    "stability penalty at margin 0.45");
	test_refusals();
	test_recovery();
	test_modelfile();
	return tap_done();
}
