/* plot_layout.c - the layout of a figure (see plot_layout.h): text
 * widths, the passes that place margins, plot areas and legends, and the
 * final texts and legend samples.  The axes are plot_axis.c's, the data
 * blocks and the clipping of curves plot_clip.c's.
 *
 * Lengths are inches from the bottom left of the canvas.  The layout is
 * found in a few passes: ranges and ticks give the tick labels, their
 * widths give the margins, the margins give the plot areas; then a crowded
 * axis gets coarser ticks and a legend that would sit on the data gets
 * head room, and the passes repeat until nothing changes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_layout_int.h"
#include "util.h"

/* Advance widths of DejaVu Sans, ' ' to '~', in 1/1000 em (read from
 * DejaVuSans.ttf). */
static const short dejavu_width[95] = {
	318, 401, 460, 838, 636, 950, 780, 275, 390, 390, 500, 838,
	318, 361, 318, 337, 636, 636, 636, 636, 636, 636, 636, 636,
	636, 636, 337, 337, 838, 838, 838, 531, 1000, 684, 686, 698,
	770, 632, 575, 775, 752, 295, 295, 656, 557, 863, 748, 787,
	603, 787, 695, 635, 611, 732, 684, 989, 685, 611, 685, 390,
	337, 390, 838, 500, 500, 613, 635, 550, 635, 615, 352, 635,
	634, 278, 278, 579, 278, 974, 634, 612, 635, 635, 411, 521,
	392, 634, 592, 818, 592, 592, 525, 636, 337, 636, 838,
};
#define WIDE_CHAR 700		/* any character beyond ASCII */

/* Spacing, in units of the font size (em). */
#define PAD 0.35		/* at the canvas edges */
#define TICK_GAP 0.65		/* axis to tick label: tick and a gap */
#define LABEL_GAP 0.35		/* tick labels to the axis label */
#define TITLE_GAP 0.45		/* panel title to the plot area */
#define LEGEND_INSET 0.45	/* legend to the frame */
#define LEGEND_ROW 1.3		/* a legend row, in legend em */
#define SAMPLE_LEN 2.2		/* a legend sample line, in legend em */
#define SAMPLE_GAP 0.5		/* sample to text, in legend em */
#define MIN_LEGEND_PT 5.0
#define MAX_PASSES 8
#define MIN_FONT_SCALE 0.5

double
plot_text_width(const char *s, double pt)
{
	const unsigned char *p;
	double w = 0;

	for (p = (const unsigned char *)s; *p; p++)
		if (*p >= 0x20 && *p < 0x7f)
			w += dejavu_width[*p - 0x20];
		else if (*p >= 0xc0)
			w += WIDE_CHAR;
	return w / 1000.0 * pt / 72.0;
}

plot_box
plot_text_box(const plot_text *t)
{
	double w = plot_text_width(t->s, t->pt), h = t->pt / 72.0;
	double start = t->just == PLOT_LEFT ? 0 : t->just == PLOT_CENTRE ?
	    w / 2 : w;
	plot_box b;

	if (t->rotate) {
		b.x0 = t->x - h / 2;
		b.x1 = t->x + h / 2;
		b.y0 = t->y - start;
		b.y1 = b.y0 + w;
	} else {
		b.x0 = t->x - start;
		b.x1 = b.x0 + w;
		b.y0 = t->y - h / 2;
		b.y1 = t->y + h / 2;
	}
	return b;
}

/* Layout passes -------------------------------------------------------- */

typedef struct pass_ctx {
	const plot_figure *fig;
	const plot_options *o;
	double pt;		/* the font size used: o's, or smaller to fit */
	double win, hin, em, ftop;
	panel_plan *plan;
	plot_layout *l;
} pass_ctx;

/* The widest major label of axis a at pt points. */
static double
widest_label(const plot_axis *a, double pt)
{
	double w = 0, x;
	int k;

	for (k = 0; k < a->nticks; k++)
		if (a->tick[k].major &&
		    (x = plot_text_width(a->tick[k].label, pt)) > w)
			w = x;
	return w;
}

static int
has_text(const char *s)
{
	return s != NULL && *s != '\0';
}

/* Margins one panel needs around its plot area. */
static void
panel_margins(const pass_ctx *c, int i, double m[4])
{
	const plot_panel *p = &c->fig->panels[i];
	const plot_axis *ax = &c->l->panel[i].axis[0];
	double em = c->em, pt = c->pt, first = 0, last = 0;
	int k;

	for (k = 0; k < ax->nticks; k++)
		if (ax->tick[k].major) {
			double w = plot_text_width(ax->tick[k].label, pt) / 2;
			double v = plot_tr(ax->tick[k].v, ax->log);
			double hi = plot_tr(ax->hi, ax->log);

			if (fabs(v - plot_tr(ax->lo, ax->log)) <
			    1e-9 * (1 + fabs(hi)))
				first = w;
			if (fabs(v - hi) < 1e-9 * (1 + fabs(hi)))
				last = w;
		}
	m[0] = PAD * em + (has_text(p->ylabel) ? em + LABEL_GAP * em : 0) +
	    c->plan[i].wy + TICK_GAP * em;
	if (m[0] < first + PAD * em)
		m[0] = first + PAD * em;
	m[1] = last + PAD * em > PAD * em ? last + PAD * em : PAD * em;
	m[2] = TICK_GAP * em + em + (has_text(p->xlabel) ? LABEL_GAP * em +
	    em : 0) + PAD * em;
	m[3] = (PAD > 0.6 ? PAD : 0.6) * em + (has_text(p->title) ?
	    em + TITLE_GAP * em : 0);
}

/* Places the plot areas of every panel.  Returns BD_OK or BD_ERR_INVAL
 * when the canvas is too small. */
static int
place_panels(pass_ctx *c, bd_error *err)
{
	const plot_figure *fig = c->fig;
	double left[10] = { 0 }, right[10] = { 0 }, top[10] = { 0 };
	double bottom[10] = { 0 }, m[4], pw, ph, sumw = 0, sumh = 0, x, y;
	int i, r, col, ok;

	for (i = 0; i < fig->npanels; i++) {
		r = i / fig->cols;
		col = i % fig->cols;
		panel_margins(c, i, m);
		if (m[0] > left[col])
			left[col] = m[0];
		if (m[1] > right[col])
			right[col] = m[1];
		if (m[2] > bottom[r])
			bottom[r] = m[2];
		if (m[3] > top[r])
			top[r] = m[3];
	}
	for (col = 0; col < fig->cols; col++)
		sumw += left[col] + right[col];
	for (r = 0; r < fig->rows; r++)
		sumh += top[r] + bottom[r];
	pw = (c->win - sumw) / fig->cols;
	ph = (c->hin - c->ftop - sumh) / fig->rows;
	for (i = 0, ok = pw >= 4 * c->em && ph >= 3 * c->em;
	    i < fig->npanels && ok; i++) {
		const plot_panel *p = &fig->panels[i];

		r = i / fig->cols;
		/* The y label along the plot area, into the margins above
		 * and below as far as the smaller allows; titles and x
		 * labels over the width of the plot area. */
		ok = (!has_text(p->ylabel) ||
		    plot_text_width(p->ylabel, c->pt) <= ph + 2 *
		    ((top[r] < bottom[r] ? top[r] : bottom[r]) - PAD * c->em)) &&
		    (!has_text(p->xlabel) ||
		    plot_text_width(p->xlabel, c->pt) <= pw) &&
		    (!has_text(p->title) ||
		    plot_text_width(p->title, c->pt) <= pw);
	}
	if (ok && has_text(fig->title))
		ok = plot_text_width(fig->title, c->pt + 1) <= c->win -
		    2 * PAD * c->em;
	if (!ok)
		return bd_fail(err, BD_ERR_INVAL, "a %.3gx%.3g in figure "
		    "is too small for the labels of %d x %d panel%s at %g pt "
		    "(give a larger size= or a smaller font=)", c->win, c->hin,
		    fig->rows, fig->cols, fig->npanels > 1 ? "s" : "",
		    c->pt);
	for (i = 0; i < fig->npanels; i++) {
		plot_panel_layout *pl = &c->l->panel[i];

		r = i / fig->cols;
		col = i % fig->cols;
		for (x = 0, y = 0; col-- > 0;)
			x += left[col] + pw + right[col];
		col = i % fig->cols;
		for (y = 0; r-- > 0;)
			y += top[r] + ph + bottom[r];
		r = i / fig->cols;
		pl->x0 = x + left[col];
		pl->x1 = pl->x0 + pw;
		pl->y1 = c->hin - c->ftop - y - top[r];
		pl->y0 = pl->y1 - ph;
	}
	return BD_OK;
}

/* The legend entries of panel i: titled series that are drawn, and the
 * off-scale mark when some spike was cut. */
static int
legend_entries(const plot_panel *p, const plot_panel_layout *pl,
    double pt, double *w)
{
	int j, n = 0;
	double x;

	*w = 0;
	if (p->key == PLOT_KEY_NONE)
		return 0;
	for (j = 0; j < p->nseries; j++)
		if (has_text(p->series[j].title) &&
		    plot_usable(&p->series[j], p) > 0) {
			n++;
			if ((x = plot_text_width(p->series[j].title, pt)) > *w)
				*w = x;
		}
	if (n > 0 && pl->nclipped > 0) {
		n++;
		if ((x = plot_text_width("off scale", pt)) > *w)
			*w = x;
	}
	return n;
}

/* Sizes and places the legend and the note of panel i in plan. */
static void
place_legend(pass_ctx *c, int i)
{
	const plot_panel *p = &c->fig->panels[i];
	plot_panel_layout *pl = &c->l->panel[i];
	panel_plan *pp = &c->plan[i];
	double pt = c->pt > 6 ? c->pt - 1 : c->pt;
	double tw, nw, w, h, lem, avail, inset = LEGEND_INSET * c->em;
	int n, rows, right, top;

	n = legend_entries(p, pl, pt, &tw);
	pp->note = has_text(p->note);
	nw = pp->note ? plot_text_width(p->note, pt) : 0;
	rows = n + pp->note;
	pp->nentries = n;
	if (rows == 0) {
		pp->legend_pt = pt;
		pp->bx0 = pp->bx1 = pp->by0 = pp->by1 = 0;
		return;
	}
	lem = pt / 72.0;
	w = n > 0 ? (SAMPLE_LEN + SAMPLE_GAP) * lem + tw : 0;
	if (nw > w)
		w = nw;
	h = rows * LEGEND_ROW * lem;
	avail = pl->x1 - pl->x0 - 2 * inset;
	if (w > avail)
		pt *= avail / w;
	if (h > 0.8 * (pl->y1 - pl->y0) && pt * 0.8 * (pl->y1 - pl->y0) / h <
	    pt)
		pt *= 0.8 * (pl->y1 - pl->y0) / h;
	if (pt < MIN_LEGEND_PT)
		pt = MIN_LEGEND_PT;
	pp->legend_pt = pt;
	lem = pt / 72.0;
	n = legend_entries(p, pl, pt, &tw);
	nw = pp->note ? plot_text_width(p->note, pt) : 0;
	w = n > 0 ? (SAMPLE_LEN + SAMPLE_GAP) * lem + tw : 0;
	if (nw > w)
		w = nw;
	if (w > avail)
		w = avail;	/* the texts get cut to fit */
	h = rows * LEGEND_ROW * lem;
	right = n == 0 || p->key == PLOT_KEY_TOP_RIGHT ||
	    p->key == PLOT_KEY_BOTTOM_RIGHT;
	top = n == 0 || p->key <= PLOT_KEY_TOP_LEFT;
	pp->bx0 = right ? pl->x1 - inset - w : pl->x0 + inset;
	pp->bx1 = pp->bx0 + w;
	pp->by1 = top ? pl->y1 - inset : pl->y0 + inset + h;
	pp->by0 = pp->by1 - h;
	pp->head_top = top;
}

/* Grows the head room of panel i when the legend block would sit on the
 * data.  Returns whether it changed. */
static int
make_head_room(pass_ctx *c, int i)
{
	const plot_panel *p = &c->fig->panels[i];
	plot_panel_layout *pl = &c->l->panel[i];
	panel_plan *pp = &c->plan[i];
	const plot_axis *ax = &pl->axis[0];
	double xa, xb, v, lo = pp->base_lo, hi = pp->base_hi, frac, need;
	double ph = pl->y1 - pl->y0, pad = 0.25 * c->em;

	if (p->has_yrange || pp->bx1 <= pp->bx0 || !(hi > lo))
		return 0;
	xa = plot_axis_value(ax, pp->bx0, pl->x0, pl->x1);
	xb = plot_axis_value(ax, pp->bx1, pl->x0, pl->x1);
	if (!plot_extreme_in(p, pp, xa, xb, pp->head_top, &v))
		return 0;
	if (pp->head_top) {
		frac = (pp->by0 - pad - pl->y0) / ph;	/* room under it */
		if (frac < 0.5)
			frac = 0.5;
		need = lo + (v - lo) / frac - hi;
	} else {
		frac = (pl->y1 - pp->by1 - pad) / ph;	/* room over it */
		if (frac < 0.5)
			frac = 0.5;
		need = lo - (hi - (hi - v) / frac);
	}
	if (need <= pp->head * (1 + 1e-9) + 1e-12)
		return 0;
	pp->head = need;
	return 1;
}

/* Whether the major labels of axis a (horizontal: x) crowd each other
 * between inches p0 and p1. */
static int
crowded(const plot_axis *a, int horizontal, double p0, double p1,
    double pt)
{
	double prev = 0, prevw = 0, q, w, em = pt / 72.0;
	int k, any = 0;

	for (k = 0; k < a->nticks; k++) {
		if (!a->tick[k].major)
			continue;
		q = plot_axis_pos(a, a->tick[k].v, p0, p1);
		w = horizontal ? plot_text_width(a->tick[k].label, pt) : em;
		if (any && q - prev < (w + prevw) / 2 + 0.4 * em)
			return 1;
		prev = q;
		prevw = w;
		any = 1;
	}
	return 0;
}

/* One pass: axes, margins, plot areas, legends; then the changes the
 * next pass needs.  Sets *again when something changed. */
static int
one_pass(pass_ctx *c, int *again, bd_error *err)
{
	const plot_figure *fig = c->fig;
	int i, j, rc, col, k;
	double wcol[10] = { 0 };

	*again = 0;
	for (i = 0; i < fig->npanels; i++) {
		const plot_panel *p = &fig->panels[i];
		plot_panel_layout *pl = &c->l->panel[i];
		panel_plan *pp = &c->plan[i];

		plot_x_range(p, &pl->axis[0], pp->density[0]);
		if (plot_y_axis(p, &pl->axis[0], pp, &pl->axis[1]) < 0)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		/* curves are cut where the axis is drawn to, head room for
		 * the legend included, so that an off-scale mark sits on
		 * the frame */
		pl->clip_lo = plot_tr(pl->axis[1].lo, p->ylog);
		pl->clip_hi = plot_tr(pl->axis[1].hi, p->ylog);
		pl->nclipped = 0;
		for (j = 0; j < p->nseries; j++)
			if (p->series[j].style == PLOT_LINES)
				pl->nclipped += plot_offscale_runs(
				    &p->series[j], p, &pl->axis[0], pl->clip_lo,
				    pl->clip_hi, NULL, NULL);
		pp->wy = widest_label(&pl->axis[1], c->pt);
	}
	/* The y labels of a column line up: the widest tick label counts. */
	for (i = 0; i < fig->npanels; i++) {
		col = i % fig->cols;
		if (c->plan[i].wy > wcol[col])
			wcol[col] = c->plan[i].wy;
	}
	for (i = 0; i < fig->npanels; i++)
		c->plan[i].wy = wcol[i % fig->cols];
	if ((rc = place_panels(c, err)) != BD_OK)
		return rc;
	for (i = 0; i < fig->npanels; i++) {
		plot_panel_layout *pl = &c->l->panel[i];
		panel_plan *pp = &c->plan[i];

		for (k = 0; k < 2; k++)
			if (pp->density[k] < 6 && crowded(&pl->axis[k], k == 0,
			    k ? pl->y0 : pl->x0, k ? pl->y1 : pl->x1,
			    c->pt)) {
				pp->density[k]++;
				*again = 1;
			}
		place_legend(c, i);
		if (make_head_room(c, i))
			*again = 1;
	}
	return BD_OK;
}

/* Final texts ---------------------------------------------------------- */

static int
add_text(plot_text **v, int *n, double x, double y, double pt,
    enum plot_just just, int rotate, const char *s)
{
	plot_text *t = realloc(*v, (size_t)(*n + 1) * sizeof **v);

	if (t == NULL)
		return -1;
	*v = t;
	t += *n;
	memset(t, 0, sizeof *t);
	t->x = x;
	t->y = y;
	t->pt = pt;
	t->just = just;
	t->rotate = rotate;
	if ((t->s = strdup(s)) == NULL)
		return -1;
	(*n)++;
	return 0;
}

/* Cuts the text of t to width w inches, ending it with "...". */
static void
cut_to(plot_text *t, double w)
{
	size_t n = strlen(t->s);
	char *buf;

	if (plot_text_width(t->s, t->pt) <= w * (1 + 1e-9) ||
	    (buf = malloc(n + 4)) == NULL)
		return;
	while (n > 0) {
		n--;
		while (n > 0 && ((unsigned char)t->s[n] & 0xc0) == 0x80)
			n--;	/* not inside a UTF-8 character */
		memcpy(buf, t->s, n);
		strcpy(buf + n, "...");
		if (plot_text_width(buf, t->pt) <= w)
			break;
	}
	free(t->s);
	t->s = buf;
}

static int
add_mark(plot_panel_layout *pl, enum plot_sample kind, int style, double x0,
    double x1, double y, double pt)
{
	plot_mark *m = realloc(pl->mark, (size_t)(pl->nmark + 1) * sizeof *m);

	if (m == NULL)
		return -1;
	pl->mark = m;
	m += pl->nmark++;
	m->kind = kind;
	m->style = style;
	m->x0 = x0;
	m->x1 = x1;
	m->y = y;
	m->pt = pt;
	m->size = 1;
	return 0;
}

/* The texts and legend samples of panel i. */
static int
make_texts(pass_ctx *c, int i)
{
	const plot_panel *p = &c->fig->panels[i];
	plot_panel_layout *pl = &c->l->panel[i];
	const panel_plan *pp = &c->plan[i];
	double em = c->em, pt = c->pt, lem = pp->legend_pt / 72.0;
	double y, x, tx;
	int k, d, right, first_ls = 0;
	const plot_axis *a;

	a = &pl->axis[0];
	for (k = 0; k < a->nticks; k++)
		if (a->tick[k].major && add_text(&pl->text, &pl->ntext,
		    plot_axis_pos(a, a->tick[k].v, pl->x0, pl->x1),
		    pl->y0 - TICK_GAP * em - em / 2, pt, PLOT_CENTRE, 0,
		    a->tick[k].label) < 0)
			return -1;
	a = &pl->axis[1];
	for (k = 0; k < a->nticks; k++)
		if (a->tick[k].major && add_text(&pl->text, &pl->ntext,
		    pl->x0 - TICK_GAP * em, plot_axis_pos(a, a->tick[k].v,
		    pl->y0, pl->y1), pt, PLOT_RIGHT, 0, a->tick[k].label) < 0)
			return -1;
	if (has_text(p->xlabel) && add_text(&pl->text, &pl->ntext,
	    (pl->x0 + pl->x1) / 2, pl->y0 - TICK_GAP * em - em -
	    LABEL_GAP * em - em / 2, pt, PLOT_CENTRE, 0, p->xlabel) < 0)
		return -1;
	if (has_text(p->ylabel) && add_text(&pl->text, &pl->ntext,
	    pl->x0 - TICK_GAP * em - pp->wy - LABEL_GAP * em - em / 2,
	    (pl->y0 + pl->y1) / 2, pt, PLOT_CENTRE, 1, p->ylabel) < 0)
		return -1;
	if (has_text(p->title) && add_text(&pl->text, &pl->ntext,
	    (pl->x0 + pl->x1) / 2, pl->y1 + TITLE_GAP * em + em / 2, pt,
	    PLOT_CENTRE, 0, p->title) < 0)
		return -1;

	/* The legend: rows from the block's top (or bottom) edge. */
	if (pp->nentries + pp->note == 0)
		return 0;
	right = pp->nentries == 0 || p->key == PLOT_KEY_TOP_RIGHT ||
	    p->key == PLOT_KEY_BOTTOM_RIGHT;
	y = pp->by1 - LEGEND_ROW * lem / 2;
	x = pp->bx0;
	tx = x + (SAMPLE_LEN + SAMPLE_GAP) * lem;
	if (pp->nentries > 0 && !pp->head_top && pp->note)
		y -= LEGEND_ROW * lem;	/* the note above the entries */
	for (d = 0; d < pl->ndrawn && pp->nentries > 0; d++) {
		const plot_drawn *dr = &pl->drawn[d];
		const plot_series *s = &p->series[dr->series];
		enum plot_sample kind;

		if (dr->markers) {
			if (first_ls == 0)
				first_ls = dr->ls;
			continue;
		}
		if (!has_text(s->title))
			continue;
		kind = s->style == PLOT_POINTS ? SAMPLE_POINT :
		    s->style == PLOT_ERRORBARS ? SAMPLE_ERRORBAR :
		    s->style == PLOT_BAND ? SAMPLE_BAND : SAMPLE_LINE;
		if (add_mark(pl, kind, dr->ls, x, x + SAMPLE_LEN * lem, y,
		    pp->legend_pt) < 0 ||
		    add_text(&pl->text, &pl->ntext, tx, y, pp->legend_pt,
		    PLOT_LEFT, 0, s->title) < 0)
			return -1;
		cut_to(&pl->text[pl->ntext - 1], pp->bx1 - tx);
		y -= LEGEND_ROW * lem;
	}
	if (pp->nentries > 0 && first_ls > 0) {
		if (add_mark(pl, SAMPLE_OFFSCALE, first_ls, x, x +
		    SAMPLE_LEN * lem, y, pp->legend_pt) < 0 ||
		    add_text(&pl->text, &pl->ntext, tx, y, pp->legend_pt,
		    PLOT_LEFT, 0, "off scale") < 0)
			return -1;
		y -= LEGEND_ROW * lem;
	}
	if (pp->note) {
		if (pp->nentries > 0 && !pp->head_top)
			y = pp->by1 - LEGEND_ROW * lem / 2;
		if (add_text(&pl->text, &pl->ntext, right ? pp->bx1 : pp->bx0,
		    y, pp->legend_pt, right ? PLOT_RIGHT : PLOT_LEFT, 0,
		    p->note) < 0)
			return -1;
		pl->text[pl->ntext - 1].grey = 1;
		cut_to(&pl->text[pl->ntext - 1], pp->bx1 - pp->bx0);
	}
	return 0;
}

/* Lays fig out at font size pt into l (emptied first). */
static int
layout_at(const plot_figure *fig, const plot_options *o, double pt,
    plot_layout *l, bd_error *err)
{
	double win = l->win, hin = l->hin;
	pass_ctx c;
	int i, rc, again = 1, pass;

	plot_layout_free(l);
	l->win = win;
	l->hin = hin;
	l->pt = pt;
	l->panel = calloc((size_t)fig->npanels, sizeof *l->panel);
	c.plan = calloc((size_t)fig->npanels, sizeof *c.plan);
	if (l->panel == NULL || c.plan == NULL) {
		free(c.plan);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	l->npanels = fig->npanels;
	c.fig = fig;
	c.o = o;
	c.pt = pt;
	c.win = win;
	c.hin = hin;
	c.em = pt / 72.0;
	c.l = l;
	c.ftop = has_text(fig->title) ? PAD * c.em + (pt + 1) / 72.0 +
	    0.3 * c.em : 0;
	for (i = 0; i < fig->npanels; i++)
		c.plan[i].head_top = 1;
	for (pass = 0; pass < MAX_PASSES && again; pass++)
		if ((rc = one_pass(&c, &again, err)) != BD_OK) {
			free(c.plan);
			return rc;
		}
	rc = BD_OK;
	if (has_text(fig->title) && add_text(&l->text, &l->ntext, win / 2,
	    hin - PAD * c.em - (pt + 1) / 144.0, pt + 1, PLOT_CENTRE, 0,
	    fig->title) < 0)
		rc = BD_ERR_NOMEM;
	for (i = 0; i < fig->npanels && rc == BD_OK; i++)
		if (plot_make_drawn(&fig->panels[i], &l->panel[i]) < 0 ||
		    make_texts(&c, i) < 0)
			rc = BD_ERR_NOMEM;
	free(c.plan);
	if (rc != BD_OK)
		return bd_fail(err, rc, "out of memory");
	return BD_OK;
}

int
plot_layout_make(const plot_figure *fig, const plot_options *o,
    double win, double hin, plot_layout *l, bd_error *err)
{
	double scale;
	int rc;

	memset(l, 0, sizeof *l);
	l->win = win;
	l->hin = hin;
	/* A canvas too small for the labels at the font size asked for
	 * gets smaller text, down to MIN_FONT_SCALE of it. */
	for (scale = 1;; scale *= 0.85) {
		if (scale < MIN_FONT_SCALE)
			scale = MIN_FONT_SCALE;
		rc = layout_at(fig, o, o->fontsize * scale, l, err);
		if (rc != BD_ERR_INVAL || scale == MIN_FONT_SCALE)
			return rc;
	}
}

static void
free_texts(plot_text *t, int n)
{
	int i;

	for (i = 0; i < n; i++)
		free(t[i].s);
	free(t);
}

void
plot_layout_free(plot_layout *l)
{
	int i, d;

	if (l == NULL)
		return;
	for (i = 0; l->panel != NULL && i < l->npanels; i++) {
		plot_panel_layout *pl = &l->panel[i];

		free_texts(pl->text, pl->ntext);
		free(pl->mark);
		for (d = 0; pl->drawn != NULL && d < pl->ndrawn; d++) {
			free(pl->drawn[d].x);
			free(pl->drawn[d].y);
			free(pl->drawn[d].err);
		}
		free(pl->drawn);
	}
	free(l->panel);
	free_texts(l->text, l->ntext);
	memset(l, 0, sizeof *l);
}
