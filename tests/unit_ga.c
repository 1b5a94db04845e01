/* unit_ga.c - the genetic algorithm on closed-form test functions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "ga.h"
#include "tap.h"

#define MAXN 8

/* A test problem: its box, its optimum and what the GA asked for. */
typedef struct problem {
	int n;
	double lo[MAXN], hi[MAXN], c[MAXN];
	int kind;		/* 0 sphere around c, 1 Rosenbrock, 2 log */
	int outside;		/* evaluations outside [lo, hi] */
	int nan_below;		/* return NAN when x[0] < 0 */
	int max_thread;
	double fmin;		/* smallest value handed back */
	long calls;
} problem;

static double
objective(const double *x, void *ctx, int thread)
{
	problem *p = ctx;
	double f = 0.0, a, b;
	int i, bad = 0;

	for (i = 0; i < p->n; i++)
		if (!(x[i] >= p->lo[i] && x[i] <= p->hi[i]))
			bad = 1;
	if (p->kind == 0) {
		for (i = 0; i < p->n; i++)
			f += (x[i] - p->c[i]) * (x[i] - p->c[i]);
	} else if (p->kind == 1) {
		for (i = 0; i + 1 < p->n; i++) {
			a = x[i + 1] - x[i] * x[i];
			b = 1.0 - x[i];
			f += 100.0 * a * a + b * b;
		}
	} else {
		/* Relative errors, so 3e5 and 2 weigh alike. */
		for (i = 0; i < p->n; i++)
			f += (x[i] / p->c[i] - 1.0) * (x[i] / p->c[i] - 1.0);
	}
	if (p->nan_below && x[0] < 0.0)
		f = NAN;
#pragma omp critical
	{
		p->outside += bad;
		if (thread > p->max_thread)
			p->max_thread = thread;
		if (f < p->fmin)
			p->fmin = f;
		p->calls++;
	}
	return f;
}

static void
problem_box(problem *p, int n, int kind, double lo, double hi)
{
	int i;

	memset(p, 0, sizeof *p);
	p->n = n;
	p->kind = kind;
	p->fmin = HUGE_VAL;
	for (i = 0; i < n; i++) {
		p->lo[i] = lo;
		p->hi[i] = hi;
	}
}

/* Runs the GA from x0 = 0 (clipped) and leaves the best in x, *f. */
static int
run(problem *p, const ga_options *o, const int *scale, const double *x0,
    double *x, double *f)
{
	ga_workspace *w = ga_alloc(p->n, o);
	double zero[MAXN] = { 0 };
	int rc;

	if (w == NULL)
		return BD_ERR_NOMEM;
	rc = ga_init(w, x0 ? x0 : zero, p->lo, p->hi, scale, objective, p);
	if (rc == BD_OK)
		rc = ga_run(w, NULL, NULL, NULL);
	ga_best(w, x, f);
	ga_free(w);
	return rc;
}

static int
stop_at_5(const ga_progress *pr, void *ctx)
{
	volatile sig_atomic_t *stop = ctx;

	if (pr->generation == 5)
		*stop = 1;
	return 0;
}

static int
count_calls(const ga_progress *pr, void *ctx)
{
	long *last = ctx;

	*last = pr->evaluations;
	return 0;
}

static void
test_sphere(void)
{
	problem p;
	ga_options o = ga_default_options();
	double x[MAXN], f, c[] = { 1.5, -2.0, 0.3, 3.0 }, err = 0.0;
	int i, rc;

	problem_box(&p, 4, 0, -5.0, 5.0);
	memcpy(p.c, c, sizeof c);
	rc = run(&p, &o, NULL, NULL, x, &f);
	for (i = 0; i < 4; i++)
		err = fmax(err, fabs(x[i] - c[i]));
	tap_ok(rc == BD_OK && f < 1e-4 && err < 1e-2,
	    "shifted sphere in 4 dims: f %.3g, max |x - c| %.3g", f, err);
	tap_ok(p.outside == 0, "sphere: every point evaluated is in the box");
	tap_ok(f == p.fmin, "ga_best is the smallest value ever returned");
	tap_ok(p.calls == o.pop + (long)o.gens * (o.pop - o.elite),
	    "evaluations: pop + gens * (pop - elite)");
}

static void
test_rosenbrock(void)
{
	problem p;
	ga_options o = ga_default_options();
	double x[MAXN], f;
	int rc;

	problem_box(&p, 2, 1, -2.0, 2.0);
	o.gens = 600;
	rc = run(&p, &o, NULL, NULL, x, &f);
	tap_ok(rc == BD_OK && f < 1e-3 && fabs(x[0] - 1.0) < 0.05 &&
	    fabs(x[1] - 1.0) < 0.1, "Rosenbrock in 2 dims: f %.3g at "
	    "(%.4f, %.4f)", f, x[0], x[1]);

	problem_box(&p, 3, 1, -2.0, 2.0);
	o.gens = 1500;
	o.pop = 80;
	o.crossover = GA_CROSS_BLX;
	o.mutation = GA_MUT_GAUSSIAN;
	o.mutation_sigma = 0.02;
	rc = run(&p, &o, NULL, NULL, x, &f);
	tap_ok(rc == BD_OK && f < 1e-2 && p.outside == 0,
	    "Rosenbrock in 3 dims, BLX and gaussian: f %.3g", f);
}

static void
test_bounds(void)
{
	problem p;
	ga_options o = ga_default_options();
	double x[MAXN], f;
	double lo[] = { 0.0, -1.0, 2.0 }, hi[] = { 1.0, 1.0, 2.0 };
	double c[] = { 3.0, -4.0, 7.0 };
	int rc;

	problem_box(&p, 3, 0, 0.0, 0.0);
	memcpy(p.lo, lo, sizeof lo);
	memcpy(p.hi, hi, sizeof hi);
	memcpy(p.c, c, sizeof c);
	o.mutation = GA_MUT_GAUSSIAN;
	o.mutation_sigma = 0.5;	/* large steps leave the box often */
	o.crossover = GA_CROSS_BLX;
	rc = run(&p, &o, NULL, NULL, x, &f);
	tap_ok(rc == BD_OK && p.outside == 0,
	    "BLX and wide gaussian steps stay in the box (%ld calls)",
	    p.calls);
	tap_ok(fabs(x[0] - 1.0) < 1e-3 && fabs(x[1] + 1.0) < 1e-3 &&
	    x[2] == 2.0, "optimum outside the box ends on the bounds");

	/* Infinite bounds: the search box comes from x0 (ga.h). */
	problem_box(&p, 2, 0, -HUGE_VAL, HUGE_VAL);
	p.lo[1] = 0.0;
	p.c[0] = 2.5;
	p.c[1] = 1.5;
	{
		double x0[] = { 2.0, 1.0 };

		rc = run(&p, NULL, NULL, x0, x, &f);
	}
	tap_ok(rc == BD_OK && p.outside == 0 && fabs(x[0] - 2.5) < 1e-2 &&
	    fabs(x[1] - 1.5) < 1e-2, "infinite bounds, linear: (%.4f, %.4f)",
	    x[0], x[1]);

	problem_box(&p, 2, 0, 0.0, 1.0);
	p.nan_below = 1;
	p.lo[0] = -1.0;
	p.c[0] = -0.5;		/* better values lie where f is NAN */
	p.c[1] = 0.5;
	rc = run(&p, NULL, NULL, NULL, x, &f);
	tap_ok(rc == BD_OK && isfinite(f) && x[0] >= 0.0 && x[0] < 1e-3,
	    "NAN counts as infeasible: f %.3g at x0 = %.3g", f, x[0]);
}

static void
test_threads(void)
{
	problem p1, p2, p3;
	ga_options o = ga_default_options();
	double x1[MAXN], x2[MAXN], x3[MAXN], f1, f2, f3;
	double c[] = { 0.1, 0.2, -0.3, 0.4, 0.5 };

	problem_box(&p1, 5, 0, -1.0, 1.0);
	memcpy(p1.c, c, sizeof c);
	p2 = p1;
	p3 = p1;
	o.gens = 30;
	o.seed = 42;
	o.threads = 1;
	run(&p1, &o, NULL, NULL, x1, &f1);
	o.threads = 2;
	run(&p2, &o, NULL, NULL, x2, &f2);
	tap_ok(f1 == f2 && memcmp(x1, x2, sizeof(double) * 5) == 0,
	    "same seed, 1 and 2 threads: bit-identical best");
#ifdef _OPENMP
	tap_ok(p1.max_thread == 0 && p2.max_thread == 1,
	    "threads=2 does use two threads");
#endif
	o.seed = 43;
	run(&p3, &o, NULL, NULL, x3, &f3);
	tap_ok(f3 != f1 && memcmp(x1, x3, sizeof(double) * 5) != 0,
	    "another seed gives another result");
}

static void
test_stop(void)
{
	problem p;
	ga_options o = ga_default_options();
	volatile sig_atomic_t stop = 0;
	ga_workspace *w;
	double x[MAXN], f, x0[] = { 0.0, 0.0, 0.0 };
	long evals = 0;
	int rc;

	problem_box(&p, 3, 1, -2.0, 2.0);
	w = ga_alloc(3, &o);
	ga_init(w, x0, p.lo, p.hi, NULL, objective, &p);
	rc = ga_run(w, stop_at_5, (void *)&stop, &stop);
	ga_best(w, x, &f);
	tap_ok(rc == BD_ERR_INTERRUPTED && ga_generation(w) == 5 &&
	    ga_stop_reason(w) == GA_STOP_USER,
	    "stop flag from the progress callback interrupts after gen 5");
	tap_ok(f == p.fmin && f == objective(x, &p, 0),
	    "interrupted run keeps the best point and its value");

	p.calls = 0;
	ga_init(w, x0, p.lo, p.hi, NULL, objective, &p);
	rc = ga_run(w, count_calls, &evals, NULL);
	tap_ok(rc == BD_OK && ga_stop_reason(w) == GA_STOP_GENS &&
	    evals == p.calls && ga_generation(w) == o.gens,
	    "progress reports the evaluations");
	ga_free(w);

	o.target = 0.5;
	w = ga_alloc(3, &o);
	ga_init(w, x0, p.lo, p.hi, NULL, objective, &p);
	rc = ga_run(w, NULL, NULL, NULL);
	ga_best(w, x, &f);
	tap_ok(rc == BD_OK && ga_stop_reason(w) == GA_STOP_TARGET &&
	    f <= 0.5 && ga_generation(w) < o.gens, "stops on the target");
	ga_free(w);
}

static void
test_log(void)
{
	problem p;
	ga_options o = ga_default_options();
	ga_workspace *w;
	double x[MAXN], f, x0[] = { 1e3, 5.0 }, u, xref;
	int scale[] = { GA_SCALE_LOG, GA_SCALE_LINEAR }, rc;

	problem_box(&p, 2, 2, 0.0, 1e7);
	p.hi[1] = 10.0;
	p.c[0] = 3e5;
	p.c[1] = 2.0;
	rc = run(&p, &o, scale, x0, x, &f);
	tap_ok(rc == BD_OK && p.outside == 0 && fabs(x[0] / 3e5 - 1.0) < 1e-3,
	    "log scale finds 3e5 in [0, 1e7]: %.6g", x[0]);

	/* x_ref = M * 10^-decades with M = |x0| = 1e3: the bound 1e7 does
	 * not coarsen the search near the start. */
	w = ga_alloc(2, &o);
	ga_init(w, x0, p.lo, p.hi, scale, objective, &p);
	xref = 1e3 * pow(10.0, -o.decades);
	u = ga_to_search(w, 0, 3e5);
	tap_close(u, log10(1.0 + 3e5 / xref), 1e-14, "signed log coordinate");
	tap_close(ga_to_search(w, 0, -3e5), -u, 1e-14, "odd in x");
	tap_close(ga_from_search(w, 0, u), 3e5, 1e-12, "and back");
	tap_ok(ga_to_search(w, 1, 2.5) == 2.5, "linear coordinate is x");
	ga_free(w);

	/* Log scale with an infinite bound. */
	problem_box(&p, 1, 2, 0.0, HUGE_VAL);
	p.c[0] = 4e6;
	rc = run(&p, &o, scale, x0, x, &f);
	tap_ok(rc == BD_OK && p.outside == 0 && fabs(x[0] / 4e6 - 1.0) < 1e-3,
	    "log scale, [0, inf) from x0 = 1e3: %.6g", x[0]);
}

int
main(void)
{
	ga_options o = ga_default_options();

	tap_ok(ga_alloc(0, NULL) == NULL, "n = 0 refused");
	o.pop = 2;
	tap_ok(ga_alloc(3, &o) == NULL, "pop = 2 refused");
	test_sphere();
	test_rosenbrock();
	test_bounds();
	test_threads();
	test_stop();
	test_log();
	return tap_done();
}
