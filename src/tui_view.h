/* tui_view.h - text plots in the terminal through gnuplot's dumb
 * terminal: measured points against a model curve. */
#ifndef BIODYN_TUI_VIEW_H
#define BIODYN_TUI_VIEW_H

#include <signal.h>
#include <stdio.h>

#include "status.h"

typedef struct tui_view_panel {
	const char *title;		/* e.g. "STHT z" */
	const char *ylabel;		/* e.g. "|P5/P0|" */
	const double *mf, *mv;		/* model curve, mn points, or NULL */
	int mn;
	const double *df, *dv;		/* measured points (NAN skipped) */
	int dn;
	int has_xrange, has_yrange;	/* the axes' ranges, else gnuplot's */
	double xlo, xhi, ylo, yhi;
	int cut;			/* the curve leaves the y range */
} tui_view_panel;

/* Draws the panels (one, or a grid of them) as a cols x lines text plot,
 * each on its ranges (a curve is cut at the y range's ends, and its
 * legend then says "off scale cut")
 * on standard output by running `program` (gnuplot) with the script on a
 * pipe (plot.h's plot_run_script; no shell is involved).  Returns BD_OK,
 * or BD_ERR_IO when the program cannot be run or fails, BD_ERR_NODATA
 * when no panel has a point, BD_ERR_INVAL when a title or label holds a
 * control character (nothing is run then), BD_ERR_INTERRUPTED when *stop
 * became nonzero while gnuplot drew (gnuplot is ended), with a message.
 * stop may be NULL. */
int tui_view_plot(const char *program, const tui_view_panel *p, int np,
    int cols, int lines, volatile sig_atomic_t *stop, bd_error *err);

/* Appends s to fp as a gnuplot string expression that gnuplot takes
 * literally: single-quoted parts, where gnuplot substitutes nothing.  In
 * double quotes gnuplot 5.4 runs `command` and reads escapes, so those
 * are never used.  Returns BD_OK, or BD_ERR_INVAL when s holds a
 * control character (plot.h's plot_check_text). */
int tui_view_quote(FILE *fp, const char *s);

#endif
