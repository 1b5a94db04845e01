/* plot_clip.c - what a panel draws: the data blocks of its series,
 * model curves cut to the y range with their off-scale marks, and the
 * extremes that decide a legend's head room (plot_layout_int.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_layout_int.h"

/* Clipping ------------------------------------------------------------- */

/* Whether y (value) is within [lo, hi] (drawn scale): 0 inside, 1 above,
 * -1 below; 2 when it cannot be drawn. */
static int
side(double y, int log, double lo, double hi)
{
	double t;

	if (!plot_drawable(y, log))
		return 2;
	t = plot_tr(y, log);
	return t > hi + 1e-12 * fabs(hi) ? 1 : t < lo - 1e-12 * fabs(lo) ?
	    -1 : 0;
}

/* The off-scale runs of curve s: counts them and, with mx (room for s->n
 * values) not NULL, stores the x of each run's extreme and its side. */
int
plot_offscale_runs(const plot_series *s, const plot_panel *p,
    const plot_axis *ax, double lo, double hi, double *mx, int *mside)
{
	int i, n = 0, run = 0, best = -1;

	for (i = 0; i <= s->n; i++) {
		int sd = i < s->n ? side(s->y[i], p->ylog, lo, hi) : 2;

		if (run != 0 && sd != run) {
			if (best >= 0 && s->x[best] >= ax->lo &&
			    s->x[best] <= ax->hi) {
				if (mx != NULL) {
					mx[n] = s->x[best];
					mside[n] = run;
				}
				n++;
			}
			run = 0;
			best = -1;
		}
		if (sd == 1 || sd == -1) {
			if (run == 0)
				best = i;
			run = sd;
			if ((sd == 1 && s->y[i] > s->y[best]) ||
			    (sd == -1 && s->y[i] < s->y[best]))
				best = i;
		}
	}
	return n;
}

/* The point where the segment from (x0, y0) to (x1, y1) (values) crosses
 * y = c (drawn scale), interpolated on the drawn scales. */
static double
cross_x(double x0, double y0, double x1, double y1, double c, int xlog,
    int ylog)
{
	double t0 = plot_tr(y0, ylog), t1 = plot_tr(y1, ylog), u;

	u = t1 != t0 ? (c - t0) / (t1 - t0) : 0;
	return plot_untr(plot_tr(x0, xlog) + u * (plot_tr(x1, xlog) -
	    plot_tr(x0, xlog)), xlog);
}

/* Appends a point to d (room made by the caller). */
static void
put(plot_drawn *d, double x, double y)
{
	d->x[d->n] = x;
	d->y[d->n] = y;
	d->n++;
}

/* The value on the edge of [lo, hi] (drawn scale) on side sd. */
static double
edge(int sd, double lo, double hi)
{
	return sd > 0 ? hi : lo;
}

/* Fills d with curve s cut to [lo, hi] (drawn scale): a segment that
 * leaves the range ends on its edge, and a NaN breaks the line until the
 * curve comes back.  Returns 0, or -1 when out of memory. */
static int
clip_curve(const plot_series *s, const plot_panel *p, double lo, double hi,
    plot_drawn *d)
{
	int i, prev = 2, xl = p->xlog, yl = p->ylog;

	d->x = malloc((size_t)(3 * s->n + 1) * sizeof *d->x);
	d->y = malloc((size_t)(3 * s->n + 1) * sizeof *d->y);
	if (d->x == NULL || d->y == NULL)
		return -1;
	d->n = 0;
	for (i = 0; i < s->n; i++) {
		double x0 = i > 0 ? s->x[i - 1] : 0, y0 = i > 0 ? s->y[i - 1] : 0;
		int sd = isfinite(s->x[i]) ? side(s->y[i], yl, lo, hi) : 2;

		if (prev != 2 && sd != 2 && sd != prev) {
			if (prev != 0)	/* comes back in, or passes through */
				put(d, cross_x(x0, y0, s->x[i], s->y[i],
				    edge(prev, lo, hi), xl, yl),
				    plot_untr(edge(prev, lo, hi), yl));
			if (sd != 0) {	/* goes out */
				put(d, cross_x(x0, y0, s->x[i], s->y[i],
				    edge(sd, lo, hi), xl, yl),
				    plot_untr(edge(sd, lo, hi), yl));
				put(d, s->x[i], NAN);
			}
		}
		if (sd == 0)
			put(d, s->x[i], s->y[i]);
		else if (sd == 2 && prev == 0)
			put(d, isfinite(s->x[i]) ? s->x[i] : x0, NAN);
		prev = sd;
	}
	return 0;
}

/* Copies series s into d unchanged. */
static int
copy_series(const plot_series *s, plot_drawn *d)
{
	size_t n = (size_t)s->n;

	d->x = malloc(n * sizeof *d->x);
	d->y = malloc(n * sizeof *d->y);
	if (d->x == NULL || d->y == NULL)
		return -1;
	memcpy(d->x, s->x, n * sizeof *d->x);
	memcpy(d->y, s->y, n * sizeof *d->y);
	if (s->style == PLOT_ERRORBARS) {
		if ((d->err = malloc(n * sizeof *d->err)) == NULL)
			return -1;
		memcpy(d->err, s->err, n * sizeof *d->err);
	}
	d->n = s->n;
	return 0;
}

/* Fills d with band s, both edges held within [lo, hi] (drawn scale):
 * an edge beyond the range, or below zero on a log axis, is drawn on
 * its edge, so the shading stays inside the frame; a NaN edge leaves a
 * gap.  d->err holds the upper edge.  Returns 0, or -1 when out of
 * memory. */
static int
clamp_band(const plot_series *s, const plot_panel *p, double lo, double hi,
    plot_drawn *d)
{
	size_t n = (size_t)s->n;
	int i;

	d->x = malloc(n * sizeof *d->x);
	d->y = malloc(n * sizeof *d->y);
	d->err = malloc(n * sizeof *d->err);
	if (d->x == NULL || d->y == NULL || d->err == NULL)
		return -1;
	for (i = 0; i < s->n; i++) {
		double a = s->y[i], b = s->yhi[i];
		int ok = isfinite(a) && isfinite(b);

		d->x[i] = s->x[i];
		a = plot_drawable(a, p->ylog) ? plot_tr(a, p->ylog) : lo;
		b = plot_drawable(b, p->ylog) ? plot_tr(b, p->ylog) : lo;
		d->y[i] = ok ? plot_untr(fmin(fmax(a, lo), hi), p->ylog) : NAN;
		d->err[i] = ok ? plot_untr(fmin(fmax(b, lo), hi), p->ylog) :
		    NAN;
	}
	d->n = s->n;
	return 0;
}

/* Points of s that can be drawn (a band's by its upper edge). */
int
plot_usable(const plot_series *s, const plot_panel *p)
{
	int i, n = 0;

	for (i = 0; i < s->n; i++)
		n += plot_drawable(s->x[i], p->xlog) &&
		    plot_drawable(s->style == PLOT_BAND ? s->yhi[i] : s->y[i],
		    p->ylog);
	return n;
}

/* The highest (top) or lowest drawn y (drawn scale) of the panel at x
 * within [xa, xb] (values), with curves cut at the clip range.  Returns
 * 0 when nothing is drawn there. */
int
plot_extreme_in(const plot_panel *p, const panel_plan *pl, double xa,
    double xb, int top, double *v)
{
	int i, j, any = 0;
	double lo = 0, hi = 0;

	for (j = 0; j < p->nseries; j++) {
		const plot_series *s = &p->series[j];

		for (i = 0; i < s->n; i++) {
			double x = s->x[i], t;
			double y = s->style == PLOT_BAND && top ? s->yhi[i] :
			    s->y[i];

			if (!plot_drawable(x, p->xlog) ||
			    !plot_drawable(y, p->ylog) || x < xa || x > xb)
				continue;
			t = plot_tr(y, p->ylog);
			if (s->style == PLOT_ERRORBARS && isfinite(s->err[i])) {
				double e = top ? y + s->err[i] : y - s->err[i];

				if (plot_drawable(e, p->ylog))
					t = plot_tr(e, p->ylog);
			}
			if (s->style == PLOT_LINES || s->style == PLOT_BAND) {
				if (t > pl->base_hi)
					t = pl->base_hi;
				if (t < pl->base_lo)
					t = pl->base_lo;
			}
			plot_widen(t, &lo, &hi, &any);
		}
	}
	*v = top ? hi : lo;
	return any;
}

/* The data blocks of panel i: series, curves cut to the clip range, and
 * the off-scale marks of each cut curve. */
int
plot_make_drawn(const plot_panel *p, plot_panel_layout *pl)
{
	int j, nmodel = 0, nmeasured = 0;

	pl->drawn = calloc((size_t)(2 * p->nseries + 1), sizeof *pl->drawn);
	if (pl->drawn == NULL)
		return -1;
	for (j = 0; j < p->nseries; j++) {
		const plot_series *s = &p->series[j];
		plot_drawn *d;

		if (plot_usable(s, p) == 0)
			continue;
		d = &pl->drawn[pl->ndrawn++];
		d->series = j;
		d->style = s->style;
		switch (s->style) {
		case PLOT_LINES:
			d->ls = PLOT_LS_MODEL(nmodel++);
			break;
		case PLOT_POINTS:
		case PLOT_ERRORBARS:
			d->ls = PLOT_LS_MEASURED(nmeasured++);
			break;
		case PLOT_IMPULSES:
			d->ls = PLOT_LS_IMPULSE;
			pl->impulses = 1;
			break;
		case PLOT_BAND:		/* the colour of the curve after it */
			d->ls = PLOT_LS_MODEL(nmodel);
			if (clamp_band(s, p, pl->clip_lo, pl->clip_hi, d) < 0)
				return -1;
			continue;
		}
		if (s->style != PLOT_LINES) {
			if (copy_series(s, d) < 0)
				return -1;
			continue;
		}
		if (clip_curve(s, p, pl->clip_lo, pl->clip_hi, d) < 0)
			return -1;
		{
			double *mx = malloc((size_t)(s->n + 1) * sizeof *mx);
			int *ms = malloc((size_t)(s->n + 1) * sizeof *ms);
			int k, n;
			plot_drawn *m;

			if (mx == NULL || ms == NULL) {
				free(mx);
				free(ms);
				return -1;
			}
			n = plot_offscale_runs(s, p, &pl->axis[0], pl->clip_lo,
			    pl->clip_hi, mx, ms);
			if (n > 0) {
				m = &pl->drawn[pl->ndrawn++];
				m->series = j;
				m->markers = 1;
				m->style = PLOT_POINTS;
				m->ls = d->ls;
				m->x = malloc((size_t)n * sizeof *m->x);
				m->y = malloc((size_t)n * sizeof *m->y);
				if (m->x == NULL || m->y == NULL) {
					free(mx);
					free(ms);
					return -1;
				}
				for (k = 0; k < n; k++) {
					m->x[k] = mx[k];
					m->y[k] = plot_untr(ms[k] > 0 ?
					    pl->clip_hi : pl->clip_lo, p->ylog);
				}
				m->n = n;
			}
			free(mx);
			free(ms);
		}
	}
	return 0;
}
