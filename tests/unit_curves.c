/* unit_curves.c - frequency grids and curve phases (curves.h). */
#include <math.h>
#include <string.h>

#include "curves.h"
#include "tap.h"

static void
grids(void)
{
	double f[5], lo, hi, one = 3.0;
	table t;

	memset(&t, 0, sizeof t);
	curves_span(NULL, 1, &lo, &hi);
	tap_ok(lo == 0.5 && hi == 20.0, "no data: the span of Table 1");
	t.n = 1;
	t.freq = &one;
	curves_span(&t, 0, &lo, &hi);
	tap_ok(lo == 3.0 && hi == 3.0, "one row: lo = hi unless widened");
	curves_span(&t, 1, &lo, &hi);
	tap_ok(lo == 3.0 && hi == 6.0, "one row widened: [lo, 2 lo]");

	tap_ok(curves_grid(CURVES_LINEAR, 1, 5, 5, f) == BD_OK && f[0] == 1 &&
	    f[2] == 3 && f[4] == 5, "linear grid: 1 2 3 4 5");
	tap_ok(curves_grid(CURVES_LOG, 1, 16, 5, f) == BD_OK && f[0] == 1 &&
	    fabs(f[2] - 4) < 1e-12 && f[4] == 16, "log grid: 1 2 4 8 16");
	tap_ok(curves_grid(CURVES_FROM_ZERO, 0.5, 20, 4, f) == BD_OK &&
	    f[0] == 5 && f[3] == 20, "from zero: 5 10 15 20");
	tap_ok(curves_grid(CURVES_LINEAR, 2, 7, 1, f) == BD_OK && f[0] == 2,
	    "one point: lo");
	f[0] = -1;
	tap_ok(curves_grid(CURVES_LINEAR, 2, 7, 0, f) == BD_ERR_INVAL &&
	    f[0] == -1, "no point: BD_ERR_INVAL, f untouched");
}

static void
phases(void)
{
	/* -170, 170, -170 degrees in radians: one smooth fall through
	 * -180 once unwrapped */
	double p[4] = { -170 * M_PI / 180, 170 * M_PI / 180,
	    -170 * M_PI / 180, NAN };
	double g[3] = { 1, 2, 3 }, c[3] = { -200, -300, -400 };
	double f[3] = { 0.5, 2.5, 2.75 }, ph[3] = { 160, 90, NAN }, y[3];

	curves_unwrap_degrees(p, 4);
	tap_ok(fabs(p[0] + 170) < 1e-9 && fabs(p[1] + 190) < 1e-9 &&
	    fabs(p[2] + 170) < 1e-9 && isnan(p[3]),
	    "unwrapped: -170 -190 -170, NAN kept");

	tap_ok(curves_at(g, c, 3, 0) == -200 && curves_at(g, c, 3, 9) == -400,
	    "interpolation held at the ends");
	tap_ok(fabs(curves_at(g, c, 3, 2.5) + 350) < 1e-12,
	    "interpolation between points");

	curves_place_phases(f, ph, 3, g, c, 3, y);
	tap_ok(fabs(y[0] + 200) < 1e-9, "the first phase on the curve's turn "
	    "(160 -> -200)");
	tap_ok(fabs(y[1] + 270) < 1e-9, "the next on the turn of the one "
	    "before (90 -> -270)");
	tap_ok(isnan(y[2]), "a missing phase gives NAN");
	curves_place_phases(f, NULL, 3, g, c, 3, y);
	tap_ok(isnan(y[0]) && isnan(y[2]), "no phases: all NAN");
}

int
main(void)
{
	grids();
	phases();
	return tap_done();
}
