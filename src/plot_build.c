/* plot_build.c - the plot command's figure from the session (see
 * plot_build.h): model curves on a fine frequency grid (curves.h),
 * models at the data with their J and residuals, measured phases placed
 * along the curves, and the panels of each kind of figure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "curves.h"
#include "dataset.h"
#include "objective.h"
#include "plot_build.h"
#include "response.h"
#include "util.h"

#define LEGEND_MAX (MODEL_NAME_MAX + 48)

/* Series a panel may hold: measured points, curves and bands of each
 * model or set, and two more. */
#define NSERIES (3 * SESSION_MAX_MODELS + 2)

/* A panel shows a slot: channel ch's modulus (slot ch) or its phase
 * (slot CH_COUNT + ch). */
#define NSLOT (2 * CH_COUNT)

/* Everything a figure points at; plot_render only reads it. */
typedef struct figure_store {
	plot_panel panel[NSLOT];
	plot_series series[NSLOT][NSERIES];
	char legend[NSLOT][NSERIES][LEGEND_MAX];
	table *view[SESSION_MAX_MODELS];	/* sets=: each set's view */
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
	/* r->band: curve i's band, lower and upper edges of the moduli
	 * ([i][0]) and of the phases in degrees around the curve as drawn
	 * ([i][1]), CH_COUNT * npts each; NULL where it has none */
	double *band_lo[SESSION_MAX_MODELS][2], *band_hi[SESSION_MAX_MODELS][2];
	char band_title[LEGEND_MAX];	/* "95 % band (local)" */
	plot_band_info binfo;
} figure_store;

static const char *const ylabel_of[2] = { "STHT (-)", "Apparent mass (kg)" };
static const char *const ylabel_ph = "Phase (deg)";
static const char *const kind_upper[2] = { "STHT", "APMS" };

/* Building the figure ------------------------------------------------ */

/* Frequency span of the figure: xrange=, the data's, or the paper's
 * (curves.h). */
static void
freq_span(const session *s, const plot_request *r, const figure_store *fs,
    double *lo, double *hi)
{
	int i;

	if (r->has_xrange) {
		*lo = r->xmin;
		*hi = r->xmax;
		return;
	}
	curves_span(s->data, 1, lo, hi);
	for (i = 0; i < r->nset; i++) {
		double a, b;

		curves_span(fs->view[i], 1, &a, &b);
		*lo = i == 0 || a < *lo ? a : *lo;
		*hi = i == 0 || b > *hi ? b : *hi;
	}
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

/* The band of curve i (r->band): model i against the data it is drawn
 * with (the sets that share the curve, stacked, in an overlay), with the
 * session's constraint and objective.  A band that cannot be had leaves
 * the curve without one, the reason in fs->binfo.why. */
static void
curve_band(const session *s, const plot_request *r, figure_store *fs,
    int i)
{
	const model *m = s->models[r->model[i]];
	const table *tab[SESSION_MAX_MODELS];
	band_options o = band_default_options();
	band_result b;
	bd_error err;
	size_t e, sz = (size_t)CH_COUNT * r->npts;
	int j, nt = 0, q, nq = 1 + fs->phase;

	for (j = 0; j < r->nset; j++)
		if (r->model[j] == r->model[i])
			tab[nt++] = fs->view[j];
	if (r->nset == 0)
		tab[nt++] = s->data;
	o.constraint = s->constraint;
	o.objective = s->objective;
	o.level = r->band;
	o.phases = fs->phase ? (1u << CH_COUNT) - 1 : 0;
	fs->binfo.wanted++;
	if (band_compute(m, tab, nt, &o, fs->grid, r->npts, &b, &err) !=
	    BD_OK) {
		if (fs->binfo.why[0] == '\0')
			snprintf(fs->binfo.why, sizeof fs->binfo.why, "%.200s",
			    err.msg);
		band_free(&b);
		return;
	}
	for (q = 0; q < nq; q++) {
		fs->band_lo[i][q] = malloc(sz * sizeof(double));
		fs->band_hi[i][q] = malloc(sz * sizeof(double));
		if (fs->band_lo[i][q] == NULL || fs->band_hi[i][q] == NULL) {
			snprintf(fs->binfo.why, sizeof fs->binfo.why, "out of "
			    "memory");
			for (; q >= 0; q--) {
				free(fs->band_lo[i][q]);
				free(fs->band_hi[i][q]);
				fs->band_lo[i][q] = fs->band_hi[i][q] = NULL;
			}
			band_free(&b);
			return;
		}
	}
	memcpy(fs->band_lo[i][0], b.lo, sz * sizeof(double));
	memcpy(fs->band_hi[i][0], b.hi, sz * sizeof(double));
	for (e = 0; nq > 1 && e < sz; e++) {
		double h = b.ph_half[e] * (180.0 / M_PI);

		fs->band_lo[i][1][e] = fs->curve[i][1][e] - h;
		fs->band_hi[i][1][e] = fs->curve[i][1][e] + h;
	}
	fs->binfo.drawn++;
	fs->binfo.n = b.n > fs->binfo.n ? b.n : fs->binfo.n;
	if (b.nnull > fs->binfo.nnull) {
		fs->binfo.nnull = b.nnull;
		fs->binfo.n = b.n;
	}
	band_free(&b);
}

/* Whether curve i is drawn: in an overlay a model shared by several
 * sets is drawn once, for the first of them. */
static int
curve_drawn(const plot_request *r, int i)
{
	int j;

	for (j = 0; j < i && r->nset > 0; j++)
		if (r->model[j] == r->model[i])
			return 0;
	return 1;
}

/* Evaluates each requested model on the grid, at the data, and against
 * the data (J per channel, eqs. 16-21, and the phase errors), with the
 * phases when the data have them.  Returns BD_OK, or an error with a
 * message. */
static int
evaluate(const session *s, const plot_request *r, figure_store *fs,
    bd_error *err)
{
	const table *t = s->data;
	int i, q, nq, ch, n = t != NULL ? t->n : 0, rc;

	fs->phase = t != NULL && table_has_phase(t) && r->nset == 0;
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
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		}
		rc = responses(m, fs->grid, r->npts, fs->curve[i], ws);
		if (rc == BD_ERR_SINGULAR)
			fs->singular = 1;
		else if (rc != BD_OK) {
			response_free(ws);
			return bd_fail(err, rc, "plot: model %s: %s (at %g to "
			    "%g Hz)", m->name, bd_strerror(rc), fs->grid[0],
			    fs->grid[r->npts - 1]);
		}
		for (ch = 0; fs->phase && ch < CH_COUNT; ch++)
			curves_unwrap_degrees(fs->curve[i][1] +
			    (size_t)ch * r->npts, r->npts);
		memset(&fs->J[i], 0, sizeof fs->J[i]);
		if (r->nset > 0)
			objective_eval(m, NULL, fs->view[i], NULL, &fs->J[i], ws);
		else if (t != NULL)
			objective_eval(m, NULL, t, NULL, &fs->J[i], ws);
		if (res && responses(m, t->freq, n, fs->fitted, ws) ==
		    BD_ERR_SINGULAR)
			fs->singular = 1;
		response_free(ws);
		if (r->band > 0 && curve_drawn(r, i))
			curve_band(s, r, fs, i);
	}
	snprintf(fs->band_title, sizeof fs->band_title, "%g %% band%s",
	    r->band, fs->binfo.nnull > 0 ? " (local)" : "");
	if (fs->phase)
		place_phases(r, fs, t);
	return BD_OK;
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

/* Appends curve i's band in slot sl to sr[*ns] when it has one, the
 * first band of the panel with the legend entry. */
static void
band_series(const plot_request *r, figure_store *fs, plot_series *sr,
    int *ns, int sl, int i, int *titled)
{
	int ch = sl % CH_COUNT, q = sl >= CH_COUNT;

	if (fs->band_lo[i][q] == NULL)
		return;
	memset(&sr[*ns], 0, sizeof sr[*ns]);
	sr[*ns].title = *titled ? NULL : fs->band_title;
	sr[*ns].style = PLOT_BAND;
	sr[*ns].n = r->npts;
	sr[*ns].x = fs->grid;
	sr[*ns].y = fs->band_lo[i][q] + (size_t)ch * r->npts;
	sr[*ns].yhi = fs->band_hi[i][q] + (size_t)ch * r->npts;
	*titled = 1;
	(*ns)++;
}

/* Builds the panel of slot sl of an overlay (sets=): each set's measured
 * points, named by the set with its model's J, then each set's model
 * curve ("SET: MODEL"), drawn once ("MODEL") when the sets share it. */
static void
overlay_panel(const session *s, const plot_request *r, figure_store *fs,
    plot_panel *p, int sl, double lo, double hi, int titled)
{
	plot_series *sr = fs->series[sl];
	int i, ns = 0, ch = sl % CH_COUNT, shared = 1, points = 0, banded = 0;

	panel_frame(r, fs, p, sl, lo, hi, titled);
	p->title = titled ? fs->ptitle[sl] : NULL;
	if (titled)
		snprintf(fs->ptitle[sl], sizeof fs->ptitle[sl], "%s %c",
		    kind_upper[ch >= CH_APMS_X], axis_letter[ch % 3]);
	for (i = 1; i < r->nset; i++)
		shared &= r->model[i] == r->model[0];
	for (i = 0; i < r->nset; i++) {
		const table *t = fs->view[i];

		if (table_count(t, ch) > 0) {
			legend(fs->legend[sl][ns], s->sets[r->set[i]]->name,
			    &fs->J[i], sl);
			sr[ns].title = fs->legend[sl][ns];
			sr[ns].style = t->sd[ch] != NULL ? PLOT_ERRORBARS :
			    PLOT_POINTS;
			sr[ns].n = t->n;
			sr[ns].x = t->freq;
			sr[ns].y = t->val[ch];
			sr[ns].err = t->sd[ch];
			ns++;
			points++;
		}
	}
	for (i = 0; i < r->nset; i++) {
		const char *m = s->models[r->model[i]]->name;

		if (!curve_drawn(r, i))
			continue;
		band_series(r, fs, sr, &ns, sl, i, &banded);
		snprintf(fs->legend[sl][ns], LEGEND_MAX, "%s%s%s", shared ?
		    "" : s->sets[r->set[i]]->name, shared ? "" : ": model ",
		    m);
		sr[ns].title = fs->legend[sl][ns];
		sr[ns].style = PLOT_LINES;
		sr[ns].n = r->npts;
		sr[ns].x = fs->grid;
		sr[ns].y = fs->curve[i][0] + (size_t)ch * r->npts;
		ns++;
	}
	if (points == 0)
		p->note = "no measured data";
	p->series = sr;
	p->nseries = ns;
}

/* Builds the panel of slot sl: measured points (with error bars when
 * the data has sd) and one curve for each requested model. */
static void
model_panel(const session *s, const plot_request *r, figure_store *fs,
    plot_panel *p, int sl, double lo, double hi, int titled)
{
	const table *t = s->data;
	plot_series *sr = fs->series[sl];
	const double *err, *y = measured_of(fs, t, sl, &err);
	int i, ns = 0, ch = sl % CH_COUNT, q = sl >= CH_COUNT, banded = 0;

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

		band_series(r, fs, sr, &ns, sl, i, &banded);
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
residual_panel(const session *s, const plot_request *r, figure_store *fs,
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
lay_out(const session *s, const plot_request *r, figure_store *fs,
    plot_figure *fig, const int *ch, int n, int cols, double lo, double hi,
    void (*make)(const session *, const plot_request *, figure_store *,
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

/* Lays out the figure of r in fig, with panels in fs.  Returns BD_OK or
 * BD_ERR_NODATA with a message. */
static int
build_figure(const session *s, const plot_request *r, figure_store *fs,
    plot_figure *fig, bd_error *err)
{
	/* compare: rows x, y, z, columns STHT, APMS (a legend of several
	 * models with their J needs the width of half a page); all: rows
	 * STHT, APMS, columns x, y, z */
	static const int compare_order[CH_COUNT] = { CH_STHT_X, CH_APMS_X,
	    CH_STHT_Y, CH_APMS_Y, CH_STHT_Z, CH_APMS_Z };
	static const int all_order[CH_COUNT] = { CH_STHT_X, CH_STHT_Y,
	    CH_STHT_Z, CH_APMS_X, CH_APMS_Y, CH_APMS_Z };
	double lo, hi;
	int ch, np = 0, one, present[CH_COUNT];

	freq_span(s, r, fs, &lo, &hi);
	memset(fig, 0, sizeof *fig);
	/* With several models in the session, say which one this is; an
	 * overlay of sets with models of their own names each in its
	 * legend. */
	for (one = 1; one < r->nset && r->model[one] == r->model[0]; one++)
		;
	fig->title = r->title != NULL ? r->title : s->nmodels > 1 &&
	    r->kind != FIG_COMPARE && one >= r->nset ?
	    s->models[r->model[0]]->name : NULL;
	fig->panels = fs->panel;
	if (r->kind == FIG_RESIDUALS) {
		if (s->data == NULL)
			return bd_fail(err, BD_ERR_NODATA, "plot residuals: no "
			    "data loaded (use 'load data FILE')");
		for (ch = 0; ch < CH_COUNT; ch++)
			if ((r->ch < 0 || r->ch == ch) &&
			    table_count(s->data, ch) > 0)
				present[np++] = ch;
		if (np == 0)
			return bd_fail(err, BD_ERR_NODATA, "plot residuals: %s "
			    "has no measured values", r->ch < 0 ? "the data" :
			    channel_name(r->ch));
		/* with phases, four in rows of two: no empty panel */
		lay_out(s, r, fs, fig, present, np, np < 3 ? np : np == 4 &&
		    fs->phase ? 2 : 3, lo, hi, residual_panel);
		return BD_OK;
	}
	if (r->nset > 0)
		lay_out(s, r, fs, fig, r->ch >= 0 ? &r->ch : all_order,
		    r->ch >= 0 ? 1 : CH_COUNT, r->ch >= 0 ? 1 : 3, lo, hi,
		    overlay_panel);
	else if (r->ch >= 0)
		lay_out(s, r, fs, fig, &r->ch, 1, 1, lo, hi, model_panel);
	else if (r->kind == FIG_COMPARE)
		lay_out(s, r, fs, fig, compare_order, CH_COUNT, 2, lo, hi,
		    model_panel);
	else
		lay_out(s, r, fs, fig, all_order, CH_COUNT, 3, lo, hi,
		    model_panel);
	return BD_OK;
}

void
plot_build_free(figure_store *fs)
{
	int i;

	if (fs == NULL)
		return;
	for (i = 0; i < 2 * SESSION_MAX_MODELS; i++) {
		free(fs->curve[i / 2][i % 2]);
		free(fs->band_lo[i / 2][i % 2]);
		free(fs->band_hi[i / 2][i % 2]);
	}
	for (i = 0; i < 2; i++) {
		free(fs->fitted[i]);
		free(fs->resid[i]);
	}
	free(fs->meas_ph);
	free(fs->grid);
	for (i = 0; i < SESSION_MAX_MODELS; i++)
		table_free(fs->view[i]);
	free(fs);
}

int
plot_build(const session *s, const plot_request *r, plot_figure *fig,
    figure_store **fsp, int *singular, bd_error *err)
{
	figure_store *fs = calloc(1, sizeof *fs);
	double lo, hi;
	int rc, i;

	*fsp = fs;
	*singular = 0;
	if (fs == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	if (r->band > 0 && r->nset == 0 && s->data == NULL)
		return bd_fail(err, BD_ERR_NODATA, "plot: a band needs data: "
		    "it comes from the fit's covariance against the data (load "
		    "data FILE, then fit)");
	for (i = 0; i < r->nset; i++)
		if ((rc = dataset_view(s->sets[r->set[i]], &fs->view[i], err)) !=
		    BD_OK)
			return rc;
	freq_span(s, r, fs, &lo, &hi);
	if ((fs->grid = malloc((size_t)r->npts * sizeof *fs->grid)) == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	/* log spaced on a log axis; on a linear axis evenly spaced over
	 * xrange= or the data's span, never below the first measured
	 * frequency; without either (or from 0) up to hi from near zero,
	 * so that the curve starts at the left edge of an axis drawn from
	 * 0 (the model has no response at 0 Hz) */
	curves_grid(r->xlog ? CURVES_LOG : lo > 0 && (r->has_xrange ||
	    s->data != NULL) ? CURVES_LINEAR : CURVES_FROM_ZERO, lo, hi,
	    r->npts, fs->grid);
	if ((rc = evaluate(s, r, fs, err)) != BD_OK ||
	    (rc = build_figure(s, r, fs, fig, err)) != BD_OK)
		return rc;
	*singular = fs->singular;
	return BD_OK;
}

void
plot_build_band_info(const figure_store *fs, plot_band_info *bi)
{
	*bi = fs->binfo;
}
