/* unit_response.c - frequency responses against closed forms and an
 * independent dense solver, derivatives against finite differences. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "response.h"
#include "tap.h"

#define NF 7
static const double freqs[NF] = { 0.5, 1.3, 2.9, 4.7, 7.1, 12.5, 20.0 };

static unsigned long rng_state = 12345;

/* Uniform in [lo, hi), a fixed LCG so runs repeat. */
static double
urand(double lo, double hi)
{
	rng_state = rng_state * 6364136223846793005UL + 1442695040888963407UL;
	return lo + (hi - lo) * ((rng_state >> 11) * (1.0 / 9007199254740992.0));
}

static void
set_diag(model *m, int conn, const double *k, const double *c)
{
	int a;

	for (a = 0; a < 3; a++) {
		m->par[m->conn[conn].k + 4 * a].value = k[a];
		m->par[m->conn[conn].c + 4 * a].value = c[a];
	}
}

/* A single mass on a diagonal spring-damper from the seat, per axis:
 * STHT = |z / (z - m w^2)|, APMS = |m z / (z - m w^2)|, z = k + i w c. */
static void
test_single_mass(void)
{
	static model m;
	const double mass = 7.5, k[3] = { 2.0e4, 3.5e4, 6.0e4 };
	const double c[3] = { 300.0, 150.0, 900.0 };
	double out[CH_COUNT * NF], es = 0.0, ea = 0.0;
	response_ws *ws;
	int a, f, st;

	model_init(&m, "one");
	model_add_segment(&m, "body", mass, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	set_diag(&m, 0, k, c);
	m.head = 0;
	m.nforce = 1;
	m.force[0] = 0;
	ws = response_alloc(&m, NF);
	st = response_eval(&m, NULL, freqs, NF, out, ws);
	tap_ok(st == BD_OK, "single mass: eval succeeds");
	for (a = 0; a < 3; a++)
		for (f = 0; f < NF; f++) {
			double w = 2 * M_PI * freqs[f];
			double complex z = k[a] + I * w * c[a];
			double complex h = z / (z - mass * w * w);
			double s = fabs(out[a * NF + f] - cabs(h)) / cabs(h);
			double p = fabs(out[(3 + a) * NF + f] - mass * cabs(h)) /
			    (mass * cabs(h));

			es = s > es ? s : es;
			ea = p > ea ? p : ea;
		}
	tap_ok(es < 1e-12, "single mass: STHT closed form, 3 axes (rel %g)", es);
	tap_ok(ea < 1e-12, "single mass: APMS closed form, 3 axes (rel %g)", ea);
	response_free(ws);
}

/* seat -> m1 -> m2, diagonal; per axis the 2x2 system
 * [m1 s^2 + z1 + z2, -z2; -z2, m2 s^2 + z2] [P1; P2] = [z1; 0]. */
static void
test_two_mass(void)
{
	static model m;
	const double m1 = 12.0, m2 = 5.0;
	const double k1[3] = { 4.0e4, 2.5e4, 9.0e4 }, c1[3] = { 500, 350, 1200 };
	const double k2[3] = { 1.5e4, 3.0e4, 4.0e4 }, c2[3] = { 120, 80, 400 };
	double out[CH_COUNT * NF], err = 0.0;
	response_ws *ws;
	int a, f;

	model_init(&m, "two");
	model_add_segment(&m, "low", m1, NULL);
	model_add_segment(&m, "top", m2, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	model_add_connection(&m, 0, 1, NULL);
	set_diag(&m, 0, k1, c1);
	set_diag(&m, 1, k2, c2);
	m.head = 1;
	m.nforce = 1;
	m.force[0] = 0;
	ws = response_alloc(&m, NF);
	tap_ok(response_eval(&m, NULL, freqs, NF, out, ws) == BD_OK,
	    "two masses: eval succeeds");
	for (a = 0; a < 3; a++)
		for (f = 0; f < NF; f++) {
			double w = 2 * M_PI * freqs[f];
			double complex z1 = k1[a] + I * w * c1[a];
			double complex z2 = k2[a] + I * w * c2[a];
			double complex a11 = -m1 * w * w + z1 + z2;
			double complex a22 = -m2 * w * w + z2;
			double complex det = a11 * a22 - z2 * z2;
			double complex p1 = z1 * a22 / det, p2 = z1 * z2 / det;
			double st = cabs(p2), ap = cabs(z1 * (1 - p1)) / (w * w);
			double e1 = fabs(out[a * NF + f] - st) / st;
			double e2 = fabs(out[(3 + a) * NF + f] - ap) / ap;

			err = fmax(err, fmax(e1, e2));
		}
	tap_ok(err < 1e-11, "two masses: hand-derived 2x2 solution (rel %g)",
	    err);
	response_free(ws);
}

/* Random full, asymmetric K and C: a stiff positive diagonal and
 * off-diagonal entries of either sign.  Masses vary by +-20 %. */
static void
randomise(model *m, double *p)
{
	int i, r, c;

	model_get_values(m, p);
	for (i = 0; i < m->nconn; i++)
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				int d = r == c;

				p[m->conn[i].k + 3 * r + c] = d ?
				    urand(1e4, 8e4) : urand(-6e3, 6e3);
				p[m->conn[i].c + 3 * r + c] = d ?
				    urand(200, 1500) : urand(-150, 150);
			}
	for (i = 0; i < m->nseg; i++)
		p[m->seg[i].mass] *= urand(0.8, 1.2);
	for (i = 0; i < m->nconn; i++)
		if (m->conn[i].eta >= 0)
			p[m->conn[i].eta] = urand(0.0, 0.3);
	for (i = 0; i < CH_COUNT; i++)
		if (m->sensor[i].f >= 0) {
			p[m->sensor[i].f] = urand(5.0, 15.0);
			p[m->sensor[i].zeta] = urand(0.05, 0.4);
		}
}

/* The reference: the whole 3n x 3n system written out from the rule
 * "connection a -> b puts Z (P_a - P_b) on b and Z (P_b - P_a) on a",
 * solved by Gaussian elimination with partial pivoting.  Fills the
 * complex STHT and seat force per axis at angular frequency w. */
static int
reference(const model *m, const double *p, double w, double complex *ys,
    double complex *yf)
{
	enum { NMAX = 3 * 8 };
	double complex A[NMAX][NMAX], X[NMAX][3], z[9];
	int n = 3 * m->nseg, i, j, r, c, a, col;

	memset(A, 0, sizeof A);
	memset(X, 0, sizeof X);
	for (i = 0; i < m->nseg; i++)
		for (r = 0; r < 3; r++)
			A[3 * i + r][3 * i + r] = -p[m->seg[i].mass] * w * w;
	for (i = 0; i < m->nconn; i++) {
		int fa = m->conn[i].from, tb = m->conn[i].to;
		double eta = m->conn[i].eta >= 0 ? p[m->conn[i].eta] : 0.0;

		for (j = 0; j < 9; j++)
			z[j] = p[m->conn[i].k + j] * (1 + I * eta) +
			    I * w * p[m->conn[i].c + j];
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				/* on b: -Z P_a + Z P_b */
				A[3 * tb + r][3 * tb + c] += z[3 * r + c];
				if (fa >= 0) {
					A[3 * tb + r][3 * fa + c] -= z[3 * r + c];
					A[3 * fa + r][3 * fa + c] += z[3 * r + c];
					A[3 * fa + r][3 * tb + c] -= z[3 * r + c];
				} else
					X[3 * tb + r][c] += z[3 * r + c];
			}
	}
	for (col = 0; col < n; col++) {
		int best = col;

		for (r = col + 1; r < n; r++)
			if (cabs(A[r][col]) > cabs(A[best][col]))
				best = r;
		if (cabs(A[best][col]) == 0.0)
			return -1;
		for (c = 0; c < n; c++) {
			double complex t = A[col][c];
			A[col][c] = A[best][c];
			A[best][c] = t;
		}
		for (a = 0; a < 3; a++) {
			double complex t = X[col][a];
			X[col][a] = X[best][a];
			X[best][a] = t;
		}
		for (r = 0; r < n; r++) {
			double complex f;

			if (r == col)
				continue;
			f = A[r][col] / A[col][col];
			for (c = 0; c < n; c++)
				A[r][c] -= f * A[col][c];
			for (a = 0; a < 3; a++)
				X[r][a] -= f * X[col][a];
		}
	}
	for (r = 0; r < n; r++)
		for (a = 0; a < 3; a++)
			X[r][a] /= A[r][r];
	for (a = 0; a < 3; a++) {
		ys[a] = X[3 * m->head + a][a];
		yf[a] = 0;
		for (i = 0; i < m->nforce; i++) {
			int ci = m->force[i], fa = m->conn[ci].from;
			int tb = m->conn[ci].to;
			double eta = m->conn[ci].eta >= 0 ? p[m->conn[ci].eta] : 0;

			for (c = 0; c < 3; c++) {
				double complex zz = p[m->conn[ci].k + 3 * a + c] *
				    (1 + I * eta) +
				    I * w * p[m->conn[ci].c + 3 * a + c];
				double complex pa = fa < 0 ? (double)(c == a) :
				    X[3 * fa + c][a];

				yf[a] += zz * (pa - X[3 * tb + c][a]);
			}
		}
		/* the seat pushes the seat mass with m.seat s^2 P0_a */
		if (m->seatmass >= 0)
			yf[a] -= p[m->seatmass] * w * w;
	}
	return 0;
}

/* Worst relative difference between the engine's moduli and complex
 * values and the reference over the test frequencies. */
static double
compare_reference(const model *m, const double *p, response_ws *ws)
{
	double out[CH_COUNT * NF], cs[3 * NF * 2], ca[3 * NF * 2], err = 0.0;
	int f, a, ch;

	if (response_eval(m, p, freqs, NF, out, ws) != BD_OK ||
	    response_complex(m, p, freqs, NF, cs, ca, ws) != BD_OK)
		return HUGE_VAL;
	for (f = 0; f < NF; f++) {
		double w = 2 * M_PI * freqs[f];
		double complex ys[3], yf[3];

		if (reference(m, p, w, ys, yf) != 0)
			return HUGE_VAL;
		for (a = 0; a < 3; a++) {
			double complex ra = -yf[a] / (w * w);
			double complex es = cs[(a * NF + f) * 2] +
			    I * cs[(a * NF + f) * 2 + 1];
			double complex eap = ca[(a * NF + f) * 2] +
			    I * ca[(a * NF + f) * 2 + 1];
			double want[2], g[2];

			err = fmax(err, cabs(es - ys[a]) / cabs(ys[a]));
			err = fmax(err, cabs(eap - ra) / cabs(ra));
			want[0] = cabs(ys[a]);
			want[1] = cabs(ra);
			for (ch = 0; ch < 2; ch++) {
				int c = 3 * ch + a, sp = m->sensor[c].f;

				g[ch] = 1.0;
				if (sp >= 0) {
					double r = freqs[f] / p[sp];
					double z = p[m->sensor[c].zeta];

					g[ch] = 1.0 / cabs(1 - r * r + 2 * I * z * r);
				}
				err = fmax(err, fabs(out[c * NF + f] -
				    want[ch] * g[ch]) / (want[ch] * g[ch]));
			}
		}
	}
	return err;
}

static double
param_scale(const model_param *q)
{
	switch (q->kind) {
	case PAR_K:
		return 1e4;
	case PAR_C:
		return 1e2;
	case PAR_MASS:
		return 1.0;
	case PAR_SENSOR_F:
		return 1.0;
	default:
		return 0.1;
	}
}

/* Analytic Jacobian against central differences for every output and
 * parameter.  Tolerance: 1e-5 relative with a floor of 1e-6 |out| / scale
 * (a change of a typical size moving the output by a millionth). */
static int
check_jacobian(model *m, const double *p0, response_ws *ws, int *worst_par,
    double *worst)
{
	int np = m->np, nrow = CH_COUNT * NF, i, k, ok = 1, kinds = 0;
	double *p = malloc(np * sizeof *p), *out = malloc(nrow * sizeof *out);
	double *jac = malloc((size_t)nrow * np * sizeof *jac);
	double *op = malloc(nrow * sizeof *op), *om = malloc(nrow * sizeof *om);

	*worst = 0.0;
	*worst_par = -1;
	memcpy(p, p0, np * sizeof *p);
	if (response_jacobian(m, p, freqs, NF, out, jac, ws) != BD_OK)
		ok = 0;
	for (i = 0; ok && i < np; i++) {
		double sc = param_scale(&m->par[i]);
		double h = 1e-6 * (fabs(p0[i]) + sc);

		kinds |= 1 << m->par[i].kind;
		p[i] = p0[i] + h;
		response_eval(m, p, freqs, NF, op, ws);
		p[i] = p0[i] - h;
		response_eval(m, p, freqs, NF, om, ws);
		p[i] = p0[i];
		for (k = 0; k < nrow; k++) {
			double fd = (op[k] - om[k]) / (2 * h);
			double an = jac[(size_t)k * np + i];
			double tol = 1e-5 * fabs(fd) + 1e-6 * fabs(out[k]) / sc;
			double e = fabs(an - fd) / tol;

			if (!(e <= 1.0)) {
				if (ok)
					printf("# param %d row %d: analytic %.10g, "
					    "differences %.10g, output %g\n", i, k,
					    an, fd, out[k]);
				ok = 0;
			}
			if (!(e <= *worst)) {
				*worst = e;
				*worst_par = i;
			}
		}
	}
	free(p);
	free(out);
	free(jac);
	free(op);
	free(om);
	return ok && kinds == 0x7f;
}

/* The paper's model with extras: loss factors on two connections,
 * sensor resonances on two channels and a seat mass, so that every
 * parameter kind is present. */
static void
paper_extended(model *m)
{
	model_paper15(m);
	model_add_loss_factor(m, 1, NULL);
	model_add_loss_factor(m, 5, NULL);
	model_add_sensor(m, CH_STHT_Z, 9.0, 0.2, NULL);
	model_add_sensor(m, CH_APMS_X, 11.0, 0.3, NULL);
	model_add_seat_mass(m, 4.5, NULL);
}

static void
test_paper_model(void)
{
	static model m;
	double p[MODEL_MAX_PARAM], worst, err;
	response_ws *ws;
	int trial, wp, ok;
	char name[64];

	paper_extended(&m);
	ws = response_alloc(&m, NF);
	for (trial = 0; trial < 3; trial++) {
		randomise(&m, p);
		err = compare_reference(&m, p, ws);
		tap_ok(err < 1e-9, "15-DoF, random full K and C (set %d): "
		    "matches the dense reference (rel %g)", trial, err);
	}
	for (trial = 0; trial < 4; trial++) {
		randomise(&m, p);
		ok = check_jacobian(&m, p, ws, &wp, &worst);
		tap_ok(ok, "15-DoF Jacobian vs central differences (set %d), every "
		    "kind; worst %.3g of tol at %s", trial, worst,
		    model_param_name(&m, wp, name, sizeof name));
	}
	response_free(ws);
}

/* Builds the paper model with extras, lets change() alter its graph,
 * and checks responses and the Jacobian on random values. */
static void
check_graph(void (*change)(model *), const char *what)
{
	static model m;
	double p[MODEL_MAX_PARAM], worst, err;
	response_ws *ws;
	int wp, ok;
	char name[64];

	paper_extended(&m);
	change(&m);
	ws = response_alloc(&m, NF);
	randomise(&m, p);
	err = compare_reference(&m, p, ws);
	tap_ok(err < 1e-9, "%s: matches the reference (rel %g)", what, err);
	ok = check_jacobian(&m, p, ws, &wp, &worst);
	tap_ok(ok, "%s: Jacobian vs central differences; worst %.3g of tol "
	    "at %s", what, worst, model_param_name(&m, wp, name, sizeof name));
	response_free(ws);
}

/* thigh -> spine closes the loop 1-2-3: the dense path */
static void
add_cycle(model *m)
{
	model_add_connection(m, 0, 2, NULL);
}

/* head -> spine beside spine -> head, and the backrest force as well */
static void
add_parallel(model *m)
{
	model_add_connection(m, 4, 2, NULL);
	m->force[m->nforce++] = 4;
}

static void
test_singular(void)
{
	static model m;
	double p[MODEL_MAX_PARAM], out[CH_COUNT * NF];
	double *jac;
	response_ws *ws;
	int st, i, allnan = 1;

	model_paper15(&m);
	ws = response_alloc(&m, NF);
	/* all K and C zero, and a massless head: its block is zero */
	model_get_values(&m, p);
	for (i = 0; i < m.np; i++)
		if (m.par[i].kind == PAR_K || m.par[i].kind == PAR_C)
			p[i] = 0.0;
	p[m.seg[4].mass] = 0.0;
	st = response_eval(&m, p, freqs, NF, out, ws);
	for (i = 0; i < CH_COUNT * NF; i++)
		if (!isnan(out[i]))
			allnan = 0;
	tap_ok(st == BD_ERR_SINGULAR && allnan,
	    "singular system: BD_ERR_SINGULAR and NAN outputs");
	jac = malloc(sizeof *jac * CH_COUNT * NF * m.np);
	st = response_jacobian(&m, p, freqs, NF, out, jac, ws);
	tap_ok(st == BD_ERR_SINGULAR && isnan(jac[0]),
	    "singular system: Jacobian also BD_ERR_SINGULAR");
	free(jac);
	m.head = -1;
	tap_ok(response_eval(&m, NULL, freqs, NF, out, ws) == BD_ERR_INVAL,
	    "no head segment: BD_ERR_INVAL");
	response_free(ws);
}

int
main(void)
{
	test_single_mass();
	test_two_mass();
	test_paper_model();
	check_graph(add_cycle, "cycle thigh->spine (dense path)");
	check_graph(add_parallel, "parallel connections, two force paths");
	test_singular();
	return tap_done();
}
