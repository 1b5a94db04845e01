/* timing.h - what the benchmarks share: thread CPU time and the
 * median of a run's rates. */
#ifndef BIODYN_BENCH_TIMING_H
#define BIODYN_BENCH_TIMING_H

#include <stdlib.h>
#include <time.h>

/* Seconds of this thread's CPU time. */
static inline double
bench_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static inline int
bench_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* The median of x[0 .. n), which it sorts. */
static inline double
bench_median(double *x, int n)
{
	qsort(x, n, sizeof *x, bench_cmp_double);
	return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

#endif
