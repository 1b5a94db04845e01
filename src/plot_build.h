/* plot_build.h - the figure of the plot command (cmd_plot.c): what its
 * command line asked for, and the plot.h figure built from that: the
 * session's models evaluated on a fine frequency grid and at the
 * measured frequencies, their J (eqs. 16-21), and the panels laid out
 * for plot_render.  It reads the session and never prints: errors come
 * back as a status and a message. */
#ifndef BIODYN_PLOT_BUILD_H
#define BIODYN_PLOT_BUILD_H

#include "plot.h"
#include "session.h"

enum fig_kind { FIG_ONE, FIG_ALL, FIG_RESIDUALS, FIG_COMPARE };

/* yrange=: the default keeps the measured points in view and cuts the
 * model's spikes (plot.h); A:B is the caller's; auto holds everything. */
enum yrange_mode { YR_DATA, YR_GIVEN, YR_ALL };

/* What the command line asked for. */
typedef struct plot_request {
	int kind;		/* enum fig_kind */
	int ch;			/* the channel, or -1 for every channel */
	int model[SESSION_MAX_MODELS];	/* session indices */
	int nmodel;
	/* sets=: the data sets overlaid (session indices), model[i] the
	 * curve of set[i] and nmodel == nset; 0 for the current set alone.
	 * An overlay draws moduli only (no phase panels). */
	int set[SESSION_MAX_MODELS];
	int nset;
	int xlog, ylog;
	int has_xrange;		/* xrange=A:B */
	double xmin, xmax;
	int yrange;		/* enum yrange_mode */
	double ymin, ymax;
	int npts;		/* points of each model curve */
	double band;		/* band=LEVEL (percent) around each model
				 * curve (band.h), 0 for none */
	const char *title;	/* figure title, or NULL */
	const char *out;	/* output file, or NULL for the default */
	plot_options o;
	char font[128];		/* storage for o.font */
} plot_request;

/* What a figure points at (curves, legends, panels); opaque. */
typedef struct figure_store figure_store;

/* Evaluates the models of r on a grid of r->npts frequencies over the
 * figure's span (xrange=, the data's, or curves.h's default) and against
 * the data, and lays out fig with panels in *fsp.  *fsp is to be freed
 * with plot_build_free once fig is drawn, also after a failure.  A
 * singular system at some frequency is no failure: *singular says the
 * curves have gaps.  With r->band each curve gets its band (band.h)
 * from the data it is drawn with; a band that cannot be had is no
 * failure either (plot_build_band_info says why).  Returns BD_OK, or
 * BD_ERR_NOMEM, BD_ERR_NODATA (no data for residuals or for a band) or
 * a model's error, with a message. */
int plot_build(const session *s, const plot_request *r, plot_figure *fig,
    figure_store **fsp, int *singular, bd_error *err);

void plot_build_free(figure_store *fs);

/* What the bands of a figure built with r->band came to: how many
 * curves got one, and of the fit's n variables the most directions any
 * band could not see (nnull > 0: the bands are only local).  When a
 * curve got none, why is in why (the first such reason). */
typedef struct plot_band_info {
	int drawn, wanted;
	int nnull, n;
	char why[256];
} plot_band_info;

void plot_build_band_info(const figure_store *fs, plot_band_info *bi);

#endif
