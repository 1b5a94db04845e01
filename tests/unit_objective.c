/* unit_objective.c - the errors J_i (eqs. 16-21) and the global
 * criterion (eq. 22). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "objective.h"
#include "tap.h"

static void
global(void)
{
	int have[CH_COUNT] = { 1, 0, 1, 0, 0, 0 };
	double J[CH_COUNT] = { 2.0, 99.0, 0.5, 7.0, 7.0, 7.0 };
	double js[CH_COUNT] = { 1.0, 0.0, 0.25, -1.0, 0.0, 0.0 };

	/* ((2 - 1) / 1)^2 + ((0.5 - 0.25) / 0.25)^2 = 1 + 1 */
	tap_close(objective_global(have, J, js), 2.0, 1e-15,
	    "eq. 22 over the channels present only");
	tap_ok(isnan(objective_global(have, J, NULL)), "eq. 22 without J*: NAN");
	have[3] = 1;
	tap_ok(isnan(objective_global(have, J, js)),
	    "eq. 22 with an unknown J* for a present channel: NAN");
	js[3] = 14.0;
	tap_close(objective_global(have, J, js), 2.25, 1e-15,
	    "eq. 22 adds ((7 - 14) / 14)^2");
	memset(have, 0, sizeof have);
	tap_ok(objective_global(have, J, js) == 0.0, "no channel: 0");
}

/* One mass m on a spring k and damper c (the same on every axis) from the
 * seat: STHT = |Z / (Z - m w^2)|, APMS = m STHT, Z = k + i w c. */
static double
closed_form(int ch, double f, double mass, double k, double c)
{
	double w = 2.0 * M_PI * f;
	double complex z = k + I * w * c, t = z / (z - mass * w * w);

	return ch < CH_APMS_X ? cabs(t) : mass * cabs(t);
}

static void
eval(void)
{
	static model m;
	const double mass = 4.0, k = 3.0e4, c = 150.0;
	const double off[4] = { 0.1, -0.2, 0.05, 0.3 };
	double jstar[CH_COUNT] = { 0.01, 0, 0, 0, 0, 0.5 };
	double want_x = 0.0, want_z = 0.0, g;
	table *t = table_alloc(4), *empty = table_alloc(4);
	response_ws *ws;
	objective_result r;
	int i, st;

	model_init(&m, "one");
	model_add_segment(&m, "head", mass, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	m.head = 0;
	m.nforce = 1;
	m.force[0] = 0;
	for (i = 0; i < 3; i++) {
		m.par[m.conn[0].k + 4 * i].value = k;
		m.par[m.conn[0].c + 4 * i].value = c;
	}
	table_add_column(t, CH_STHT_X, 0);
	table_add_column(t, CH_APMS_Z, 0);
	table_add_column(t, CH_STHT_Y, 0);	/* present, all missing */
	for (i = 0; i < 4; i++) {
		t->freq[i] = 1.0 + 2.5 * i;
		t->val[CH_STHT_X][i] = closed_form(CH_STHT_X, t->freq[i], mass,
		    k, c) + off[i];
		want_x += off[i] * off[i];
		if (i != 2) {	/* a missing value */
			t->val[CH_APMS_Z][i] = closed_form(CH_APMS_Z,
			    t->freq[i], mass, k, c) - 2.0 * off[i];
			want_z += 4.0 * off[i] * off[i];
		}
		empty->freq[i] = t->freq[i];
	}
	ws = response_alloc(&m, 4);
	st = objective_eval(&m, NULL, empty, jstar, &r, ws);
	tap_ok(st == BD_ERR_NODATA && r.total == 0.0,
	    "a table without values: BD_ERR_NODATA");
	st = objective_eval(&m, NULL, t, jstar, &r, ws);
	if (st == BD_ERR_UNSUPPORTED) {
		for (i = 0; i < 5; i++)
			printf("ok %d # SKIP response_eval is not in this build\n",
			    ++tap_n);
	} else {
		tap_ok(st == BD_OK && r.have[CH_STHT_X] && r.have[CH_APMS_Z] &&
		    !r.have[CH_STHT_Y] && !r.have[CH_STHT_Z] &&
		    r.J[CH_STHT_Y] == 0.0, "channels with values are present");
		tap_close(r.J[CH_STHT_X], want_x, 1e-9,
		    "J stht_x against the closed form (eqs. 10, 16)");
		tap_close(r.J[CH_APMS_Z], want_z, 1e-9,
		    "J apms_z skips the missing value (eqs. 13, 20)");
		tap_close(r.total, want_x + want_z, 1e-9, "J total is the sum");
		g = pow((want_x - 0.01) / 0.01, 2) + pow((want_z - 0.5) / 0.5,
		    2);
		tap_close(r.global, g, 1e-9, "J global (eq. 22)");
	}
	response_free(ws);
	table_free(t);
	table_free(empty);
}

int
main(void)
{
	global();
	eval();
	return tap_done();
}
