/* cmd_tui.c - the terminal screens as commands: edit, view. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cmd.h"
#include "curves.h"
#include "interrupt.h"
#include "plot.h"
#include "response.h"
#include "tui_screen.h"
#include "tui_view.h"

#define VIEW_POINTS 400	/* model curve points */

static int
cmd_edit(session *s, int argc, char **argv)
{
	bd_error err;

	if (argc != 1)
		return cmd_usage(s, cmd_find("edit"));
	if (!s->interactive)
		return cmd_error(s, "edit needs a terminal");
	if (tui_edit_run(s, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

/* The size of the terminal on stdout; 80x24 when it is not one (the
 * COLUMNS and LINES variables may say otherwise). */
static void
term_size(int *cols, int *lines)
{
	struct winsize ws;
	const char *c = getenv("COLUMNS"), *l = getenv("LINES");

	*cols = 80;
	*lines = 24;
	if (isatty(1) && ioctl(1, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 &&
	    ws.ws_row > 0) {
		*cols = ws.ws_col;
		*lines = ws.ws_row - 1;	/* room for the prompt */
	} else {
		if (c != NULL && atoi(c) >= 40)
			*cols = atoi(c);
		if (l != NULL && atoi(l) >= 10)
			*lines = atoi(l);
	}
}

/* Picks the channels of `view [stht|apms] [x|y|z] | view all` into
 * want[CH_COUNT], and xrange=A:B and yrange=A:B|auto into *r (has_* set
 * for a range given).  Returns CMD_OK, or CMD_FAIL after the usage or
 * the range's error. */
typedef struct view_ranges {
	int has_x, has_y, yauto;
	double xlo, xhi, ylo, yhi;
} view_ranges;

static int
view_words_parse(session *s, int argc, char **argv, int *want,
    view_ranges *r)
{
	int i, ch, kind = -1, axis = -1, all = 0, nw = 0;

	memset(r, 0, sizeof *r);
	for (i = 1; i < argc; i++) {
		if (strncmp(argv[i], "xrange=", 7) == 0) {
			if (cmd_parse_range(s, "xrange", argv[i] + 7, &r->xlo,
			    &r->xhi) != CMD_OK)
				return CMD_FAIL;
			if (!(r->xlo >= 0))
				return cmd_error(s, "xrange=%s: frequencies are "
				    "not negative", argv[i] + 7);
			r->has_x = 1;
			continue;
		}
		if (strncmp(argv[i], "yrange=", 7) == 0) {
			if (strcmp(argv[i] + 7, "auto") == 0)
				r->yauto = 1;
			else if (cmd_parse_range(s, "yrange", argv[i] + 7,
			    &r->ylo, &r->yhi) != CMD_OK)
				return CMD_FAIL;
			else
				r->has_y = 1;
			continue;
		}
		nw++;
		if (strcmp(argv[i], "all") == 0)
			all = 1;
		else if (strcmp(argv[i], "stht") == 0 && kind < 0)
			kind = 0;
		else if (strcmp(argv[i], "apms") == 0 && kind < 0)
			kind = 1;
		else if (strlen(argv[i]) == 1 && strchr("xyz", argv[i][0]) &&
		    axis < 0)
			axis = (int)(strchr("xyz", argv[i][0]) - "xyz");
		else
			return cmd_usage(s, cmd_find("view"));
	}
	if (all && nw != 1)
		return cmd_usage(s, cmd_find("view"));
	for (ch = 0; ch < CH_COUNT; ch++)
		want[ch] = (kind < 0 || ch / 3 == kind) &&
		    (axis < 0 || ch % 3 == axis);
	return CMD_OK;
}

/* Widens [*lo, *hi] (*any: not empty yet) by the finite y of the points
 * whose x lies in [xlo, xhi]. */
static void
widen(const double *x, const double *y, int n, double xlo, double xhi,
    double *lo, double *hi, int *any)
{
	int i;

	for (i = 0; x != NULL && i < n; i++)
		if (isfinite(y[i]) && x[i] >= xlo && x[i] <= xhi) {
			if (!*any || y[i] < *lo)
				*lo = y[i];
			if (!*any || y[i] > *hi)
				*hi = y[i];
			*any = 1;
		}
}

/* The y range of panel p when none is given, as plot's: the measured
 * points, and the model curve at most their spread beyond them (a spike
 * is cut, and the legend says so); from 0 when the points lie well above
 * it.  Without measured points (or with yrange=auto) gnuplot's own. */
static void
view_y_range(tui_view_panel *p, double xlo, double xhi)
{
	double mlo = 0, mhi = 0, clo = 0, chi = 0, span;
	int hm = 0, hc = 0;

	widen(p->df, p->dv, p->dn, xlo, xhi, &mlo, &mhi, &hm);
	widen(p->mf, p->mv, p->mn, xlo, xhi, &clo, &chi, &hc);
	if (!hm)
		return;
	span = mhi - mlo;
	if (!(span > 1e-9 * fabs(mhi)))
		span = fabs(mhi) > 0 ? fabs(mhi) / 2 : 1;
	p->ylo = hc && clo < mlo ? clo : mlo;
	p->yhi = hc && chi > mhi ? chi : mhi;
	if (p->ylo < mlo - span) {
		p->ylo = mlo - span;
		p->cut = 1;
	}
	if (p->yhi > mhi + span) {
		p->yhi = mhi + span;
		p->cut = 1;
	}
	if (p->ylo >= 0 && p->ylo <= 0.5 * p->yhi)
		p->ylo = 0;
	p->has_yrange = 1;
}

static int
cmd_view(session *s, int argc, char **argv)
{
	static const char *const title[CH_COUNT] = { "STHT x", "STHT y",
		"STHT z", "APMS x", "APMS y", "APMS z" };
	const table *t = s->data;
	tui_view_panel p[CH_COUNT];
	view_ranges vr;
	double lo, hi, *f, *out;
	response_ws *ws;
	bd_error err;
	int want[CH_COUNT], np = 0, ch, rc, cols, lines;

	if (view_words_parse(s, argc, argv, want, &vr) != CMD_OK)
		return CMD_FAIL;
	curves_span(t, 1, &lo, &hi);
	if (vr.has_x) {
		lo = vr.xlo > 0 ? vr.xlo : vr.xhi / VIEW_POINTS;
		hi = vr.xhi;
	}
	f = malloc(VIEW_POINTS * sizeof *f);
	out = malloc(CH_COUNT * VIEW_POINTS * sizeof *out);
	ws = response_alloc(S_MODEL(s), VIEW_POINTS);
	if (f == NULL || out == NULL || ws == NULL) {
		free(f);
		free(out);
		response_free(ws);
		return cmd_error(s, "out of memory");
	}
	curves_grid(CURVES_LINEAR, lo, hi, VIEW_POINTS, f);
	/* eqs. 10-15 on a fine grid over the data's range */
	rc = response_eval(S_MODEL(s), NULL, f, VIEW_POINTS, out, ws);
	response_free(ws);
	if (rc != BD_OK && rc != BD_ERR_SINGULAR) {
		if (t == NULL) {
			free(f);
			free(out);
			return cmd_error(s, "view: model response: %s",
			    bd_strerror(rc));
		}
		cmd_warn(s, "view: model response: %s; showing the data only",
		    bd_strerror(rc));
	}
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!want[ch])
			continue;
		memset(&p[np], 0, sizeof p[np]);
		p[np].title = title[ch];
		p[np].ylabel = ch < CH_APMS_X ? "|STHT|" : "APMS (kg)";
		if (rc == BD_OK || rc == BD_ERR_SINGULAR) {
			p[np].mf = f;
			p[np].mv = out + ch * VIEW_POINTS;
			p[np].mn = VIEW_POINTS;
		}
		if (t != NULL && t->val[ch] != NULL) {
			p[np].df = t->freq;
			p[np].dv = t->val[ch];
			p[np].dn = t->n;
		}
		p[np].has_xrange = vr.has_x;
		p[np].xlo = vr.xlo;
		p[np].xhi = vr.xhi;
		if (vr.has_y) {
			double clo = 0, chi = 0;
			int hc = 0;

			p[np].has_yrange = 1;
			p[np].ylo = vr.ylo;
			p[np].yhi = vr.yhi;
			widen(p[np].mf, p[np].mv, p[np].mn, lo, hi, &clo, &chi,
			    &hc);
			p[np].cut = hc && (clo < vr.ylo || chi > vr.yhi);
		} else if (!vr.yauto)
			view_y_range(&p[np], lo, hi);
		np++;
	}
	term_size(&cols, &lines);
	rc = tui_view_plot(plot_gnuplot_program(), p, np, cols, lines,
	    &session_interrupted, &err);
	free(f);
	free(out);
	if (rc != BD_OK)
		return cmd_error(s, "view: %s", err.msg);
	return CMD_OK;
}

static const char *const view_words[] = { "stht", "apms", "all", "x", "y",
	"z", NULL };
static const char *const view_keys[] = { "xrange", "yrange", NULL };

const cmd cmd_table_tui[] = {
	{ "edit", "edit", "edit the K and C matrices on a full screen",
	  "Shows each connection's K and C as 3x3 grids.  Keys: arrows or\n"
	  "hjkl move, PgUp/PgDn page, Enter or a digit types a value (Enter\n"
	  "accepts, Esc abandons), f freezes or thaws, b sets bounds,\n"
	  "u undoes, q quits keeping the changes, ? lists the keys.\n"
	  "Entries of an axis a connection does not act along show -.\n"
	  "Needs a terminal of 72x11 or more.", cmd_edit, NULL, NULL, NULL, CMD_CHANGES_MODELS,
	  NULL },
	{ "view", "view [stht|apms] [x|y|z] | view all [xrange=A:B] "
	  "[yrange=A:B|auto]",
	  "measured vs model as a text plot in the terminal",
	  "Plots through gnuplot's dumb terminal ($BIODYN_GNUPLOT, else\n"
	  "gnuplot), sized to the terminal (80x24, or $COLUMNS x $LINES,\n"
	  "when not at one).  The model curve covers the data's frequencies,\n"
	  "0.5-20 Hz without data, or xrange= (Hz).  The y range follows the\n"
	  "measured points, as plot's does: a model spike beyond their spread\n"
	  "is cut, and the legend says \"off scale cut\"; yrange=A:B sets it,\n"
	  "yrange=auto shows the whole curve.", cmd_view, view_words,
	  view_keys, NULL, 0, NULL },
	{ NULL }
};
