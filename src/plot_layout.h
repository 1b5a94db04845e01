/* plot_layout.h - where everything of a figure goes, before gnuplot runs.
 *
 * plot_layout() decides the axis ranges, the ticks and their labels, the
 * margins of every panel (from the widths of the real tick labels), the
 * legends and notes, and clips model curves to the y range, marking the
 * spikes it cut off.  Every text of the figure gets a position in inches
 * from the bottom left of the canvas, so gnuplot draws text at screen
 * coordinates and the figure looks the same in every format: gnuplot's
 * own placement of labels depends on each terminal's idea of a character
 * size, which for the SVG terminal is far from the real font.
 *
 * Text widths are estimated from the advance widths of DejaVu Sans (the
 * default font); other fonts get the same estimate, which is close for
 * the usual sans and serif faces.  The layout is pure computation: it
 * never prints and never runs gnuplot. */
#ifndef BIODYN_PLOT_LAYOUT_H
#define BIODYN_PLOT_LAYOUT_H

#include "plot.h"
#include "status.h"

#define PLOT_TICKS_MAX 64

/* The narrowest axis range, relative to the larger magnitude of its
 * ends: below it, a double no longer tells the ticks apart. */
#define PLOT_RANGE_MIN 1e-12
/* The widest: ends and width of a range stay finite with room for the
 * layout's arithmetic. */
#define PLOT_RANGE_MAX 1e300

/* Whether [lo, hi] is too narrow to draw (equal ends, a few ulps apart,
 * or NaN): such a range is widened, or refused when the user gave it. */
int plot_flat(double lo, double hi);

enum plot_just { PLOT_LEFT, PLOT_CENTRE, PLOT_RIGHT };

/* One piece of text: anchored at (x, y) inches, y its vertical centre. */
typedef struct plot_text {
	double x, y;
	double pt;		/* font size, points */
	enum plot_just just;
	int rotate;		/* non-zero: turned 90 degrees anticlockwise */
	int grey;		/* a note: drawn in grey */
	char *s;		/* owned */
} plot_text;

/* A box around a text, inches: for the overlap checks. */
typedef struct plot_box {
	double x0, y0, x1, y1;
} plot_box;

/* A legend sample. */
enum plot_sample { SAMPLE_LINE, SAMPLE_POINT, SAMPLE_ERRORBAR,
	SAMPLE_OFFSCALE, SAMPLE_BAND };
typedef struct plot_mark {
	enum plot_sample kind;
	int style;		/* gnuplot line style */
	double x0, x1, y;	/* inches; a point sits at (x0 + x1) / 2 */
	double size;		/* point size factor */
	double pt;		/* the legend's font size */
} plot_mark;

/* One data block of a panel's plot command. */
typedef struct plot_drawn {
	int series;		/* the plot_series it comes from */
	int markers;		/* non-zero: the off-scale marks of that series */
	enum plot_style style;
	int ls;			/* gnuplot line style */
	int n;
	double *x, *y, *err;	/* owned; err only for PLOT_ERRORBARS, and
				 * for PLOT_BAND its upper edge */
} plot_drawn;

typedef struct plot_tick {
	double v;
	int major;		/* labelled */
	char label[48];
} plot_tick;

typedef struct plot_axis {
	double lo, hi;		/* the range drawn */
	int log;
	int nticks;
	plot_tick tick[PLOT_TICKS_MAX];
} plot_axis;

typedef struct plot_panel_layout {
	double x0, y0, x1, y1;	/* the plot area, inches */
	plot_axis axis[2];	/* x, y */
	double clip_lo, clip_hi;	/* curves are cut at these y */
	int impulses;		/* draw the zero line */
	int nclipped;		/* spikes marked off scale */
	plot_text *text;
	int ntext;
	plot_mark *mark;
	int nmark;
	plot_drawn *drawn;
	int ndrawn;
} plot_panel_layout;

typedef struct plot_layout {
	double win, hin;	/* canvas, inches */
	double pt;		/* font size of the text: the options', or
				 * smaller when the canvas was too small */
	plot_panel_layout *panel;
	int npanels;
	plot_text *text;	/* the figure title */
	int ntext;
} plot_layout;

/* The gnuplot line style of model curve k and measured series k. */
#define PLOT_LS_MODEL(k) (1 + (k) % 6)
#define PLOT_LS_MEASURED(k) (11 + (k) % 6)
#define PLOT_LS_IMPULSE 21

/* Lays out fig (already checked) on a canvas of win x hin inches with the
 * font size of o, or a smaller one (down to half) when the labels do not
 * fit at that size; l->pt tells.  Fills *l, which the caller releases
 * with plot_layout_free (also after a failure).  Returns BD_OK,
 * BD_ERR_NOMEM, or BD_ERR_INVAL when the canvas is too small even so
 * (the message says what to change). */
int plot_layout_make(const plot_figure *fig, const plot_options *o,
    double win, double hin, plot_layout *l, bd_error *err);
void plot_layout_free(plot_layout *l);

/* The estimated width in inches of s (UTF-8) at pt points. */
double plot_text_width(const char *s, double pt);

/* The box of t, inches. */
plot_box plot_text_box(const plot_text *t);

#endif
