/* unit_joint.c - the joint problem of several data sets: its variables,
 * its stacked residuals and their analytic Jacobian against central
 * differences, and a joint fit that recovers each set's own entry. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "joint.h"
#include "tap.h"

#define NF 25
#define NSETS 2

static const double k1[NSETS] = { 4.2e4, 6.9e4 };	/* per set */

/* Noise-free STHT x, y, z of m at NF frequencies. */
static table *
make_data(const model *m)
{
	response_ws *ws = response_alloc(m, NF);
	double out[CH_COUNT * NF];
	table *t = table_alloc(NF);
	int ch, k;

	for (k = 0; k < NF; k++)
		t->freq[k] = 0.5 + 0.8 * k;
	response_eval(m, NULL, t->freq, NF, out, ws);
	response_free(ws);
	for (ch = CH_STHT_X; ch <= CH_STHT_Z; ch++) {
		table_add_column(t, ch, 0);
		for (k = 0; k < NF; k++)
			t->val[ch][k] = out[ch * NF + k];
	}
	return t;
}

/* The paper's model with K1[z,z], C1[z,z] and K2[z,z] free alone. */
static void
make_model(model *m, double k)
{
	int i;

	model_paper15(m);
	for (i = 0; i < m->np; i++)
		m->par[i].frozen = 1;
	m->par[model_param_find(m, "K1[z,z]")].value = k;
	m->par[model_param_find(m, "K1[z,z]")].frozen = 0;
	m->par[model_param_find(m, "C1[z,z]")].frozen = 0;
	m->par[model_param_find(m, "K2[z,z]")].frozen = 0;
}

/* The worst relative difference between jac and central differences. */
static double
fd_worst(joint *j, double *x, const double *jac)
{
	double *r = malloc(sizeof *r * (size_t)j->nres);
	double *r2 = malloc(sizeof *r2 * (size_t)j->nres), worst = 0.0;
	int a, b;

	for (b = 0; b < j->n; b++) {
		double keep = x[b], h = 1e-6 * fabs(keep);

		x[b] = keep + h;
		joint_residuals(x, r2, NULL, j);
		x[b] = keep - h;
		joint_residuals(x, r, NULL, j);
		x[b] = keep;
		for (a = 0; a < j->nres; a++) {
			double fd = (r2[a] - r[a]) / (2 * h);
			double e = fabs(fd - jac[(size_t)a * j->n + b]) /
			    (fabs(fd) + 1e-6);

			if (e > worst)
				worst = e;
		}
	}
	free(r);
	free(r2);
	return worst;
}

int
main(void)
{
	model *m[NSETS], truth;
	table *t[NSETS];
	unsigned char per[MODEL_MAX_PARAM] = { 0 };
	fit_options o = fit_default_options();
	joint j;
	joint_result res;
	bd_error err;
	double *x, *r, *jac, ssq = 0.0;
	int s, i, p;

	for (s = 0; s < NSETS; s++) {
		make_model(&truth, k1[s]);
		t[s] = make_data(&truth);
		m[s] = malloc(sizeof *m[s]);
		make_model(m[s], 5e4);	/* the start: the truths' 1/1.5 */
		m[s]->par[model_param_find(m[s], "C1[z,z]")].value *= 1.5;
		m[s]->par[model_param_find(m[s], "K2[z,z]")].value /= 1.5;
	}
	per[model_param_find(m[0], "K1[z,z]")] = 1;
	o.objective = FIT_OBJ_SUM;
	tap_ok(joint_init(&j, m, (const table *const *)t, 1, per, &o, &err) ==
	    BD_ERR_INVAL, "one set is refused");
	tap_ok(joint_init(&j, m, (const table *const *)t, NSETS, per, &o,
	    &err) == BD_OK, "joint_init");
	tap_ok(j.n == 4 && j.nshared == 2, "2 shared variables and one per "
	    "set (n %d, shared %d)", j.n, j.nshared);
	tap_ok(j.nres == j.set[0].fp.nres + j.set[1].fp.nres,
	    "the residuals are every set's");
	tap_ok(j.owner[2] == 0 && j.owner[3] == 1, "the per-set variables "
	    "come last, set by set");
	x = malloc(sizeof *x * (size_t)j.n);
	r = malloc(sizeof *r * (size_t)j.nres);
	jac = malloc(sizeof *jac * (size_t)j.nres * (size_t)j.n);
	joint_start(&j, x);
	tap_ok(joint_residuals(x, r, jac, &j) == 0, "residuals at the start");
	for (i = 0; i < j.nres; i++)
		ssq += r[i] * r[i];
	tap_close(joint_value(x, &j, 0), ssq, 1e-9,
	    "joint_value is the sum of squared residuals");
	tap_ok(fd_worst(&j, x, jac) < 1e-5, "the stacked Jacobian matches "
	    "central differences");
	o.refine.max_iter = 500;
	tap_ok(joint_fit(&j, &o, 0, 1, NULL, &res, &err) == BD_OK,
	    "joint_fit");
	tap_ok(res.final_value < 1e-3 * res.start_value, "the fit ends near "
	    "zero (%g from %g)", res.final_value, res.start_value);
	p = model_param_find(m[0], "K1[z,z]");
	for (s = 0; s < NSETS; s++)
		tap_close(m[s]->par[p].value, k1[s], 1e-4,
		    s == 0 ? "set 1 keeps its own K1[z,z]" :
		    "set 2 keeps its own K1[z,z]");
	tap_close(m[1]->par[model_param_find(m[1], "C1[z,z]")].value,
	    m[0]->par[model_param_find(m[0], "C1[z,z]")].value, 1e-12,
	    "C1[z,z] is shared");
	make_model(&truth, 1.0);
	tap_close(m[0]->par[model_param_find(m[0], "K2[z,z]")].value,
	    truth.par[model_param_find(&truth, "K2[z,z]")].value, 1e-4,
	    "the shared K2[z,z] is recovered");
	joint_free(&j);
	free(x);
	free(r);
	free(jac);
	for (s = 0; s < NSETS; s++) {
		table_free(t[s]);
		free(m[s]);
	}
	return tap_done();
}
