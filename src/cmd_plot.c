/* cmd_plot.c - plot: figures of models against the measured data.
 *
 * The command builds a plot.h figure (panels of measured points and model
 * curves) and leaves the drawing to plot_render(), which quotes every
 * string it passes to gnuplot.  Model curves are evaluated on a fine
 * frequency grid, not only at the measured frequencies. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd.h"
#include "curves.h"
#include "objective.h"
#include "plot.h"
#include "response.h"
#include "util.h"

enum fig_kind { FIG_ONE, FIG_ALL, FIG_RESIDUALS, FIG_COMPARE };

/* yrange=: the default keeps the measured points in view and cuts the
 * model's spikes (plot.h); A:B is the caller's; auto holds everything. */
enum yrange_mode { YR_DATA, YR_GIVEN, YR_ALL };

#define DEFAULT_POINTS 400
#define LEGEND_MAX (MODEL_NAME_MAX + 48)

/* What the command line asked for. */
typedef struct plot_request {
	int kind;		/* enum fig_kind */
	int ch;			/* the channel, or -1 for every channel */
	int model[SESSION_MAX_MODELS];	/* session indices */
	int nmodel;
	int xlog, ylog;
	int has_xrange;		/* xrange=A:B */
	double xmin, xmax;
	int yrange;		/* enum yrange_mode */
	double ymin, ymax;
	int npts;		/* points of each model curve */
	const char *title;	/* figure title, or NULL */
	const char *out;	/* output file, or NULL for the default */
	plot_options o;
	char font[128];		/* storage for o.font */
} plot_request;

/* A panel shows a slot: channel ch's modulus (slot ch) or its phase
 * (slot CH_COUNT + ch). */
#define NSLOT (2 * CH_COUNT)

/* Everything a figure points at; plot_render only reads it. */
typedef struct figure_store {
	plot_panel panel[NSLOT];
	plot_series series[NSLOT][SESSION_MAX_MODELS + 2];
	char legend[NSLOT][SESSION_MAX_MODELS + 2][LEGEND_MAX];
	char ptitle[NSLOT][64];
	double *grid;		/* npts frequencies */
	/* CH_COUNT * npts each: moduli, then phases in degrees (unwrapped
	 * along the grid) */
	double *curve[SESSION_MAX_MODELS][2];
	double *fitted[2];	/* model at the data, CH_COUNT * n; phases
				 * in radians */
	double *resid[2];	/* measured - model, CH_COUNT * n; phases in
				 * degrees, wrapped */
	double *meas_ph;	/* measured phases (degrees) on the turn of
				 * the first model's curve, CH_COUNT * n */
	int phase;		/* the data have phase: phase panels */
	objective_result J[SESSION_MAX_MODELS];
	int singular;		/* some curve point could not be solved */
} figure_store;

static const char *const kind_words[] = { "stht", "apms", "all",
	"residuals", "compare", NULL };

static const char *const ylabel_of[2] = { "STHT (-)", "Apparent mass (kg)" };
static const char *const ylabel_ph = "Phase (deg)";
static const char *const kind_upper[2] = { "STHT", "APMS" };

/* Words after the figure, besides key=value. */
static const char *const plot_words[] = { "to", "keep", NULL };

/* Options ------------------------------------------------------------ */

enum { O_SIZE, O_FONT, O_LOG, O_POINTS, O_TITLE, O_CHANNEL, O_MODEL,
	O_DPI, O_XRANGE, O_YRANGE, O_NOPT };
static const char *const option_keys[] = {
	"size", "font", "log", "points", "title", "channel", "model", "dpi",
	"xrange", "yrange", NULL
};

/* Parses "A:B" (two numbers, A < B) of option key into *lo, *hi. */
static int
parse_range(session *s, const char *key, const char *v, double *lo,
    double *hi)
{
	const char *colon = strchr(v, ':');
	char a[64];
	size_t n = colon != NULL ? (size_t)(colon - v) : 0;

	if (colon == NULL || n == 0 || n >= sizeof a ||
	    (memcpy(a, v, n), a[n] = '\0', util_parse_double(a, lo)) != BD_OK ||
	    util_parse_double(colon + 1, hi) != BD_OK || !isfinite(*lo) ||
	    !isfinite(*hi) || !(*lo < *hi))
		return cmd_error(s, "%s=%s: expected A:B with A < B (e.g. "
		    "%s=%s)%s", key, v, key, key[0] == 'x' ? "0.5:20" : "0:3",
		    key[0] == 'y' ? ", or auto" : "");
	return CMD_OK;
}

/* Parses "WxH" with an optional unit suffix (px, in, cm) into r->o.
 * Pixels are for PNG; inches or centimetres for every format (a PNG
 * then gets size times dpi pixels).  Checked against the output format
 * once it is known, by check_size. */
static int
parse_size(session *s, const char *v, plot_request *r, char *unit)
{
	char *buf = strdup(v), *x, *suffix;
	double w = 0, h = 0;
	int ok;

	if (buf == NULL)
		return cmd_error(s, "out of memory");
	*unit = 'p';
	suffix = buf + strlen(buf);
	while (suffix > buf && suffix[-1] >= 'a' && suffix[-1] <= 'z')
		suffix--;
	if (strcmp(suffix, "in") == 0)
		*unit = 'i';
	else if (strcmp(suffix, "cm") == 0)
		*unit = 'c';
	ok = *suffix == '\0' || strcmp(suffix, "px") == 0 || *unit != 'p';
	*suffix = '\0';
	x = strchr(buf, 'x');
	if (ok && x != NULL) {
		*x = '\0';
		ok = util_parse_double(buf, &w) == BD_OK &&
		    util_parse_double(x + 1, &h) == BD_OK && w > 0 && h > 0;
	} else
		ok = 0;
	free(buf);
	if (!ok)
		return cmd_error(s, "size=%s: expected WxH (pixels for PNG, "
		    "or with 'in' or 'cm', e.g. size=3.5x2.6in)", v);
	r->o.width = w;
	r->o.height = h;
	r->o.unit = *unit == 'c' ? PLOT_CM : PLOT_INCH;
	return CMD_OK;
}

/* Parses font="Name,12", "Name" or ",12". */
static int
parse_font(session *s, const char *v, plot_request *r)
{
	const char *comma = strrchr(v, ',');
	size_t n = comma != NULL ? (size_t)(comma - v) : strlen(v);
	double pt;

	if (comma != NULL) {
		if (util_parse_double(comma + 1, &pt) != BD_OK || pt < 2 ||
		    pt > 100)
			return cmd_error(s, "font=%s: the size after the comma "
			    "must be a number of points in [2, 100]", v);
		r->o.fontsize = pt;
	}
	if (n >= sizeof r->font)
		return cmd_error(s, "font=%s: name too long", v);
	if (n > 0) {
		memcpy(r->font, v, n);
		r->font[n] = '\0';
		if (strchr(r->font, ',') != NULL ||
		    strchr(r->font, '\'') != NULL)
			return cmd_error(s, "font=%s: a font name has no commas "
			    "or apostrophes", v);
		r->o.font = r->font;
	}
	return CMD_OK;
}

/* Applies the key=value options in v to r. */
static int
apply_options(session *s, const char **v, plot_request *r, char *unit)
{
	double d;
	int ch, i;

	if (v[O_SIZE] != NULL && parse_size(s, v[O_SIZE], r, unit) != CMD_OK)
		return CMD_FAIL;
	if (v[O_FONT] != NULL && parse_font(s, v[O_FONT], r) != CMD_OK)
		return CMD_FAIL;
	if (v[O_LOG] != NULL) {
		const char *l = v[O_LOG];

		if (strcmp(l, "none") == 0)
			r->xlog = r->ylog = 0;
		else if (strcmp(l, "x") == 0 || strcmp(l, "y") == 0 ||
		    strcmp(l, "xy") == 0 || strcmp(l, "yx") == 0) {
			r->xlog = strchr(l, 'x') != NULL;
			r->ylog = strchr(l, 'y') != NULL;
		} else
			return cmd_error(s, "log=%s: expected x, y, xy or none",
			    l);
	}
	if (v[O_POINTS] != NULL) {
		if (cmd_opt_whole(s, "points", v[O_POINTS], 10, 100000, &d))
			return CMD_FAIL;
		r->npts = (int)d;
	}
	if (v[O_DPI] != NULL) {
		if (cmd_opt_number(s, "dpi", v[O_DPI], 30, 2400, &d))
			return CMD_FAIL;
		r->o.dpi = d;
	}
	r->title = v[O_TITLE];
	if (v[O_XRANGE] != NULL) {
		if (parse_range(s, "xrange", v[O_XRANGE], &r->xmin, &r->xmax) !=
		    CMD_OK)
			return CMD_FAIL;
		if (r->xmin < 0 || (r->xlog && r->xmin <= 0))
			return cmd_error(s, "xrange=%s: frequencies are %s",
			    v[O_XRANGE], r->xlog ? "positive on a log axis" :
			    "not negative");
		r->has_xrange = 1;
	}
	if (v[O_YRANGE] != NULL && strcmp(v[O_YRANGE], "auto") == 0)
		r->yrange = YR_ALL;
	else if (v[O_YRANGE] != NULL) {
		if (parse_range(s, "yrange", v[O_YRANGE], &r->ymin, &r->ymax) !=
		    CMD_OK)
			return CMD_FAIL;
		if (r->ylog && r->ymin <= 0)
			return cmd_error(s, "yrange=%s: a log axis needs A > 0",
			    v[O_YRANGE]);
		r->yrange = YR_GIVEN;
	}
	if (v[O_CHANNEL] != NULL) {
		if (r->kind == FIG_ONE || r->kind == FIG_ALL)
			return cmd_error(s, "channel= is for 'plot compare' and "
			    "'plot residuals'");
		ch = channel_find(v[O_CHANNEL]);
		if (ch < 0)
			return cmd_error(s, "channel=%s: unknown channel "
			    "(expected stht_x, stht_y, stht_z, apms_x, apms_y "
			    "or apms_z)", v[O_CHANNEL]);
		r->ch = ch;
	}
	if (v[O_MODEL] != NULL) {
		if (r->kind == FIG_COMPARE)
			return cmd_error(s, "model= is not for 'plot compare' "
			    "(name the models after 'compare')");
		i = session_find_model(s, v[O_MODEL]);
		if (i < 0)
			return cmd_error(s, "model=%s: no such model (see "
			    "'models')", v[O_MODEL]);
		r->model[0] = i;
	}
	return CMD_OK;
}

/* Parsing ------------------------------------------------------------ */

/* Whether the driver will write out as a PNG (the default name is one). */
static int
is_png_name(const char *out)
{
	const char *dot = out != NULL ? strrchr(out, '.') : NULL;

	return out == NULL || (dot != NULL && strcasecmp(dot, ".png") == 0);
}

/* Reads the figure words: "stht x", "apms_z", "all", "residuals",
 * "compare MODEL...".  Returns the index of the first word after them,
 * or -1 after reporting an error. */
static int
parse_figure(session *s, int argc, char **argv, plot_request *r)
{
	const char *w = argv[1];
	int i = 2, k, ch;

	if ((ch = channel_find(w)) >= 0) {
		r->kind = FIG_ONE;
		r->ch = ch;
		return 2;
	}
	for (k = 0; kind_words[k] != NULL; k++)
		if (strcmp(w, kind_words[k]) == 0)
			break;
	switch (k) {
	case 0:
	case 1:
		if (argc < 3 || strlen(argv[2]) != 1 ||
		    strchr("xyz", argv[2][0]) == NULL) {
			cmd_error(s, "plot %s: %s%s%s (expected x, y or z)", w,
			    argc < 3 ? "missing axis" : "unknown axis '",
			    argc < 3 ? "" : argv[2], argc < 3 ? "" : "'");
			return -1;
		}
		r->kind = FIG_ONE;
		r->ch = (k == 0 ? CH_STHT_X : CH_APMS_X) +
		    (int)(strchr("xyz", argv[2][0]) - "xyz");
		return 3;
	case 2:
		r->kind = FIG_ALL;
		return 2;
	case 3:
		r->kind = FIG_RESIDUALS;
		return 2;
	case 4:
		r->kind = FIG_COMPARE;
		r->nmodel = 0;
		for (; i < argc && strcmp(argv[i], "to") != 0 &&
		    strcmp(argv[i], "keep") != 0 &&
		    strchr(argv[i], '=') == NULL; i++) {
			int m = session_find_model(s, argv[i]);

			if (m < 0) {
				cmd_error(s, "plot compare: no model '%s' (see "
				    "'models')", argv[i]);
				return -1;
			}
			if (r->nmodel == SESSION_MAX_MODELS) {
				cmd_error(s, "plot compare: at most %d models",
				    SESSION_MAX_MODELS);
				return -1;
			}
			r->model[r->nmodel++] = m;
		}
		if (r->nmodel == 0) {
			cmd_error(s, "plot compare: name the models to compare "
			    "(see 'models')");
			return -1;
		}
		return i;
	}
	cmd_error(s, "plot: unknown figure '%s' (expected stht AXIS, apms "
	    "AXIS, all, residuals or compare MODEL...)", w);
	return -1;
}

/* Fills r from the command line. */
static int
parse_request(session *s, int argc, char **argv, plot_request *r)
{
	const char *v[O_NOPT] = { NULL };
	char **opt;
	char unit = 'p';
	int i, nopt = 0, rc, notitle = 0;

	memset(r, 0, sizeof *r);
	r->ch = -1;
	r->model[0] = s->cur;
	r->nmodel = 1;
	r->npts = DEFAULT_POINTS;
	r->o = plot_default_options();
	if (argc < 2)
		return cmd_error(s, "usage: %s (WHAT: stht AXIS, apms AXIS, "
		    "all, residuals or compare MODEL...; see 'help plot')",
		    cmd_find("plot")->usage);
	if ((i = parse_figure(s, argc, argv, r)) < 0)
		return CMD_FAIL;
	opt = malloc((size_t)argc * sizeof *opt);
	if (opt == NULL)
		return cmd_error(s, "out of memory");
	for (rc = CMD_OK; i < argc && rc == CMD_OK; i++) {
		if (strcmp(argv[i], "to") == 0) {
			if (i + 1 >= argc || r->out != NULL)
				rc = cmd_error(s, "plot: 'to' takes one FILE");
			else
				r->out = argv[++i];
		} else if (strcmp(argv[i], "keep") == 0) {
			r->o.keep = 1;
		} else if (strcmp(argv[i], "title=") == 0) {
			notitle = 1;	/* no title, not even the model's name */
		} else if (strchr(argv[i], '=') != NULL) {
			opt[nopt++] = argv[i];
		} else {
			rc = cmd_error(s, "plot: unexpected word '%s' (options "
			    "are 'to FILE', 'keep' and key=value)", argv[i]);
		}
	}
	if (rc == CMD_OK)
		rc = cmd_parse_options(s, nopt, opt, 0, option_keys, v);
	free(opt);
	if (rc == CMD_OK)
		rc = apply_options(s, v, r, &unit);
	if (notitle)
		r->title = "";
	if (rc == CMD_OK && unit == 'p' && r->o.width > 0 &&
	    !is_png_name(r->out))
		rc = cmd_error(s, "size in pixels is for PNG; give inches or "
		    "centimetres (size=3.5x2.6in)");
	if (rc == CMD_OK && unit != 'p' && r->o.width > 0 &&
	    is_png_name(r->out)) {
		/* A PNG in inches: the driver wants pixels. */
		double k = r->o.dpi / (unit == 'c' ? 2.54 : 1.0);

		r->o.width = round(r->o.width * k);
		r->o.height = round(r->o.height * k);
		r->o.unit = PLOT_INCH;
	}
	return rc;
}

/* Building the figure ------------------------------------------------ */

/* Frequency span of the figure: xrange=, the data's, or the paper's
 * (curves.h). */
static void
freq_span(const session *s, const plot_request *r, double *lo, double *hi)
{
	if (r->has_xrange) {
		*lo = r->xmin;
		*hi = r->xmax;
	} else
		curves_span(s->data, 1, lo, hi);
}

/* Responses of m at the n frequencies f into out[0] (moduli) and, when
 * out[1] is not NULL, out[1] (phases, radians).  Returns the status. */
static int
responses(const model *m, const double *f, int n, double *const *out,
    response_ws *ws)
{
	return out[1] != NULL ? response_phase(m, NULL, f, n, out[0], out[1],
	    ws) : response_eval(m, NULL, f, n, out[0], ws);
}

/* Measured phases, and phase residuals, as the figure draws them (in
 * degrees): the measured phases unwrapped along frequency, whatever
 * turn the table wrote, their first point on the turn of the first
 * model's curve there; residuals measured - model, wrapped to
 * (-180, 180]. */
static void
place_phases(const plot_request *r, figure_store *fs, const table *t)
{
	int ch, k, n = t->n;

	for (ch = 0; ch < CH_COUNT; ch++) {
		curves_place_phases(t->freq, t->ph[ch], n, fs->grid,
		    fs->curve[0][1] + (size_t)ch * r->npts, r->npts,
		    fs->meas_ph + (size_t)ch * n);
		for (k = 0; k < n && fs->fitted[1] != NULL; k++) {
			double dr = t->ph[ch] != NULL ? t->ph[ch][k] *
			    (M_PI / 180.0) : NAN;

			fs->resid[1][ch * n + k] = util_wrap_angle(dr -
			    fs->fitted[1][ch * n + k]) * (180.0 / M_PI);
		}
	}
}

/* Evaluates each requested model on the grid, at the data, and against
 * the data (J per channel, eqs. 16-21, and the phase errors), with the
 * phases when the data have them.  Returns CMD_OK or reports. */
static int
evaluate(session *s, const plot_request *r, figure_store *fs)
{
	const table *t = s->data;
	int i, q, nq, ch, n = t != NULL ? t->n : 0, rc;

	fs->phase = t != NULL && table_has_phase(t);
	nq = 1 + fs->phase;
	for (i = 0; i < r->nmodel; i++) {
		const model *m = s->models[r->model[i]];
		response_ws *ws = response_alloc(m, r->npts > n ? r->npts : n);
		int res = r->kind == FIG_RESIDUALS && i == 0 && t != NULL;
		int bad = ws == NULL;

		for (q = 0; q < nq; q++) {
			fs->curve[i][q] = malloc((size_t)CH_COUNT * r->npts *
			    sizeof(double));
			bad |= fs->curve[i][q] == NULL;
			if (res) {
				fs->fitted[q] = malloc((size_t)CH_COUNT * n *
				    sizeof(double));
				fs->resid[q] = malloc((size_t)CH_COUNT * n *
				    sizeof(double));
				bad |= fs->fitted[q] == NULL || fs->resid[q] == NULL;
			}
		}
		if (i == 0 && fs->phase) {
			fs->meas_ph = malloc((size_t)CH_COUNT * n * sizeof(double));
			bad |= fs->meas_ph == NULL;
		}
		if (bad) {
			response_free(ws);
			return cmd_error(s, "out of memory");
		}
		rc = responses(m, fs->grid, r->npts, fs->curve[i], ws);
		if (rc == BD_ERR_SINGULAR)
			fs->singular = 1;
		else if (rc != BD_OK) {
			response_free(ws);
			return cmd_error(s, "plot: model %s: %s", m->name,
			    bd_strerror(rc));
		}
		for (ch = 0; fs->phase && ch < CH_COUNT; ch++)
			curves_unwrap_degrees(fs->curve[i][1] +
			    (size_t)ch * r->npts, r->npts);
		memset(&fs->J[i], 0, sizeof fs->J[i]);
		if (t != NULL)
			objective_eval(m, NULL, t, NULL, &fs->J[i], ws);
		if (res && responses(m, t->freq, n, fs->fitted, ws) ==
		    BD_ERR_SINGULAR)
			fs->singular = 1;
		response_free(ws);
	}
	if (fs->phase)
		place_phases(r, fs, t);
	return CMD_OK;
}

/* The J of slot sl in r (J_i, or the phase error), or NAN when r has
 * none. */
static double
slot_J(const objective_result *r, int sl)
{
	int ch = sl % CH_COUNT;

	if (sl < CH_COUNT)
		return r->have[ch] ? r->J[ch] : NAN;
	return r->have_ph[ch] ? r->Jph[ch] : NAN;
}

/* Common settings of a panel for slot sl.  A phase panel has a linear
 * y axis of its own: yrange= and log=y are the moduli's. */
static void
panel_frame(const plot_request *r, figure_store *fs, plot_panel *p, int sl,
    double lo, double hi, int titled)
{
	int ch = sl % CH_COUNT, ph = sl >= CH_COUNT;

	memset(p, 0, sizeof *p);
	p->xlabel = "Frequency (Hz)";
	p->ylabel = ph ? ylabel_ph : ylabel_of[ch >= CH_APMS_X];
	p->xlog = r->xlog;
	p->ylog = r->ylog && !ph;
	p->has_xrange = 1;
	p->xmin = r->xlog || r->has_xrange ? lo : 0;
	p->xmax = hi;
	p->has_yrange = r->yrange == YR_GIVEN && !ph;
	p->ymin = r->ymin;
	p->ymax = r->ymax;
	p->yfit_all = r->yrange == YR_ALL;
	p->key = PLOT_KEY_TOP_RIGHT;
	if (titled) {
		int n = snprintf(fs->ptitle[sl], sizeof fs->ptitle[sl],
		    "%s %c%s", kind_upper[ch >= CH_APMS_X], axis_letter[ch % 3],
		    ph ? " phase" : "");

		/* One model in a grid: its J goes in the title, so that the
		 * legend stays narrow; a phase panel's title is long enough,
		 * its J goes in the legend. */
		if (r->nmodel == 1 && !ph && !isnan(slot_J(&fs->J[0], sl)))
			snprintf(fs->ptitle[sl] + n, sizeof fs->ptitle[sl] - n,
			    " (J = %.3g)", slot_J(&fs->J[0], sl));
		p->title = fs->ptitle[sl];
	}
}

/* Formats a legend entry "WHAT" or "WHAT (J = 0.0123)". */
static void
legend(char *buf, const char *what, const objective_result *J, int sl)
{
	if (!isnan(slot_J(J, sl)))
		snprintf(buf, LEGEND_MAX, "%s (J = %.3g)", what, slot_J(J, sl));
	else
		snprintf(buf, LEGEND_MAX, "%s", what);
}

/* The measured values of slot sl in t (moduli, or phases as drawn) and
 * their sd, or NULL when t has none. */
static const double *
measured_of(const figure_store *fs, const table *t, int sl,
    const double **err)
{
	int ch = sl % CH_COUNT;

	*err = NULL;
	if (t == NULL)
		return NULL;
	if (sl < CH_COUNT) {
		*err = t->sd[ch];
		return table_count(t, ch) > 0 ? t->val[ch] : NULL;
	}
	*err = t->ph_sd[ch];
	return table_count_phase(t, ch) > 0 ? fs->meas_ph + (size_t)ch * t->n :
	    NULL;
}

/* Builds the panel of slot sl: measured points (with error bars when
 * the data has sd) and one curve for each requested model. */
static void
model_panel(session *s, const plot_request *r, figure_store *fs,
    plot_panel *p, int sl, double lo, double hi, int titled)
{
	const table *t = s->data;
	plot_series *sr = fs->series[sl];
	const double *err, *y = measured_of(fs, t, sl, &err);
	int i, ns = 0, ch = sl % CH_COUNT, q = sl >= CH_COUNT;

	panel_frame(r, fs, p, sl, lo, hi, titled);
	if (y != NULL) {
		sr[ns].title = "Measured";
		sr[ns].style = err != NULL ? PLOT_ERRORBARS : PLOT_POINTS;
		sr[ns].n = t->n;
		sr[ns].x = t->freq;
		sr[ns].y = y;
		sr[ns].err = err;
		ns++;
	} else {
		p->note = q ? "no measured phase" : "no measured data";
	}
	for (i = 0; i < r->nmodel; i++) {
		const char *name = r->kind == FIG_COMPARE ?
		    s->models[r->model[i]]->name : "Model";

		if (titled && r->nmodel == 1 && !q)
			snprintf(fs->legend[sl][ns], LEGEND_MAX, "%s", name);
		else
			legend(fs->legend[sl][ns], name, &fs->J[i], sl);
		sr[ns].title = fs->legend[sl][ns];
		sr[ns].style = PLOT_LINES;
		sr[ns].n = r->npts;
		sr[ns].x = fs->grid;
		sr[ns].y = fs->curve[i][q] + (size_t)ch * r->npts;
		ns++;
	}
	p->series = sr;
	p->nseries = ns;
}

/* Builds the residual panel of slot sl (measured - model at the
 * measured frequencies, drawn as stems with markers); a phase slot
 * without measured phases gets a note alone. */
static void
residual_panel(session *s, const plot_request *r, figure_store *fs,
    plot_panel *p, int sl, double lo, double hi, int titled)
{
	const table *t = s->data;
	plot_series *sr = fs->series[sl];
	int ch = sl % CH_COUNT, q = sl >= CH_COUNT, k;
	double *res = fs->resid[q] + (size_t)ch * t->n;
	const double *err;

	panel_frame(r, fs, p, sl, lo, hi, titled);
	p->ylog = 0;
	p->ylabel = q ? "Phase residual (deg)" : ch >= CH_APMS_X ?
	    "Residual (kg)" : "Residual (-)";
	if (measured_of(fs, t, sl, &err) == NULL) {
		p->note = "no measured phase";
		return;
	}
	for (k = 0; k < t->n && !q; k++)
		res[k] = t->val[ch][k] - fs->fitted[0][(size_t)ch * t->n + k];
	sr[0].style = PLOT_IMPULSES;
	sr[0].n = t->n;
	sr[0].x = t->freq;
	sr[0].y = res;
	if (titled && !q)
		snprintf(fs->legend[sl][1], LEGEND_MAX, "Measured - model");
	else
		legend(fs->legend[sl][1], "Measured - model", &fs->J[0], sl);
	sr[1].title = fs->legend[sl][1];
	sr[1].style = err != NULL ? PLOT_ERRORBARS : PLOT_POINTS;
	sr[1].n = t->n;
	sr[1].x = t->freq;
	sr[1].y = res;
	sr[1].err = err;
	p->series = sr;
	p->nseries = 2;
}

/* Lays the slots of the n channels ch (a modulus layout of rows of
 * cols, filled row by row) into fig: with phase panels each row of
 * moduli gets a row of their phases below it, and a short row of moduli
 * is padded with empty panels.  Each panel is built by make; a figure
 * of more than one panel gets panel titles. */
static void
lay_out(session *s, const plot_request *r, figure_store *fs,
    plot_figure *fig, const int *ch, int n, int cols, double lo, double hi,
    void (*make)(session *, const plot_request *, figure_store *,
    plot_panel *, int, double, double, int))
{
	int k, q, j, np = 0, nq = 1 + fs->phase, titled = n > 1 || fs->phase;

	for (k = 0; k < n; k += cols)
		for (q = 0; q < nq; q++)
			for (j = k; j < k + cols && (j < n || fs->phase); j++) {
				plot_panel *p = &fs->panel[np++];

				if (j < n)
					make(s, r, fs, p, ch[j] + q * CH_COUNT, lo,
					    hi, titled);
				else
					memset(p, 0, sizeof *p);
			}
	fig->cols = cols;
	fig->rows = (np + cols - 1) / cols;
	fig->npanels = np;
}

/* Lays out the figure of r in fig, with panels in fs.  Returns CMD_OK or
 * reports an error. */
static int
build_figure(session *s, const plot_request *r, figure_store *fs,
    plot_figure *fig)
{
	/* compare: rows x, y, z, columns STHT, APMS (a legend of several
	 * models with their J needs the width of half a page); all: rows
	 * STHT, APMS, columns x, y, z */
	static const int compare_order[CH_COUNT] = { CH_STHT_X, CH_APMS_X,
	    CH_STHT_Y, CH_APMS_Y, CH_STHT_Z, CH_APMS_Z };
	static const int all_order[CH_COUNT] = { CH_STHT_X, CH_STHT_Y,
	    CH_STHT_Z, CH_APMS_X, CH_APMS_Y, CH_APMS_Z };
	double lo, hi;
	int ch, np = 0, present[CH_COUNT];

	freq_span(s, r, &lo, &hi);
	memset(fig, 0, sizeof *fig);
	/* With several models in the session, say which one this is. */
	fig->title = r->title != NULL ? r->title : s->nmodels > 1 &&
	    r->kind != FIG_COMPARE ? s->models[r->model[0]]->name : NULL;
	fig->panels = fs->panel;
	if (r->kind == FIG_RESIDUALS) {
		if (s->data == NULL)
			return cmd_error(s, "plot residuals: no data loaded "
			    "(use 'load data FILE')");
		for (ch = 0; ch < CH_COUNT; ch++)
			if ((r->ch < 0 || r->ch == ch) &&
			    table_count(s->data, ch) > 0)
				present[np++] = ch;
		if (np == 0)
			return cmd_error(s, "plot residuals: %s has no measured "
			    "values", r->ch < 0 ? "the data" :
			    channel_name(r->ch));
		/* with phases, four in rows of two: no empty panel */
		lay_out(s, r, fs, fig, present, np, np < 3 ? np : np == 4 &&
		    fs->phase ? 2 : 3, lo, hi, residual_panel);
		return CMD_OK;
	}
	if (r->ch >= 0)
		lay_out(s, r, fs, fig, &r->ch, 1, 1, lo, hi, model_panel);
	else if (r->kind == FIG_COMPARE)
		lay_out(s, r, fs, fig, compare_order, CH_COUNT, 2, lo, hi,
		    model_panel);
	else
		lay_out(s, r, fs, fig, all_order, CH_COUNT, 3, lo, hi,
		    model_panel);
	return CMD_OK;
}

/* A grid gets a full page width and room for its legends unless a size
 * was given: 7 in wide, GRID_ROW_IN a row. */
#define GRID_WIDTH_IN 7.0
#define GRID_ROW_IN 2.3
static void
grid_size(const plot_figure *fig, const char *out, plot_options *o)
{
	double k;

	if (o->width > 0 || (fig->rows == 1 && fig->cols == 1))
		return;
	k = is_png_name(out) ? o->dpi : 1.0;
	/* one response and its phase: a journal column */
	o->width = round((fig->cols == 1 ? GRID_WIDTH_IN / 2 : GRID_WIDTH_IN)
	    * k);
	o->height = round(GRID_ROW_IN * fig->rows * k);
	o->unit = PLOT_INCH;
}

static void
store_free(figure_store *fs)
{
	int i;

	if (fs == NULL)
		return;
	for (i = 0; i < 2 * SESSION_MAX_MODELS; i++)
		free(fs->curve[i / 2][i % 2]);
	for (i = 0; i < 2; i++) {
		free(fs->fitted[i]);
		free(fs->resid[i]);
	}
	free(fs->meas_ph);
	free(fs->grid);
	free(fs);
}

/* The default file name of r: biodyn-stht-x.png, biodyn-all.png,
 * biodyn-residuals.png, biodyn-compare.png, biodyn-compare-stht-x.png. */
static void
default_name(const plot_request *r, char *buf, size_t size)
{
	static const char *const kind[] = { "", "all", "residuals",
	    "compare" };
	char chn[16] = "";

	if (r->ch >= 0)
		snprintf(chn, sizeof chn, "%s-%c", r->ch >= CH_APMS_X ? "apms" :
		    "stht", axis_letter[r->ch % 3]);
	snprintf(buf, size, "biodyn-%s%s%s.png", kind[r->kind],
	    r->kind != FIG_ONE && *chn ? "-" : "", chn);
}

/* Prints where the figure went: "plot: wrote FILE", the kept files, and
 * at a terminal the folder of a default name and whether an older file
 * was replaced. */
static void
say_written(session *s, const plot_request *r, const char *out, int existed)
{
	const char *dot = strrchr(out, '.');
	int base = (int)(dot - out);
	char *cwd;

	printf("plot: wrote %s", out);
	if (r->o.keep)
		printf(" (and %.*s.gp, %.*s.dat)", base, out, base, out);
	if (s->interactive && r->out == NULL &&
	    (cwd = getcwd(NULL, 0)) != NULL) {
		printf(" in %s", cwd);
		free(cwd);
	}
	if (s->interactive && existed)
		printf(" (replaced the older file)");
	putchar('\n');
}

static int
cmd_plot(session *s, int argc, char **argv)
{
	plot_request *r = malloc(sizeof *r);
	figure_store *fs = calloc(1, sizeof *fs);
	plot_figure fig;
	plot_info info;
	bd_error err;
	char defname[64];
	const char *out;
	struct stat st;
	double lo, hi;
	int rc = CMD_FAIL, existed;

	if (r == NULL || fs == NULL) {
		rc = cmd_error(s, "out of memory");
		goto done;
	}
	if (parse_request(s, argc, argv, r) != CMD_OK)
		goto done;
	freq_span(s, r, &lo, &hi);
	if ((fs->grid = malloc((size_t)r->npts * sizeof *fs->grid)) == NULL) {
		rc = cmd_error(s, "out of memory");
		goto done;
	}
	/* log spaced on a log axis; on a linear axis evenly spaced over
	 * xrange=, or without it up to hi from near zero, so that the curve
	 * starts at the left edge of an axis drawn from 0 */
	curves_grid(r->xlog ? CURVES_LOG : r->has_xrange ? CURVES_LINEAR :
	    CURVES_FROM_ZERO, lo, hi, r->npts, fs->grid);
	if (evaluate(s, r, fs) != CMD_OK ||
	    build_figure(s, r, fs, &fig) != CMD_OK)
		goto done;
	if (fs->singular)
		cmd_warn(s, "the system is singular at some frequencies; the "
		    "curve has gaps there");
	default_name(r, defname, sizeof defname);
	out = r->out != NULL ? r->out : defname;
	grid_size(&fig, out, &r->o);
	existed = stat(out, &st) == 0;
	if (plot_render_info(&fig, &r->o, out, &info, &err) != BD_OK) {
		rc = cmd_error(s, "plot: %s", err.msg);
		goto done;
	}
	say_written(s, r, out, existed);
	if (info.fontsize < r->o.fontsize * 0.999)
		cmd_warn(s, "the labels did not fit at %g pt and are drawn at "
		    "%.2g pt (give a larger size= or a smaller font=)",
		    r->o.fontsize, info.fontsize);
	if (info.offscale > 0 && s->interactive)
		printf("plot: %d model spike%s beyond the measured range cut "
		    "and marked 'off scale' (yrange=auto shows %s)\n",
		    info.offscale, info.offscale > 1 ? "s" : "",
		    info.offscale > 1 ? "them" : "it");
	rc = CMD_OK;
done:
	free(r);
	store_free(fs);
	return rc;
}

const cmd cmd_table_plot[] = {
	{ "plot", "plot WHAT [to FILE] [keep] [k=v...]",
	  "figures of the model against the data, through gnuplot",
	  "WHAT is one of:\n"
	  "stht x, apms z, ...: one response, measured points and the model\n"
	  "curve.  all: the six responses, rows STHT and APMS, columns x y z.\n"
	  "residuals: measured minus model for each measured channel.\n"
	  "compare MODEL...: several models of the session, each with its J.\n"
	  "When the data have phase columns, each row of responses gets a\n"
	  "row of their phases below it (degrees, unwrapped along frequency;\n"
	  "residuals wrapped to +-180).\n"
	  "to FILE: .png, .pdf or .svg (default biodyn-WHAT.png here).\n"
	  "keep: also FILE.gp and FILE.dat, to restyle it with gnuplot.\n"
	  "Options: size=WxH (pixels for PNG; 3.5x2.6in or 9x6cm for any)\n"
	  "font=\"Name,9\" log=x|y|xy|none points=N (curve points, 400)\n"
	  "dpi=N (PNG, 300) title=TEXT (default: the model's name when the\n"
	  "session has several; title= for none) model=NAME channel=CHANNEL (compare,\n"
	  "residuals) xrange=A:B (Hz) yrange=A:B|auto.\n"
	  "The y range keeps the measured points in view: a model spike\n"
	  "beyond their spread is cut and marked 'off scale'; yrange=auto\n"
	  "shows everything.", cmd_plot, kind_words, option_keys,
	  plot_words },
	{ NULL }
};
