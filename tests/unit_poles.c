/* unit_poles.c - state-matrix eigenvalues against closed forms, and the
 * stability and passivity verdicts. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "model.h"
#include "poles.h"
#include "tap.h"

/* Sets connection conn's K and C to k and c (row-major 3x3). */
static void
set_kc(model *m, int conn, const double *k, const double *c)
{
	int j;

	for (j = 0; j < 9; j++) {
		m->par[m->conn[conn].k + j].value = k[j];
		m->par[m->conn[conn].c + j].value = c[j];
	}
}

static void
diag3(double *x, double a, double b, double c)
{
	memset(x, 0, 9 * sizeof *x);
	x[0] = a;
	x[4] = b;
	x[8] = c;
}

/* Worst distance from each computed eigenvalue to the nearest expected
 * one that is still unmatched, relative to |expected|.  Each expected
 * value is matched once, so multiplicities count. */
static double
match(const poles_report *r, const double complex *want, int n)
{
	int used[64] = { 0 }, i, j;
	double worst = 0.0;

	if (r->n != n)
		return HUGE_VAL;
	for (i = 0; i < n; i++) {
		double complex got = r->re[i] + I * r->im[i];
		double best = HUGE_VAL;
		int bj = -1;

		for (j = 0; j < n; j++)
			if (!used[j] && cabs(got - want[j]) < best) {
				best = cabs(got - want[j]);
				bj = j;
			}
		used[bj] = 1;
		best /= cabs(want[bj]);
		worst = best > worst ? best : worst;
	}
	return worst;
}

/* One mass on a spring-damper per axis: -zeta w0 +- i w0 sqrt(1-zeta^2). */
static void
test_single(void)
{
	static model m;
	const double mass = 6.0, kk[3] = { 2.0e4, 5.0e4, 8.0e4 };
	const double cc[3] = { 200.0, 300.0, 150.0 };
	double k[9], c[9], e;
	double complex want[6];
	poles_report r;
	int a, sorted = 1, i;

	model_init(&m, "one");
	model_add_segment(&m, "body", mass, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	diag3(k, kk[0], kk[1], kk[2]);
	diag3(c, cc[0], cc[1], cc[2]);
	set_kc(&m, 0, k, c);
	for (a = 0; a < 3; a++) {
		double w0 = sqrt(kk[a] / mass), z = cc[a] / (2 * sqrt(kk[a] * mass));

		want[2 * a] = -z * w0 + I * w0 * sqrt(1 - z * z);
		want[2 * a + 1] = conj(want[2 * a]);
	}
	tap_ok(poles_compute(&m, NULL, &r, NULL) == BD_OK, "single mass: ok");
	e = match(&r, want, 6);
	tap_ok(e < 1e-12, "single mass: -zeta w0 +- i w0 sqrt(1-zeta^2) on "
	    "each axis (rel %g)", e);
	for (i = 1; i < r.n; i++)
		if (fabs(r.im[i]) < fabs(r.im[i - 1]))
			sorted = 0;
	tap_ok(sorted, "eigenvalues sorted by |im|");
	tap_ok(r.stable && r.nunstable == 0, "damped single mass is stable");
	tap_ok(r.k_symmetric[0] && r.k_psd[0] && r.c_symmetric[0] &&
	    r.c_psd[0] && r.passive, "diagonal positive K and C are passive");

	/* the same mass isotropic: each pole three times */
	diag3(k, kk[0], kk[0], kk[0]);
	diag3(c, cc[0], cc[0], cc[0]);
	set_kc(&m, 0, k, c);
	for (a = 1; a < 3; a++) {
		want[2 * a] = want[0];
		want[2 * a + 1] = want[1];
	}
	poles_compute(&m, NULL, &r, NULL);
	e = match(&r, want, 6);
	tap_ok(e < 1e-7, "isotropic single mass: triple poles (rel %g)", e);

	/* negative stiffness on y: a real positive pole */
	diag3(k, kk[0], -kk[1], kk[2]);
	diag3(c, cc[0], cc[1], cc[2]);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(!r.stable && r.nunstable == 1, "negative stiffness: unstable, "
	    "one pole in the right half plane (%d)", r.nunstable);
	tap_ok(r.k_symmetric[0] && !r.k_psd[0] && !r.passive,
	    "negative stiffness: symmetric, not PSD, not passive");

	/* undamped: poles on the imaginary axis are not stable */
	diag3(k, kk[0], kk[1], kk[2]);
	diag3(c, 0, 0, 0);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(!r.stable && r.nunstable == 0 && r.nmarginal == 6,
	    "undamped: six marginal poles, not stable");

	/* overdamped and passive: the slow poles -k/c sit far below the
	 * eigenvalue solver's resolution, yet the model is stable by the
	 * passivity theorem */
	diag3(k, 1.0, 1.0, 1.0);
	diag3(c, 1e9, 1e9, 1e9);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(r.stable && r.certified && r.nmarginal == 3,
	    "overdamped passive: stable by the theorem (%d marginal)",
	    r.nmarginal);
	/* a growing mode beside a very stiff, very damped one: the stiff mode
	 * sets max|lambda| near 1e11 rad/s, which must not hide re = +10 */
	diag3(k, 1e4, -1e3, 1e4);
	diag3(c, 1e12, 1.0, 1.0);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(!r.stable && r.nunstable >= 1, "a slow growing mode is "
	    "unstable beside a 1e11 rad/s mode (%d unstable)", r.nunstable);
	diag3(k, 1.0, 1.0, 1.0);
	diag3(c, 1e9, 1e9, 1e9);
	set_kc(&m, 0, k, c);
	/* the same with an asymmetric K is not certified */
	k[1] = 0.5;
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(!r.stable && !r.certified, "asymmetric: no certificate");

	/* a free mass: zero eigenvalues are not stable */
	diag3(k, 0, 0, 0);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(!r.stable, "free mass: not stable");

	m.par[m.seg[0].mass].value = 0.0;
	tap_ok(poles_compute(&m, NULL, &r, NULL) == BD_ERR_SINGULAR,
	    "zero mass: BD_ERR_SINGULAR");
}

/* seat -k1,c1- m1 -k2,c2- m2 with C = alpha K on every axis: modes of
 * m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0 and poles
 * -alpha w^2 / 2 +- i w sqrt(1 - (alpha w / 2)^2). */
static void
test_two_mass(void)
{
	static model m;
	const double m1 = 10.0, m2 = 4.0, alpha = 0.002;
	const double k1[3] = { 3.0e4, 1.0e4, 6.0e4 }, k2[3] = { 2.0e4, 0.5e4, 3.0e4 };
	double k[9], c[9], e;
	double complex want[12];
	poles_report r;
	int a, s;

	model_init(&m, "two");
	model_add_segment(&m, "low", m1, NULL);
	model_add_segment(&m, "top", m2, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	model_add_connection(&m, 0, 1, NULL);
	diag3(k, k1[0], k1[1], k1[2]);
	diag3(c, alpha * k1[0], alpha * k1[1], alpha * k1[2]);
	set_kc(&m, 0, k, c);
	diag3(k, k2[0], k2[1], k2[2]);
	diag3(c, alpha * k2[0], alpha * k2[1], alpha * k2[2]);
	set_kc(&m, 1, k, c);
	for (a = 0; a < 3; a++) {
		double qa = m1 * m2, qb = -(m1 * k2[a] + m2 * (k1[a] + k2[a]));
		double qc = k1[a] * k2[a], disc = sqrt(qb * qb - 4 * qa * qc);

		for (s = 0; s < 2; s++) {
			double w2 = (-qb + (s ? disc : -disc)) / (2 * qa);
			double w = sqrt(w2), zr = alpha * w / 2;
			double complex p = -zr * w + I * w * sqrt(1 - zr * zr);

			want[4 * a + 2 * s] = p;
			want[4 * a + 2 * s + 1] = conj(p);
		}
	}
	tap_ok(poles_compute(&m, NULL, &r, NULL) == BD_OK && r.n == 12,
	    "two masses: 12 eigenvalues");
	e = match(&r, want, 12);
	tap_ok(e < 1e-10, "two masses: proportional damping closed form "
	    "(rel %g)", e);
	tap_ok(r.stable, "two masses: stable");
}

/* A vertical-only chain seat -k1,c1- m1 -k2,c2- m2 along z: x and y are
 * reached by no connection, so they are left out, named, and the verdict
 * is that of the z modes (the two-mass closed form of test_two_mass). */
static void
test_vertical(void)
{
	static model m;
	const double m1 = 10.0, m2 = 4.0, alpha = 0.002, k1 = 6.0e4, k2 = 3.0e4;
	double k[9], c[9], e, qa, qb, qc, disc;
	double complex want[4];
	poles_report r;
	int s, i, ok;

	model_init(&m, "vertical");
	model_add_segment(&m, "low", m1, NULL);
	model_add_segment(&m, "top", m2, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	model_add_connection(&m, 0, 1, NULL);
	diag3(k, 0, 0, k1);
	diag3(c, 0, 0, alpha * k1);
	set_kc(&m, 0, k, c);
	diag3(k, 0, 0, k2);
	diag3(c, 0, 0, alpha * k2);
	set_kc(&m, 1, k, c);
	qa = m1 * m2;
	qb = -(m1 * k2 + m2 * (k1 + k2));
	qc = k1 * k2;
	disc = sqrt(qb * qb - 4 * qa * qc);
	for (s = 0; s < 2; s++) {
		double w = sqrt((-qb + (s ? disc : -disc)) / (2 * qa));
		double zr = alpha * w / 2;

		want[2 * s] = -zr * w + I * w * sqrt(1 - zr * zr);
		want[2 * s + 1] = conj(want[2 * s]);
	}
	tap_ok(poles_compute(&m, NULL, &r, NULL) == BD_OK,
	    "vertical-only: ok");
	tap_ok(r.n == 4, "vertical-only: 4 eigenvalues, the z modes (%d)",
	    r.n);
	e = match(&r, want, 4);
	tap_ok(e < 1e-10, "vertical-only: the z modes' closed form (rel %g)", e);
	ok = r.nunconstrained == 4;
	for (i = 0; ok && i < 4; i++)
		ok = r.unconstrained[i] % 3 != AX_Z;
	tap_ok(ok, "vertical-only: x and y of both segments unconstrained "
	    "(%d)", r.nunconstrained);
	tap_ok(r.stable && r.certified && r.nunstable == 0 &&
	    r.nmarginal == 0, "vertical-only: stable");

	/* x reaches the lower segment alone: top.x is unconstrained */
	m.par[m.conn[0].k].value = 2.0e4;
	m.par[m.conn[0].c].value = 100.0;
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(r.n == 6 && r.nunconstrained == 3 && r.stable,
	    "x on connection 1 alone: 6 eigenvalues, 3 unconstrained, stable");
	ok = 0;
	for (i = 0; i < r.nunconstrained; i++)
		ok += r.unconstrained[i] == 3 * 1 + AX_X;
	tap_ok(ok == 1, "... among them top.x");

	/* an off-diagonal entry reaches both of its axes */
	m.par[m.conn[1].k + 3 * AX_Y + AX_Z].value = 1.0e3;
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(r.nunconstrained == 1 && r.unconstrained[0] == 3 * 1 + AX_X &&
	    !r.stable && r.nmarginal > 0, "K2[y,z] reaches y of both ends, "
	    "which nothing holds: not stable (%d marginal)", r.nmarginal);

	/* nothing connected: no eigenvalue, not stable */
	for (i = 0; i < m.np; i++)
		if (m.par[i].kind == PAR_K || m.par[i].kind == PAR_C)
			m.par[i].value = 0.0;
	tap_ok(poles_compute(&m, NULL, &r, NULL) == BD_OK && r.n == 0 &&
	    r.nunconstrained == 6 && !r.stable, "nothing connected: every "
	    "coordinate unconstrained, not stable");
}

/* Symmetry and definiteness flags of single connections. */
static void
test_flags(void)
{
	static model m;
	double k[9] = { 4e4, 1e3, 0, 1e3, 3e4, 0, 0, 0, 2e4 };
	double c[9] = { 300, 50, 0, -50, 300, 0, 0, 0, 300 };
	poles_report r;

	model_init(&m, "flags");
	model_add_segment(&m, "body", 5.0, NULL);
	model_add_connection(&m, MODEL_SEAT, 0, NULL);
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(r.k_symmetric[0] && r.k_psd[0], "symmetric positive K flagged");
	tap_ok(!r.c_symmetric[0] && r.c_psd[0] && !r.passive,
	    "skew part in C: not symmetric, symmetric part PSD, not passive");
	/* symmetric but indefinite: eigenvalues 4e4 +- 5e4 */
	k[1] = k[3] = 5e4;
	k[4] = 4e4;
	set_kc(&m, 0, k, c);
	poles_compute(&m, NULL, &r, NULL);
	tap_ok(r.k_symmetric[0] && !r.k_psd[0], "indefinite K: not PSD");
	tap_close(r.n, 6, 0, "six eigenvalues for one segment");
}

/* The paper's 15-DoF model with every K and C entry set to a fixed
 * pseudo-random value (diagonal K 1e4 to 1e5 N/m, C 100 to 1000 N s/m,
 * off-diagonal entries up to a tenth of that, not symmetric): the
 * eigenvalues
 * alone (eig_hqr) agree with those that come with the vectors (dgeev),
 * and the derivatives of each eigenvalue from the pencil's null vectors
 * (poles_mode_sensitivity) with those from the state matrix's
 * eigenvectors.  uncouple 1 sets every off-diagonal entry to 0 (the
 * eigenvalues alone then come from three blocks, one an axis), 2 those
 * that join y to x or z (two blocks: x and z together, y alone). */
static void
mode_sensitivity(int uncouple, const char *what)
{
	static model m;
	static double p[MODEL_MAX_PARAM], dre[POLES_MAX * MODEL_MAX_PARAM];
	static double dim[POLES_MAX * MODEL_MAX_PARAM];
	double re[POLES_MAX], im[POLES_MAX], re2[POLES_MAX], im2[POLES_MAX];
	double r1[MODEL_MAX_PARAM], i1[MODEL_MAX_PARAM], ev = 0.0, dv = 0.0;
	double big = 0.0;
	unsigned s = 12345;
	int i, j, k, n, ok = 1;

	model_paper15(&m);
	model_get_values(&m, p);
	for (i = 0; i < m.nconn; i++)
		for (j = 0; j < 9; j++) {
			double u1, u2;

			s = s * 1103515245u + 12345u;
			u1 = ((s >> 8) % 2001) / 1000.0 - 1.0;
			s = s * 1103515245u + 12345u;
			u2 = ((s >> 8) % 2001) / 1000.0 - 1.0;
			p[m.conn[i].k + j] = j % 4 == 0 ? 5.5e4 + 4.5e4 * u1 :
			    1e4 * u1;
			p[m.conn[i].c + j] = j % 4 == 0 ? 550.0 + 450.0 * u2 :
			    100.0 * u2;
			/* entries 1, 3, 5, 7 join y to another axis */
			if ((uncouple == 1 && j % 4 != 0) ||
			    (uncouple == 2 && j % 2 == 1))
				p[m.conn[i].k + j] = p[m.conn[i].c + j] = 0.0;
		}
	n = 6 * m.nseg;
	ok = poles_sensitivity(&m, p, re2, im2, NULL, NULL) == BD_OK &&
	    poles_sensitivity(&m, p, re, im, dre, dim) == BD_OK;
	tap_ok(ok, "%s: eigenvalues with and without vectors", what);
	for (k = 0; ok && k < n; k++) {
		double best = HUGE_VAL, sc = 0.0, d = 0.0;

		big = fmax(big, hypot(re[k], im[k]));
		for (j = 0; j < n; j++)	/* the same set, in any order */
			best = fmin(best, hypot(re[k] - re2[j], im[k] - im2[j]));
		ev = fmax(ev, best);
		if (poles_mode_sensitivity(&m, p, re[k], im[k], r1, i1) != BD_OK) {
			ok = 0;
			break;
		}
		for (j = 0; j < m.np; j++) {
			sc = fmax(sc, fabs(dre[k * m.np + j]) +
			    fabs(dim[k * m.np + j]));
			d = fmax(d, fabs(dre[k * m.np + j] - r1[j]) +
			    fabs(dim[k * m.np + j] - i1[j]));
		}
		dv = fmax(dv, d / sc);
	}
	tap_ok(ok && ev <= 1e-12 * big, "%s: eigenvalues alone agree with "
	    "dgeev's (%g of max |lambda|)", what, ev / big);
	tap_ok(ok && dv < 1e-9, "%s: each eigenvalue's derivatives from the "
	    "pencil agree with the eigenvectors' (rel %g)", what, dv);
}

static void
test_mode_sensitivity(void)
{
	mode_sensitivity(0, "perturbed 15-DoF");
	mode_sensitivity(1, "perturbed 15-DoF, diagonal");
	mode_sensitivity(2, "perturbed 15-DoF, y uncoupled");
}

int
main(void)
{
	test_single();
	test_two_mass();
	test_vertical();
	test_flags();
	test_mode_sensitivity();
	return tap_done();
}
