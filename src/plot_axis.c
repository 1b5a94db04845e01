/* plot_axis.c - the axes of a figure's panels: the x range, the y range
 * (the measured points in view, model spikes cut beyond CLIP_SPAN times
 * their spread, head room for the legend), the ticks and their labels,
 * and positions along an axis (plot_layout_int.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_layout_int.h"
#include "util.h"

/* The y range shows the measured points and at most CLIP_SPAN times
 * their spread beyond them on either side: a spike of the model beyond
 * that is cut and marked, so that one unstable pole cannot squeeze the
 * data into a corner.  Without measured points the model's own 5-95 %
 * spread serves. */
#define CLIP_SPAN 1.0

/* Axis values ---------------------------------------------------------- */

/* The smallest step of 1, 2 or 5 times a power of ten that puts at most
 * maxint intervals over span. */
static double
nice_step(double span, int maxint)
{
	static const double mult[] = { 1, 2, 5, 10 };
	double p;
	int i;

	if (maxint < 1)
		maxint = 1;
	p = pow(10, floor(log10(span / maxint)));
	for (i = 0; i < 3; i++)
		if (span / (mult[i] * p) <= maxint * (1 + 1e-9))
			break;
	return mult[i] * p;
}

/* Formats v for a tick label: plain digits from 1e-4 to below 1e6 with
 * the decimals the step needs, else a short exponent ("2e6", "5e-5"). */
static void
format_tick(double v, double step, char *buf, size_t size)
{
	double a = fabs(v);
	int dec;

	if (a < step * 1e-6)
		v = a = 0;	/* -0 and rounding noise */
	if (a == 0 || (a >= 1e-4 && a < 1e6 && step >= 1e-4)) {
		dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
		if (dec > 8)
			dec = 8;
		snprintf(buf, size, "%.*f", dec, v);
		return;
	}
	{
		char tmp[32], *e, *d;

		snprintf(tmp, sizeof tmp, "%.3g", v);
		e = strchr(tmp, 'e');
		if (e == NULL) {
			snprintf(buf, size, "%s", tmp);
			return;
		}
		*e++ = '\0';
		d = e;
		if (*d == '+')
			d++;
		else if (*d == '-')
			d++;
		while (*d == '0' && d[1] != '\0')
			d++;
		snprintf(buf, size, "%se%s%s", tmp, *e == '-' ? "-" : "", d);
	}
}

int
plot_flat(double lo, double hi)
{
	return !(hi - lo > PLOT_RANGE_MIN * fmax(fabs(lo), fabs(hi)));
}

static void
add_tick(plot_axis *a, double v, int major, double step)
{
	plot_tick *t;

	if (a->nticks >= PLOT_TICKS_MAX)
		return;
	t = &a->tick[a->nticks++];
	t->v = v;
	t->major = major;
	t->label[0] = '\0';
	if (major)
		format_tick(v, step, t->label, sizeof t->label);
}

/* Linear ticks over [a->lo, a->hi] at multiples of step. */
static void
linear_ticks(plot_axis *a, double step)
{
	double k0 = ceil(a->lo / step - 1e-9), k1 = floor(a->hi / step + 1e-9);
	long i, n;

	a->nticks = 0;
	while (k1 - k0 + 1 > PLOT_TICKS_MAX)
		step *= 2, k0 = ceil(a->lo / step - 1e-9),
		    k1 = floor(a->hi / step + 1e-9);
	if (!(k1 >= k0))	/* no tick, or NaN */
		return;
	/* An integer count: beyond 2^53, k0 + 1 == k0, and a loop on the
	 * double k would never end. */
	n = (long)(k1 - k0);
	for (i = 0; i <= n; i++)
		add_tick(a, (k0 + (double)i) * step, 1, step);
}

/* Log ticks over [a->lo, a->hi] (values, not logs): 1, 2 and 5 times the
 * powers of ten labelled, the others unlabelled, at density 0; at
 * density 1 only the powers of ten are labelled; beyond, every d-th
 * power of ten, without minor ticks. */
static void
log_ticks(plot_axis *a, int density)
{
	int k, m, k0 = (int)floor(log10(a->lo) + 1e-9);
	int k1 = (int)floor(log10(a->hi) + 1e-9), nmajor = 0, every;

	a->nticks = 0;
	every = density <= 1 ? 1 : density;
	if (k1 - k0 > 6 && every < (k1 - k0 + 5) / 6)
		every = (k1 - k0 + 5) / 6;
	for (k = k0; k <= k1; k++)
		for (m = 1; m <= 9; m++) {
			double v = m * pow(10, k);
			int major;

			if (v < a->lo * (1 - 1e-9) || v > a->hi * (1 + 1e-9))
				continue;
			if (every > 1 && (m != 1 || k % every != 0))
				continue;
			major = m == 1 || (density == 0 && (m == 2 || m == 5));
			nmajor += major;
			add_tick(a, v, major, v);
		}
	if (nmajor < 2)	/* less than a decade: label every tick */
		for (k = 0; k < a->nticks; k++)
			if (!a->tick[k].major) {
				a->tick[k].major = 1;
				format_tick(a->tick[k].v, a->tick[k].v,
				    a->tick[k].label, sizeof a->tick[k].label);
			}
}

/* Rounds [*lo, *hi] (logs) outward to 1, 2 or 5 times a power of ten. */
static void
log_round_out(double *lo, double *hi)
{
	static const double m[] = { 1, 2, 5, 10 };
	double k = floor(*lo + 1e-9), best = k;
	int i;

	for (i = 0; i < 3; i++)
		if (k + log10(m[i]) <= *lo + 1e-9)
			best = k + log10(m[i]);
	*lo = best;
	k = floor(*hi - 1e-9);
	for (i = 0; i < 4; i++)
		if (k + log10(m[i]) >= *hi - 1e-9) {
			*hi = k + log10(m[i]);
			break;
		}
}

/* Data spans --------------------------------------------------------- */

/* Whether series s is measured data (points, error bars or residual
 * stems), as opposed to a model curve or band. */
static int
is_measured(const plot_series *s)
{
	return s->style != PLOT_LINES && s->style != PLOT_BAND;
}

/* Widens [*lo, *hi] (drawn scale) by v. */
void
plot_widen(double v, double *lo, double *hi, int *any)
{
	if (!*any || v < *lo)
		*lo = v;
	if (!*any || v > *hi)
		*hi = v;
	*any = 1;
}

/* The drawn-scale span in y of the series of p that measured selects
 * (1 measured, 0 curves) at x within [xlo, xhi] (values).  Error bars
 * count.  Returns whether there was any point. */
static int
y_span(const plot_panel *p, int measured, double xlo, double xhi,
    double *lo, double *hi)
{
	int i, j, any = 0;

	for (j = 0; j < p->nseries; j++) {
		const plot_series *s = &p->series[j];

		if (is_measured(s) != measured || s->style == PLOT_BAND)
			continue;
		for (i = 0; i < s->n; i++) {
			double x = s->x[i], y = s->y[i];

			if (!plot_drawable(x, p->xlog) ||
			    !plot_drawable(y, p->ylog) || x < xlo || x > xhi)
				continue;
			plot_widen(plot_tr(y, p->ylog), lo, hi, &any);
			if (s->style == PLOT_ERRORBARS && isfinite(s->err[i])) {
				if (plot_drawable(y + s->err[i], p->ylog))
					plot_widen(plot_tr(y + s->err[i],
					    p->ylog), lo, hi, &any);
				if (plot_drawable(y - s->err[i], p->ylog))
					plot_widen(plot_tr(y - s->err[i],
					    p->ylog), lo, hi, &any);
			}
		}
	}
	return any;
}

/* The 5 % and 95 % quantiles of the model curves of p (drawn scale) at x
 * within [xlo, xhi].  Returns 0 when there is no point, -1 when out of
 * memory. */
static int
curve_quantiles(const plot_panel *p, double xlo, double xhi, double *q05,
    double *q95)
{
	int i, j, n = 0, cap = 0;
	double *v;

	for (j = 0; j < p->nseries; j++)
		if (p->series[j].style == PLOT_LINES)
			cap += p->series[j].n;
	if (cap == 0)
		return 0;
	if ((v = malloc((size_t)cap * sizeof *v)) == NULL)
		return -1;
	for (j = 0; j < p->nseries; j++) {
		const plot_series *s = &p->series[j];

		if (s->style != PLOT_LINES)
			continue;
		for (i = 0; i < s->n; i++)
			if (plot_drawable(s->x[i], p->xlog) &&
			    plot_drawable(s->y[i], p->ylog) && s->x[i] >= xlo &&
			    s->x[i] <= xhi)
				v[n++] = plot_tr(s->y[i], p->ylog);
	}
	if (n > 0) {
		qsort(v, (size_t)n, sizeof *v, util_cmp_double);
		*q05 = v[(int)floor(0.05 * (n - 1))];
		*q95 = v[(int)ceil(0.95 * (n - 1))];
	}
	free(v);
	return n > 0;
}

/* The x range of panel p (drawn scale): the caller's, or the data's,
 * rounded out to ticks on a linear axis. */
void
plot_x_range(const plot_panel *p, plot_axis *a, int density)
{
	double lo = 0, hi = 0, step;
	int i, j, any = 0;

	a->log = p->xlog;
	if (p->has_xrange) {
		a->lo = p->xmin;
		a->hi = p->xmax;
	} else {
		for (j = 0; j < p->nseries; j++)
			for (i = 0; i < p->series[j].n; i++) {
				const plot_series *s = &p->series[j];

				if (plot_drawable(s->x[i], p->xlog) &&
				    plot_drawable(s->y[i], p->ylog))
					plot_widen(plot_tr(s->x[i],
					    p->xlog), &lo, &hi, &any);
			}
		if (!any) {
			lo = 0;
			hi = 1;
		} else if (plot_flat(lo, hi)) {
			lo -= p->xlog ? 0.5 : fabs(lo) > 0 ? fabs(lo) / 2 : 1;
			hi = lo + (p->xlog ? 1 : 2 * (fabs(lo) > 0 ? fabs(lo) /
			    2 : 1));
		}
		if (!p->xlog) {
			step = nice_step(hi - lo, 6);
			lo = floor(lo / step + 1e-9) * step;
			hi = ceil(hi / step - 1e-9) * step;
		}
		a->lo = plot_untr(lo, p->xlog);
		a->hi = plot_untr(hi, p->xlog);
	}
	if (a->log)
		log_ticks(a, density);
	else
		linear_ticks(a, nice_step(a->hi - a->lo, 6 - density));
}

/* The automatic y range of p (drawn scale), before rounding: the measured
 * points, and the curves as far as CLIP_SPAN allows. */
static int
auto_y_range(const plot_panel *p, double xlo, double xhi, double *lo,
    double *hi)
{
	double mlo = 0, mhi = 0, clo = 0, chi = 0, span, cap_lo = 0, cap_hi = 0;
	int hm = y_span(p, 1, xlo, xhi, &mlo, &mhi);
	int hc = y_span(p, 0, xlo, xhi, &clo, &chi);

	if (!hm && !hc) {
		*lo = 0;
		*hi = 1;
		return 0;
	}
	if (p->yfit_all) {
		*lo = hm && (!hc || mlo < clo) ? mlo : clo;
		*hi = hm && (!hc || mhi > chi) ? mhi : chi;
		return 0;
	}
	if (hm) {
		cap_lo = mlo;
		cap_hi = mhi;
	} else if (curve_quantiles(p, xlo, xhi, &cap_lo, &cap_hi) < 0) {
		return -1;
	}
	span = cap_hi - cap_lo;
	if (plot_flat(cap_lo, cap_hi))
		span = p->ylog ? 1 : fabs(cap_hi) > 0 ? fabs(cap_hi) / 2 : 1;
	cap_lo -= CLIP_SPAN * span;
	cap_hi += CLIP_SPAN * span;
	/* The measured points, and the curves as far as the caps. */
	*lo = hm ? mlo : clo;
	*hi = hm ? mhi : chi;
	if (hc && clo < *lo)
		*lo = clo;
	if (hc && chi > *hi)
		*hi = chi;
	if (*lo < cap_lo)
		*lo = cap_lo;
	if (*hi > cap_hi)
		*hi = cap_hi;
	return 0;
}

/* Sets the y axis of p from plan: range, rounding, head room, ticks. */
int
plot_y_axis(const plot_panel *p, const plot_axis *ax, panel_plan *pl,
    plot_axis *a)
{
	double lo, hi, step = 1;
	int impulses = 0, j;

	a->log = p->ylog;
	for (j = 0; j < p->nseries; j++)
		if (p->series[j].style == PLOT_IMPULSES)
			impulses = 1;
	if (p->has_yrange) {
		a->lo = p->ymin;
		a->hi = p->ymax;
		pl->base_lo = plot_tr(a->lo, a->log);
		pl->base_hi = plot_tr(a->hi, a->log);
		if (a->log)
			log_ticks(a, pl->density[1]);
		else
			linear_ticks(a, nice_step(a->hi - a->lo,
			    6 - pl->density[1]));
		return 0;
	}
	if (auto_y_range(p, ax->lo, ax->hi, &lo, &hi) < 0)
		return -1;
	if (!a->log) {
		if (impulses || (lo >= 0 && lo <= 0.5 * hi))
			lo = lo < 0 ? lo : 0;
		if (impulses || (hi <= 0 && hi >= 0.5 * lo))
			hi = hi > 0 ? hi : 0;
	}
	if (plot_flat(lo, hi)) {
		double d = a->log ? 0.5 : fabs(lo) > 0 ? fabs(lo) / 10 : 1;

		lo -= d;
		hi += d;
	}
	if (a->log) {
		log_round_out(&lo, &hi);
	} else {
		step = nice_step(hi - lo, 6 - pl->density[1]);
		lo = floor(lo / step + 1e-9) * step;
		hi = ceil(hi / step - 1e-9) * step;
	}
	pl->base_lo = lo;
	pl->base_hi = hi;
	if (pl->head_top)
		hi += pl->head;
	else
		lo -= pl->head;
	a->lo = plot_untr(lo, a->log);
	a->hi = plot_untr(hi, a->log);
	if (a->log)
		log_ticks(a, pl->density[1]);
	else
		linear_ticks(a, step);
	return 0;
}

/* Position of value v on axis a between inches p0 and p1. */
double
plot_axis_pos(const plot_axis *a, double v, double p0, double p1)
{
	double t0 = plot_tr(a->lo, a->log), t1 = plot_tr(a->hi, a->log);

	return p0 + (plot_tr(v, a->log) - t0) / (t1 - t0) * (p1 - p0);
}

/* The value at inch q on axis a between inches p0 and p1. */
double
plot_axis_value(const plot_axis *a, double q, double p0, double p1)
{
	double t0 = plot_tr(a->lo, a->log), t1 = plot_tr(a->hi, a->log);

	return plot_untr(t0 + (q - p0) / (p1 - p0) * (t1 - t0), a->log);
}
