/* tui_fmt.c - number formats for the terminal screens. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tui_fmt.h"

char *
tui_eng(double v, char *buf, size_t size)
{
	static const char suffix[] = "afpnum kMGTPE";	/* 10^-18 .. 10^18 */
	char tmp[32];
	double a, mant;
	int e3, digits;

	if (isnan(v) || isinf(v)) {
		snprintf(buf, size, isnan(v) ? "nan" : v < 0 ? "-inf" : "inf");
		return buf;
	}
	if (v == 0.0) {
		snprintf(buf, size, "0");
		return buf;
	}
	/* Round to three significant digits first, so that printing the
	 * mantissa never carries into the next group (999.6 -> 1.00k). */
	snprintf(tmp, sizeof tmp, "%.2e", fabs(v));
	a = strtod(tmp, NULL);
	e3 = (int)floor(log10(a) / 3.0 + 1e-12);
	if (e3 < -6 || e3 > 6) {
		snprintf(buf, size, "%.2e", v);
		return buf;
	}
	mant = a / pow(10.0, 3.0 * e3);
	digits = mant < 10.0 ? 2 : mant < 100.0 ? 1 : 0;
	snprintf(buf, size, "%s%.*f%.*s", v < 0 ? "-" : "", digits, mant,
	    suffix[e3 + 6] == ' ' ? 0 : 1, &suffix[e3 + 6]);
	return buf;
}
