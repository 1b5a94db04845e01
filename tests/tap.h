/* tap.h - a minimal Test Anything Protocol emitter for the unit tests. */
#ifndef BIODYN_TAP_H
#define BIODYN_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int tap_n, tap_failed;

static int
tap_ok(int cond, const char *fmt, ...)
{
	va_list ap;

	tap_n++;
	printf("%s %d - ", cond ? "ok" : "not ok", tap_n);
	va_start(ap, fmt);
	vprintf(fmt, ap);
	va_end(ap);
	printf("\n");
	if (!cond)
		tap_failed++;
	fflush(stdout);
	return cond;
}

/* |got - want| <= tol * max(1, |want|) */
static int
tap_close(double got, double want, double tol, const char *what)
{
	double scale = fabs(want) > 1.0 ? fabs(want) : 1.0;
	int ok = isfinite(got) && fabs(got - want) <= tol * scale;

	if (!ok)
		printf("# %s: got %.17g, want %.17g (tol %g)\n", what, got,
		    want, tol);
	return tap_ok(ok, "%s", what);
}

static int
tap_done(void)
{
	printf("1..%d\n", tap_n);
	return tap_failed ? 1 : 0;
}

#endif
