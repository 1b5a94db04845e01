/* ga.c - a real-coded genetic algorithm (see ga.h).
 *
 * Individuals live in search coordinates u (ga.h).  A generation keeps the
 * elite unchanged and fills the rest with children of tournament winners:
 * crossover (SBX or BLX-alpha) with probability crossover_rate, then
 * per-variable mutation.  Children are reflected into the search box, so
 * every evaluated point respects the bounds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "ga.h"

struct ga_workspace {
	int n;
	ga_options o;
	ga_objective_fn f;
	void *ctx;
	int ready;

	int *scale;
	double *xlo, *xhi;	/* search box in x, inside [lo, hi] */
	double *ulo, *uhi;	/* the same box in u */
	double *xref;		/* log reference, 0 for linear variables */

	double *u, *fit;	/* current population, pop x n, and values */
	double *nu, *nfit;	/* next population */
	double *x;		/* pop x n points handed to f */
	int *order;		/* current population sorted, best first */

	double *best_x;
	double best_f;
	int gen;
	long evals;
	double mean;
	int feasible;
	struct timespec t0;
	uint64_t rng[4];
	int stop_reason;
};

/* ---------------------------------------------------------------- random */

static uint64_t
splitmix64(uint64_t *s)
{
	uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

static uint64_t
rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

/* xoshiro256** by Blackman and Vigna. */
static uint64_t
rng_next(uint64_t *s)
{
	uint64_t r = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;

	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return r;
}

static void
rng_seed(uint64_t *s, uint64_t seed)
{
	int i;

	for (i = 0; i < 4; i++)
		s[i] = splitmix64(&seed);
}

/* Uniform in [0, 1). */
static double
rng_uniform(uint64_t *s)
{
	return (double)(rng_next(s) >> 11) * 0x1.0p-53;
}

/* Uniform integer in [0, k). */
static int
rng_int(uint64_t *s, int k)
{
	return (int)(rng_uniform(s) * k);
}

/* Standard normal, polar method. */
static double
rng_normal(uint64_t *s)
{
	double a, b, q;

	do {
		a = 2.0 * rng_uniform(s) - 1.0;
		b = 2.0 * rng_uniform(s) - 1.0;
		q = a * a + b * b;
	} while (q >= 1.0 || q == 0.0);
	return a * sqrt(-2.0 * log(q) / q);
}

/* ---------------------------------------------------------------- scales */

static double
to_search(const ga_workspace *w, int i, double x)
{
	double r = w->xref[i];

	if (w->scale[i] == GA_SCALE_LINEAR)
		return x;
	return copysign(log1p(fabs(x) / r) / M_LN10, x);
}

static double
from_search(const ga_workspace *w, int i, double u)
{
	double r = w->xref[i], x;

	if (w->scale[i] == GA_SCALE_LINEAR)
		x = u;
	else
		x = copysign(r * expm1(fabs(u) * M_LN10), u);
	/* Rounding in the transform must not leave the box. */
	if (x < w->xlo[i])
		x = w->xlo[i];
	if (x > w->xhi[i])
		x = w->xhi[i];
	return x;
}

double
ga_to_search(const ga_workspace *w, int i, double x)
{
	return to_search(w, i, x);
}

double
ga_from_search(const ga_workspace *w, int i, double u)
{
	return from_search(w, i, u);
}

/* Folds u back into [lo, hi] by reflection at the edges. */
static double
reflect(double u, double lo, double hi)
{
	double width = hi - lo, t;

	if (!(width > 0.0))
		return lo;
	if (u >= lo && u <= hi)
		return u;
	t = fmod(u - lo, 2.0 * width);
	if (t < 0.0)
		t += 2.0 * width;
	if (t > width)
		t = 2.0 * width - t;
	u = lo + t;
	return u < lo ? lo : u > hi ? hi : u;
}

/* Sets the search box and the log reference of variable i (ga.h). */
static void
set_box(ga_workspace *w, int i, double x0, double lo, double hi)
{
	double mag, wide;

	if (w->scale[i] == GA_SCALE_LOG) {
		/* The reference comes from the start alone: a wide safety
		 * bound (K <= 1e8) must not coarsen the search near x0. */
		mag = fabs(x0);
		if (mag == 0.0)
			mag = 1.0;
		w->xref[i] = mag * pow(10.0, -w->o.decades);
		wide = mag * pow(10.0, w->o.decades);
		w->xlo[i] = fmax(lo, -wide);
		w->xhi[i] = fmin(hi, wide);
	} else {
		w->xref[i] = 0.0;
		wide = w->o.span * (fabs(x0) > 1.0 ? fabs(x0) : 1.0);
		w->xlo[i] = isfinite(lo) ? lo : x0 - wide;
		w->xhi[i] = isfinite(hi) ? hi : x0 + wide;
	}
	w->ulo[i] = to_search(w, i, w->xlo[i]);
	w->uhi[i] = to_search(w, i, w->xhi[i]);
}

/* ---------------------------------------------------------------- life cycle */

ga_options
ga_default_options(void)
{
	ga_options o;

	memset(&o, 0, sizeof o);
	o.pop = 60;
	o.gens = 200;
	o.seed = 1;
	o.crossover = GA_CROSS_SBX;
	o.crossover_rate = 0.9;
	o.sbx_eta = 15.0;
	o.blx_alpha = 0.5;
	o.mutation = GA_MUT_POLYNOMIAL;
	o.mutation_rate = -1.0;
	o.mutation_eta = 20.0;
	o.mutation_sigma = 0.1;
	o.elite = 2;
	o.tournament = 3;
	o.init_spread = 0.1;
	o.init_local = 0.5;
	o.decades = 4.0;
	o.span = 1.0;
	o.time_limit_s = 0.0;
	o.target = -HUGE_VAL;
	o.threads = 0;
	return o;
}

static int
options_ok(const ga_options *o)
{
	return o->pop >= 4 && o->gens >= 0 && o->elite >= 0 &&
	    o->elite < o->pop && o->tournament >= 1 &&
	    (o->crossover == GA_CROSS_SBX || o->crossover == GA_CROSS_BLX) &&
	    (o->mutation == GA_MUT_POLYNOMIAL ||
	    o->mutation == GA_MUT_GAUSSIAN) &&
	    o->crossover_rate >= 0.0 && o->crossover_rate <= 1.0 &&
	    o->mutation_rate <= 1.0 && o->sbx_eta >= 0.0 &&
	    o->mutation_eta >= 0.0 && o->blx_alpha >= 0.0 &&
	    o->mutation_sigma >= 0.0 && o->init_spread >= 0.0 &&
	    o->init_local >= 0.0 && o->init_local <= 1.0 &&
	    o->decades > 0.0 && o->span > 0.0 && o->time_limit_s >= 0.0 &&
	    o->threads >= 0 && !isnan(o->target);
}

ga_workspace *
ga_alloc(int n, const ga_options *opts)
{
	ga_workspace *w;
	size_t pn;

	if (n < 1)
		return NULL;
	if ((w = calloc(1, sizeof *w)) == NULL)
		return NULL;
	w->n = n;
	w->o = opts ? *opts : ga_default_options();
	if (!options_ok(&w->o)) {
		free(w);
		return NULL;
	}
	pn = (size_t)w->o.pop * n;
	w->scale = calloc(n, sizeof *w->scale);
	w->xlo = calloc(n, sizeof(double));
	w->xhi = calloc(n, sizeof(double));
	w->ulo = calloc(n, sizeof(double));
	w->uhi = calloc(n, sizeof(double));
	w->xref = calloc(n, sizeof(double));
	w->best_x = calloc(n, sizeof(double));
	w->u = calloc(pn, sizeof(double));
	w->nu = calloc(pn, sizeof(double));
	w->x = calloc(pn, sizeof(double));
	w->fit = calloc(w->o.pop, sizeof(double));
	w->nfit = calloc(w->o.pop, sizeof(double));
	w->order = calloc(w->o.pop, sizeof *w->order);
	if (!w->scale || !w->xlo || !w->xhi || !w->ulo || !w->uhi ||
	    !w->xref || !w->best_x || !w->u || !w->nu || !w->x || !w->fit ||
	    !w->nfit || !w->order) {
		ga_free(w);
		return NULL;
	}
	return w;
}

void
ga_free(ga_workspace *w)
{
	if (w == NULL)
		return;
	free(w->scale);
	free(w->xlo);
	free(w->xhi);
	free(w->ulo);
	free(w->uhi);
	free(w->xref);
	free(w->best_x);
	free(w->u);
	free(w->nu);
	free(w->x);
	free(w->fit);
	free(w->nfit);
	free(w->order);
	free(w);
}

static double
elapsed(const ga_workspace *w)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)(t.tv_sec - w->t0.tv_sec) +
	    1e-9 * (double)(t.tv_nsec - w->t0.tv_nsec);
}

/* ---------------------------------------------------------------- evaluation */

/* Evaluates individuals [from, pop) of population u into fit, in parallel,
 * then updates the best point and the generation's statistics in index
 * order, so the outcome does not depend on the thread count. */
static void
evaluate(ga_workspace *w, const double *u, double *fit, int from)
{
	int n = w->n, pop = w->o.pop, i, j, nt = 1, nfin;
	double sum;

	for (i = from; i < pop; i++)
		for (j = 0; j < n; j++)
			w->x[(size_t)i * n + j] = from_search(w, j,
			    u[(size_t)i * n + j]);
#ifdef _OPENMP
	nt = w->o.threads > 0 ? w->o.threads : omp_get_max_threads();
#endif
	(void)nt;
#pragma omp parallel for schedule(static) num_threads(nt)
	for (i = from; i < pop; i++) {
		int th = 0;
		double v;

#ifdef _OPENMP
		th = omp_get_thread_num();
#endif
		v = w->f(w->x + (size_t)i * n, w->ctx, th);
		fit[i] = isnan(v) ? HUGE_VAL : v;
	}
	w->evals += pop - from;
	sum = 0.0;
	nfin = 0;
	for (i = 0; i < pop; i++) {
		if (isfinite(fit[i])) {
			sum += fit[i];
			nfin++;
		}
		if (i >= from && fit[i] < w->best_f) {
			w->best_f = fit[i];
			memcpy(w->best_x, w->x + (size_t)i * n,
			    n * sizeof(double));
		}
	}
	w->feasible = nfin;
	w->mean = nfin ? sum / nfin : HUGE_VAL;
}

/* Sorts the population indices by value, ties by index (insertion sort:
 * populations are small and the order must be deterministic). */
static void
sort_population(ga_workspace *w)
{
	int pop = w->o.pop, i, k, t;

	for (i = 0; i < pop; i++)
		w->order[i] = i;
	for (i = 1; i < pop; i++) {
		t = w->order[i];
		for (k = i; k > 0 && w->fit[w->order[k - 1]] > w->fit[t]; k--)
			w->order[k] = w->order[k - 1];
		w->order[k] = t;
	}
}

int
ga_init(ga_workspace *w, const double *x0, const double *lo,
    const double *hi, const int *scale, ga_objective_fn f, void *ctx)
{
	int n = w->n, pop = w->o.pop, i, j, nlocal;
	double x, *u0;

	w->ready = 0;
	if (f == NULL || x0 == NULL || lo == NULL || hi == NULL)
		return BD_ERR_INVAL;
	for (j = 0; j < n; j++) {
		if (!isfinite(x0[j]) || isnan(lo[j]) || isnan(hi[j]) ||
		    lo[j] > hi[j] || lo[j] == HUGE_VAL || hi[j] == -HUGE_VAL)
			return BD_ERR_INVAL;
		w->scale[j] = scale ? scale[j] : GA_SCALE_LINEAR;
		if (w->scale[j] != GA_SCALE_LINEAR &&
		    w->scale[j] != GA_SCALE_LOG)
			return BD_ERR_INVAL;
	}
	w->f = f;
	w->ctx = ctx;
	rng_seed(w->rng, w->o.seed);
	for (j = 0; j < n; j++) {
		x = x0[j] < lo[j] ? lo[j] : x0[j] > hi[j] ? hi[j] : x0[j];
		set_box(w, j, x, lo[j], hi[j]);
		w->u[j] = to_search(w, j, x);
		w->u[j] = w->u[j] < w->ulo[j] ? w->ulo[j] :
		    w->u[j] > w->uhi[j] ? w->uhi[j] : w->u[j];
	}
	u0 = w->u;
	nlocal = (int)lround(w->o.init_local * pop);
	for (i = 1; i < pop; i++) {
		double *ui = w->u + (size_t)i * n;

		for (j = 0; j < n; j++) {
			double width = w->uhi[j] - w->ulo[j];

			if (i < nlocal)
				ui[j] = reflect(u0[j] + w->o.init_spread *
				    width * rng_normal(w->rng), w->ulo[j],
				    w->uhi[j]);
			else
				ui[j] = w->ulo[j] + width *
				    rng_uniform(w->rng);
		}
	}
	w->best_f = HUGE_VAL;
	for (j = 0; j < n; j++)
		w->best_x[j] = from_search(w, j, u0[j]);
	w->gen = 0;
	w->evals = 0;
	w->stop_reason = GA_STOP_NONE;
	clock_gettime(CLOCK_MONOTONIC, &w->t0);
	evaluate(w, w->u, w->fit, 0);
	sort_population(w);
	w->ready = 1;
	return BD_OK;
}

/* ---------------------------------------------------------------- operators */

/* Tournament: the best of opts.tournament random picks, by rank. */
static const double *
select_parent(ga_workspace *w)
{
	int best = w->o.pop, k, r;

	for (k = 0; k < w->o.tournament; k++) {
		r = rng_int(w->rng, w->o.pop);
		if (r < best)
			best = r;
	}
	return w->u + (size_t)w->order[best] * w->n;
}

/* Bounded SBX on one variable (Deb and Agrawal, as in NSGA-II). */
static void
sbx_pair(double *c1, double *c2, double lo, double hi, double eta,
    uint64_t *rng)
{
	double y1 = fmin(*c1, *c2), y2 = fmax(*c1, *c2), d = y2 - y1;
	double r, beta, alpha, bq, e = 1.0 / (eta + 1.0), a, b;

	if (d <= 1e-14 * (1.0 + fabs(y1)))
		return;
	r = rng_uniform(rng);
	beta = 1.0 + 2.0 * (y1 - lo) / d;
	alpha = 2.0 - pow(beta, -(eta + 1.0));
	bq = r <= 1.0 / alpha ? pow(r * alpha, e) :
	    pow(1.0 / (2.0 - r * alpha), e);
	a = 0.5 * ((y1 + y2) - bq * d);
	beta = 1.0 + 2.0 * (hi - y2) / d;
	alpha = 2.0 - pow(beta, -(eta + 1.0));
	bq = r <= 1.0 / alpha ? pow(r * alpha, e) :
	    pow(1.0 / (2.0 - r * alpha), e);
	b = 0.5 * ((y1 + y2) + bq * d);
	a = reflect(a, lo, hi);
	b = reflect(b, lo, hi);
	if (rng_uniform(rng) < 0.5) {
		*c1 = b;
		*c2 = a;
	} else {
		*c1 = a;
		*c2 = b;
	}
}

static void
crossover(ga_workspace *w, double *c1, double *c2)
{
	int j;
	double a, b, d;

	for (j = 0; j < w->n; j++) {
		if (w->o.crossover == GA_CROSS_SBX) {
			if (rng_uniform(w->rng) < 0.5)
				sbx_pair(&c1[j], &c2[j], w->ulo[j], w->uhi[j],
				    w->o.sbx_eta, w->rng);
			continue;
		}
		a = fmin(c1[j], c2[j]);
		b = fmax(c1[j], c2[j]);
		d = w->o.blx_alpha * (b - a);
		c1[j] = reflect(a - d + (b - a + 2.0 * d) *
		    rng_uniform(w->rng), w->ulo[j], w->uhi[j]);
		c2[j] = reflect(a - d + (b - a + 2.0 * d) *
		    rng_uniform(w->rng), w->ulo[j], w->uhi[j]);
	}
}

/* Deb's bounded polynomial mutation, or a normal step. */
static void
mutate(ga_workspace *w, double *c)
{
	double rate = w->o.mutation_rate < 0.0 ? 1.0 / w->n :
	    w->o.mutation_rate;
	double lo, hi, width, d1, d2, r, p, val, dq, eta = w->o.mutation_eta;
	int j;

	for (j = 0; j < w->n; j++) {
		if (rng_uniform(w->rng) >= rate)
			continue;
		lo = w->ulo[j];
		hi = w->uhi[j];
		width = hi - lo;
		if (!(width > 0.0))
			continue;
		if (w->o.mutation == GA_MUT_GAUSSIAN) {
			c[j] = reflect(c[j] + w->o.mutation_sigma * width *
			    rng_normal(w->rng), lo, hi);
			continue;
		}
		d1 = (c[j] - lo) / width;
		d2 = (hi - c[j]) / width;
		r = rng_uniform(w->rng);
		p = 1.0 / (eta + 1.0);
		if (r < 0.5) {
			val = 2.0 * r + (1.0 - 2.0 * r) *
			    pow(1.0 - d1, eta + 1.0);
			dq = pow(val, p) - 1.0;
		} else {
			val = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) *
			    pow(1.0 - d2, eta + 1.0);
			dq = 1.0 - pow(val, p);
		}
		c[j] = reflect(c[j] + dq * width, lo, hi);
	}
}

int
ga_iterate(ga_workspace *w)
{
	int n = w->n, pop = w->o.pop, k, e;
	double *c1, *c2, *t;
	size_t sz = n * sizeof(double);

	if (!w->ready)
		return BD_ERR_INVAL;
	for (e = 0; e < w->o.elite; e++) {
		memcpy(w->nu + (size_t)e * n, w->u + (size_t)w->order[e] * n,
		    sz);
		w->nfit[e] = w->fit[w->order[e]];
	}
	for (k = e; k < pop; k += 2) {
		c1 = w->nu + (size_t)k * n;
		/* An odd last child is bred into scratch space and dropped. */
		c2 = k + 1 < pop ? c1 + n : w->x;
		memcpy(c1, select_parent(w), sz);
		memcpy(c2, select_parent(w), sz);
		if (rng_uniform(w->rng) < w->o.crossover_rate)
			crossover(w, c1, c2);
		mutate(w, c1);
		mutate(w, c2);
	}
	evaluate(w, w->nu, w->nfit, e);
	t = w->u;
	w->u = w->nu;
	w->nu = t;
	t = w->fit;
	w->fit = w->nfit;
	w->nfit = t;
	sort_population(w);
	w->gen++;
	return BD_OK;
}

/* ---------------------------------------------------------------- queries */

void
ga_best(const ga_workspace *w, double *x, double *fbest)
{
	if (x)
		memcpy(x, w->best_x, w->n * sizeof(double));
	if (fbest)
		*fbest = w->best_f;
}

int
ga_generation(const ga_workspace *w)
{
	return w->gen;
}

void
ga_get_progress(const ga_workspace *w, ga_progress *p)
{
	p->generation = w->gen;
	p->best = w->best_f;
	p->mean = w->mean;
	p->elapsed_s = w->ready ? elapsed(w) : 0.0;
	p->evaluations = w->evals;
	p->feasible = w->feasible;
}

int
ga_stop_reason(const ga_workspace *w)
{
	return w->stop_reason;
}

int
ga_run(ga_workspace *w, ga_progress_fn progress, void *cb_ctx,
    volatile sig_atomic_t *stop)
{
	ga_progress p;
	int rc;

	if (!w->ready)
		return BD_ERR_INVAL;
	w->stop_reason = GA_STOP_NONE;
	for (;;) {
		if (stop && *stop) {
			w->stop_reason = GA_STOP_USER;
			return BD_ERR_INTERRUPTED;
		}
		if (w->best_f <= w->o.target) {
			w->stop_reason = GA_STOP_TARGET;
			return BD_OK;
		}
		if (w->gen >= w->o.gens) {
			w->stop_reason = GA_STOP_GENS;
			return BD_OK;
		}
		if (w->o.time_limit_s > 0.0 &&
		    elapsed(w) >= w->o.time_limit_s) {
			w->stop_reason = GA_STOP_TIME;
			return BD_OK;
		}
		if ((rc = ga_iterate(w)) != BD_OK)
			return rc;
		if (progress) {
			ga_get_progress(w, &p);
			if (progress(&p, cb_ctx)) {
				w->stop_reason = GA_STOP_USER;
				return BD_ERR_INTERRUPTED;
			}
		}
	}
}
