/* plot_check.c - what plot.h's callers give gnuplot: the checks of
 * figures, options and strings, and the quoting that makes gnuplot take
 * every string literally.  Also used by tui_view.c for its text plots. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot.h"
#include "plot_int.h"

int
plot_check_text(const char *s, const char *what, bd_error *err)
{
	const unsigned char *p;

	if (s == NULL)
		return BD_OK;
	for (p = (const unsigned char *)s; *p; p++)
		if (*p < 0x20 || *p == 0x7f)
			return bd_fail(err, BD_ERR_INVAL, "%s contains a %s "
			    "(not allowed in a plot) after \"%.*s\"", what,
			    *p == '\n' ? "newline" : "control character",
			    (int)((const char *)p - s < 60 ?
			    (const char *)p - s : 60), s);
	return BD_OK;
}

/* Writes prefix and s as one gnuplot string expression.  Text goes in
 * single quotes, where gnuplot substitutes nothing (no `command`, no
 * @macro).  An apostrophe becomes a separate "'" joined with '.': the
 * doubling '' that gnuplot documents fails in gnuplot 5.4 for two
 * apostrophes in a row or at the start of a string. */
static void
put_quoted_after(FILE *f, const char *prefix, const char *s)
{
	const char *part[2] = { prefix, s };
	int i, open = 0, any = 0;
	const char *p;

	for (i = 0; i < 2; i++)
		for (p = part[i]; *p; p++) {
			if (*p == '\'') {
				if (open)
					fputc('\'', f);
				fputs(any ? ".\"'\"" : "\"'\"", f);
				open = 0;
			} else {
				if (!open)
					fputs(any ? ".'" : "'", f);
				fputc(*p, f);
				open = 1;
			}
			any = 1;
		}
	if (open)
		fputc('\'', f);
	else if (!any)
		fputs("''", f);
}

void
plot_quote(FILE *f, const char *s)
{
	put_quoted_after(f, "", s);
}

void
plot_quote_path(FILE *f, const char *path)
{
	put_quoted_after(f, path[0] == '/' ? "" : "./", path);
}

/* Checks an axis range given by the caller. */
static int
check_range(int has, int log, double lo, double hi, int panel,
    const char *axis, bd_error *err)
{
	if (!has)
		return BD_OK;
	if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || (log && lo <= 0))
		return bd_fail(err, BD_ERR_INVAL, "panel %d: bad %s range "
		    "[%g, %g]", panel, axis, lo, hi);
	return BD_OK;
}

int
plot_check_figure(const plot_figure *fig, bd_error *err)
{
	int i, j, rc;
	char what[64];

	if (fig == NULL || fig->panels == NULL || fig->rows < 1 ||
	    fig->cols < 1 || fig->rows > 10 || fig->cols > 10 ||
	    fig->npanels < 1 || fig->npanels > fig->rows * fig->cols)
		return bd_fail(err, BD_ERR_INVAL, "a figure needs 1 to "
		    "rows x cols panels on a grid of at most 10 x 10");
	if ((rc = plot_check_text(fig->title, "figure title", err)) != BD_OK)
		return rc;
	for (i = 0; i < fig->npanels; i++) {
		const plot_panel *p = &fig->panels[i];

		const char *text[] = { p->title, p->xlabel, p->ylabel,
		    p->note };
		static const char *const name[] = { "title", "x label",
		    "y label", "note" };

		for (j = 0; j < 4; j++) {
			snprintf(what, sizeof what, "panel %d %s", i + 1,
			    name[j]);
			if ((rc = plot_check_text(text[j], what, err)) != BD_OK)
				return rc;
		}
		if ((rc = check_range(p->has_xrange, p->xlog, p->xmin,
		    p->xmax, i + 1, "x", err)) != BD_OK ||
		    (rc = check_range(p->has_yrange, p->ylog, p->ymin,
		    p->ymax, i + 1, "y", err)) != BD_OK)
			return rc;
		if ((unsigned)p->key > PLOT_KEY_NONE || p->nseries < 0 ||
		    (p->nseries > 0 && p->series == NULL))
			return bd_fail(err, BD_ERR_INVAL, "panel %d: bad key "
			    "or series list", i + 1);
		for (j = 0; j < p->nseries; j++) {
			const plot_series *s = &p->series[j];

			snprintf(what, sizeof what, "panel %d series %d "
			    "title", i + 1, j + 1);
			if ((rc = plot_check_text(s->title, what, err)) != BD_OK)
				return rc;
			if ((unsigned)s->style > PLOT_BAND || s->n < 0 ||
			    (s->n > 0 && (s->x == NULL || s->y == NULL)) ||
			    (s->n > 0 && s->style == PLOT_ERRORBARS &&
			    s->err == NULL) || (s->n > 0 &&
			    s->style == PLOT_BAND && s->yhi == NULL))
				return bd_fail(err, BD_ERR_INVAL, "panel %d "
				    "series %d: bad style or missing data",
				    i + 1, j + 1);
		}
	}
	return BD_OK;
}

int
plot_check_options(const plot_options *o, bd_error *err)
{
	if (!isfinite(o->width) || !isfinite(o->height) || o->width < 0 ||
	    o->height < 0 || (o->unit != PLOT_INCH && o->unit != PLOT_CM))
		return bd_fail(err, BD_ERR_INVAL, "size %gx%g is not a size",
		    o->width, o->height);
	if (!(o->dpi > 0 && o->dpi < 10000))
		return bd_fail(err, BD_ERR_INVAL, "dpi=%g outside (0, 10000)",
		    o->dpi);
	if (!(o->fontsize > 0 && o->fontsize < 200))
		return bd_fail(err, BD_ERR_INVAL, "font size %g outside "
		    "(0, 200) pt", o->fontsize);
	if (!(o->linewidth > 0 && o->linewidth < 100))
		return bd_fail(err, BD_ERR_INVAL, "line width %g outside "
		    "(0, 100)", o->linewidth);
	if (o->font == NULL || *o->font == '\0' ||
	    strpbrk(o->font, ",'") != NULL ||
	    plot_check_text(o->font, "font", err) != BD_OK)
		return bd_fail(err, BD_ERR_INVAL, "bad font name (a "
		    "family name without commas or control characters)");
	return BD_OK;
}
