/* unit_rotation.c - rotations and the head sensor's tilt (DESIGN.md
 * section 8), checked against an inverted pendulum on a moving base in
 * closed form, against central differences, against the long-double
 * reference, and through the poles.
 *
 * The pendulum: a rigid body of mass m, moment of inertia I about its
 * centre of mass, centre of mass h above a joint on a base moving along
 * x with acceleration A; a rotational spring k and damper c at the
 * joint.  Then ((I + m h^2) s^2 + c s + k - m g h) theta = -m h A, and
 * an accelerometer at the centre of mass reads A + h theta'' + g theta
 * along its own x axis.  biodyn's model of it: one segment joined to the
 * seat by translational springs of KS N/m along every axis (so its joint
 * moves with the seat to about m w^2 / KS), pitching about that joint
 * through connection 1, with h.sensor = h and the tilt on. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "modelfile.h"
#include "poles.h"
#include "response.h"
#include "response_check.h"
#include "tap.h"

#define PM 30.0
#define PH 0.3
#define PI_ 1.2
#define PC 20.0
#define KS 1e15

/* The pendulum model, pitching (axis ROT_PITCH) or rolling, with
 * rotational stiffness k, damping c, sensor height hs and tilt. */
static void
pendulum(model *m, int axis, double k, double c, double hs, int tilt,
    double ks)
{
	int a, r;

	model_init(m, "pendulum");
	model_add_segment(m, "body", PM, NULL);
	model_add_connection(m, MODEL_SEAT, 0, NULL);
	for (a = 0; a < 3; a++)
		m->par[m->conn[0].k + 4 * a].value = ks;
	m->head = 0;
	m->nforce = 1;
	m->force[0] = 0;
	r = model_add_rotation(m, 0, axis, NULL);
	m->par[m->seg[0].height].value = PH;
	m->par[m->rot[r].inertia].value = PI_;
	m->par[m->rot[r].kr].value = k;
	m->par[m->rot[r].cr].value = c;
	model_set_sensor_height(m, hs, NULL);
	m->tilt = tilt;
}

/* The closed form of the sensor's reading over A at f Hz, gravity g:
 * 1 + (hs s^2 + g tilt) theta / A. */
static double complex
closed_form_g(double f, double k, double c, double hs, int tilt, double g)
{
	double complex s = I * 2.0 * M_PI * f;
	double complex d = (PI_ + PM * PH * PH) * s * s + c * s + k -
	    PM * g * PH;
	double complex th = -PM * PH / d;	/* theta over A */

	return 1.0 + (hs * s * s + (tilt ? g : 0.0)) * th;
}

static double complex
closed_form(double f, double k, double c, double hs, int tilt)
{
	return closed_form_g(f, k, c, hs, tilt, MODEL_G);
}

static void
test_pendulum(void)
{
	static model m;
	static const double f[3] = { 0.5, 1.0, 2.0 };
	static const double want[3] = { 0.7975, 0.9471, 0.5386 };
	const double k = 2.0 * PM * MODEL_G * PH;
	double out[CH_COUNT * 3], worst = 0.0, dworst = 0.0;
	response_ws *ws;
	int i, axis;

	for (axis = 0; axis < ROT_COUNT; axis++) {
		int ch = axis == ROT_PITCH ? CH_STHT_X : CH_STHT_Y;

		pendulum(&m, axis, k, PC, PH, 1, KS);
		ws = response_alloc(&m, 3);
		tap_ok(response_eval(&m, NULL, f, 3, out, ws) == BD_OK,
		    "pendulum (%s): eval", rot_axis_name[axis]);
		tap_ok(response_engine_used(ws) == RESPONSE_DENSE,
		    "pendulum (%s): the generalised-coordinate engine",
		    rot_axis_name[axis]);
		for (i = 0; i < 3; i++) {
			double cf = cabs(closed_form(f[i], k, PC, PH, 1));
			double e = fabs(out[ch * 3 + i] - cf) / cf;

			worst = fmax(worst, e);
			dworst = fmax(dworst, fabs(cabs(closed_form_g(f[i],
			    2.0 * PM * 9.81 * PH, PC, PH, 1, 9.81)) - want[i]));
		}
		response_free(ws);
		tap_ok(worst < 1e-10, "pendulum (%s): |STHT| at 0.5, 1, 2 Hz "
		    "is the closed form to %.1e (< 1e-10)", rot_axis_name[axis],
		    worst);
		/* DESIGN.md's numbers were worked out with g = 9.81 (see
		 * below): g = 9.80665 moves the first by 2e-4 */
		tap_close(out[ch * 3 + 0], want[0], 3e-4, "pendulum: |STHT| "
		    "0.7975 at 0.5 Hz (DESIGN.md section 8)");
		tap_close(out[ch * 3 + 1], want[1], 3e-4, "pendulum: |STHT| "
		    "0.9471 at 1 Hz");
		tap_close(out[ch * 3 + 2], want[2], 3e-4, "pendulum: |STHT| "
		    "0.5386 at 2 Hz");
		/* z does not rotate: the stiff joint springs alone */
		tap_close(out[CH_STHT_Z * 3], 1.0, 1e-12,
		    "pendulum: STHT z is 1");
	}
	tap_ok(dworst < 5e-5, "DESIGN.md's numbers are the closed form's "
	    "with g = 9.81 to 4 digits (%.1e)", dworst);
}

/* As s -> 0 the reading over A tends to 1 - m g h / (k - m g h) with the
 * tilt, to 1 without it (theta'' vanishes with s^2). */
static void
test_static_limit(void)
{
	static model m;
	const double k = 3.0 * PM * MODEL_G * PH, f = 1e-6;
	const double lim = 1.0 - PM * MODEL_G * PH / (k - PM * MODEL_G * PH);
	double out[CH_COUNT];
	response_ws *ws;

	pendulum(&m, ROT_PITCH, k, PC, PH, 1, KS);
	ws = response_alloc(&m, 1);
	response_eval(&m, NULL, &f, 1, out, ws);
	tap_ok(fabs(out[CH_STHT_X] - lim) / lim < 1e-10, "static limit with "
	    "the tilt: %.12f, 1 - m g h / (k - m g h) = %.12f", out[CH_STHT_X],
	    lim);
	m.tilt = 0;
	response_eval(&m, NULL, &f, 1, out, ws);
	tap_ok(fabs(out[CH_STHT_X] - 1.0) < 1e-10,
	    "static limit without the tilt: 1 (%.12f)", out[CH_STHT_X]);
	response_free(ws);
}

/* The natural frequency sqrt((k - m g h) / (I + m h^2)): there the
 * pendulum's D(s) is imaginary.  theta over A comes from the complex
 * STHT with h.sensor 1 and 0 (tilt off): their difference; then D =
 * -m h A / theta.  The poles give the same frequency. */
static void
test_natural_frequency(void)
{
	static model m;
	static poles_report pr;
	const double k = 2.0 * PM * MODEL_G * PH;
	const double jt = PI_ + PM * PH * PH;
	const double wn = sqrt((k - PM * MODEL_G * PH) / jt);
	double f = wn / (2.0 * M_PI), c1[6], c0[6], best = HUGE_VAL;
	double complex th, d;
	response_ws *ws;
	int i;

	pendulum(&m, ROT_PITCH, k, PC, 1.0, 0, KS);
	ws = response_alloc(&m, 1);
	response_complex(&m, NULL, &f, 1, c1, NULL, ws);
	m.par[m.sensor_h].value = 0.0;
	response_complex(&m, NULL, &f, 1, c0, NULL, ws);
	response_free(ws);
	th = (c1[0] - c0[0]) + I * (c1[1] - c0[1]);
	/* A = s^2 = -wn^2 per unit of P0 */
	d = PM * PH * wn * wn / th;
	tap_ok(fabs(creal(d)) / (jt * wn * wn) < 1e-10, "natural frequency "
	    "%.6f Hz: Re D = %.1e of (I + m h^2) wn^2", f,
	    fabs(creal(d)) / (jt * wn * wn));
	tap_close(cimag(d), PC * wn, 1e-10, "natural frequency: Im D = c wn");
	/* poles: the stiff joint springs would take dgeev's accuracy, so
	 * softer ones: their effect on the slow mode is about m wn^2 / K */
	pendulum(&m, ROT_PITCH, k, 0.0, PH, 1, 1e10);
	tap_ok(poles_compute(&m, NULL, &pr, NULL) == BD_OK && pr.n ==
	    2 * (3 + 1), "poles: 8 eigenvalues (3 coordinates and an angle)");
	for (i = 0; i < pr.n; i++)
		if (fabs(hypot(pr.re[i], pr.im[i]) - wn) < fabs(best - wn))
			best = hypot(pr.re[i], pr.im[i]);
	tap_ok(fabs(best - wn) / wn < 1e-6, "poles: the undamped pendulum's "
	    "mode at %.9f rad/s, closed form %.9f", best, wn);
}

/* Gravity and passivity: below k = m g h the upright body falls over. */
static void
test_gravity(void)
{
	static model m;
	static poles_report pr;
	const double mgh = PM * MODEL_G * PH;

	pendulum(&m, ROT_ROLL, 0.8 * mgh, PC, PH, 1, 1e6);
	m.par[m.conn[0].c].value = m.par[m.conn[0].c + 4].value =
	    m.par[m.conn[0].c + 8].value = 100.0;
	poles_compute(&m, NULL, &pr, NULL);
	tap_ok(!pr.stable && pr.nunstable == 1 && !pr.passive,
	    "k = 0.8 m g h: one pole in the right half-plane, and the total "
	    "stiffness, gravity included, is not positive semidefinite");
	m.par[m.rot[0].kr].value = 1.5 * mgh;
	poles_compute(&m, NULL, &pr, NULL);
	tap_ok(pr.stable && pr.passive && pr.certified,
	    "k = 1.5 m g h: passive, stable by theorem");
}

/* A two-body model with everything a rotation touches: pitch and roll
 * of the upper body about the lower, the lower pitching about the seat
 * (so the upper's pitch spring acts on the relative angle), full K and C,
 * a loss factor, sensor resonances, a seat mass, h.sensor and the tilt. */
static void
rich_model(model *m)
{
	int i, j;
	unsigned seed = 7;

	model_init(m, "rich");
	model_add_segment(m, "lower", 20.0, NULL);
	model_add_segment(m, "upper", 30.0, NULL);
	model_add_connection(m, MODEL_SEAT, 0, NULL);
	model_add_connection(m, 0, 1, NULL);
	model_add_connection(m, MODEL_BACKREST, 1, NULL);
	for (i = 0; i < 3; i++)
		for (j = 0; j < 9; j++) {
			seed = seed * 1103515245u + 12345u;
			m->par[m->conn[i].k + j].value = (j % 4 == 0 ? 3e4 :
			    2e3) * (0.5 + (seed >> 16) / 65536.0);
			m->par[m->conn[i].c + j].value = (j % 4 == 0 ? 400.0 :
			    30.0) * (0.5 + (seed >> 8 & 255) / 256.0);
		}
	model_add_loss_factor(m, 1, NULL);
	m->par[m->conn[1].eta].value = 0.15;
	model_add_sensor(m, CH_STHT_X, 9.0, 0.3, NULL);
	model_add_sensor(m, CH_APMS_Y, 11.0, 0.25, NULL);
	model_add_seat_mass(m, 4.0, NULL);
	m->head = 1;
	m->nforce = 2;
	m->force[0] = 0;
	m->force[1] = 2;
	model_add_rotation(m, 0, ROT_PITCH, NULL);
	model_add_rotation(m, 1, ROT_PITCH, NULL);
	model_add_rotation(m, 1, ROT_ROLL, NULL);
	m->par[m->seg[0].height].value = 0.12;
	m->par[m->seg[1].height].value = 0.31;
	m->par[m->rot[1].kr].value = 700.0;
	m->par[m->rot[2].cr].value = 35.0;
	m->par[m->rot[0].inertia].value = 0.4;
	model_set_sensor_height(m, 0.2, NULL);
	m->tilt = 1;
}

#define NFJ 11
static const double fj[NFJ] = { 0.5, 0.8, 1.2, 1.7, 2.5, 3.3, 4.8, 6.1,
	8.5, 12.0, 19.0 };

static void
test_jacobian(void)
{
	static model m;
	static double jac[CH_COUNT * NFJ * MODEL_MAX_PARAM];
	static double jph[CH_COUNT * NFJ * MODEL_MAX_PARAM];
	double out[CH_COUNT * NFJ], op[CH_COUNT * NFJ], om[CH_COUNT * NFJ];
	double ph[CH_COUNT * NFJ], pp[CH_COUNT * NFJ], pm[CH_COUNT * NFJ];
	double v[MODEL_MAX_PARAM], worst = 0.0, pworst = 0.0, cworst = 0.0;
	const double *jc;
	char wname[64] = "", pname[64] = "";
	response_ws *ws;
	int j, e, np;

	rich_model(&m);
	np = m.np;
	ws = response_alloc(&m, NFJ);
	model_get_values(&m, v);
	tap_ok(response_jacobian_phase(&m, v, fj, NFJ, 0x3f, 0x3f, out, jac,
	    ph, jph, ws) == BD_OK, "rich model: Jacobian with phases");
	for (j = 0; j < np; j++) {
		double h = 1e-6 * fmax(fabs(v[j]), 1e-3), keep = v[j];

		v[j] = keep + h;
		response_phase(&m, v, fj, NFJ, op, pp, ws);
		v[j] = keep - h;
		response_phase(&m, v, fj, NFJ, om, pm, ws);
		v[j] = keep;
		for (e = 0; e < CH_COUNT * NFJ; e++) {
			double fd = (op[e] - om[e]) / (2.0 * h);
			double an = jac[(size_t)e * np + j];
			double sc = fmax(fabs(out[e]) / fmax(fabs(keep), 1e-3),
			    1e-12);
			double d = fabs(fd - an) / (fabs(fd) + sc);
			double dp = remainder(pp[e] - pm[e], 2.0 * M_PI) /
			    (2.0 * h);
			double pd = fabs(dp - jph[(size_t)e * np + j]) /
			    (fabs(dp) + 1.0 / fmax(fabs(keep), 1e-3));

			if (d > worst) {
				worst = d;
				model_param_name(&m, j, wname, sizeof wname);
			}
			if (pd > pworst) {
				pworst = pd;
				model_param_name(&m, j, pname, sizeof pname);
			}
		}
	}
	tap_ok(worst < 1e-5, "every modulus derivative (K, C, eta, masses, "
	    "Kr, Cr, I, h, h.sensor, sensors, m.seat) is the central "
	    "difference's (worst %.1e at %s)", worst, wname);
	tap_ok(pworst < 1e-5, "every phase derivative is the central "
	    "difference's (worst %.1e at %s)", pworst, pname);
	tap_ok(response_jacobian_cols(&m, v, fj, NFJ, 0x3f, out, &jc, ws) ==
	    BD_OK, "by columns");
	for (e = 0; e < CH_COUNT * NFJ; e++)
		for (j = 0; j < np; j++) {
			int ch = e / NFJ, k = e % NFJ;
			double d = fabs(jc[((size_t)ch * np + j) * NFJ + k] -
			    jac[(size_t)e * np + j]);

			cworst = fmax(cworst, d / fmax(fabs(jac[(size_t)e * np +
			    j]), 1e-300));
		}
	tap_ok(cworst < 1e-13, "by columns: the rows' numbers (%.1e)", cworst);
	response_free(ws);
}

/* The eigenvalue derivatives of the enlarged state (the stability
 * penalty of fits) against central differences. */
/* Worst |a - b| over |b|, the floor 1e-9 of each run of nk entries' size
 * keeping the entries that vanish from dividing by 0. */
static double
worst_rel(const double *a, const double *b, int n, int nk)
{
	double w = 0.0;
	int i, k;

	for (i = 0; i < n; i += nk) {
		double big = 0.0;

		for (k = i; k < i + nk; k++)
			big = fmax(big, fabs(b[k]));
		for (k = i; k < i + nk; k++)
			w = fmax(w, fabs(a[k] - b[k]) / fmax(fabs(b[k]),
			    1e-9 * big + 1e-300));
	}
	return w;
}

/* With every off-diagonal K and C entry 0 the engine solves x with the
 * pitch angles, y with the roll angles and z apart: the same numbers as
 * one LU of the whole (RESPONSE_COUPLED), values, phases and every
 * derivative, by rows and by columns. */
static void
test_blocks(void)
{
	static model m;
	static double jac[2][CH_COUNT * NFJ * MODEL_MAX_PARAM];
	static double jph[2][CH_COUNT * NFJ * MODEL_MAX_PARAM];
	static double col[2][CH_COUNT * NFJ * MODEL_MAX_PARAM];
	double out[2][CH_COUNT * NFJ], ph[2][CH_COUNT * NFJ];
	double we = 0.0, wj = 0.0, wc = 0.0;
	const double *jc;
	response_ws *ws;
	int i, j, e, np;

	rich_model(&m);
	for (i = 0; i < m.nconn; i++)
		for (j = 0; j < 9; j++)
			if (j % 4 != 0)
				m.par[m.conn[i].k + j].value =
				    m.par[m.conn[i].c + j].value = 0.0;
	np = m.np;
	ws = response_alloc(&m, NFJ);
	for (e = 0; e < 2; e++) {
		response_set_engine(ws, e ? RESPONSE_COUPLED : RESPONSE_AUTO);
		tap_ok(response_jacobian_phase(&m, NULL, fj, NFJ, 0x3f, 0x3f,
		    out[e], jac[e], ph[e], jph[e], ws) == BD_OK &&
		    response_jacobian_cols(&m, NULL, fj, NFJ, 0x3f, out[e], &jc,
		    ws) == BD_OK, "diagonal K and C, %s: Jacobians",
		    e ? "one LU" : "blocks");
		memcpy(col[e], jc, sizeof *jc * CH_COUNT * NFJ * np);
	}
	response_free(ws);
	we = fmax(worst_rel(out[0], out[1], CH_COUNT * NFJ, NFJ),
	    worst_rel(ph[0], ph[1], CH_COUNT * NFJ, NFJ));
	wj = fmax(worst_rel(jac[0], jac[1], CH_COUNT * NFJ * np, np),
	    worst_rel(jph[0], jph[1], CH_COUNT * NFJ * np, np));
	wc = worst_rel(col[0], col[1], CH_COUNT * NFJ * np, NFJ);
	tap_ok(we < 1e-12, "blocks: moduli and phases are one LU's to %.1e "
	    "(< 1e-12)", we);
	tap_ok(wj < 1e-12, "blocks: every derivative by rows, moduli and "
	    "phases, is one LU's to %.1e (< 1e-12)", wj);
	tap_ok(wc < 1e-12, "blocks: by columns, to %.1e (< 1e-12)", wc);
}

static void
test_pole_sensitivity(void)
{
	static model m;
	static double re[POLES_MAX], im[POLES_MAX], rp[POLES_MAX], ip[POLES_MAX];
	static double rm[POLES_MAX], imm[POLES_MAX];
	static double dre[POLES_MAX * MODEL_MAX_PARAM], dim[POLES_MAX *
	    MODEL_MAX_PARAM];
	double v[MODEL_MAX_PARAM], worst = 0.0;
	char wname[64] = "";
	int j, k, n;

	rich_model(&m);
	model_get_values(&m, v);
	n = poles_count(&m);
	tap_ok(n == 2 * (6 + 3) && poles_sensitivity(&m, v, re, im, dre, dim)
	    == BD_OK, "poles_sensitivity: 18 eigenvalues (6 coordinates and "
	    "3 angles)");
	for (j = 0; j < m.np; j++) {
		double h = 1e-6 * fmax(fabs(v[j]), 1e-3), keep = v[j];

		v[j] = keep + h;
		poles_sensitivity(&m, v, rp, ip, NULL, NULL);
		v[j] = keep - h;
		poles_sensitivity(&m, v, rm, imm, NULL, NULL);
		v[j] = keep;
		for (k = 0; k < n; k++) {
			int a = 0, b = 0, i;
			double fr, fi, d;

			/* the same eigenvalue: the nearest */
			for (i = 1; i < n; i++) {
				if (hypot(rp[i] - re[k], ip[i] - im[k]) <
				    hypot(rp[a] - re[k], ip[a] - im[k]))
					a = i;
				if (hypot(rm[i] - re[k], imm[i] - im[k]) <
				    hypot(rm[b] - re[k], imm[b] - im[k]))
					b = i;
			}
			fr = (rp[a] - rm[b]) / (2.0 * h);
			fi = (ip[a] - imm[b]) / (2.0 * h);
			d = hypot(fr - dre[(size_t)k * m.np + j], fi -
			    dim[(size_t)k * m.np + j]) / (hypot(fr, fi) +
			    hypot(re[k], im[k]) / fmax(fabs(keep), 1e-3));
			if (d > worst) {
				worst = d;
				model_param_name(&m, j, wname, sizeof wname);
			}
		}
	}
	tap_ok(worst < 1e-5, "eigenvalue derivatives (every parameter) are "
	    "the central difference's (worst %.1e at %s)", worst, wname);
}

static void
test_reference(void)
{
	static model m;
	response_accuracy acc;
	response_ws *ws;
	int st;

	rich_model(&m);
	ws = response_alloc(&m, NFJ);
	st = response_check(&m, NULL, fj, NFJ, 0x3f, ws, &acc);
	tap_ok(st == BD_OK && acc.worst_rel < 1e-11 && acc.nbad == 0,
	    "the long-double "
	    "reference agrees (worst %.1e, %s at %g Hz)", acc.worst_rel,
	    channel_name(acc.worst_ch), acc.worst_freq);
	response_free(ws);
}

/* A model file round trip, the names and the defaults. */
static void
test_round_trip(void)
{
	static model m, back;
	char path[] = "/tmp/unit_rotation_XXXXXX";
	int fd = mkstemp(path), same = 1, i;
	char a[64], b[64];
	FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;

	rich_model(&m);
	if (fp != NULL) {
		modelfile_print(&m, fp);
		fclose(fp);
	}
	tap_ok(modelfile_read(&back, path, NULL) == BD_OK,
	    "a model with rotations reads back");
	same = back.np == m.np && back.nrot == m.nrot && back.tilt == m.tilt &&
	    back.sensor_h == m.sensor_h;
	for (i = 0; same && i < m.np; i++)
		same = m.par[i].value == back.par[i].value &&
		    m.par[i].lo == back.par[i].lo &&
		    m.par[i].hi == back.par[i].hi &&
		    m.par[i].frozen == back.par[i].frozen &&
		    strcmp(model_param_name(&m, i, a, sizeof a),
		    model_param_name(&back, i, b, sizeof b)) == 0;
	tap_ok(same, "... every parameter, name, flag and bound in place");
	tap_ok(model_param_find(&m, "Kr2[roll]") == m.rot[2].kr &&
	    model_param_find(&m, "Cr1[pitch]") == m.rot[0].cr &&
	    model_param_find(&m, "I.upper[pitch]") == m.rot[1].inertia &&
	    model_param_find(&m, "h.lower") == m.seg[0].height &&
	    model_param_find(&m, "h.sensor") == m.sensor_h,
	    "names: Kr2[roll], Cr1[pitch], I.upper[pitch], h.lower, h.sensor");
	tap_ok(!m.par[m.rot[0].inertia].frozen == 0 &&
	    m.par[m.seg[0].height].frozen && !m.par[m.rot[0].kr].frozen &&
	    !m.par[m.rot[0].cr].frozen && m.par[m.rot[0].kr].lo == 0.0 &&
	    m.par[m.rot[0].kr].hi == MODEL_KR_MAX &&
	    m.par[m.rot[0].cr].hi == MODEL_CR_MAX,
	    "defaults: I and h frozen, Kr and Cr free in [0, max]");
	tap_ok(model_add_rotation(&m, 1, ROT_ROLL, NULL) < 0,
	    "a second roll of the same segment is refused");
	remove(path);
}

int
main(void)
{
	test_pendulum();
	test_static_limit();
	test_natural_frequency();
	test_gravity();
	test_jacobian();
	test_blocks();
	test_pole_sensitivity();
	test_reference();
	test_round_trip();
	return tap_done();
}
