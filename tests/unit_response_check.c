/* unit_response_check.c - the long-double reference solve against a closed
 * form and against the response engine, the accuracy check, and the
 * check for peaks between the measured frequencies. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "poles.h"
#include "response.h"
#include "response_check.h"
#include "tap.h"

#define NF 6
static const double freqs[NF] = { 0.5, 1.0, 2.7, 5.3, 11.0, 20.0 };

static unsigned long rng_state = 424242;

static double
urand(double lo, double hi)
{
	rng_state = rng_state * 6364136223846793005UL + 1442695040888963407UL;
	return lo + (hi - lo) * ((rng_state >> 11) * (1.0 / 9007199254740992.0));
}

/* Two masses in a chain, seat -> 1 -> 2, diagonal springs and dampers,
 * the second spring 1e12 N/m (an ill-conditioned system).  Per axis:
 * P2 / P0 = Z1 Z2 / D, D = A B + Z2 (A + B), A = m1 s^2 + Z1,
 * B = m2 s^2, and F = Z1 (1 - P1), 1 - P1 = (m1 s^2 B + Z2 (m1 s^2 + B))
 * / D: written without the cancellation of the expanded determinant. */
static void
test_chain_closed_form(void)
{
	static model m;
	const double m1 = 12.0, m2 = 4.0, k1 = 3e4, c1 = 400.0, k2 = 1e12,
	    c2 = 5.0;
	double out[CH_COUNT * NF], worst = 0.0;
	int a, f;

	model_init(&m, "chain");
	model_add_segment(&m, "a", m1, NULL);
	model_add_segment(&m, "b", m2, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	model_add_connection(&m, 0, 1, NULL);
	for (a = 0; a < 3; a++) {
		m.par[m.conn[0].k + 4 * a].value = k1;
		m.par[m.conn[0].c + 4 * a].value = c1;
		m.par[m.conn[1].k + 4 * a].value = k2;
		m.par[m.conn[1].c + 4 * a].value = c2;
	}
	m.head = 1;
	m.nforce = 1;
	m.force[0] = 0;
	tap_ok(response_reference(&m, NULL, freqs, NF, out) == BD_OK,
	    "chain: the reference solve succeeds");
	for (f = 0; f < NF; f++) {
		long double w = 2.0L * M_PI * freqs[f];
		long double complex s = I * w, z1 = k1 + s * c1, z2 = k2 + s * c2;
		long double complex A = m1 * s * s + z1, B = m2 * s * s;
		long double complex den = A * B + z2 * (A + B);
		long double complex p2 = z1 * z2 / den;
		long double complex q1 = (m1 * s * s * B + z2 * (m1 * s * s +
		    B)) / den;
		double stht = (double)cabsl(p2);
		double apms = (double)(cabsl(z1 * q1) / (w * w));

		for (a = 0; a < 3; a++) {
			double e1 = fabs(out[a * NF + f] - stht) / stht;
			double e2 = fabs(out[(3 + a) * NF + f] - apms) / apms;
			if (e1 > worst)
				worst = e1;
			if (e2 > worst)
				worst = e2;
		}
	}
	/* Its condition (about 1e12 / 3e4) times the long-double epsilon
	 * (5e-20), and 1 - P1 of about 5e-3 at 0.5 Hz loses two more
	 * digits of the force: some 1e-9 in all. */
	tap_ok(worst < 3e-9, "chain with a 1e12 N/m spring: the reference "
	    "matches the closed form (worst rel err %.2g)", worst);
}

/* The paper's model with full random K and C, loss factors and a sensor
 * resonance: engine and reference agree, and the check says so. */
static void
test_paper_model(void)
{
	static model m;
	double eng[CH_COUNT * NF], ref[CH_COUNT * NF], worst = 0.0;
	response_accuracy acc;
	response_ws *ws;
	int i, k, bd;

	model_paper15(&m);
	for (i = 0; i < m.np; i++) {
		model_param *p = &m.par[i];

		if (p->kind == PAR_K)
			p->value = p->row == p->col ? urand(1e3, 1e5) :
			    urand(-5e3, 5e3);
		else if (p->kind == PAR_C)
			p->value = p->row == p->col ? urand(10, 1e3) :
			    urand(-50, 50);
	}
	model_add_loss_factor(&m, 2, NULL);
	m.par[m.conn[2].eta].value = 0.15;
	model_add_sensor(&m, CH_STHT_Z, 14.0, 0.2, NULL);
	ws = response_alloc(&m, NF);
	tap_ok(ws != NULL && response_eval(&m, NULL, freqs, NF, eng, ws) ==
	    BD_OK && response_reference(&m, NULL, freqs, NF, ref) == BD_OK,
	    "paper model: both solves succeed");
	for (k = 0; k < CH_COUNT * NF; k++) {
		double d = fabs(eng[k] - ref[k]) / fabs(ref[k]);
		if (!(d <= worst))
			worst = d;
	}
	tap_ok(worst < 1e-10, "paper model with loss factor and sensor: "
	    "engine and reference agree (worst rel diff %.2g)", worst);
	bd = response_check(&m, NULL, freqs, NF, 0x3f, ws, &acc);
	tap_ok(bd == BD_OK && acc.nbad == 0 && acc.worst_rel == worst,
	    "the check reports the same worst difference and no bad "
	    "frequency (%.2g at %g Hz)", acc.worst_rel, acc.worst_freq);
	response_free(ws);
}

/* A zero mass with no connection: the reference reports a singular
 * system and NAN entries rather than numbers. */
static void
test_singular(void)
{
	static model m;
	double out[CH_COUNT * NF];
	int rc;

	model_init(&m, "free");
	model_add_segment(&m, "a", 1.0, NULL);
	model_add_segment(&m, "b", 1.0, NULL);
	m.par[m.seg[0].mass].value = 0.0;
	model_add_connection(&m, MODEL_SEAT, 1, NULL);
	m.par[m.conn[0].k].value = 1e4;
	m.head = 1;
	m.nforce = 1;
	m.force[0] = 0;
	rc = response_reference(&m, NULL, freqs, NF, out);
	tap_ok(rc == BD_ERR_SINGULAR && isnan(out[0]), "a singular system is "
	    "reported (status %d), its entries are NAN", rc);
}

/* The paper's model with every damper along x nearly gone (0.5 N s/m):
 * lightly damped modes along x; the least damped one's damped frequency
 * in fd and its damping ratio in zeta. */
static void
peaky_model(model *m, double *fd, double *zeta)
{
	poles_report pr;
	int j;

	model_paper15(m);
	for (j = 0; j < m->np; j++)
		if (m->par[j].kind == PAR_C && m->par[j].row == 0 &&
		    m->par[j].col == 0)
			m->par[j].value = 0.5;
	*fd = *zeta = NAN;
	if (poles_compute(m, NULL, &pr, NULL) != BD_OK)
		return;
	for (j = 0; j < pr.n; j++) {
		double z = -pr.re[j] / hypot(pr.re[j], pr.im[j]);

		if (pr.im[j] > 0.0 && (isnan(*zeta) || z < *zeta)) {
			*zeta = z;
			*fd = pr.im[j] / (2.0 * M_PI);
		}
	}
}

/* The default model is smooth between the measured frequencies.  A
 * lightly damped mode halfway between two of them, 0.5 Hz apart, peaks
 * there far above both: the check names the channel, the interval, the
 * peak and the mode.  The same mode on a grid that resolves it (0.002
 * Hz apart) is no peak between samples, and where the channel was not
 * measured at the interval's ends the interval is the wider one around
 * them. */
static void
test_peaks(void)
{
	static model m;
	double f[5], fine[201], fd, zeta;
	unsigned char has[CH_COUNT * 5];
	response_peaks pk;
	int k, rc;

	model_paper15(&m);
	for (k = 0; k < 40; k++)
		fine[k] = 0.5 * (k + 1);
	rc = response_peaks_check(&m, NULL, fine, 40, 0x3f, NULL, &pk);
	tap_ok(rc == BD_OK && pk.npeak == 0 && pk.ratio > 0.0 &&
	    pk.ratio < 1.5, "the default model has no peak between 0.5 Hz "
	    "steps (largest ratio %.3g)", pk.ratio);
	peaky_model(&m, &fd, &zeta);
	tap_ok(zeta > 0.0 && zeta < 1e-3 && fd > 1.5 && fd < 19.0,
	    "dampers of 0.5 N s/m along x: a mode at %.4g Hz, damping "
	    "ratio %.2g", fd, zeta);
	for (k = 0; k < 5; k++)
		f[k] = fd + 0.5 * (k - 2) - 0.25;
	rc = response_peaks_check(&m, NULL, f, 5, 1u << CH_STHT_X, NULL, &pk);
	tap_ok(rc == BD_OK && pk.npeak == 1 && pk.ch == CH_STHT_X &&
	    pk.ratio > 10.0 && fabs(pk.freq - fd) < 1e-9 * fd &&
	    pk.lo == f[2] && pk.hi == f[3] && fabs(pk.value - pk.ratio *
	    pk.end_value) < 1e-12 * pk.value && fabs(pk.zeta - zeta) < 1e-9,
	    "that mode halfway between two measured frequencies: %d peak, STHT x %.3g at %.4g "
	    "Hz between %.4g and %.4g, %.3g times the larger end, damping "
	    "ratio %.2g", pk.npeak, pk.value, pk.freq, pk.lo, pk.hi, pk.ratio,
	    pk.zeta);
	memset(has, 1, sizeof has);
	has[CH_STHT_X * 5 + 2] = has[CH_STHT_X * 5 + 3] = 0;
	rc = response_peaks_check(&m, NULL, f, 5, 1u << CH_STHT_X, has, &pk);
	tap_ok(rc == BD_OK && pk.npeak == 1 && pk.lo == f[1] &&
	    pk.hi == f[4], "with STHT x not measured at %.4g and %.4g Hz the "
	    "peak lies between %.4g and %.4g", f[2], f[3], pk.lo, pk.hi);
	for (k = 0; k < 201; k++)
		fine[k] = fd + 0.002 * (k - 100) + 0.001;
	rc = response_peaks_check(&m, NULL, fine, 201, 1u << CH_STHT_X, NULL,
	    &pk);
	tap_ok(rc == BD_OK && pk.npeak == 0, "on a grid 0.002 Hz apart the "
	    "same mode is measured, not hidden (largest ratio %.3g)",
	    pk.ratio);
}

int
main(void)
{
	test_chain_closed_form();
	test_paper_model();
	test_singular();
	test_peaks();
	return tap_done();
}
