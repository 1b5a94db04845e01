/* plot_layout_int.h - what the files of the layout (plot_layout.c,
 * plot_axis.c, plot_clip.c) share and plot_layout.h does not publish.
 *
 * Values are the caller's numbers; the drawn scale is log10 of them on a
 * log axis and the numbers themselves on a linear one. */
#ifndef BIODYN_PLOT_LAYOUT_INT_H
#define BIODYN_PLOT_LAYOUT_INT_H

#include <math.h>

#include "plot_layout.h"

/* The state of one panel between passes. */
typedef struct panel_plan {
	int density[2];		/* tick coarseness of x and y */
	double head;		/* head room (drawn scale) at the legend's end */
	int head_top;		/* the head room is at the top */
	double base_lo, base_hi;	/* y range before head room, drawn scale */
	double wy;		/* widest y tick label */
	double legend_pt;
	int nentries;
	int note;
	double bx0, by0, bx1, by1;	/* legend and note block */
} panel_plan;

/* The value on the drawn scale: log10 on a log axis. */
static inline double
plot_tr(double v, int log)
{
	return log ? log10(v) : v;
}

static inline double
plot_untr(double t, int log)
{
	return log ? pow(10, t) : t;
}

/* Whether v can be drawn on an axis. */
static inline int
plot_drawable(double v, int log)
{
	return isfinite(v) && (!log || v > 0);
}

/* Widens [*lo, *hi] (drawn scale) by v; *any says whether the span
 * holds a value yet, and is set. */
void plot_widen(double v, double *lo, double *hi, int *any);

/* plot_axis.c: ranges and ticks.  plot_x_range sets a from p (the
 * caller's range, or the data's rounded out to ticks); plot_y_axis sets
 * a from p and the plan pl (range with head room, ticks) and records the
 * range before head room in pl; returns 0, or -1 when out of memory. */
void plot_x_range(const plot_panel *p, plot_axis *a, int density);
int plot_y_axis(const plot_panel *p, const plot_axis *ax, panel_plan *pl,
    plot_axis *a);

/* The position in inches of value v on axis a drawn between inches p0
 * and p1, and the value at inch q. */
double plot_axis_pos(const plot_axis *a, double v, double p0, double p1);
double plot_axis_value(const plot_axis *a, double q, double p0, double p1);

/* plot_clip.c: what is drawn.  The points of s that can be drawn. */
int plot_usable(const plot_series *s, const plot_panel *p);

/* The off-scale runs of curve s beyond [lo, hi] (drawn scale) within the
 * x range of ax: counts them and, with mx (room for s->n values) not
 * NULL, stores the x of each run's extreme in mx and its side (1 above,
 * -1 below) in mside. */
int plot_offscale_runs(const plot_series *s, const plot_panel *p,
    const plot_axis *ax, double lo, double hi, double *mx, int *mside);

/* The highest (top) or lowest drawn y (drawn scale) of p at x within
 * [xa, xb] (values), with curves cut at pl's range before head room.
 * Returns 0 when nothing is drawn there. */
int plot_extreme_in(const plot_panel *p, const panel_plan *pl, double xa,
    double xb, int top, double *v);

/* Fills pl->drawn with the data blocks of p: series, curves cut to the
 * clip range, and the off-scale marks of each cut curve.  Returns 0, or
 * -1 when out of memory (what was made is freed with the layout). */
int plot_make_drawn(const plot_panel *p, plot_panel_layout *pl);

#endif
