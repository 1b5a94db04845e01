/* fitmap_stable.c - FIT_STABLE, FIT_FREE's variables with the stability
 * penalty on by default; and that penalty (fitprob.h), which any map
 * adds under a margin or resolved. */
#include <math.h>
#include <stdlib.h>

#include "fitmap.h"
#include "poles.h"
#include "ties.h"

/* The decay rate that resolved asks of a mode of damped frequency f
 * (Hz): pi Delta(f) inside the band of the data (fitprob.h), into *ask,
 * and its derivative with respect to f into *dask. */
static void
resolved_ask(const fitprob *fp, double f, double *ask, double *dask)
{
	const double *x = fp->t->freq;
	int n = fp->t->n, i;
	double d, dd = 0.0, w = 1.0, dw = 0.0;
	double lo = x[0], hi = x[n - 1], d0 = x[1] - x[0];
	double d1 = x[n - 1] - x[n - 2];

	/* the spacing, linear between the middles of the intervals */
	if (n == 2 || f <= 0.5 * (x[0] + x[1]))
		d = d0;
	else if (f >= 0.5 * (x[n - 2] + x[n - 1]))
		d = d1;
	else {
		for (i = 1; i + 1 < n && f > 0.5 * (x[i] + x[i + 1]); i++)
			;
		{
			double m0 = 0.5 * (x[i - 1] + x[i]);
			double m1 = 0.5 * (x[i] + x[i + 1]);
			double s0 = x[i] - x[i - 1], s1 = x[i + 1] - x[i];

			dd = (s1 - s0) / (m1 - m0);
			d = s0 + dd * (f - m0);
		}
	}
	/* the ramps outside the band */
	if (f < lo - d0 || f > hi + d1)
		w = 0.0;
	else if (f < lo) {
		w = 1.0 - (lo - f) / d0;
		dw = 1.0 / d0;
	} else if (f > hi) {
		w = 1.0 - (f - hi) / d1;
		dw = -1.0 / d1;
	}
	*ask = M_PI * d * w;
	*dask = M_PI * (dd * w + d * dw);
}

/* The decay rate asked of the mode re + i im: the margin's, resolved's
 * when larger (then *byband is 1 and *dask its derivative with respect
 * to the frequency), and FITPROB_STABLE_RATE on top. */
static double
mode_ask(const fitprob *fp, double re, double im, double *dask, int *byband)
{
	double ask = fp->margin * hypot(re, im), band = 0.0;

	*byband = 0;
	*dask = 0.0;
	if (fp->resolved && im != 0.0)
		resolved_ask(fp, fabs(im) / (2.0 * M_PI), &band, dask);
	if (band > ask) {
		ask = band;
		*byband = 1;
	}
	return ask + FITPROB_STABLE_RATE;
}

int
fitprob_stability_check(const fitprob *fp, const double *p,
    fitprob_mode_check *c)
{
	double re[POLES_MAX], im[POLES_MAX], worst = 0.0;
	int k, rc = BD_OK, byband;

	c->broken = 0;
	if (fp->nstab == 0)
		return BD_OK;
	rc = poles_sensitivity(fp->m, p, re, im, NULL, NULL);
	for (k = 0; rc == BD_OK && k < fp->nstab; k++) {
		double dask, ask = mode_ask(fp, re[k], im[k], &dask, &byband);
		double miss = (re[k] + ask) / (FITPROB_STABLE_TOL * ask);

		/* a coordinate nothing reaches gives an exact 0 that no
		 * fit can move (poles.h) */
		if (re[k] == 0.0 && im[k] == 0.0)
			continue;
		if (miss > 1.0 && miss > worst) {
			worst = miss;
			c->broken = 1;
			c->hz = fabs(im[k]) / (2.0 * M_PI);
			c->rate = -re[k];
			c->ask = ask;
		}
	}
	return rc;
}

/* The rows of jac are nstab x n; L is the map's expand's. */
double
fitmap_stability_penalty(const fitprob *fp, const double *p, const double *L,
    double *r, double *jac)
{
	const int np = fp->m->np, ne = fp->nstab;
	double re[POLES_MAX], im[POLES_MAX], gap[POLES_MAX], ssq = 0.0;
	double dask[POLES_MAX];
	int byband[POLES_MAX];
	double *dre = NULL, *dim = NULL;
	int order[POLES_MAX], j, k, v, rc;

	if (jac != NULL) {
		dre = malloc(sizeof *dre * 2 * (size_t)ne * (size_t)np);
		if (dre == NULL)
			return HUGE_VAL;
		dim = dre + (size_t)ne * np;
	}
	/* the eigenvalues alone; the derivatives below only of the modes
	 * that break the constraint (poles_mode_sensitivity) */
	rc = poles_sensitivity(fp->m, p, re, im, NULL, NULL);
	/* Residual j is the j-th largest: the order of LAPACK's eigenvalues
	 * may change from one point to the next, the sorted values are
	 * continuous. */
	for (k = 0; rc == BD_OK && k < ne; k++) {
		gap[k] = re[k] + mode_ask(fp, re[k], im[k], &dask[k],
		    &byband[k]);
		/* a coordinate nothing reaches gives an exact 0 that no fit
		 * can move (poles.h): no residual, no derivative */
		if (re[k] == 0.0 && im[k] == 0.0)
			gap[k] = 0.0;
		order[k] = k;
	}
	for (k = 1; rc == BD_OK && k < ne; k++) {
		int j = k, t = order[k];

		for (; j > 0 && gap[order[j - 1]] < gap[t]; j--)
			order[j] = order[j - 1];
		order[j] = t;
	}
	for (j = 0; rc == BD_OK && j < ne; j++) {
		int k = order[j];
		double w = hypot(re[k], im[k]), g = gap[k], rk = 0.0;
		if (g > 0.0)
			rk = fp->stab_w * g;
		if (r != NULL)
			r[j] = rk;
		ssq += rk * rk;
		if (jac == NULL)
			continue;
		if (g > 0.0 && poles_mode_sensitivity(fp->m, p, re[k], im[k],
		    dre + (size_t)k * np, dim + (size_t)k * np) != BD_OK) {
			rc = BD_ERR_SOLVER;
			break;
		}
		if (g > 0.0 && fp->m->ntie > 0) {
			ties_fold(fp->m, p, dre + (size_t)k * np, 1);
			ties_fold(fp->m, p, dim + (size_t)k * np, 1);
		}
		for (v = 0; v < fp->n; v++) {
			double dr = 0.0;

			if (g > 0.0) {
				double drv = fp->map->chain_row(fp, dre +
				    (size_t)k * np, 1, L, v);
				double div = fp->map->chain_row(fp, dim +
				    (size_t)k * np, 1, L, v);

				if (byband[k])
					/* d ask = dask df, f = |im| / 2 pi */
					dr = drv + dask[k] * (im[k] > 0.0 ?
					    div : -div) / (2.0 * M_PI);
				else
					dr = drv + (w > 0.0 ? fp->margin *
					    (re[k] * drv + im[k] * div) / w :
					    0.0);
			}
			jac[(size_t)j * fp->n + v] = fp->stab_w * dr;
		}
	}
	free(dre);
	return rc == BD_OK && isfinite(ssq) ? ssq : HUGE_VAL;
}

const struct fit_map fitmap_stable = {
	FITMAP_FREE_METHODS,
	.margin = FITPROB_STABLE_ZETA,
};
