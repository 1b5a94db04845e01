/* cmd_tui.c - the terminal screens as commands: edit, view. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cmd.h"
#include "curves.h"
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
 * want[CH_COUNT].  Returns 0 for words it does not know. */
static int
view_channels(int argc, char **argv, int *want)
{
	int kind = -1, axis = -1, i, ch;

	for (i = 1; i < argc; i++) {
		if (strcmp(argv[i], "all") == 0 && argc == 2)
			continue;
		else if (strcmp(argv[i], "stht") == 0 && kind < 0)
			kind = 0;
		else if (strcmp(argv[i], "apms") == 0 && kind < 0)
			kind = 1;
		else if (strlen(argv[i]) == 1 && strchr("xyz", argv[i][0]) &&
		    axis < 0)
			axis = (int)(strchr("xyz", argv[i][0]) - "xyz");
		else
			return 0;
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		want[ch] = (kind < 0 || ch / 3 == kind) &&
		    (axis < 0 || ch % 3 == axis);
	return 1;
}

static int
cmd_view(session *s, int argc, char **argv)
{
	static const char *const title[CH_COUNT] = { "STHT x", "STHT y",
		"STHT z", "APMS x", "APMS y", "APMS z" };
	const table *t = s->data;
	tui_view_panel p[CH_COUNT];
	double lo, hi, *f, *out;
	response_ws *ws;
	bd_error err;
	int want[CH_COUNT], np = 0, ch, rc, cols, lines;

	if (!view_channels(argc, argv, want))
		return cmd_usage(s, cmd_find("view"));
	curves_span(t, 1, &lo, &hi);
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
		np++;
	}
	term_size(&cols, &lines);
	rc = tui_view_plot(plot_gnuplot_program(), p, np, cols, lines, &err);
	free(f);
	free(out);
	if (rc != BD_OK)
		return cmd_error(s, "view: %s", err.msg);
	return CMD_OK;
}

static const char *const view_words[] = { "stht", "apms", "all", "x", "y",
	"z", NULL };

const cmd cmd_table_tui[] = {
	{ "edit", "edit", "edit the K and C matrices on a full screen",
	  "Shows each connection's K and C as 3x3 grids.  Keys: arrows or\n"
	  "hjkl move, PgUp/PgDn page, Enter or a digit types a value (Enter\n"
	  "accepts, Esc abandons), f freezes or thaws, b sets bounds,\n"
	  "u undoes, q quits keeping the changes, ? lists the keys.\n"
	  "Needs a terminal.", cmd_edit, NULL, NULL, NULL, CMD_CHANGES_MODELS,
	  NULL },
	{ "view", "view [stht|apms] [x|y|z] | view all",
	  "measured vs model as a text plot in the terminal",
	  "Plots through gnuplot's dumb terminal ($BIODYN_GNUPLOT, else\n"
	  "gnuplot), sized to the terminal (80x24, or $COLUMNS x $LINES,\n"
	  "when not at one).  The model curve covers the data's frequencies,\n"
	  "0.5-20 Hz without data.", cmd_view, view_words, NULL, NULL,
	  0, NULL },
	{ NULL }
};
