/* unit_seatmass.c - the seat-fixed mass m.seat: it adds itself to the
 * APMS along every axis and changes nothing else, on the tree and the
 * dense path.  unit_response.c checks its derivative, with every other
 * kind, against central differences and its reference solver. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "response.h"
#include "tap.h"

#define NF 6
static const double freqs[NF] = { 0.5, 1.7, 3.9, 5.2, 9.5, 18.0 };

/* One mass on a diagonal spring-damper from the seat with a seat mass
 * ms: APMS_a = |m z / (z - m w^2) + ms|, z = k + i w c, STHT as without. */
static void
test_closed_form(void)
{
	static model m;
	const double mass = 60.0, ms = 7.25, k[3] = { 3.0e4, 2.0e4, 5.0e4 };
	const double c[3] = { 800.0, 600.0, 1500.0 };
	double out[CH_COUNT * NF], ea = 0.0, es = 0.0;
	response_ws *ws;
	int a, f;

	model_init(&m, "one");
	model_add_segment(&m, "body", mass, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	for (a = 0; a < 3; a++) {
		m.par[m.conn[0].k + 4 * a].value = k[a];
		m.par[m.conn[0].c + 4 * a].value = c[a];
	}
	m.head = 0;
	m.nforce = 1;
	m.force[0] = 0;
	tap_ok(model_add_seat_mass(&m, ms, NULL) == BD_OK &&
	    m.seatmass == m.np - 1, "model_add_seat_mass adds m.seat");
	tap_close(model_total_mass(&m, NULL), mass + ms, 1e-15,
	    "the total mass counts the seat mass");
	ws = response_alloc(&m, NF);
	tap_ok(response_eval(&m, NULL, freqs, NF, out, ws) == BD_OK,
	    "eval with a seat mass succeeds");
	for (a = 0; a < 3; a++)
		for (f = 0; f < NF; f++) {
			double w = 2 * M_PI * freqs[f];
			double complex z = k[a] + I * w * c[a];
			double complex h = z / (z - mass * w * w);
			double want = cabs(mass * h + ms);

			ea = fmax(ea, fabs(out[(3 + a) * NF + f] - want) / want);
			es = fmax(es, fabs(out[a * NF + f] - cabs(h)) / cabs(h));
		}
	tap_ok(ea < 1e-12, "APMS = |m z / (z - m w^2) + m.seat| on 3 axes "
	    "(rel %g)", ea);
	tap_ok(es < 1e-12, "STHT unchanged by the seat mass (rel %g)", es);

	/* along an axis no connection reaches, the APMS is the seat mass */
	for (a = 0; a < 2; a++) {
		m.par[m.conn[0].k + 4 * a].value = 0.0;
		m.par[m.conn[0].c + 4 * a].value = 0.0;
	}
	response_eval(&m, NULL, freqs, NF, out, ws);
	ea = 0.0;
	for (f = 0; f < NF; f++)
		for (a = 0; a < 2; a++)
			ea = fmax(ea, fabs(out[(3 + a) * NF + f] - ms) / ms);
	tap_ok(ea < 1e-12, "vertical-only: APMS x and y equal m.seat (rel %g)",
	    ea);
	response_free(ws);

	tap_ok(model_add_seat_mass(&m, 1.0, NULL) < 0, "a second seat mass is "
	    "refused");
	model_init(&m, "neg");
	tap_ok(model_add_seat_mass(&m, -1.0, NULL) < 0 &&
	    model_add_seat_mass(&m, NAN, NULL) < 0 && m.seatmass == -1,
	    "a negative or nan seat mass is refused");
}

/* Full K and C that differ from entry to entry (deterministic), so that
 * the axes couple and the complex APMS has every phase. */
static void
spread(const model *m, double *p)
{
	int i, j;

	model_get_values(m, p);
	for (i = 0; i < m->nconn; i++)
		for (j = 0; j < 9; j++) {
			double u = sin(3.0 * (9 * i + j) + 1.0);

			p[m->conn[i].k + j] = j % 4 == 0 ? 4e4 * (1.0 + 0.5 * u) :
			    4e3 * u;
			p[m->conn[i].c + j] = j % 4 == 0 ? 600.0 * (1.0 + 0.5 * u) :
			    80.0 * u;
		}
}

/* The complex APMS y with and without the seat mass differ by m.seat
 * exactly, STHT does not change, and d|y|/dm.seat = re(y) / |y| on the
 * APMS rows of the Jacobian, 0 on the STHT rows. */
static void
test_paper(int cycle, const char *what)
{
	static model m;
	double p[MODEL_MAX_PARAM], q[MODEL_MAX_PARAM], out[CH_COUNT * NF];
	double cs1[3 * NF * 2], ca1[3 * NF * 2], cs0[3 * NF * 2];
	double ca0[3 * NF * 2], *jac, err = 0.0, derr = 0.0;
	response_ws *ws;
	int a, f, st;

	model_paper15(&m);
	if (cycle)
		model_add_connection(&m, 0, 2, NULL);
	model_add_seat_mass(&m, 5.5, NULL);
	ws = response_alloc(&m, NF);
	jac = malloc(sizeof *jac * CH_COUNT * NF * m.np);
	spread(&m, p);
	memcpy(q, p, sizeof q);
	q[m.seatmass] = 0.0;
	st = response_complex(&m, p, freqs, NF, cs1, ca1, ws);
	st |= response_complex(&m, q, freqs, NF, cs0, ca0, ws);
	st |= response_jacobian(&m, p, freqs, NF, out, jac, ws);
	tap_ok(st == BD_OK && jac != NULL, "%s: responses succeed", what);
	for (a = 0; st == BD_OK && a < 3; a++)
		for (f = 0; f < NF; f++) {
			int k = (a * NF + f) * 2;
			double complex y = ca1[k] + I * ca1[k + 1];
			double complex y0 = ca0[k] + I * ca0[k + 1];
			double ds = jac[(size_t)(a * NF + f) * m.np + m.seatmass];
			double da = jac[(size_t)((3 + a) * NF + f) * m.np +
			    m.seatmass];

			err = fmax(err, cabs(y - y0 - p[m.seatmass]) /
			    p[m.seatmass]);
			err = fmax(err, hypot(cs1[k] - cs0[k],
			    cs1[k + 1] - cs0[k + 1]) / hypot(cs0[k], cs0[k + 1]));
			derr = fmax(derr, fabs(ds) + fabs(da - creal(y) / cabs(y)));
		}
	tap_ok(err < 1e-12, "%s: complex APMS minus the same without m.seat "
	    "is m.seat, STHT unchanged (rel %g)", what, err);
	tap_ok(derr < 1e-12, "%s: d APMS / d m.seat = re(y) / |y|, d STHT / "
	    "d m.seat = 0 (err %g)", what, derr);
	free(jac);
	response_free(ws);
}

int
main(void)
{
	test_closed_form();
	test_paper(0, "15-DoF tree");
	test_paper(1, "15-DoF with a loop (dense path)");
	return tap_done();
}
