/* unit_refine.c - the Ceres wrapper on problems with known answers. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "refine.h"
#include "tap.h"

#define MAXM 40
#define MAXN 4

/* r = A x - b, or a fit of data (t, y) by one of the models below. */
typedef struct problem {
	int kind, m, n;
	double A[MAXM][MAXN], b[MAXM];
	double t[MAXM], y[MAXM];
	double limit;		/* kind 4: x[0] > limit is infeasible */
	int bad_calls;		/* calls where the callback refused */
	int stops_at;		/* progress: set *stop at this iteration */
	volatile sig_atomic_t *stop;
} problem;

enum { LINEAR, EXPFIT, LINEFIT, SUMFIT, WALL };

static int
residuals(const double *x, double *r, double *jac, void *ctx)
{
	problem *p = ctx;
	int i, j, n = p->n;
	double e;

	if (p->kind == WALL && x[0] > p->limit) {
		p->bad_calls++;
		return 1;
	}
	for (i = 0; i < p->m; i++) {
		switch (p->kind) {
		case LINEAR:
		case WALL:
			r[i] = -p->b[i];
			for (j = 0; j < n; j++) {
				r[i] += p->A[i][j] * x[j];
				if (jac)
					jac[i * n + j] = p->A[i][j];
			}
			break;
		case EXPFIT:	/* y = a exp(b t) */
			e = exp(x[1] * p->t[i]);
			r[i] = x[0] * e - p->y[i];
			if (jac) {
				jac[i * n] = e;
				jac[i * n + 1] = x[0] * p->t[i] * e;
			}
			break;
		case LINEFIT:	/* y = a + b t */
			r[i] = x[0] + x[1] * p->t[i] - p->y[i];
			if (jac) {
				jac[i * n] = 1.0;
				jac[i * n + 1] = p->t[i];
			}
			break;
		case SUMFIT:	/* y = (a + b) t: only a + b is identifiable */
			r[i] = (x[0] + x[1]) * p->t[i] - p->y[i];
			if (jac) {
				jac[i * n] = p->t[i];
				jac[i * n + 1] = p->t[i];
			}
			break;
		}
	}
	return 0;
}

static double
half_ssq(problem *p, const double *x)
{
	double r[MAXM], s = 0.0;
	int i;

	residuals(x, r, NULL, p);
	for (i = 0; i < p->m; i++)
		s += r[i] * r[i];
	return 0.5 * s;
}

/* Solves the n x n system M z = v in place by Gauss-Jordan elimination
 * with partial pivoting (the test's own reference). */
static void
gauss(int n, double M[MAXN][MAXN], double *v)
{
	int i, j, k, piv;
	double t;

	for (k = 0; k < n; k++) {
		piv = k;
		for (i = k + 1; i < n; i++)
			if (fabs(M[i][k]) > fabs(M[piv][k]))
				piv = i;
		for (j = 0; j < n; j++) {
			t = M[k][j];
			M[k][j] = M[piv][j];
			M[piv][j] = t;
		}
		t = v[k];
		v[k] = v[piv];
		v[piv] = t;
		for (i = 0; i < n; i++) {
			if (i == k)
				continue;
			t = M[i][k] / M[k][k];
			for (j = 0; j < n; j++)
				M[i][j] -= t * M[k][j];
			v[i] -= t * v[k];
		}
	}
	for (i = 0; i < n; i++)
		v[i] /= M[i][i];
}

/* A^T A and A^T b of a linear problem. */
static void
normal_equations(const problem *p, double N[MAXN][MAXN], double *v)
{
	int i, j, k;

	for (j = 0; j < p->n; j++) {
		v[j] = 0.0;
		for (k = 0; k < p->n; k++)
			N[j][k] = 0.0;
		for (i = 0; i < p->m; i++) {
			v[j] += p->A[i][j] * p->b[i];
			for (k = 0; k < p->n; k++)
				N[j][k] += p->A[i][j] * p->A[i][k];
		}
	}
}

static void
make_linear(problem *p)
{
	int i, j;

	memset(p, 0, sizeof *p);
	p->kind = LINEAR;
	p->m = 12;
	p->n = 3;
	for (i = 0; i < p->m; i++) {
		for (j = 0; j < p->n; j++)
			p->A[i][j] = sin(1.0 + i * 1.7 + j * 0.9) +
			    (i == j ? 2.0 : 0.0);
		p->b[i] = cos(0.3 * i) + 0.1 * i;
	}
}

static void
test_linear(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double N[MAXN][MAXN], v[MAXN], x[MAXN] = { 0 }, err = 0.0, cerr = 0.0;
	double e[MAXN], inv, tol, y[MAXN] = { 0.5, -1.5, 2.0 };
	int rc, i, j, k;

	make_linear(&p);
	normal_equations(&p, N, v);
	gauss(3, N, v);
	o.want_covariance = 1;
	o.function_tol = o.parameter_tol = 1e-16;	/* to rounding */
	rc = refine_solve(&o, 3, x, NULL, NULL, p.m, residuals, &p, &s);
	for (j = 0; j < 3; j++)
		err = fmax(err, fabs(x[j] - v[j]));
	/* With residuals left, the solver compares costs, which cannot
	 * tell x from v once 0.5 d^T N d (d = x - v) is below the rounding
	 * of the cost, 16 eps cost(v) say: |d|^2 <= 2 * that * |N^-1|. */
	inv = 0.0;
	for (k = 0; k < 3; k++) {
		normal_equations(&p, N, e);
		for (j = 0; j < 3; j++)
			e[j] = j == k;
		gauss(3, N, e);
		for (j = 0; j < 3; j++)
			inv += e[j] * e[j];
	}
	tol = sqrt(2.0 * 16.0 * DBL_EPSILON * half_ssq(&p, v) * sqrt(inv));
	tap_ok(rc == BD_OK && s.converged && err <= tol,
	    "linear least squares matches the normal equations (%.2g <= "
	    "%.2g)", err, tol);
	tap_ok(s.final_cost <= half_ssq(&p, v) * (1.0 + 16.0 * DBL_EPSILON),
	    "and its cost is the least");
	tap_close(s.final_cost, half_ssq(&p, x), 1e-12,
	    "final cost is 0.5 sum r^2 at the returned x");
	tap_close(s.final_ssq, 2.0 * s.final_cost, 1e-12,
	    "final_ssq is sum r^2");
	tap_close(s.initial_cost, half_ssq(&p, (double[MAXN]){ 0 }), 1e-12,
	    "initial cost at the start");

	/* Covariance: column k of (A^T A)^-1. */
	for (k = 0; k < 3 && s.have_covariance; k++) {
		normal_equations(&p, N, v);
		for (j = 0; j < 3; j++)
			e[j] = j == k;
		gauss(3, N, e);
		for (j = 0; j < 3; j++)
			cerr = fmax(cerr, fabs(s.covariance[j * 3 + k] - e[j]) /
			    fabs(e[k]));
	}
	tap_ok(s.have_covariance && cerr < 1e-9 && s.rank == 3 &&
	    s.nnull == 0, "covariance is (A^T A)^-1, full rank (%.2g)", cerr);
	refine_summary_free(&s);

	/* A consistent system b = A y: zero residual, exact solution. */
	for (i = 0; i < p.m; i++)
		for (p.b[i] = 0.0, j = 0; j < 3; j++)
			p.b[i] += p.A[i][j] * y[j];
	x[0] = x[1] = x[2] = 0.0;
	rc = refine_solve(&o, 3, x, NULL, NULL, p.m, residuals, &p, &s);
	err = fmax(fabs(x[0] - y[0]), fmax(fabs(x[1] - y[1]),
	    fabs(x[2] - y[2])));
	tap_ok(rc == BD_OK && err < 1e-13,
	    "consistent linear system solved to rounding (%.2g)", err);
	refine_summary_free(&s);
}

/* A two-parameter fit to m points t = 0, dt, 2 dt ...; y is left 0. */
static void
make_data(problem *p, int kind, int m, double dt)
{
	int i;

	memset(p, 0, sizeof *p);
	p->kind = kind;
	p->m = m;
	p->n = 2;
	for (i = 0; i < m; i++)
		p->t[i] = dt * i;
}

/* r = x - 3, but the callback refuses x > 1.5. */
static void
make_wall(problem *p)
{
	memset(p, 0, sizeof *p);
	p->kind = WALL;
	p->m = p->n = 1;
	p->A[0][0] = 1.0;
	p->b[0] = 3.0;
	p->limit = 1.5;
}

static void
make_exp(problem *p, double noise)
{
	int i;

	make_data(p, EXPFIT, 20, 0.15);
	for (i = 0; i < p->m; i++) {
		p->y[i] = 2.5 * exp(-1.3 * p->t[i]) +
		    noise * sin(7.0 * i + 0.5);
	}
}

static void
test_exp(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double x[2] = { 1.0, 0.0 };
	int rc;

	make_exp(&p, 0.0);
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && fabs(x[0] - 2.5) < 1e-8 &&
	    fabs(x[1] + 1.3) < 1e-8, "exponential fit recovers a = %.10g, "
	    "b = %.10g", x[0], x[1]);
	tap_ok(s.final_cost < 1e-20 && s.iterations > 0 &&
	    s.initial_cost > s.final_cost, "noise-free fit: cost %.3g after "
	    "%d iterations", s.final_cost, s.iterations);
	refine_summary_free(&s);

	make_exp(&p, 0.05);
	x[0] = 1.0;
	x[1] = 0.0;
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && s.final_cost > 1e-4,
	    "noisy exponential fit converges");
	tap_close(s.final_cost, half_ssq(&p, x), 1e-12,
	    "noisy fit: final cost equals the callback at x");
	refine_summary_free(&s);
}

static void
test_bounds(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double x[2] = { 0.0, 0.0 }, lo[2] = { -1.0, -1.0 };
	double hi[2] = { 1.0, HUGE_VAL };
	int rc;

	/* r = x - (3, -2): the box [-1, 1] x [-1, inf) holds x = (1, -1). */
	memset(&p, 0, sizeof p);
	p.kind = LINEAR;
	p.m = p.n = 2;
	p.A[0][0] = p.A[1][1] = 1.0;
	p.b[0] = 3.0;
	p.b[1] = -2.0;
	rc = refine_solve(&o, 2, x, lo, hi, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && x[0] == 1.0 && x[1] == -1.0,
	    "optimum outside the box ends on the bounds (%.17g, %.17g)",
	    x[0], x[1]);
	tap_close(s.final_cost, 0.5 * (4.0 + 1.0), 1e-12,
	    "cost on the bounds");
	refine_summary_free(&s);

	/* A start outside the box is clipped in: it starts at (1, -1). */
	x[0] = 5.0;
	x[1] = -7.0;
	p.b[0] = 0.5;
	p.b[1] = -0.25;
	rc = refine_solve(&o, 2, x, lo, hi, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && fabs(x[0] - 0.5) < 1e-10 &&
	    fabs(x[1] + 0.25) < 1e-10, "inner optimum from a start outside");
	tap_close(s.initial_cost, 0.5 * (0.25 + 0.5625), 1e-14,
	    "the start was clipped into the box");
	refine_summary_free(&s);

	lo[0] = 2.0;
	rc = refine_solve(&o, 2, x, lo, hi, p.m, residuals, &p, &s);
	tap_ok(rc == BD_ERR_INVAL, "lo > hi refused: %s", s.message);
	refine_summary_free(&s);
}

static void
test_infeasible(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double x[1] = { 0.0 };
	int rc;

	make_wall(&p);
	rc = refine_solve(&o, 1, x, NULL, NULL, 1, residuals, &p, &s);
	tap_ok(rc == BD_OK && p.bad_calls > 0 && x[0] <= 1.5 && x[0] > 1.0,
	    "infeasible steps are rejected: x = %.6g after %d refusals",
	    x[0], p.bad_calls);
	tap_close(s.final_cost, half_ssq(&p, x), 1e-12,
	    "the result is a feasible point with the reported cost");
	refine_summary_free(&s);

	x[0] = 2.0;
	rc = refine_solve(&o, 1, x, NULL, NULL, 1, residuals, &p, &s);
	tap_ok(rc == BD_ERR_INVAL && strstr(s.message, "infeasible") != NULL,
	    "an infeasible start is refused: %s", s.message);
	refine_summary_free(&s);
}

static void
make_line(problem *p)
{
	int i;

	make_data(p, LINEFIT, 11, 0.5);
	for (i = 0; i < p->m; i++) {
		p->y[i] = 1.0 + 2.0 * p->t[i] + 0.01 * sin(3.0 * i);
	}
	p->y[p->m - 1] += 20.0;	/* one outlier at the largest t */
}

static void
test_loss(void)
{
	problem p;
	refine_options o = refine_default_options();
	double xl[2] = { 0, 0 }, xh[2] = { 0, 0 }, xc[2] = { 0, 0 };
	double el, eh, ec;
	int r1, r2, r3;

	make_line(&p);
	r1 = refine_solve(&o, 2, xl, NULL, NULL, p.m, residuals, &p, NULL);
	o.loss_scale = 0.1;
	o.loss = REFINE_LOSS_HUBER;
	r2 = refine_solve(&o, 2, xh, NULL, NULL, p.m, residuals, &p, NULL);
	o.loss = REFINE_LOSS_CAUCHY;
	r3 = refine_solve(&o, 2, xc, NULL, NULL, p.m, residuals, &p, NULL);
	el = hypot(xl[0] - 1.0, xl[1] - 2.0);
	eh = hypot(xh[0] - 1.0, xh[1] - 2.0);
	ec = hypot(xc[0] - 1.0, xc[1] - 2.0);
	tap_ok(r1 == BD_OK && r2 == BD_OK && r3 == BD_OK,
	    "line fits with and without loss");
	tap_ok(xl[1] > 2.5 && xh[1] < xl[1] && xc[1] < xl[1],
	    "the outlier pulls the plain slope up (%.4g); Huber (%.4g) and "
	    "Cauchy (%.4g) less", xl[1], xh[1], xc[1]);
	tap_ok(eh < 0.5 * el && ec < 0.5 * el && ec < 0.05,
	    "robust fits are nearer the true line: plain %.3g, Huber %.3g, "
	    "Cauchy %.3g", el, eh, ec);
}

static void
test_rank(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double x[2] = { 0.0, 0.0 }, *v, dot, c0, c1;
	int i, rc;

	make_data(&p, SUMFIT, 8, 1.0);
	for (i = 0; i < p.m; i++) {
		p.y[i] = 3.0 * p.t[i] + 0.1 * cos(i);
	}
	o.want_covariance = 1;
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && s.rank == 1 && s.nnull == 1,
	    "x1 + x2 only: rank 1 of 2 (%s)", s.message);
	v = s.null_space;
	dot = v ? (v[0] - v[1]) / sqrt(2.0) : 0.0;
	tap_ok(v && fabs(fabs(dot) - 1.0) < 1e-10 && v[0] > 0.0,
	    "null direction (1, -1)/sqrt2: (%.6f, %.6f)", v ? v[0] : 0,
	    v ? v[1] : 0);
	tap_ok(s.singular_values && s.singular_values[1] <=
	    1e-7 * s.singular_values[0], "second singular value ~ 0");
	/* The pseudo-inverse maps the null direction to zero. */
	if (s.have_covariance) {
		c0 = s.covariance[0] - s.covariance[1];
		c1 = s.covariance[2] - s.covariance[3];
	} else
		c0 = c1 = 1.0;
	tap_ok(s.have_covariance && fabs(c0) < 1e-10 * s.covariance[0] &&
	    fabs(c1) < 1e-10 * s.covariance[0],
	    "covariance of a rank-deficient problem is the pseudo-inverse");
	refine_summary_free(&s);
}

static void
test_analysis(void)
{
	/* [3 0 0; 0 0 4] (2 x 3): singular values 4, 3, 0; null e2. */
	double J[6] = { 3, 0, 0, 0, 0, 4 }, sv[3], ns[9];
	double K[6] = { 1, 1, 0, 2, 2, 0 };
	int rank, nnull, rc;

	rc = refine_jacobian_analysis(2, 3, J, 1e-7, sv, &rank, ns, &nnull);
	tap_ok(rc == BD_OK && sv[0] == 4.0 && sv[1] == 3.0 && sv[2] == 0.0 &&
	    rank == 2 && nnull == 1, "singular values of a wide matrix");
	tap_ok(fabs(ns[1] - 1.0) < 1e-14 && fabs(ns[0]) < 1e-14 &&
	    fabs(ns[2]) < 1e-14, "its null vector is e2");

	/* Rows (1 1 0) and (2 2 0): sv sqrt(10), 0, 0; nulls span e3 and
	 * (1, -1, 0)/sqrt2. */
	rc = refine_jacobian_analysis(2, 3, K, 1e-7, sv, &rank, ns, &nnull);
	tap_ok(rc == BD_OK && rank == 1 && nnull == 2 &&
	    fabs(sv[0] - sqrt(10.0)) < 1e-14, "rank 1 matrix");
	tap_ok(fabs(ns[0] + ns[1]) < 1e-12 && fabs(ns[3] + ns[4]) < 1e-12 &&
	    fabs(ns[0] * ns[3] + ns[1] * ns[4] + ns[2] * ns[5]) < 1e-12,
	    "two orthogonal null vectors with x1 = -x2");
	J[0] = NAN;
	tap_ok(refine_jacobian_analysis(2, 3, J, 1e-7, sv, &rank, ns,
	    &nnull) == BD_ERR_INVAL, "non-finite Jacobian refused");
}

static int
progress(int iteration, double cost, void *ctx)
{
	problem *p = ctx;

	if (iteration >= p->stops_at)
		*p->stop = 1;
	return 0;
}

static void
test_stop(void)
{
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	volatile sig_atomic_t stop = 0;
	double x[2] = { 1.0, 0.0 };
	int rc;

	make_exp(&p, 0.0);
	p.stops_at = 1;
	p.stop = &stop;
	o.stop = &stop;
	o.progress = progress;
	o.progress_ctx = &p;
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	tap_ok(rc == BD_ERR_INTERRUPTED && s.status == rc &&
	    s.iterations == 1, "stop flag ends the solve after iteration 1");
	tap_ok(s.final_cost < s.initial_cost &&
	    fabs(s.final_cost - half_ssq(&p, x)) <= 1e-12 * s.final_cost,
	    "an interrupted solve returns its current point");
	refine_summary_free(&s);

	o = refine_default_options();
	o.max_iter = 2;
	x[0] = 1.0;
	x[1] = 0.0;
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	tap_ok(rc == BD_OK && !s.converged && s.iterations == 2,
	    "max_iter: usable result, not converged (%s)", s.message);
	refine_summary_free(&s);
}

/* Runs every kind of solve with stdout and stderr sent to a file and
 * checks that the file stays empty. */
static void
test_silence(void)
{
	char path[] = "/tmp/biodyn-refine-XXXXXX";
	int fd = mkstemp(path), out = dup(1), err = dup(2), rc;
	problem p;
	refine_options o = refine_default_options();
	refine_summary s;
	double x[2] = { 0.0, 0.0 };
	off_t size;

	fflush(stdout);
	fflush(stderr);
	dup2(fd, 1);
	dup2(fd, 2);

	o.function_tol = -1.0;	/* Ceres logs invalid options as errors */
	make_exp(&p, 0.0);
	rc = refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	refine_summary_free(&s);
	o = refine_default_options();
	o.want_covariance = 1;
	make_data(&p, SUMFIT, 3, 1.0);
	refine_solve(&o, 2, x, NULL, NULL, p.m, residuals, &p, &s);
	refine_summary_free(&s);
	make_wall(&p);
	x[0] = 0.0;
	refine_solve(&o, 1, x, NULL, NULL, 1, residuals, &p, &s);
	refine_summary_free(&s);

	fflush(stdout);
	fflush(stderr);
	dup2(out, 1);
	dup2(err, 2);
	close(out);
	close(err);
	size = lseek(fd, 0, SEEK_END);
	close(fd);
	unlink(path);
	tap_ok(rc == BD_ERR_SOLVER, "invalid Ceres options: solver error");
	tap_ok(size == 0, "nothing printed on stdout or stderr (%ld bytes)",
	    (long)size);
}

int
main(void)
{
	test_linear();
	test_exp();
	test_bounds();
	test_infeasible();
	test_loss();
	test_rank();
	test_analysis();
	test_stop();
	test_silence();
	return tap_done();
}
