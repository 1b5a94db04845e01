/* cmd_plot.c - plot: figures of models against the measured data.
 *
 * The command reads its words and options into a plot_request, has
 * plot_build.c build a plot.h figure (panels of measured points and model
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

#include "band.h"
#include "cmd.h"
#include "dataset.h"
#include "fitlog.h"
#include "joint.h"
#include "plot.h"
#include "plot_build.h"
#include "plot_layout.h"
#include "table.h"
#include "util.h"

#define DEFAULT_POINTS 400	/* points of each model curve */

static const char *const kind_words[] = { "stht", "apms", "all",
	"residuals", "compare", NULL };

/* Words after the figure, besides key=value. */
static const char *const plot_words[] = { "to", "keep", "band", NULL };

/* Options ------------------------------------------------------------ */

enum { O_SIZE, O_FONT, O_LOG, O_POINTS, O_TITLE, O_CHANNEL, O_MODEL,
	O_DPI, O_XRANGE, O_YRANGE, O_SETS, O_BAND, O_NOPT };
static const char *const option_keys[] = {
	"size", "font", "log", "points", "title", "channel", "model", "dpi",
	"xrange", "yrange", "sets", "band", NULL
};

/* sets=all or sets=A,B,...: the data sets to overlay, each drawn with
 * the model of its name when there is one, else with r's model. */
static int
parse_sets(session *s, const char *v, plot_request *r)
{
	char *copy = strdup(v), *w, *save = NULL;
	int i, all = strcmp(v, "all") == 0, m = r->model[0], rc = CMD_OK;

	if (copy == NULL)
		return cmd_error(s, "out of memory");
	if (r->kind != FIG_ONE && r->kind != FIG_ALL)
		rc = cmd_error(s, "sets= is for plot all and plot of one "
		    "response");
	r->nset = 0;
	for (i = 0; all && i < s->nsets && rc == CMD_OK; i++)
		if (r->nset == SESSION_MAX_MODELS)
			rc = cmd_error(s, "sets=: at most %d data sets in one "
			    "figure", SESSION_MAX_MODELS);
		else
			r->set[r->nset++] = i;
	for (w = all ? NULL : strtok_r(copy, ",", &save); w != NULL &&
	    rc == CMD_OK; w = strtok_r(NULL, ",", &save))
		if ((i = session_find_data(s, w)) < 0)
			rc = cmd_error(s, "sets=: no data set '%s' (see 'data')",
			    w);
		else if (r->nset == SESSION_MAX_MODELS)
			rc = cmd_error(s, "sets=: at most %d data sets in one "
			    "figure", SESSION_MAX_MODELS);
		else
			r->set[r->nset++] = i;
	if (rc == CMD_OK && r->nset == 0)
		rc = cmd_error(s, "sets=%s: no data set (see 'data')", v);
	for (i = 0; i < r->nset && rc == CMD_OK; i++) {
		int k = session_find_model(s, s->sets[r->set[i]]->name);

		r->model[i] = k >= 0 ? k : m;
	}
	r->nmodel = rc == CMD_OK ? r->nset : 1;
	if (rc != CMD_OK)
		r->nset = 0;
	free(copy);
	return rc;
}

int
cmd_parse_range(session *s, const char *key, const char *v, double *lo,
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
	if (fabs(*lo) > PLOT_RANGE_MAX || fabs(*hi) > PLOT_RANGE_MAX ||
	    !isfinite(*hi - *lo))
		return cmd_error(s, "%s=%s: the ends must lie within "
		    "-1e300 and 1e300", key, v);
	if (plot_flat(*lo, *hi))
		return cmd_error(s, "%s=%s: too narrow (B - A must be at least "
		    "%g of the larger of |A| and |B|)", key, v, PLOT_RANGE_MIN);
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
	if (w > (*unit == 'c' ? 254 : *unit == 'i' ? 100 : 20000) ||
	    h > (*unit == 'c' ? 254 : *unit == 'i' ? 100 : 20000))
		return cmd_error(s, "size=%s: too large (at most 20000 pixels, "
		    "100 in or 254 cm a side)", v);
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
		if (cmd_parse_range(s, "xrange", v[O_XRANGE], &r->xmin, &r->xmax) !=
		    CMD_OK)
			return CMD_FAIL;
		if (r->xmin < 0 || (r->xlog && r->xmin <= 0))
			return cmd_error(s, "xrange=%s: frequencies are %s",
			    v[O_XRANGE], r->xlog ? "positive on a log axis" :
			    "not negative");
		if (r->xmax > TABLE_FREQ_MAX)
			return cmd_error(s, "xrange=%s: frequencies go up to "
			    "%g Hz", v[O_XRANGE], TABLE_FREQ_MAX);
		r->has_xrange = 1;
	}
	if (v[O_YRANGE] != NULL && strcmp(v[O_YRANGE], "auto") == 0)
		r->yrange = YR_ALL;
	else if (v[O_YRANGE] != NULL) {
		if (cmd_parse_range(s, "yrange", v[O_YRANGE], &r->ymin, &r->ymax) !=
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
	if (v[O_SETS] != NULL && parse_sets(s, v[O_SETS], r) != CMD_OK)
		return CMD_FAIL;
	if (v[O_BAND] != NULL && cmd_opt_number(s, "band", v[O_BAND],
	    BAND_LEVEL_MIN, BAND_LEVEL_MAX, &r->band))
		return CMD_FAIL;
	if (r->band > 0 && r->kind != FIG_ONE && r->kind != FIG_ALL)
		return cmd_error(s, "band is for plot all and plot of one "
		    "response (one model's curves)");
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
	r->o.stop = &session_interrupted;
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
				cmd_warn_replaces_data(s, r->out = argv[++i]);
		} else if (strcmp(argv[i], "keep") == 0) {
			r->o.keep = 1;
		} else if (strcmp(argv[i], "band") == 0) {
			r->band = BAND_LEVEL_DEFAULT;
		} else if (strcmp(argv[i], "title=") == 0) {
			notitle = 1;	/* no title, not even the model's name */
		} else if (strchr(argv[i], '=') != NULL) {
			opt[nopt++] = argv[i];
		} else {
			rc = cmd_error(s, "plot: unexpected word '%s' (options "
			    "are 'to FILE', 'keep', 'band' and key=value)",
			    argv[i]);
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

/* Whether the log holds a fit (ga, refine, fit) of the model named
 * name. */
static int
was_fitted(const session *s, const char *name)
{
	int k;

	for (k = 0; k < fitlog_count(s->fits); k++) {
		const fitlog_entry *e = fitlog_at(s->fits, k);

		if (strcmp(e->model, name) == 0 && e->constraint >= 0)
			return 1;
	}
	return 0;
}

/* Says what the bands of r came to: local (and how far) or not, and
 * the curves left without one, or without a fit behind them. */
static void
say_band(session *s, const plot_request *r, const figure_store *fs)
{
	plot_band_info bi;
	int i;

	plot_build_band_info(fs, &bi);
	for (i = 0; i < (r->nset > 0 ? r->nset : 1); i++)
		if (!was_fitted(s, s->models[r->model[i]]->name)) {
			cmd_warn(s, "band: model %s has no fit in this "
			    "session; its band is the covariance at its "
			    "current values", s->models[r->model[i]]->name);
			break;
		}
	if (r->nset > 0 && s->joint != NULL && s->joint->nper > 0)
		cmd_warn(s, "band: an overlay draws each set's model, not the "
		    "joint fit's per-set values; a curve shared by several "
		    "sets gets the band of one fit to them all");
	if (bi.drawn < bi.wanted)
		cmd_warn(s, "band: %d of %d curves drawn without a band: %s",
		    bi.wanted - bi.drawn, bi.wanted, bi.why);
	if (bi.drawn == 0)
		return;
	if (bi.n == 0)
		printf("plot: band: of zero width (nothing of the model is "
		    "free)\n");
	else if (bi.nnull > 0)
		printf("plot: band: local, %d of %d directions undetermined "
		    "(see 'report'); the %g %% band leaves them out\n",
		    bi.nnull, bi.n, r->band);
	else
		printf("plot: band: %g %% from the covariance of %d "
		    "variables\n", r->band, bi.n);
}

static int
cmd_plot(session *s, int argc, char **argv)
{
	plot_request *r = malloc(sizeof *r);
	figure_store *fs = NULL;
	plot_figure fig;
	plot_info info;
	bd_error err;
	char defname[64];
	const char *out;
	struct stat st;
	int rc = CMD_FAIL, existed, singular;

	if (r == NULL) {
		rc = cmd_error(s, "out of memory");
		goto done;
	}
	if (parse_request(s, argc, argv, r) != CMD_OK)
		goto done;
	if (plot_build(s, r, &fig, &fs, &singular, &err) != BD_OK) {
		rc = cmd_error(s, "%s", err.msg);
		goto done;
	}
	if (singular)
		cmd_warn(s, "the system is singular at some frequencies; the "
		    "curve has gaps there");
	if (r->band > 0)
		say_band(s, r, fs);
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
	plot_build_free(fs);
	return rc;
}

static const cmd_sub plot_subs[] = {
	{ "compare", CMD_ARGS(ARG_MODEL) }, { NULL, 0 }
};

const cmd cmd_table_plot[] = {
	{ "plot", "plot WHAT [to FILE] [keep] [band[=LEVEL]] [k=v...]",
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
	  "band, band=LEVEL (all, one response; 50-99.9, default 95): a\n"
	  "shaded band around each model curve, the delta-method interval\n"
	  "from the fit's covariance against the data (report's), under the\n"
	  "current constraint and objective.  Where the data leave some\n"
	  "directions of the variables undetermined the band is only local\n"
	  "(said, and '(local)' in the legend).  Needs data.  With sets=, a\n"
	  "curve drawn for several sets gets the band of one fit to all of\n"
	  "them (a joint fit with every entry shared).\n"
	  "Options: size=WxH (pixels for PNG; 3.5x2.6in or 9x6cm for any)\n"
	  "font=\"Name,9\" log=x|y|xy|none points=N (curve points, 400)\n"
	  "dpi=N (PNG, 300) title=TEXT (default: the model's name when the\n"
	  "session has several; title= for none) model=NAME channel=CHANNEL (compare,\n"
	  "residuals) xrange=A:B (Hz) yrange=A:B|auto.\n"
	  "sets=A,B|all (all, one response): the data sets in one figure,\n"
	  "each with a legend entry (its J), and the model of each set's name\n"
	  "as its curve (else the current model, drawn once); moduli only.\n"
	  "The y range keeps the measured points in view: a model spike\n"
	  "beyond their spread is cut and marked 'off scale'; yrange=auto\n"
	  "shows everything.", cmd_plot, kind_words, option_keys,
	  plot_words, CMD_ARG1(ARG_CHANNEL) | CMD_READS_DATA, plot_subs },
	{ NULL }
};
