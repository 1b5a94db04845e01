/* residual.c - residual analysis of one channel (see residual.h). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fitprob.h"
#include "model.h"
#include "residual.h"
#include "util.h"

/* median |X| / MEDIAN_ABS_NORMAL estimates the sd of a normal X */
#define MEDIAN_ABS_NORMAL 0.6744897501960817

residual_options
residual_default_options(void)
{
	residual_options o;

	o.alpha = 0.01;
	o.feature_z = 3.0;
	o.feature_rel = 3.0;
	o.rel_floor = 1e-4;
	o.mag_floor = 0.05;
	o.lowfreq_z = 2.0;
	o.lowfreq_n = 3;
	return o;
}

const char *
residual_noise_name(int noise)
{
	switch (noise) {
	case RESIDUAL_NOISE_SD:
		return "sd";
	case RESIDUAL_NOISE_RELATIVE:
		return "relative";
	case RESIDUAL_NOISE_CONSTANT:
		return "constant";
	}
	return "?";
}

/* Median of |x[0..n-1]|, using tmp (n doubles) as scratch; n >= 1. */
static double
median_abs(const double *x, int n, double *tmp)
{
	int i;

	for (i = 0; i < n; i++)
		tmp[i] = fabs(x[i]);
	qsort(tmp, n, sizeof *tmp, util_cmp_double);
	return n % 2 ? tmp[n / 2] : 0.5 * (tmp[n / 2 - 1] + tmp[n / 2]);
}

/* Two-sided normal p value of a z score. */
static double
p_two_sided(double z)
{
	return isfinite(z) ? erfc(fabs(z) / sqrt(2.0)) : NAN;
}

/* Weighted straight-line fit y = a + b x over n points (w NULL for unit
 * weights).  Stores b and its t statistic from the scatter about the line
 * (so it does not trust the weights' absolute scale); NAN for both when
 * n < 3 or x does not vary. */
static void
line_fit(const double *x, const double *y, const double *w, int n,
    double *slope, double *t)
{
	double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, rss = 0, b, a, se;
	int i;

	*slope = *t = NAN;
	if (n < 3)
		return;
	for (i = 0; i < n; i++) {
		double wi = w ? w[i] : 1.0;
		sw += wi;
		sx += wi * x[i];
		sy += wi * y[i];
	}
	sx /= sw;
	sy /= sw;
	for (i = 0; i < n; i++) {
		double wi = w ? w[i] : 1.0;
		sxx += wi * (x[i] - sx) * (x[i] - sx);
		sxy += wi * (x[i] - sx) * (y[i] - sy);
	}
	if (!(sxx > 0.0))
		return;
	b = sxy / sxx;
	a = sy - b * sx;
	for (i = 0; i < n; i++) {
		double e = y[i] - a - b * x[i];
		rss += (w ? w[i] : 1.0) * e * e;
	}
	se = sqrt(rss / (n - 2) / sxx);
	*slope = b;
	*t = se > 0.0 ? b / se : copysign(HUGE_VAL, b);
	if (b == 0.0 && se == 0.0)
		*t = 0.0;
}

/* The used points, in frequency order, and scratch space. */
typedef struct work {
	int m;
	int *idx;		/* input index of used point j */
	char *taken;		/* points inside a feature found already */
	double *f, *y, *r, *mag, *sig, *z, *zs, *tmp, *tmp2;
} work;

/* Estimates the noise from the residuals alone.  Successive differences
 * of r / |y| cancel a misfit that is smooth across neighbouring
 * frequencies, and their median ignores a few large steps, so c =
 * median |diff| / (0.6745 sqrt 2) estimates relative noise sigma = c |y|.
 * The slope of ln |diff r| on ln |y| says whether noise really scales
 * with |y| (slope 1) or is constant (slope 0); constant noise is chosen
 * when the slope is below 0.5 and clearly (3 standard errors) below 1. */
static void
estimate_noise(work *w, const residual_options *o, double ymed,
    residual_report *rep)
{
	int m = w->m, j, nd = 0;
	double c_rel, c_abs, slope, t;

	for (j = 0; j + 1 < m; j++)
		w->tmp2[j] = w->r[j + 1] / w->mag[j + 1] - w->r[j] / w->mag[j];
	c_rel = median_abs(w->tmp2, m - 1, w->tmp) /
	    (MEDIAN_ABS_NORMAL * sqrt(2.0));
	for (j = 0; j + 1 < m; j++)
		w->tmp2[j] = w->r[j + 1] - w->r[j];
	c_abs = median_abs(w->tmp2, m - 1, w->tmp) /
	    (MEDIAN_ABS_NORMAL * sqrt(2.0));

	/* ln |diff r| against ln of the pair's magnitude; w->zs and w->sig
	 * serve as scratch here, they are filled later */
	for (j = 0; j + 1 < m; j++) {
		double d = fabs(w->r[j + 1] - w->r[j]);
		if (d > 0.0) {
			w->zs[nd] = log(0.5 * (w->mag[j] + w->mag[j + 1]));
			w->sig[nd] = log(d);
			nd++;
		}
	}
	line_fit(w->zs, w->sig, NULL, nd, &slope, &t);
	rep->noise_exponent = slope;
	rep->noise_exponent_se = isfinite(t) && t != 0.0 ? fabs(slope / t) :
	    NAN;

	rep->noise = RESIDUAL_NOISE_RELATIVE;
	if (ymed == 0.0 || (isfinite(slope) && slope < 0.5 &&
	    isfinite(rep->noise_exponent_se) &&
	    1.0 - slope > 3.0 * rep->noise_exponent_se))
		rep->noise = RESIDUAL_NOISE_CONSTANT;
	if (rep->noise == RESIDUAL_NOISE_RELATIVE) {
		rep->noise_c = fmax(c_rel, o->rel_floor);
		for (j = 0; j < m; j++)
			w->sig[j] = rep->noise_c * w->mag[j];
	} else {
		rep->noise_c = fmax(c_abs, fmax(o->rel_floor * ymed, DBL_MIN));
		for (j = 0; j < m; j++)
			w->sig[j] = rep->noise_c;
	}
}

/* Wald-Wolfowitz runs test on the signs of r, and the lag-1
 * autocorrelation of z about zero. */
static void
randomness(const work *w, const residual_options *o, residual_report *rep)
{
	int j, last = 0, m = w->m;
	double n1, n2, nn, var, num = 0, den = 0;

	rep->npos = rep->nneg = rep->runs = 0;
	for (j = 0; j < m; j++) {
		int s = (w->r[j] > 0) - (w->r[j] < 0);
		if (s == 0)
			continue;
		if (s > 0)
			rep->npos++;
		else
			rep->nneg++;
		if (s != last)
			rep->runs++;
		last = s;
	}
	n1 = rep->npos;
	n2 = rep->nneg;
	nn = n1 + n2;
	rep->runs_expected = nn > 0 ? 2.0 * n1 * n2 / nn + 1.0 : NAN;
	var = nn > 1 ? 2.0 * n1 * n2 * (2.0 * n1 * n2 - nn) /
	    (nn * nn * (nn - 1.0)) : 0.0;
	rep->runs_z = var > 0.0 ? (rep->runs - rep->runs_expected) /
	    sqrt(var) : NAN;
	rep->runs_p = p_two_sided(rep->runs_z);

	for (j = 0; j < m; j++) {
		den += w->z[j] * w->z[j];
		if (j + 1 < m)
			num += w->z[j] * w->z[j + 1];
	}
	rep->acf1 = den > 0.0 ? num / den : NAN;
	rep->acf1_z = rep->acf1 * sqrt((double)m);
	rep->acf1_p = p_two_sided(rep->acf1_z);
	rep->structured = rep->runs_p < o->alpha || rep->acf1_p < o->alpha;
}

/* Centre and height of the parabola through points j-1, j, j+1 of
 * (f, zs); falls back to point j at an end or when the three points do
 * not bend the right way. */
static void
vertex(const work *w, int j, int sign, double *fc, double *zc)
{
	double t0, t2, y0, y1, y2, den, a, b, tv;

	*fc = w->f[j];
	*zc = w->zs[j];
	if (j == 0 || j + 1 >= w->m)
		return;
	/* abscissae relative to f[j], so the parabola is y1 + b t + a t^2 */
	t0 = w->f[j - 1] - w->f[j];
	t2 = w->f[j + 1] - w->f[j];
	y0 = w->zs[j - 1];
	y1 = w->zs[j];
	y2 = w->zs[j + 1];
	den = t0 * t2 * (t0 - t2);
	a = (t2 * (y0 - y1) - t0 * (y2 - y1)) / den;
	b = (t0 * t0 * (y2 - y1) - t2 * t2 * (y0 - y1)) / den;
	if (!(a * sign < 0.0))
		return;
	tv = fmin(fmax(-b / (2.0 * a), t0), t2);
	*fc = w->f[j] + tv;
	*zc = y1 + b * tv + a * tv * tv;
}

/* Frequency where zs crosses level between used points j (above) and
 * j + step (not above). */
static double
crossing(const work *w, int j, int step, double level)
{
	double za = w->zs[j], zb = w->zs[j + step];

	return w->f[j] + (w->f[j + step] - w->f[j]) * (za - level) / (za - zb);
}

static int
cmp_abs_desc(const void *a, const void *b)
{
	double x = fabs(*(const double *)a), y = fabs(*(const double *)b);

	return (x < y) - (x > y);
}

/* Peaks and dips of the [1 2 1]/4 smoothed z.  A feature is a local
 * extreme of one sign whose |zs| reaches the threshold; its extent is
 * where zs stays beyond half its extreme, and a smaller extreme inside an
 * extent already taken belongs to that feature. */
static void
features(work *w, const residual_options *o, residual_report *rep)
{
	int m = w->m, j, nc = 0, k;
	double thr;
	char *taken = w->taken;

	for (j = 0; j < m; j++) {
		if (m == 1)
			w->zs[j] = w->z[j];
		else if (j == 0)
			w->zs[j] = (2.0 * w->z[0] + w->z[1]) / 3.0;
		else if (j == m - 1)
			w->zs[j] = (2.0 * w->z[j] + w->z[j - 1]) / 3.0;
		else
			w->zs[j] = (w->z[j - 1] + 2.0 * w->z[j] +
			    w->z[j + 1]) / 4.0;
	}
	thr = fmax(o->feature_z, o->feature_rel *
	    median_abs(w->zs, m, w->tmp));

	/* candidates as (zs, j) pairs in tmp2, largest first */
	for (j = 0; j < m; j++) {
		double v = w->zs[j];
		int s = v > 0 ? 1 : -1;
		if (fabs(v) < thr)
			continue;
		if ((j > 0 && s * w->zs[j - 1] > s * v) ||
		    (j + 1 < m && s * w->zs[j + 1] > s * v))
			continue;
		w->tmp[2 * nc] = v;
		w->tmp[2 * nc + 1] = j;
		nc++;
	}
	qsort(w->tmp, nc, 2 * sizeof *w->tmp, cmp_abs_desc);

	rep->nfeature = rep->nfeature_all = 0;
	memset(taken, 0, m);
	for (k = 0; k < nc; k++) {
		int jc = (int)w->tmp[2 * k + 1], s = w->tmp[2 * k] > 0 ? 1 : -1;
		int jl = jc, jr = jc, open = 0;
		double half = 0.5 * w->zs[jc], fl, fr;
		residual_feature *ft;

		if (taken[jc])
			continue;
		while (jl > 0 && s * w->zs[jl - 1] > s * half)
			jl--;
		while (jr + 1 < m && s * w->zs[jr + 1] > s * half)
			jr++;
		if (jl > 0)
			fl = crossing(w, jl, -1, half);
		else {
			fl = w->f[0];
			open = 1;
		}
		if (jr + 1 < m)
			fr = crossing(w, jr, 1, half);
		else {
			fr = w->f[m - 1];
			open = 1;
		}
		memset(taken + jl, 1, jr - jl + 1);
		rep->nfeature_all++;
		if (rep->nfeature >= RESIDUAL_MAX_FEATURES)
			continue;
		ft = &rep->feature[rep->nfeature++];
		vertex(w, jc, s, &ft->f_hz, &ft->size);
		ft->width_hz = fr - fl;
		ft->sign = s;
		ft->index = w->idx[jc];
		ft->open = open;
	}
}

int
residual_analyse(const double *f, const double *y, const double *yhat,
    const double *sd, int n, const residual_options *opt,
    residual_report *rep, bd_error *err)
{
	residual_options o = opt ? *opt : residual_default_options();
	work w;
	double *buf, ymed, sum = 0.0;
	int i, j, m = 0;

	memset(rep, 0, sizeof *rep);
	if (n < 0 || !f || !y || !yhat)
		return bd_fail(err, BD_ERR_INVAL, "residual: bad arguments");
	for (i = 0; i < n; i++) {
		if (!(f[i] > 0.0) || (i > 0 && !(f[i] > f[i - 1])))
			return bd_fail(err, BD_ERR_INVAL, "residual: "
			    "frequencies must be positive and increasing");
		if (isfinite(y[i]) && isfinite(yhat[i]) && (!sd ||
		    (isfinite(sd[i]) && sd[i] > 0.0)))
			m++;
	}
	if (m < 4)
		return bd_fail(err, BD_ERR_NODATA,
		    "residual: %d usable points, need at least 4", m);

	rep->r = malloc(3 * (size_t)n * sizeof *rep->r);
	buf = malloc(11 * (size_t)m * sizeof *buf);
	w.idx = malloc((size_t)m * sizeof *w.idx);
	w.taken = malloc((size_t)m);
	if (!rep->r || !buf || !w.idx || !w.taken) {
		free(rep->r);
		free(buf);
		free(w.idx);
		free(w.taken);
		rep->r = NULL;
		return bd_fail(err, BD_ERR_NOMEM, "residual: out of memory");
	}
	rep->sigma = rep->r + n;
	rep->z = rep->r + 2 * n;
	w.m = m;
	w.f = buf;
	w.y = buf + m;
	w.r = buf + 2 * m;
	w.mag = buf + 3 * m;
	w.sig = buf + 4 * m;
	w.z = buf + 5 * m;
	w.zs = buf + 6 * m;
	w.tmp2 = buf + 7 * m;
	w.tmp = buf + 9 * m;	/* 2m: features keep pairs here */

	rep->n = n;
	rep->nused = m;
	for (i = j = 0; i < n; i++) {
		rep->r[i] = rep->sigma[i] = rep->z[i] = NAN;
		if (!(isfinite(y[i]) && isfinite(yhat[i]) && (!sd ||
		    (isfinite(sd[i]) && sd[i] > 0.0))))
			continue;
		w.idx[j] = i;
		w.f[j] = f[i];
		w.y[j] = y[i];
		w.r[j] = y[i] - yhat[i];
		j++;
	}
	ymed = median_abs(w.y, m, w.tmp);
	for (j = 0; j < m; j++)
		w.mag[j] = fmax(fabs(w.y[j]), o.mag_floor * ymed);

	if (sd) {
		rep->noise = RESIDUAL_NOISE_SD;
		rep->noise_c = rep->noise_exponent = NAN;
		rep->noise_exponent_se = NAN;
		for (j = 0; j < m; j++)
			w.sig[j] = sd[w.idx[j]];
	} else
		estimate_noise(&w, &o, ymed, rep);

	rep->chi2 = 0.0;
	for (j = 0; j < m; j++) {
		double q = w.r[j] / w.mag[j];
		w.z[j] = w.r[j] / w.sig[j];
		rep->chi2 += w.z[j] * w.z[j];
		sum += q * q;
		i = w.idx[j];
		rep->r[i] = w.r[j];
		rep->sigma[i] = w.sig[j];
		rep->z[i] = w.z[j];
	}
	rep->chi2_n = rep->chi2 / m;
	rep->rms_rel = sqrt(sum / m);

	randomness(&w, &o, rep);

	/* trends; tmp and tmp2 hold abscissae, ordinates and weights */
	for (j = 0; j < m; j++)
		w.tmp[j] = log(w.f[j]);
	line_fit(w.tmp, w.z, NULL, m, &rep->slope_z_logf, &rep->t_z_logf);
	for (j = 0; j < m; j++) {
		w.tmp[j] = w.r[j] / w.mag[j];
		w.tmp2[j] = (w.mag[j] / w.sig[j]) * (w.mag[j] / w.sig[j]);
	}
	line_fit(w.f, w.tmp, w.tmp2, m, &rep->slope_rel_f, &rep->t_rel_f);

	features(&w, &o, rep);
	free(buf);
	free(w.idx);
	free(w.taken);
	return BD_OK;
}

void
residual_report_free(residual_report *rep)
{
	free(rep->r);
	rep->r = rep->sigma = rep->z = NULL;
}

int
residual_lowfreq_check(int ch, const double *f, const double *y,
    const double *yhat, const double *sigma, int n, double total_mass,
    const residual_options *opt, residual_lowfreq *out, bd_error *err)
{
	residual_options o = opt ? *opt : residual_default_options();
	double sy = 0, sm = 0, sv = 0;
	int i, apms, k = 0;

	memset(out, 0, sizeof *out);
	if (ch < 0 || ch >= CH_COUNT || !f || !y || !sigma || n < 0 ||
	    o.lowfreq_n < 1)
		return bd_fail(err, BD_ERR_INVAL, "low-frequency check: bad "
		    "arguments");
	apms = ch >= CH_APMS_X;
	if (apms && !(total_mass > 0.0 && isfinite(total_mass)))
		return bd_fail(err, BD_ERR_INVAL, "low-frequency check: total "
		    "mass must be positive");
	for (i = 0; i < n && k < o.lowfreq_n; i++) {
		if (!isfinite(y[i]) || !(isfinite(sigma[i]) && sigma[i] > 0.0))
			continue;
		sy += y[i];
		sm += yhat ? yhat[i] : NAN;
		sv += sigma[i] * sigma[i];
		out->f_hi = f[i];
		k++;
	}
	if (k == 0)
		return bd_fail(err, BD_ERR_NODATA, "low-frequency check: no "
		    "measured %s", channel_name(ch));
	out->npts = k;
	out->mean = sy / k;
	out->model_mean = yhat ? sm / k : NAN;
	out->sigma_mean = sqrt(sv) / k;
	out->expected = apms ? total_mass : 1.0;
	out->dev = (out->mean - out->expected) / out->sigma_mean;
	out->supported_mass = apms ? out->mean : NAN;
	out->flag = apms ? out->dev > o.lowfreq_z :
	    fabs(out->dev) > o.lowfreq_z;
	return BD_OK;
}

double
residual_aic(double rss, int n, int k)
{
	if (n < 1 || !(rss > 0.0))
		return NAN;
	return n * log(rss / n) + 2.0 * k;
}

double
residual_aicc(double rss, int n, int k)
{
	double aic = residual_aic(rss, n, k);

	if (isnan(aic))
		return aic;
	if (n - k - 1 <= 0)
		return HUGE_VAL;
	return aic + 2.0 * k * (k + 1.0) / (n - k - 1.0);
}

int
residual_aicc_trust(int n, int k)
{
	if (n - k - 1 <= 0)
		return RESIDUAL_AICC_MEANINGLESS;
	if (2 * k > n)
		return RESIDUAL_AICC_UNRELIABLE;
	return RESIDUAL_AICC_OK;
}

double
residual_bic(double rss, int n, int k)
{
	if (n < 1 || !(rss > 0.0))
		return NAN;
	return n * log(rss / n) + k * log((double)n);
}

int
residual_criteria(const model *m, const table *t, int constraint,
    int objective, int extra, residual_ic *ic, bd_error *err)
{
	model *one = NULL;
	fitprob fp;
	double *x = NULL, *r = NULL, chi2 = 0.0;
	int i, rc, nvar;

	if (objective == FIT_OBJ_AUTO)
		objective = fitprob_objective_auto(t);
	if (objective == FIT_OBJ_GLOBAL || objective == FIT_OBJ_CHANNEL)
		objective = FIT_OBJ_SUM;
	/* fitprob wants a free variable; with none, one thawed parameter
	 * gives the same residuals (re-entry is exact) and k counts 0 */
	nvar = -1;
	for (i = 0; i < m->np && nvar < 0; i++)
		if (!m->par[i].frozen)
			nvar = 0;
	if (nvar < 0) {
		if ((one = malloc(sizeof *one)) == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		memcpy(one, m, sizeof *one);
		if (one->np > 0)
			one->par[0].frozen = 0;
		m = one;
	}
	rc = fitprob_init(&fp, m, t, constraint, objective, 0, NULL, err);
	if (rc != BD_OK) {
		free(one);
		return rc;
	}
	x = malloc(sizeof *x * (size_t)fp.n);
	r = malloc(sizeof *r * (size_t)fp.nres);
	if (x == NULL || r == NULL)
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
	else {
		fitprob_start(&fp, x);
		if (fitprob_residuals(&fp, x, r, NULL) != 0)
			chi2 = HUGE_VAL;
		for (i = 0; i < fp.ndata && isfinite(chi2); i++)
			chi2 += r[i] * r[i];
		ic->n = fp.ndata;
		ic->k = (one != NULL ? 0 : fp.n) + 1 + extra;
		ic->chi2 = chi2;
		ic->aicc = residual_aicc(chi2, ic->n, ic->k);
		ic->bic = residual_bic(chi2, ic->n, ic->k);
		ic->trust = residual_aicc_trust(ic->n, ic->k);
	}
	free(x);
	free(r);
	fitprob_free(&fp);
	free(one);
	return rc;
}

int
residual_cv_blocks(int n, int nblocks, int *block_of)
{
	int i;

	if (nblocks < 1 || nblocks > n || !block_of)
		return BD_ERR_INVAL;
	for (i = 0; i < n; i++)
		block_of[i] = (int)((long long)i * nblocks / n);
	return BD_OK;
}

int
residual_cv_interleaved(int n, int nfolds, int *fold_of)
{
	int i;

	if (nfolds < 1 || nfolds > n || !fold_of)
		return BD_ERR_INVAL;
	for (i = 0; i < n; i++)
		fold_of[i] = i % nfolds;
	return BD_OK;
}
