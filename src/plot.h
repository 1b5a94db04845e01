/* plot.h - publication figures through gnuplot.
 *
 * The caller describes a figure (a grid of panels, each with labelled axes
 * and series of points or curves) and plot_render() turns it into a PNG,
 * PDF or SVG file by running gnuplot as a child process.  The module knows
 * nothing about the model: it draws numbers it is given.
 *
 * All strings the caller gives (titles, labels, legend entries, notes,
 * file names) are passed to gnuplot as quoted strings and printed
 * literally (no enhanced-text markup).  Strings with control characters,
 * newlines included, are refused.  The caller keeps ownership of every
 * string and array; plot_render() only reads them. */
#ifndef BIODYN_PLOT_H
#define BIODYN_PLOT_H

#include <signal.h>
#include <stdio.h>

#include "status.h"

/* How a series is drawn. */
enum plot_style {
	PLOT_LINES,		/* a model curve: coloured line, own dash type */
	PLOT_POINTS,		/* measured data: black open markers */
	PLOT_ERRORBARS,		/* measured data with err[] = sd: markers, bars */
	PLOT_IMPULSES,		/* residuals: bars from zero, zero line drawn */
	PLOT_BAND		/* a model's confidence band: shaded from y
				 * to yhi in the colour of the next curve
				 * (list it just before its curve, which is
				 * then drawn over it); like a curve, it is
				 * cut at the y range and never widens it */
};

/* Where a panel's legend goes. */
enum plot_key {
	PLOT_KEY_TOP_RIGHT,	/* the default */
	PLOT_KEY_TOP_LEFT,
	PLOT_KEY_BOTTOM_RIGHT,
	PLOT_KEY_BOTTOM_LEFT,
	PLOT_KEY_NONE
};

/* Units of plot_options.width/height for PDF and SVG. */
enum plot_unit {
	PLOT_INCH,
	PLOT_CM
};

typedef struct plot_series {
	const char *title;	/* legend entry; NULL or "" for none */
	enum plot_style style;
	int n;			/* points; a series with n == 0 is left out */
	const double *x;	/* n values */
	const double *y;	/* n values; NAN leaves a gap */
	const double *err;	/* n values, PLOT_ERRORBARS only */
	const double *yhi;	/* n values, PLOT_BAND only: the upper edge */
} plot_series;

typedef struct plot_panel {
	const char *title;	/* above the panel; NULL for none */
	const char *xlabel;	/* with units: "Frequency (Hz)" */
	const char *ylabel;	/* with units: "STHT (-)" */
	const char *note;	/* text inside the panel, or NULL */
	int xlog, ylog;		/* non-zero for a logarithmic axis */
	int has_xrange, has_yrange;	/* non-zero: use the limits below */
	double xmin, xmax, ymin, ymax;
	/* Without has_yrange the y range keeps the measured points (every
	 * series but PLOT_LINES and PLOT_BAND) in view and cuts model
	 * curves that go further than the points' spread beyond them,
	 * marking each cut spike "off scale"; without measured points the
	 * curves' own 5-95 % spread serves.  yfit_all non-zero: the range
	 * holds everything but bands.  A band never widens the range: it
	 * is held within it. */
	int yfit_all;
	enum plot_key key;
	const plot_series *series;
	int nseries;
} plot_panel;

/* rows x cols panels, filled row by row; npanels <= rows * cols. */
typedef struct plot_figure {
	const char *title;	/* over the whole figure, or NULL */
	int rows, cols;
	const plot_panel *panels;
	int npanels;
} plot_figure;

/* Output options.  width and height are pixels for PNG and inches or
 * centimetres (unit) for PDF and SVG; 0 picks a size for the layout: one
 * journal column (3.5 x 2.6 in, or 1050 x 780 px) for a single panel and
 * a full page width (7 in) for a grid.  An SVG is written with 72 units an
 * inch, so its text keeps the same size against the figure as in the PDF,
 * and states its width and height in cm or inches, so that every viewer
 * draws it at the size asked for.  Margins, ticks and legends come from
 * plot_layout.h: every text is placed at screen coordinates from the real
 * label widths, so the three formats look alike.
 * fontsize is in points at the printed size; a PNG is drawn as if printed
 * at dpi pixels an inch, so the same options give the same look in every
 * format.  linewidth scales every line.  keep, when non-zero, also writes
 * FIGURE.gp and FIGURE.dat beside FIGURE.ext: a standalone script and its
 * data that reproduce the figure when gnuplot runs FIGURE.gp in that
 * directory. */
typedef struct plot_options {
	double width, height;
	enum plot_unit unit;
	double dpi;
	const char *font;
	double fontsize;
	double linewidth;
	int keep;
	/* When not NULL, polled while the figure is made: once *stop is
	 * set, gnuplot is ended and plot_render gives BD_ERR_INTERRUPTED
	 * (nothing written).  *stop is left set. */
	volatile sig_atomic_t *stop;
} plot_options;

/* Returns the defaults: size 0 (by layout), inches, 300 dpi, DejaVu Sans
 * at 9 pt, line width 1, keep off, no stop flag. */
plot_options plot_default_options(void);

/* The gnuplot program to run: $BIODYN_GNUPLOT when set and not empty,
 * else "gnuplot" (looked up on PATH).  The string is not to be freed. */
const char *plot_gnuplot_program(void);

/* Writes s to f as a gnuplot string expression that gnuplot takes
 * literally (single-quoted parts; no `command`, no @macro, no escapes).
 * s must pass plot_check_text. */
void plot_quote(FILE *f, const char *s);

/* Refuses a string with control characters (newlines included), which
 * would end a gnuplot command in the middle of a string.  what names the
 * string in the message.  NULL is accepted.  Returns BD_OK or
 * BD_ERR_INVAL. */
int plot_check_text(const char *s, const char *what, bd_error *err);

/* Runs prog (looked up on PATH, no shell) with the len bytes of script
 * on its standard input and waits for it; *status gets the wait status.
 * With text not NULL, what prog prints on either stream is collected
 * into *text (malloc'd, NUL-terminated, the first 8 KiB; the caller
 * frees it); with text NULL, prog writes to biodyn's own standard output
 * and error, which the caller flushes first.  SIGPIPE is blocked while
 * writing, so a program that dies early gives EPIPE here rather than
 * killing biodyn.  Returns BD_OK when prog ran (whatever its status),
 * BD_ERR_UNSUPPORTED when it cannot be started, BD_ERR_IO or
 * BD_ERR_NOMEM with a message. */
int plot_run_script(const char *prog, const char *script, size_t len,
    char **text, int *status, bd_error *err);

/* plot_run_script, polling *stop (when stop is not NULL) while prog
 * runs.  With text not NULL, prog runs in a process group of its own, so
 * that a Ctrl-C at the terminal reaches biodyn alone.  Once *stop is set,
 * prog gets SIGTERM (SIGKILL if it has not ended within a second), is
 * waited for, and the call returns BD_ERR_INTERRUPTED with "interrupted"
 * in err (*text is then NULL). */
int plot_run_script_stop(const char *prog, const char *script, size_t len,
    char **text, int *status, volatile sig_atomic_t *stop, bd_error *err);

/* Draws fig into outfile, whose extension picks the format: .png
 * (pngcairo), .pdf (pdfcairo) or .svg.  The file appears only when
 * gnuplot succeeded; before that gnuplot draws into a temporary file,
 * written by util.h's write path: beside the target (a symbolic link is
 * followed and stays), removed on failure; a device or a pipe is written
 * in place after gnuplot succeeded, from a temporary file in $TMPDIR
 * (default /tmp).  With o->keep, FIGURE.gp and FIGURE.dat are written the
 * same way and renamed with the figure.  o may be NULL for the defaults.
 * Returns BD_OK; BD_ERR_INVAL for a bad figure, string or extension;
 * BD_ERR_UNSUPPORTED when gnuplot is missing or lacks the cairo
 * terminals; BD_ERR_IO when a file cannot be written or gnuplot fails,
 * with the path and the first lines gnuplot printed in err.  Never
 * prints.  Strings are drawn literally (no enhanced-text markup). */
int plot_render(const plot_figure *fig, const plot_options *o,
    const char *outfile, bd_error *err);

/* What plot_render_info found while drawing. */
typedef struct plot_info {
	double fontsize;	/* points used: o's, or less when the labels
				 * did not fit at that size (down to half) */
	int offscale;		/* model spikes cut at the y range and marked */
} plot_info;

/* plot_render, filling *info (when not NULL) on success. */
int plot_render_info(const plot_figure *fig, const plot_options *o,
    const char *outfile, plot_info *info, bd_error *err);

#endif
