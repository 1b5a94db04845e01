/* curves.c - frequency grids and curve phases (see curves.h). */
#include <math.h>

#include "curves.h"
#include "util.h"

void
curves_span(const table *t, int widen, double *lo, double *hi)
{
	if (t != NULL && t->n > 0) {
		*lo = t->freq[0];
		*hi = t->freq[t->n - 1];
	} else {
		*lo = CURVES_LO;
		*hi = CURVES_HI;
	}
	if (widen && !(*hi > *lo))
		*hi = *lo * 2;
}

int
curves_grid(enum curves_spacing sp, double lo, double hi, int n, double *f)
{
	int k;

	if (n < 1 || (sp != CURVES_LINEAR && sp != CURVES_LOG &&
	    sp != CURVES_FROM_ZERO))
		return BD_ERR_INVAL;
	for (k = 0; k < n; k++)
		if (n == 1 && sp != CURVES_FROM_ZERO)
			f[k] = lo;
		else if (sp == CURVES_LOG)
			f[k] = lo * pow(hi / lo, (double)k / (n - 1));
		else if (sp == CURVES_LINEAR)
			f[k] = lo + (hi - lo) * k / (n - 1);
		else
			f[k] = hi * (k + 1) / n;
	if (sp == CURVES_LOG)
		f[n - 1] = hi;
	return BD_OK;
}

void
curves_unwrap_degrees(double *p, int n)
{
	int k;

	for (k = 0; k < n; k++) {
		p[k] *= 180.0 / M_PI;
		if (k > 0 && !isnan(p[k - 1]))
			p[k] = p[k - 1] + util_wrap_angle((p[k] - p[k - 1]) *
			    (M_PI / 180.0)) * (180.0 / M_PI);
	}
}

double
curves_at(const double *g, const double *y, int n, double x)
{
	int j = 1;

	if (x <= g[0] || n == 1)
		return y[0];
	while (j < n - 1 && g[j] < x)
		j++;
	if (x >= g[j])
		return y[j];
	return y[j - 1] + (y[j] - y[j - 1]) * (x - g[j - 1]) / (g[j] - g[j - 1]);
}

void
curves_place_phases(const double *f, const double *ph, int n,
    const double *g, const double *c, int nc, double *y)
{
	double prev = NAN;
	int k;

	for (k = 0; k < n; k++) {
		double dr = ph != NULL ? ph[k] * (M_PI / 180.0) : NAN;
		/* the first point goes near the curve, the next near the
		 * point before */
		double near = !isnan(prev) ? prev : curves_at(g, c, nc, f[k]);

		y[k] = near + util_wrap_angle(dr - near * (M_PI / 180.0)) *
		    (180.0 / M_PI);
		if (!isnan(y[k]))
			prev = y[k];
	}
}
