/* noise.c - noise of measured data from the data alone (see noise.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "noise.h"
#include "util.h"

static double
median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, util_cmp_double);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Weights of the quadratic through (x[j], .) j = 0..3 that predicts the
 * value at x0: Lagrange basis at x0.  Returns sum of squares of w. */
static double
lagrange(const double *x, int m, double x0, double *w)
{
	double s = 0.0;
	int i, j;

	for (i = 0; i < m; i++) {
		w[i] = 1.0;
		for (j = 0; j < m; j++)
			if (j != i)
				w[i] *= (x0 - x[j]) / (x[i] - x[j]);
		s += w[i] * w[i];
	}
	return s;
}

double
noise_relative(const double *f, const double *y, int n)
{
	double *lx = malloc(sizeof *lx * (size_t)(n + 1));
	double *ly = malloc(sizeof *ly * (size_t)(n + 1));
	double *e = malloc(sizeof *e * (size_t)(n + 1));
	double c = NAN, ymed;
	int i, m = 0, ne = 0;

	if (lx == NULL || ly == NULL || e == NULL)
		goto out;
	for (i = 0; i < n; i++)
		if (isfinite(y[i]) && f[i] > 0.0)
			e[m++] = fabs(y[i]);
	if (m < NOISE_MIN_POINTS)
		goto out;
	ymed = median(e, m);
	if (!(ymed > 0.0))
		goto out;
	m = 0;
	for (i = 0; i < n; i++)
		if (isfinite(y[i]) && f[i] > 0.0) {
			lx[m] = log(f[i]);
			ly[m++] = log(fmax(fabs(y[i]), NOISE_MAG_FLOOR * ymed));
		}
	/* Predict point i from four neighbours: two on each side inside,
	 * the four nearest on one side at the ends. */
	for (i = 0; i < m; i++) {
		double x[4], v[4], w[4], s, p = 0.0;
		int j, lo = i - 2, k = 0;

		if (lo < 0)
			lo = 0;
		if (lo + 4 >= m)
			lo = m - 5;
		for (j = lo; j <= lo + 4; j++)
			if (j != i && k < 4) {
				x[k] = lx[j];
				v[k++] = ly[j];
			}
		if (k < 4)
			continue;
		s = lagrange(x, 4, lx[i], w);
		for (j = 0; j < 4; j++)
			p += w[j] * v[j];
		e[ne++] = fabs(ly[i] - p) / sqrt(1.0 + s);
	}
	if (ne >= NOISE_MIN_POINTS - 2) {
		/* The median alone is robust but wastes most of the
		 * information (an error of about 20 % on 40 points); a root
		 * mean square clipped at 2.5 sigma keeps the robustness at
		 * much of the efficiency.  0.9112 is E[x^2 | |x| < 2.5] of
		 * a standard normal. */
		double sig = median(e, ne) / 0.6745;
		int it;

		for (it = 0; it < 3 && sig > 0.0; it++) {
			double ss = 0.0;
			int nin = 0;

			for (i = 0; i < ne; i++)
				if (e[i] < 2.5 * sig) {
					ss += e[i] * e[i];
					nin++;
				}
			if (nin < NOISE_MIN_POINTS - 2)
				break;
			sig = sqrt(ss / nin / 0.9112);
		}
		c = fmax(sig, NOISE_REL_FLOOR);
	}
out:
	free(lx);
	free(ly);
	free(e);
	return c;
}

int
noise_sigma(const table *t, double *sigma, double *c)
{
	int ch, k, bad = 0, n = t->n;

	for (ch = 0; ch < CH_COUNT; ch++) {
		double cc = NAN, ymed = 0.0, *tmp;
		int m = 0;

		if (c != NULL)
			c[ch] = NAN;
		for (k = 0; k < n; k++)
			sigma[ch * n + k] = NAN;
		if (t->val[ch] == NULL || table_count(t, ch) == 0)
			continue;
		if (t->sd[ch] != NULL) {
			for (k = 0; k < n; k++)
				if (!isnan(t->val[ch][k]))
					sigma[ch * n + k] = t->sd[ch][k];
			/* a measured value whose sd is missing gets the
			 * estimate, as a column without sds would (N-W1) */
			for (k = 0; k < n && !(isfinite(t->val[ch][k]) &&
			    isnan(t->sd[ch][k])); k++)
				;
			if (k == n)
				continue;
		}
		cc = noise_relative(t->freq, t->val[ch], n);
		tmp = malloc(sizeof *tmp * (size_t)n);
		if (tmp != NULL) {
			for (k = 0; k < n; k++)
				if (isfinite(t->val[ch][k]))
					tmp[m++] = fabs(t->val[ch][k]);
			ymed = m > 0 ? median(tmp, m) : 0.0;
			free(tmp);
		}
		if (!isfinite(cc) || !(ymed > 0.0)) {
			bad++;
			continue;
		}
		if (c != NULL && t->sd[ch] == NULL)
			c[ch] = cc;
		for (k = 0; k < n; k++)
			if (isfinite(t->val[ch][k]) && isnan(sigma[ch * n + k]))
				sigma[ch * n + k] = cc * fmax(fabs(
				    t->val[ch][k]), NOISE_MAG_FLOOR * ymed);
	}
	return bad;
}
