/* tui_view.c - text plots through gnuplot's dumb terminal.  The script
 * is built in memory and run by plot.h's plot_run_script, with the
 * string checks and quoting of plot_render. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "plot.h"
#include "tui_view.h"

int
tui_view_quote(FILE *fp, const char *s)
{
	if (plot_check_text(s, "text", NULL) != BD_OK)
		return BD_ERR_INVAL;
	plot_quote(fp, s);
	return BD_OK;
}

/* Writes one inline data block "$NAME << EOD ... EOD" of the finite
 * points; returns their number. */
static int
write_block(FILE *fp, const char *name, const double *x, const double *y,
    int n)
{
	int i, k = 0;

	fprintf(fp, "$%s << EOD\n", name);
	for (i = 0; x != NULL && y != NULL && i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			fprintf(fp, "%.9g %.9g\n", x[i], y[i]);
			k++;
		}
	fprintf(fp, "EOD\n");
	return k;
}

/* Writes panel i's title and y label as gnuplot commands.  Returns
 * BD_OK, or BD_ERR_INVAL (a control character) with a message. */
static int
write_labels(FILE *fp, const tui_view_panel *p, int i, bd_error *err)
{
	const char *title = p->title ? p->title : "";
	const char *ylabel = p->ylabel ? p->ylabel : "";
	char what[32];
	int rc;

	snprintf(what, sizeof what, "panel %d title", i + 1);
	if ((rc = plot_check_text(title, what, err)) != BD_OK)
		return rc;
	snprintf(what, sizeof what, "panel %d y label", i + 1);
	if ((rc = plot_check_text(ylabel, what, err)) != BD_OK)
		return rc;
	fprintf(fp, "set title ");
	plot_quote(fp, title);
	fprintf(fp, "\nset ylabel ");
	plot_quote(fp, ylabel);
	fprintf(fp, "\n");
	return BD_OK;
}

/* Writes the whole script; returns the number of points plotted, or
 * BD_ERR_INVAL for a title with a control character, with a message. */
static int
write_script(FILE *fp, const tui_view_panel *p, int np, int cols, int lines,
    bd_error *err)
{
	int i, total = 0, nm, nd, rows = np > 3 ? 2 : 1;
	char name[16];

	fprintf(fp, "set terminal dumb size %d,%d\n",
	    cols, lines);
	fprintf(fp, "set key top right opaque\nset xlabel \"f (Hz)\"\n");
	if (np > 1)
		fprintf(fp, "set multiplot layout %d,%d\n", rows,
		    (np + rows - 1) / rows);
	for (i = 0; i < np; i++) {
		snprintf(name, sizeof name, "m%d", i);
		nm = write_block(fp, name, p[i].mf, p[i].mv, p[i].mn);
		snprintf(name, sizeof name, "d%d", i);
		nd = write_block(fp, name, p[i].df, p[i].dv, p[i].dn);
		total += nm + nd;
		if (write_labels(fp, &p[i], i, err) != BD_OK)
			return BD_ERR_INVAL;
		if (nm + nd == 0) {
			/* An empty panel still keeps the layout. */
			fprintf(fp, "set xrange [0.5:20]\nset yrange [0:1]\n"
			    "plot NaN notitle\nset autoscale\n");
			continue;
		}
		if (p[i].has_xrange)
			fprintf(fp, "set xrange [%.9g:%.9g]\n", p[i].xlo,
			    p[i].xhi);
		if (p[i].has_yrange)
			fprintf(fp, "set yrange [%.9g:%.9g]\n", p[i].ylo,
			    p[i].yhi);
		fprintf(fp, "plot ");
		if (nm > 0)
			fprintf(fp, "$m%d with lines title \"model%s\"%s", i,
			    p[i].cut ? " (off scale cut)" : "",
			    nd > 0 ? ", " : "");
		if (nd > 0)
			fprintf(fp, "$d%d with points pt \"o\" "
			    "title \"measured\"", i);
		fprintf(fp, "\nset autoscale\n");
	}
	if (np > 1)
		fprintf(fp, "unset multiplot\n");
	return total;
}

int
tui_view_plot(const char *program, const tui_view_panel *p, int np,
    int cols, int lines, volatile sig_atomic_t *stop, bd_error *err)
{
	char *script = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&script, &len);
	int status, n, rc;

	if (fp == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	n = write_script(fp, p, np, cols, lines, err);
	if ((fclose(fp) != 0 || script == NULL) && n >= 0)
		n = bd_fail(err, BD_ERR_NOMEM, "out of memory");
	if (n < 0) {
		free(script);
		return n;
	}
	/* gnuplot draws on our standard output: what we wrote comes first */
	fflush(stdout);
	rc = plot_run_script_stop(program, script, len, NULL, &status, stop,
	    err);
	free(script);
	if (rc == BD_ERR_UNSUPPORTED) {
		/* cannot be started: the exit status a shell gives */
		bd_error why;

		if (err == NULL)
			return BD_ERR_IO;
		why = *err;
		return bd_fail(err, BD_ERR_IO, "%s (exit status 127)", why.msg);
	}
	if (rc != BD_OK)
		return rc;
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return bd_fail(err, BD_ERR_IO, "%s failed (exit status %d)",
		    program, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
	if (n == 0)
		return bd_fail(err, BD_ERR_NODATA, "nothing to plot");
	return BD_OK;
}
