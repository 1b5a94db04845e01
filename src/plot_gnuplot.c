/* plot_gnuplot.c - draws plot.h figures by running gnuplot: the size of
 * the figure, its gnuplot script (from plot_layout.h's layout), the run
 * and its error message, and the files written (the figure, and with
 * keep FIGURE.gp and FIGURE.dat).
 *
 * The whole figure (data as inline data blocks, then the commands) is one
 * script fed to gnuplot's standard input through a pipe; gnuplot's
 * standard output and error come back through a second pipe and give the
 * error message when it fails (plot_run.c).  Every caller string reaches
 * gnuplot in single quotes, where gnuplot expands nothing, and every file
 * name gets a "./" in front when relative (plot_check.c). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "plot.h"
#include "plot_int.h"
#include "plot_layout.h"
#include "util.h"

enum fmt { FMT_PNG, FMT_PDF, FMT_SVG };

static const char *const fmt_ext[] = { ".png", ".pdf", ".svg" };

#define NO_CAIRO_HINT "this gnuplot has no cairo terminals (install the " \
	"Debian package gnuplot-nox, or gnuplot-qt / gnuplot-x11, which " \
	"also have cairo)"

/* Model curves: colour-blind safe colours (Okabe and Ito), each with its
 * own dash type so that a greyscale print still tells them apart. */
static const char *const model_colour[] = {
	"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"
};
#define NMODEL_STYLES 6
/* Measured data: black open circle, square, triangle, diamond,
 * inverted triangle, pentagon (an overlay of up to six sets). */
static const int measured_pt[] = { 6, 4, 8, 12, 10, 14 };
#define NMEASURED_STYLES 6

/* The largest PNG side accepted, in pixels. */
#define PNG_MAX 20000

plot_options
plot_default_options(void)
{
	plot_options o;

	o.width = 0;
	o.height = 0;
	o.unit = PLOT_INCH;
	o.dpi = 300;
	o.font = "DejaVu Sans";
	o.fontsize = 9;
	o.linewidth = 1;
	o.keep = 0;
	o.stop = NULL;
	return o;
}

/* Finds the format from the extension of path.  Sets *fmt and returns
 * BD_OK, or BD_ERR_INVAL naming the extension. */
static int
format_of(const char *path, enum fmt *fmt, bd_error *err)
{
	const char *slash = strrchr(path, '/');
	const char *dot = strrchr(slash != NULL ? slash + 1 : path, '.');
	int i;

	if (dot == NULL || dot[1] == '\0')
		return bd_fail(err, BD_ERR_INVAL, "%s: no file extension "
		    "(use .png, .pdf or .svg)", path);
	for (i = 0; i < 3; i++)
		if (strcasecmp(dot, fmt_ext[i]) == 0) {
			*fmt = (enum fmt)i;
			return BD_OK;
		}
	return bd_fail(err, BD_ERR_INVAL, "%s: unknown extension '%s' "
	    "(use .png, .pdf or .svg)", path, dot);
}

/* The printed size of the figure in inches, and for a PNG its size in
 * pixels (*px, *py). */
static int
figure_size(const plot_figure *fig, const plot_options *o, enum fmt fmt,
    double *win, double *hin, long *px, long *py, bd_error *err)
{
	double cellw, wpx, hpx;

	if (o->width > 0 && o->height > 0) {
		if (fmt == FMT_PNG) {
			*win = o->width / o->dpi;
			*hin = o->height / o->dpi;
		} else {
			*win = o->unit == PLOT_CM ? o->width / 2.54 : o->width;
			*hin = o->unit == PLOT_CM ? o->height / 2.54 :
			    o->height;
		}
	} else if (o->width > 0 || o->height > 0) {
		return bd_fail(err, BD_ERR_INVAL, "give both width and "
		    "height, or neither");
	} else if (fig->rows == 1 && fig->cols == 1) {
		*win = 3.5;	/* one journal column */
		*hin = 2.6;
	} else {
		*win = fig->cols == 1 ? 3.5 : 7.0;	/* full page width */
		cellw = *win / fig->cols;
		*hin = fig->rows * cellw * 0.8;
	}
	/* Checked as doubles: lround of 1e308 has no value (size=1e308x1). */
	wpx = fmt == FMT_PNG && o->width > 0 ? o->width : *win * o->dpi;
	hpx = fmt == FMT_PNG && o->height > 0 ? o->height : *hin * o->dpi;
	if (fmt == FMT_PNG && !(wpx >= 15.5 && hpx >= 15.5 &&
	    wpx < PNG_MAX + 0.5 && hpx < PNG_MAX + 0.5))
		return bd_fail(err, BD_ERR_INVAL, "PNG size %.6gx%.6g outside "
		    "16..%d pixels", wpx, hpx, PNG_MAX);
	if (!(*win >= 0.5 && *hin >= 0.5 && *win <= 100 && *hin <= 100))
		return bd_fail(err, BD_ERR_INVAL, "figure size %.2gx%.2g in "
		    "outside 0.5..100 in", *win, *hin);
	*px = lround(wpx);
	*py = lround(hpx);
	return BD_OK;
}

/* Everything the script writer needs besides the figure. */
typedef struct script_ctx {
	const plot_figure *fig;
	const plot_options *o;
	enum fmt fmt;
	double win, hin;	/* printed size, inches */
	long px, py;		/* PNG size, pixels */
	const char *output;	/* file gnuplot writes */
	const char *datafile;	/* NULL: inline data blocks */
	const plot_layout *layout;
} script_ctx;

/* Writes one block's points, one "x y [err]" line each. */
static void
put_points(FILE *f, const plot_drawn *d)
{
	int i;

	for (i = 0; i < d->n; i++) {
		if (isfinite(d->x[i]) && isfinite(d->y[i]))
			fprintf(f, "%.10g\t%.10g", d->x[i], d->y[i]);
		else
			fprintf(f, "%.10g\tNaN", d->x[i]);
		if (d->err != NULL)
			fprintf(f, isfinite(d->err[i]) ? "\t%.10g" : "\tNaN",
			    d->err[i]);
		fputc('\n', f);
	}
}

/* Writes the data of every drawn block, either as inline data blocks
 * ($p<panel>d<block>) or as the blocks of a data file, separated by two
 * blank lines, in the order the plot commands use them (gnuplot's
 * "index"). */
static void
put_data(FILE *f, const script_ctx *c, int inline_blocks)
{
	const plot_layout *l = c->layout;
	int i, j, k = 0;

	for (i = 0; i < l->npanels; i++)
		for (j = 0; j < l->panel[i].ndrawn; j++) {
			const plot_drawn *d = &l->panel[i].drawn[j];
			const char *t = c->fig->panels[i].series[d->series].title;

			if (inline_blocks) {
				fprintf(f, "$p%dd%d << EOD\n", i, j);
				put_points(f, d);
				fputs("EOD\n", f);
			} else {
				fprintf(f, "%s# index %d: panel %d, series %d"
				    " '%s'%s: x %s\n", k ? "\n\n" : "", k,
				    i + 1, d->series + 1, t ? t : "",
				    d->markers ? ", off-scale marks" :
				    d->style == PLOT_LINES ? ", cut to the y range" :
				    d->style == PLOT_BAND ? ", band held within "
				    "the y range" : "", d->style == PLOT_BAND ?
				    "lower upper" : d->err != NULL ? "y sd" : "y");
				put_points(f, d);
			}
			k++;
		}
}

/* Markers shrink with the text when the layout had to shrink it.  The
 * SVG terminal draws a point of size 1 about a third larger than
 * pdfcairo and has no pointscale, so its sizes are cut to match. */
static double
point_scale(const script_ctx *c)
{
	return c->layout->pt / c->o->fontsize * (c->fmt == FMT_SVG ? 0.75 : 1);
}

/* Size of the off-scale triangles. */
#define OFFSCALE_PS 0.7
/* The shading of a band: its curve's colour, this opaque. */
#define BAND_FILL "fs transparent solid 0.22 noborder"

/* Writes the terminal and the figure-wide look. */
static void
put_setup(FILE *f, const script_ctx *c)
{
	const plot_options *o = c->o;
	double scale = c->fmt == FMT_PNG ? o->dpi / 96.0 : 1.0;
	int i;

	fputs("set encoding utf8\n", f);
	switch (c->fmt) {
	case FMT_PNG:
		/* pngcairo draws 1 pt of text as 1/96 in and a line of
		 * width 1 as 1 pixel; pdfcairo's line of width 1 is 0.5 pt. */
		fprintf(f, "set terminal pngcairo size %ld,%ld noenhanced "
		    "background '#ffffff' fontscale %.4g linewidth %.4g "
		    "pointscale %.4g dashlength 1 font ", c->px, c->py, scale,
		    o->dpi / 144.0 * o->linewidth, scale);
		break;
	case FMT_PDF:
		fprintf(f, "set terminal pdfcairo size %.4gin,%.4gin "
		    "noenhanced fontscale 0.75 linewidth %.4g dashlength 1 "
		    "font ", c->win, c->hin, o->linewidth);
		break;
	case FMT_SVG:
		/* 72 units an inch: text in points keeps its size, and a
		 * line of width 1 is 0.5 pt as in the PDF.  The
		 * width and height get their units after gnuplot ran. */
		fprintf(f, "set terminal svg size %ld,%ld fixed noenhanced "
		    "background '#ffffff' linewidth %.4g dashlength 1 font ",
		    lround(c->win * 72), lround(c->hin * 72), 0.5 * o->linewidth);
		break;
	}
	fprintf(f, "'%s,%.3g'\n", o->font, o->fontsize);	/* no ' in it */
	fputs("set output ", f);
	plot_quote_path(f, c->output);
	fputc('\n', f);

	fputs("# Text and legends are placed at screen coordinates by biodyn,\n"
	    "# from the widths of the labels.\n"
	    "set border 3 back lw 1 lc rgb '#000000'\n"
	    "set tics nomirror out scale 0.5 textcolor rgb '#000000'\n"
	    "set style line 100 lc rgb '#d9d9d9' lw 1 dt 1\n"
	    "set grid back ls 100\n"
	    "set bars small\n"
	    "unset key\nunset title\nunset xlabel\nunset ylabel\n", f);
	for (i = 0; i < NMODEL_STYLES; i++)
		fprintf(f, "set style line %d lc rgb '%s' lw 2 dt %d\n",
		    PLOT_LS_MODEL(i), model_colour[i], i + 1);
	for (i = 0; i < NMEASURED_STYLES; i++)
		fprintf(f, "set style line %d lc rgb '#000000' lw 0.8 pt %d "
		    "ps %.3g\n", PLOT_LS_MEASURED(i), measured_pt[i],
		    0.75 * point_scale(c));
	fprintf(f, "set style line %d lc rgb '#555555' lw 1.5\n",
	    PLOT_LS_IMPULSE);
	fputs("set multiplot\n", f);
}

/* Writes the tick marks of one axis; their labels are texts. */
static void
put_ticks(FILE *f, const char *a, const plot_axis *ax)
{
	int k;

	fprintf(f, "set %stics (", a);
	for (k = 0; k < ax->nticks; k++)
		fprintf(f, "%s'' %.10g%s", k ? ", " : "", ax->tick[k].v + 0.0,
		    ax->tick[k].major ? "" : " 1");	/* + 0.0: no -0 */
	fprintf(f, ")\nunset m%stics\n", a);
}

/* Writes one axis: scale, range and ticks. */
static void
put_axis(FILE *f, const char *a, const plot_axis *ax)
{
	fprintf(f, "%s logscale %s\n", ax->log ? "set" : "unset", a);
	fprintf(f, "set %srange [%.10g:%.10g]\n", a, ax->lo, ax->hi);
	put_ticks(f, a, ax);
}

/* Writes text t as label number n, at screen coordinates. */
static void
put_text(FILE *f, const script_ctx *c, int n, const plot_text *t)
{
	static const char *const just[] = { "left", "center", "right" };

	fprintf(f, "set label %d ", n);
	plot_quote(f, t->s);
	fprintf(f, " at screen %.5f, screen %.5f %s%s front font ',%.3g'%s\n",
	    t->x / c->win, t->y / c->hin, just[t->just],
	    t->rotate ? " rotate by 90" : "", t->pt,
	    t->grey ? " textcolor rgb '#444444'" : "");
}

/* Writes a legend sample: a line, a marker (with a bar for error bars),
 * or an off-scale triangle. */
static void
put_mark(FILE *f, const script_ctx *c, int *nlabel, int *narrow,
    int *nobject, const plot_mark *m)
{
	double xm = (m->x0 + m->x1) / 2 / c->win, y = m->y / c->hin;
	double bar = 0.35 * m->pt / 72.0 / c->hin;

	switch (m->kind) {
	case SAMPLE_LINE:
		fprintf(f, "set arrow %d from screen %.5f, screen %.5f to "
		    "screen %.5f, screen %.5f nohead ls %d front\n",
		    ++*narrow, m->x0 / c->win, y, m->x1 / c->win, y, m->style);
		break;
	case SAMPLE_ERRORBAR:
		fprintf(f, "set arrow %d from screen %.5f, screen %.5f to "
		    "screen %.5f, screen %.5f nohead ls %d front\n",
		    ++*narrow, xm, y - bar, xm, y + bar, m->style);
		/* FALLTHROUGH */
	case SAMPLE_POINT:
		fprintf(f, "set label %d '' at screen %.5f, screen %.5f point "
		    "ls %d front\n", ++*nlabel, xm, y, m->style);
		break;
	case SAMPLE_OFFSCALE:
		fprintf(f, "set label %d '' at screen %.5f, screen %.5f point "
		    "ls %d pt 9 ps %.3g front\n", ++*nlabel, xm, y, m->style,
		    OFFSCALE_PS * point_scale(c));
		break;
	case SAMPLE_BAND:
		fprintf(f, "set object %d rect from screen %.5f, screen %.5f "
		    "to screen %.5f, screen %.5f fc rgb '%s' " BAND_FILL
		    " front\n", ++*nobject, m->x0 / c->win, y - 1.4 * bar,
		    m->x1 / c->win, y + 1.4 * bar,
		    model_colour[(m->style - 1) % NMODEL_STYLES]);
		break;
	}
}

/* Writes panel i: its plot area, axes, texts, legend and plot command, or
 * an empty frame when nothing is drawn. */
static void
put_panel(FILE *f, const script_ctx *c, int i, int *block)
{
	const plot_panel_layout *pl = &c->layout->panel[i];
	int j, nlabel = 0, narrow = 0, nobject = 0;

	fprintf(f, "\n# panel %d\n", i + 1);
	fprintf(f, "set lmargin at screen %.5f\nset rmargin at screen %.5f\n"
	    "set bmargin at screen %.5f\nset tmargin at screen %.5f\n",
	    pl->x0 / c->win, pl->x1 / c->win, pl->y0 / c->hin,
	    pl->y1 / c->hin);
	put_axis(f, "x", &pl->axis[0]);
	put_axis(f, "y", &pl->axis[1]);
	fputs("unset label\nunset arrow\nunset object\n", f);
	if (i == 0)
		for (j = 0; j < c->layout->ntext; j++)
			put_text(f, c, ++nlabel, &c->layout->text[j]);
	for (j = 0; j < pl->ntext; j++)
		put_text(f, c, ++nlabel, &pl->text[j]);
	for (j = 0; j < pl->nmark; j++)
		put_mark(f, c, &nlabel, &narrow, &nobject, &pl->mark[j]);
	fprintf(f, "%s xzeroaxis%s\n", pl->impulses ? "set" : "unset",
	    pl->impulses ? " lt -1 lw 0.8" : "");
	if (pl->ndrawn == 0) {
		fputs("plot NaN notitle\n", f);
		return;
	}
	fputs("plot ", f);
	for (j = 0; j < pl->ndrawn; j++) {
		const plot_drawn *d = &pl->drawn[j];

		if (c->datafile == NULL)
			fprintf(f, "$p%dd%d", i, j);
		else {
			plot_quote_path(f, c->datafile);
			fprintf(f, " index %d", *block);
		}
		(*block)++;
		if (d->markers)
			fprintf(f, " using 1:2 with points ls %d pt 9 ps %.3g",
			    d->ls, OFFSCALE_PS * point_scale(c));
		else if (d->style == PLOT_LINES)
			fprintf(f, " using 1:2 with lines ls %d", d->ls);
		else if (d->style == PLOT_POINTS)
			fprintf(f, " using 1:2 with points ls %d", d->ls);
		else if (d->style == PLOT_ERRORBARS)
			fprintf(f, " using 1:2:3 with yerrorbars ls %d", d->ls);
		else if (d->style == PLOT_BAND)
			fprintf(f, " using 1:2:3 with filledcurves ls %d "
			    BAND_FILL, d->ls);
		else
			fprintf(f, " using 1:2 with impulses ls %d", d->ls);
		fputs(" notitle", f);
		fputs(j + 1 < pl->ndrawn ? ", \\\n    " : "\n", f);
	}
}

/* Writes the whole gnuplot script for c to f. */
static void
put_script(FILE *f, const script_ctx *c)
{
	int i, block = 0;

	if (c->datafile == NULL)
		put_data(f, c, 1);
	put_setup(f, c);
	for (i = 0; i < c->fig->npanels; i++)
		put_panel(f, c, i, &block);
	fputs("\nunset multiplot\nset output\n", f);
}

/* Builds the script for c in memory.  Returns a malloc'd string (caller
 * frees) and its length, or NULL when out of memory. */
static char *
script_text(const script_ctx *c, size_t *len)
{
	char *buf = NULL;
	FILE *f = open_memstream(&buf, len);

	if (f == NULL)
		return NULL;
	put_script(f, c);
	if (ferror(f)) {
		fclose(f);
		free(buf);
		return NULL;
	}
	fclose(f);
	return buf;
}

/* Shortens gnuplot's output to its first few lines of substance (no
 * blank lines, no caret lines), joined by " | ", into out. */
static void
first_lines(const char *text, char *out, size_t size)
{
	const char *p = text;
	size_t n = 0;
	int lines = 0;

	out[0] = '\0';
	while (*p && lines < 3 && n + 1 < size) {
		const char *end = strchr(p, '\n'), *q;
		size_t len;

		if (end == NULL)
			end = p + strlen(p);
		while (p < end && (*p == ' ' || *p == '\t'))
			p++;
		for (q = p; q < end && (*q == '^' || *q == ' '); q++)
			;
		len = (size_t)(end - p);
		if (q < end && len > 0) {
			if (len > 150)
				len = 150;
			n += snprintf(out + n, size - n, "%s%.*s",
			    lines ? " | " : "", (int)len, p);
			if (n >= size)
				n = size - 1;
			lines++;
		}
		p = *end ? end + 1 : end;
	}
	/* Control characters from gnuplot do not belong in a message. */
	for (char *s = out; *s; s++)
		if ((unsigned char)*s < 0x20)
			*s = ' ';
}

/* The message of a figure stopped by Ctrl-C; returns
 * BD_ERR_INTERRUPTED. */
static int
interrupted(const char *outfile, bd_error *err)
{
	return bd_fail(err, BD_ERR_INTERRUPTED, "%s: interrupted; nothing "
	    "written", outfile);
}

/* Runs gnuplot on script and turns a failure into a message about
 * outfile.  Returns BD_OK when gnuplot exited with status 0, and
 * BD_ERR_INTERRUPTED once *stop is set. */
static int
run_gnuplot(const char *script, size_t len, const char *outfile,
    volatile sig_atomic_t *stop, bd_error *err)
{
	const char *prog = plot_gnuplot_program();
	char *text, lines[300];
	int rc, status;

	rc = plot_run_script_stop(prog, script, len, &text, &status, stop, err);
	if (rc == BD_ERR_INTERRUPTED)
		return interrupted(outfile, err);
	if (rc != BD_OK)
		return rc;
	if (status == 0) {
		free(text);
		return BD_OK;
	}
	first_lines(text, lines, sizeof lines);
	if (strstr(text, "unknown or ambiguous terminal type") != NULL)
		rc = bd_fail(err, BD_ERR_UNSUPPORTED, "%s: %s", prog,
		    NO_CAIRO_HINT);
	else if (WIFEXITED(status) && WEXITSTATUS(status) == 127 &&
	    *lines == '\0')
		rc = bd_fail(err, BD_ERR_UNSUPPORTED, "%s: " NOT_FOUND_HINT,
		    prog);
	else if (WIFSIGNALED(status))
		rc = bd_fail(err, BD_ERR_IO, "%s: gnuplot killed by signal "
		    "%d%s%s", outfile, WTERMSIG(status), *lines ? ": " : "",
		    lines);
	else
		rc = bd_fail(err, BD_ERR_IO, "%s: gnuplot failed (exit %d)%s%s",
		    outfile, WIFEXITED(status) ? WEXITSTATUS(status) : -1,
		    *lines ? ": " : "", lines);
	free(text);
	return rc;
}

/* Prepares FIGURE.dat and FIGURE.gp for outfile (not yet committed).
 * Returns BD_OK, or an error with neither left open. */
static int
keep_write(atomic_file *gp, atomic_file *dat, const script_ctx *c,
    const char *outfile, bd_error *err)
{
	const char *dot = strrchr(outfile, '.');
	const char *slash = strrchr(outfile, '/');
	size_t base = (size_t)(dot - outfile);
	char *gpname = malloc(base + 4), *datname = malloc(base + 5);
	script_ctx k = *c;
	int rc;

	if (gpname == NULL || datname == NULL) {
		free(gpname);
		free(datname);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	snprintf(gpname, base + 4, "%.*s.gp", (int)base, outfile);
	snprintf(datname, base + 5, "%.*s.dat", (int)base, outfile);
	rc = atomic_open(dat, datname, err);
	if (rc == BD_OK) {
		rc = atomic_open(gp, gpname, err);
		if (rc != BD_OK)
			atomic_abort(dat);
	}
	if (rc == BD_OK) {
		/* The script runs in its own directory: plain names. */
		k.output = slash != NULL ? slash + 1 : outfile;
		k.datafile = slash != NULL ? strrchr(datname, '/') + 1 :
		    datname;
		fputs("# biodyn figure: run 'gnuplot ", gp->fp);
		fprintf(gp->fp, "%s' in this directory.\n", slash != NULL ?
		    strrchr(gpname, '/') + 1 : gpname);
		put_script(gp->fp, &k);
		fprintf(dat->fp, "# biodyn figure data for %s\n# one block "
		    "a series, blocks apart by two blank lines (gnuplot "
		    "index)\n", k.output);
		put_data(dat->fp, c, 0);
	}
	free(gpname);
	free(datname);
	return rc;
}

/* Gives the SVG gnuplot wrote in path its printed size: gnuplot writes
 * width and height without units, which 96-dpi tools read as pixels, so
 * a figure of 72 units an inch came out three quarters of its size.  The
 * size becomes the one asked for, in cm or inches, over the same
 * viewBox.  Returns BD_OK or BD_ERR_IO naming outfile. */
static int
svg_set_size(const char *path, const script_ctx *c, const char *outfile,
    bd_error *err)
{
	FILE *f = fopen(path, "rb");
	char *buf = NULL, *w, *h, *end, size[96];
	long n;
	int rc = BD_OK;

	if (f == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot read gnuplot's SVG: "
		    "%s", outfile, strerror(errno));
	if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 ||
	    fseek(f, 0, SEEK_SET) != 0 || (buf = malloc((size_t)n + 1)) ==
	    NULL || fread(buf, 1, (size_t)n, f) != (size_t)n) {
		fclose(f);
		free(buf);
		return bd_fail(err, BD_ERR_IO, "%s: cannot read gnuplot's SVG",
		    outfile);
	}
	fclose(f);
	buf[n] = '\0';
	w = strstr(buf, "<svg");
	w = w != NULL ? strstr(w, " width=\"") : NULL;
	h = w != NULL ? strstr(w, " height=\"") : NULL;
	end = h != NULL ? strchr(h + 9, '"') : NULL;
	if (end == NULL) {
		free(buf);
		return bd_fail(err, BD_ERR_IO, "%s: gnuplot's SVG has no size",
		    outfile);
	}
	if (c->o->unit == PLOT_CM && c->o->width > 0)
		snprintf(size, sizeof size, " width=\"%.6gcm\" height=\"%.6gcm\"",
		    c->o->width, c->o->height);
	else
		snprintf(size, sizeof size, " width=\"%.6gin\" height=\"%.6gin\"",
		    c->win, c->hin);
	if ((f = fopen(path, "wb")) == NULL ||
	    fwrite(buf, 1, (size_t)(w - buf), f) != (size_t)(w - buf) ||
	    fputs(size, f) < 0 ||
	    fwrite(end + 1, 1, strlen(end + 1), f) != strlen(end + 1))
		rc = BD_ERR_IO;
	if (f != NULL && fclose(f) != 0)
		rc = BD_ERR_IO;
	free(buf);
	if (rc != BD_OK)
		return bd_fail(err, rc, "%s: cannot write: %s", outfile,
		    strerror(errno));
	return BD_OK;
}

int
plot_render(const plot_figure *fig, const plot_options *opt,
    const char *outfile, bd_error *err)
{
	return plot_render_info(fig, opt, outfile, NULL, err);
}

int
plot_render_info(const plot_figure *fig, const plot_options *opt,
    const char *outfile, plot_info *info, bd_error *err)
{
	plot_options defaults = plot_default_options();
	const plot_options *o = opt != NULL ? opt : &defaults;
	script_ctx c;
	plot_layout layout;
	/* FIGURE.dat, FIGURE.gp (with keep) and the figure, committed
	 * together in that order. */
	atomic_file af[3];
	struct stat st;
	char *script = NULL;
	size_t len;
	int nf = 0, rc, i;

	if (outfile == NULL || *outfile == '\0')
		return bd_fail(err, BD_ERR_INVAL, "no output file");
	if ((rc = plot_check_text(outfile, "output file name", err)) != BD_OK ||
	    (rc = plot_check_figure(fig, err)) != BD_OK ||
	    (rc = plot_check_options(o, err)) != BD_OK)
		return rc;
	memset(&c, 0, sizeof c);
	c.fig = fig;
	c.o = o;
	if ((rc = format_of(outfile, &c.fmt, err)) != BD_OK ||
	    (rc = figure_size(fig, o, c.fmt, &c.win, &c.hin, &c.px, &c.py,
	    err)) != BD_OK)
		return rc;
	if (c.fmt == FMT_PNG) {	/* the layout of the pixels drawn */
		c.win = c.px / o->dpi;
		c.hin = c.py / o->dpi;
	}
	if ((rc = plot_layout_make(fig, o, c.win, c.hin, &layout, err)) !=
	    BD_OK) {
		plot_layout_free(&layout);
		return rc;
	}
	c.layout = &layout;

	if (o->keep) {
		if ((rc = keep_write(&af[0], &af[1], &c, outfile, err)) !=
		    BD_OK)
			goto fail;
		nf = 2;
	}
	/* gnuplot draws into a temporary file with the extension of the
	 * format; the target gets it only on success (util.h). */
	if ((rc = atomic_open_flags(&af[nf], outfile, ATOMIC_EXTERNAL,
	    fmt_ext[c.fmt], err)) != BD_OK)
		goto fail;
	c.output = af[nf++].tmp;
	if ((rc = plot_check_text(c.output, "temporary file name", err)) !=
	    BD_OK)
		goto fail;
	if ((script = script_text(&c, &len)) == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto fail;
	}
	if (o->stop != NULL && *o->stop) {
		rc = interrupted(outfile, err);
		goto fail;
	}
	if ((rc = run_gnuplot(script, len, outfile, o->stop, err)) != BD_OK)
		goto fail;
	if (stat(c.output, &st) != 0 || st.st_size == 0) {
		rc = bd_fail(err, BD_ERR_IO, "%s: gnuplot wrote nothing",
		    outfile);
		goto fail;
	}
	if (c.fmt == FMT_SVG && (rc = svg_set_size(c.output, &c, outfile,
	    err)) != BD_OK)
		goto fail;
	if (info != NULL) {
		info->fontsize = layout.pt;
		info->offscale = 0;
		for (i = 0; i < layout.npanels; i++)
			info->offscale += layout.panel[i].nclipped;
	}
	free(script);
	rc = atomic_commit_all(af, nf, err);
	plot_layout_free(&layout);
	return rc;

fail:
	for (i = 0; i < nf; i++)
		atomic_abort(&af[i]);
	free(script);
	plot_layout_free(&layout);
	return rc;
}
