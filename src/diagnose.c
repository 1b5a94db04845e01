/* diagnose.c - residual analysis, candidate extensions, and their honest
 * comparison with the base model (see diagnose.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "diagnose.h"
#include "fit.h"
#include "noise.h"
#include "search.h"
#include "response.h"
#include "util.h"

#define KIND_BIT(k) (1u << (k))

diag_options
diag_default_options(void)
{
	diag_options o;

	o.kinds = KIND_BIT(EXT_MISSING_SEGMENT) | KIND_BIT(EXT_MASS_MISMATCH) |
	    KIND_BIT(EXT_SENSOR_RESONANCE) | KIND_BIT(EXT_HYSTERETIC_DAMPING) |
	    KIND_BIT(EXT_SEAT_CUSHION) | KIND_BIT(EXT_AXIS_COUPLING);
	o.constraint = FIT_FREE;
	o.max_iter = 2000;
	o.start_iter = 200;
	o.base_starts = 8;
	o.budget_s = 90.0;
	o.search_share = 0.75;
	o.min_rounds = 1;
	o.rounds = 0;
	o.seed = 1;
	o.nblocks = 5;
	o.aicc_max = -10.0;
	o.bic_max = -10.0;
	o.cv_min = 0.1;
	o.tie_aicc = 4.0;
	o.threads = 0;
	return o;
}

void
diag_model_name(const char *base, int kind, char *buf, size_t size)
{
	snprintf(buf, size, "%.*s+%s", (int)(MODEL_NAME_MAX - 2 -
	    strlen(extend_kind_name(kind))), base, extend_kind_name(kind));
}

/* Fitting in noise units ------------------------------------------- */

/* The weight of the phase at row k of channel ch of wt, as a weighted
 * fit has it (fitprob_phase_weight); 0 where there is no phase. */
static double
phase_weight(const table *wt, int ch, int k)
{
	if (wt->ph[ch] == NULL || wt->val[ch] == NULL)
		return 0.0;
	return fitprob_phase_weight(wt->val[ch][k], wt->ph[ch][k],
	    wt->ph_sd[ch] != NULL ? wt->ph_sd[ch][k] : NAN,
	    wt->sd[ch] != NULL && wt->sd[ch][k] > 0.0 ? 1.0 / wt->sd[ch][k] :
	    0.0, FIT_OBJ_WEIGHTED);
}

/* The measured values a fit to wt weighs: moduli and phases. */
static int
count_values(const table *wt)
{
	int ch, k, n = 0;

	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; wt->val[ch] != NULL && k < wt->n; k++)
			n += (!isnan(wt->val[ch][k]) && wt->sd[ch][k] > 0.0) +
			    (phase_weight(wt, ch, k) > 0.0);
	return n;
}

/* Squared residuals in noise units of m against wt, per channel (its
 * modulus and, where wt has them, its phases, as the fits weigh them),
 * over the rows whose block is b (all rows when b < 0).  Returns their
 * sum, or HUGE_VAL when the model cannot be evaluated. */
static double
chi2_eval(const model *m, const table *wt, const int *block_of, int b,
    double *chi2)
{
	const int nf = wt->n, phase = table_has_phase(wt);
	response_ws *ws = response_alloc(m, nf);
	double *out = malloc(sizeof *out * 2 * CH_COUNT * (size_t)nf);
	double *ph = out != NULL ? out + CH_COUNT * nf : NULL;
	double sum = HUGE_VAL;
	int ch, k;

	if (ws != NULL && out != NULL && (phase ?
	    response_phase(m, NULL, wt->freq, nf, out, ph, ws) :
	    response_eval(m, NULL, wt->freq, nf, out, ws)) == BD_OK) {
		sum = 0.0;
		for (ch = 0; ch < CH_COUNT; ch++) {
			double c2 = 0.0;

			for (k = 0; wt->val[ch] != NULL && k < nf; k++) {
				double y = wt->val[ch][k], sd = wt->sd[ch][k];
				double z = (y - out[ch * nf + k]) / sd, w;

				if (isnan(y) || !(sd > 0.0) ||
				    (b >= 0 && block_of[k] != b))
					continue;
				c2 += z * z;
				if (phase && (w = phase_weight(wt, ch, k)) >
				    0.0) {
					z = w * util_wrap_angle(ph[ch * nf + k] -
					    wt->ph[ch][k] * (M_PI / 180.0));
					c2 += z * z;
				}
			}
			if (chi2 != NULL)
				chi2[ch] = c2;
			sum += c2;
		}
		if (!isfinite(sum))
			sum = HUGE_VAL;
	}
	response_free(ws);
	free(out);
	return sum;
}

static int
count_free(const model *m)
{
	int i, n = 0;

	for (i = 0; i < m->np; i++)
		n += !m->par[i].frozen;
	return n;
}

/* Refits m's free parameters to wt in noise units (at most max_iter Ceres
 * iterations) and fills df, with k = free variables + 1 and n = the
 * measured values.  A model with nothing free is evaluated as it is.
 * Returns BD_OK or the refine status. */
static int
refit_within(model *m, const table *wt, int constraint, int max_iter,
    double time_s, volatile sig_atomic_t *stop, diag_fit *df)
{
	fit_options fo = fit_default_options();
	fit_result res;
	bd_error err;
	int rc = BD_OK, nvar = 0;

	fo.objective = FIT_OBJ_WEIGHTED;
	fo.constraint = constraint;
	fo.refine.max_iter = max_iter;
	fo.refine.threads = 1;
	if (time_s > 0.0)
		fo.refine.time_limit_s = time_s;
	df->cut = 0;
	if (max_iter > 0 && count_free(m) > 0) {
		rc = fit_refine(m, wt, NULL, &fo, NULL, NULL, stop, &res, &err);
		nvar = res.nvar;
		df->cut = rc == BD_OK && time_s > 0.0 && res.time_s >= time_s;
		if (rc == BD_ERR_INTERRUPTED)
			rc = BD_OK;
	}
	df->rss = chi2_eval(m, wt, NULL, -1, df->chi2);
	df->n = count_values(wt);
	if (nvar == 0)
		nvar = count_free(m);
	df->k = nvar + 1;
	df->aicc = residual_aicc(df->rss, df->n, df->k);
	df->bic = residual_bic(df->rss, df->n, df->k);
	df->ok = rc == BD_OK && isfinite(df->rss);
	return rc;
}

static int
refit(model *m, const table *wt, int constraint, int max_iter,
    volatile sig_atomic_t *stop, diag_fit *df)
{
	return refit_within(m, wt, constraint, max_iter, 0.0, stop, df);
}

/* The time the next refit of a diagnosis may take, when units refits in
 * a row (or nt at a time) are left before the deadline and each took
 * avg seconds so far: what the others leave at that rate, and at least
 * an equal share of what remains (never below DIAG_TAIL_MIN_S).  0 (no
 * limit) without a deadline. */
#define DIAG_TAIL_MIN_S 0.05
static double
tail_limit(double deadline, int units, double avg)
{
	double rem;

	if (!(deadline > 0.0))
		return 0.0;
	rem = deadline - util_now();
	if (units < 1)
		units = 1;
	return fmax(DIAG_TAIL_MIN_S, fmax(rem / units, rem - avg *
	    (units - 1)));
}

/* Held-out squared error of the model fitted as m: for each frequency
 * block, refits a copy to the other blocks and sums its squared error in
 * noise units on the block.  The refit starts from m (fitted to all the
 * data), which leaks a little; the block itself pulls nothing.  time_s
 * limits the refit (0: none); *cut says whether it stopped there. */
static double
cv_one(const model *m, const table *wt, const int *block_of, int b,
    int constraint, int max_iter, double time_s, int *cut,
    volatile sig_atomic_t *stop)
{
	table *tr = table_copy(wt);
	model *c = malloc(sizeof *c);
	diag_fit df;
	double e = HUGE_VAL;
	int ch, k;

	if (tr != NULL && c != NULL) {
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; tr->val[ch] != NULL && k < tr->n; k++)
				if (block_of[k] == b)
					tr->val[ch][k] = NAN;
		memcpy(c, m, sizeof *c);
		if (refit_within(c, tr, constraint, max_iter, time_s, stop,
		    &df) == BD_OK)
			e = chi2_eval(c, wt, block_of, b, NULL);
		*cut = df.cut;
	}
	table_free(tr);
	free(c);
	return e;
}

/* The weighted table ---------------------------------------------- */

/* A copy of t whose sd columns hold the noise every fit here uses: t's
 * own sd where present, else the noise estimated from the measured values
 * alone (noise.h), so that a poor fit cannot inflate it.  Channels that
 * the analysis could not use are emptied. */
static table *
noise_table(const table *t, const diag_report *rep, const double *sigma)
{
	table *w = table_copy(t);
	int ch, k;

	if (w == NULL)
		return NULL;
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (w->val[ch] == NULL)
			continue;
		if (!rep->ch[ch].have) {
			for (k = 0; k < w->n; k++)
				w->val[ch][k] = NAN;
			continue;
		}
		if (w->sd[ch] == NULL &&
		    table_add_column(w, ch, 1) != BD_OK) {
			table_free(w);
			return NULL;
		}
		for (k = 0; k < w->n; k++)
			w->sd[ch][k] = sigma[ch * w->n + k];
	}
	return w;
}

/* Step 1: residuals and physical checks ---------------------------- */

static int
analyse(const model *m, const table *t, const diag_options *o,
    const double *sigma, diag_report *rep, bd_error *err)
{
	response_ws *ws = response_alloc(m, t->n);
	double *out = malloc(sizeof *out * CH_COUNT * (size_t)t->n);
	fit_uncertainty u;
	bd_error e2;
	int ch, i, rc = BD_OK, any = 0;

	if (ws == NULL || out == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto done;
	}
	if (response_eval(m, NULL, t->freq, t->n, out, ws) != BD_OK) {
		rc = bd_fail(err, BD_ERR_SINGULAR, "diagnose: the model cannot "
		    "be evaluated at the data frequencies");
		goto done;
	}
	rep->total_mass = model_total_mass(m, NULL);
	for (ch = 0; ch < CH_COUNT; ch++) {
		diag_channel *dc = &rep->ch[ch];

		if (table_count(t, ch) < 4)
			continue;
		if (residual_analyse(t->freq, t->val[ch], out + ch * t->n,
		    sigma + ch * t->n, t->n, NULL, &dc->rep, &e2) != BD_OK)
			continue;
		dc->have = any = 1;
		dc->noise_c = rep->noise_c[ch];
		dc->have_lowfreq = residual_lowfreq_check(ch, t->freq,
		    t->val[ch], out + ch * t->n, dc->rep.sigma, t->n,
		    rep->total_mass, NULL, &dc->lf, &e2) == BD_OK;
	}
	if (!any) {
		rc = bd_fail(err, BD_ERR_NODATA, "diagnose: no channel has 4 "
		    "usable measured values");
		goto done;
	}
	rep->have_poles = poles_compute(m, NULL, &rep->poles, &e2) == BD_OK;
	for (i = 0; i < m->np && rep->nbound < DIAG_MAX_BOUND; i++) {
		const model_param *p = &m->par[i];
		double tol = 1e-6 * fmax(fabs(p->value), 1e-12);

		if (p->frozen)
			continue;
		if (p->value <= p->lo + tol || p->value >= p->hi - tol) {
			rep->bound_par[rep->nbound] = i;
			rep->bound_hi[rep->nbound++] = p->value >= p->hi - tol;
		}
	}
	rep->nnull = -1;
	if (count_free(m) > 0 &&
	    fit_uncertainty_compute(m, t, o->constraint, &u, &e2) == BD_OK) {
		rep->nnull = u.nnull;
		for (i = 0; i < u.nnull && i < 3; i++) {
			int j, best = 0;

			for (j = 1; j < u.n; j++)
				if (fabs(u.null[i * u.n + j]) >
				    fabs(u.null[i * u.n + best]))
					best = j;
			snprintf(rep->null_main[i], sizeof rep->null_main[i],
			    "%s", u.name[best]);
		}
		fit_uncertainty_free(&u);
	}
done:
	response_free(ws);
	free(out);
	return rc;
}

/* Step 2: candidates ---------------------------------------------- */

/* Feature frequencies per channel that guide the grids: the two largest
 * of the model as given and of the base refitted. */
#define FEAT_MAX 4
typedef struct features {
	int n[CH_COUNT];
	double f[CH_COUNT][FEAT_MAX];
} features;

static void
add_features(features *ft, int ch, const residual_report *r)
{
	int i;

	for (i = 0; i < r->nfeature && i < 2 && ft->n[ch] < FEAT_MAX; i++)
		ft->f[ch][ft->n[ch]++] = r->feature[i].f_hz;
}

/* Adds the features of m's residuals against wt (noise as in wt). */
static void
refit_features(const model *m, const table *wt, features *ft)
{
	response_ws *ws = response_alloc(m, wt->n);
	double *out = malloc(sizeof *out * CH_COUNT * (size_t)wt->n);
	residual_report r;
	int ch;

	if (ws != NULL && out != NULL &&
	    response_eval(m, NULL, wt->freq, wt->n, out, ws) == BD_OK)
		for (ch = 0; ch < CH_COUNT; ch++) {
			if (wt->val[ch] == NULL || table_count(wt, ch) < 4 ||
			    residual_analyse(wt->freq, wt->val[ch],
			    out + ch * wt->n, wt->sd[ch], wt->n, NULL, &r,
			    NULL) != BD_OK)
				continue;
			add_features(ft, ch, &r);
			residual_report_free(&r);
		}
	response_free(ws);
	free(out);
}

static int
masses_free(const model *m)
{
	int i;

	for (i = 0; i < m->nseg; i++)
		if (!m->par[m->seg[i].mass].frozen)
			return 1;
	return 0;
}

#define SEG_MASS0 4.0	/* kg, start of an added segment */
#define SEG_ZETA0 0.2
#define SEG_OFF_HZ 0.2	/* the switched-off segment: this soft ... */
#define SEG_OFF_MASS (EXTEND_MASS_LO * SEG_MASS0)	/* ... and this light */
#define SENSOR_OFF_ZETA 0.7071	/* flattest: |H|^2 = 1 / (1 + r^4) */

/* One candidate: an extension of one kind at one place, its starts and
 * its search. */
typedef struct cand {
	int kind;
	int attach, channel, conn;	/* where, by kind; -1 if none */
	const model *base;		/* the base optimum it extends */
	int ngrid;			/* fixed starts after the nested one */
	double grid[16];		/* frequency, factor, eta or sign */
	int order[16];			/* grid points, best fixed start first */
	int ga_starts;			/* 0: no GA starts (axis coupling) */
	model *seed;			/* best fixed start, for GA starts */
	search s;
	int live;			/* s is set up */
	int fixed_done;			/* its fixed starts have run */
	int dropped;			/* no more GA rounds (focus) */
	search_result res;
	model *m;			/* the fitted model */
	int npar;
	int par[64];			/* its new parameters */
} cand;

/* Builds the candidate's model from its base optimum into m: the
 * extension switched off (x < 0: nested, so that the base is one of its
 * points) or at grid value x.  Fills c->par once.  Returns BD_OK or the
 * extension's status. */
static int
build(cand *c, double x, model *m, bd_error *err)
{
	const model *base = c->base;
	extend_result er;
	int rc, i, a, off = x < 0.0;

	memcpy(m, base, sizeof *m);
	switch (c->kind) {
	case EXT_MISSING_SEGMENT: {
		double mass = off ? SEG_OFF_MASS : SEG_MASS0;
		double f = off ? SEG_OFF_HZ : x;
		double k = extend_segment_k(f, mass);

		rc = extend_segment(m, c->attach, mass, k, extend_segment_c(
		    SEG_ZETA0, k, mass), NULL, &er, err);
		if (rc == BD_OK) {
			/* its mass bounds are those of a 4 kg start */
			model_param *mp = &m->par[m->seg[m->nseg - 1].mass];

			mp->lo = EXTEND_MASS_LO * SEG_MASS0;
			mp->hi = EXTEND_MASS_HI * SEG_MASS0;
		}
		break;
	}
	case EXT_MASS_MISMATCH:
		rc = extend_mass_similar(m, off ? 1.0 : x, &er, err);
		break;
	case EXT_SENSOR_RESONANCE:
		rc = extend_sensor(m, c->channel, off ? EXTEND_SENSOR_F_HI : x,
		    off ? SENSOR_OFF_ZETA : 0.15, &er, err);
		break;
	case EXT_HYSTERETIC_DAMPING:
		rc = extend_hysteretic(m, NULL, 0, off ? 0.0 : x, &er, err);
		break;
	case EXT_SEAT_CUSHION: {
		double mt = model_total_mass(base, NULL);
		double k = extend_segment_k(off ? 60.0 : x, mt);

		rc = extend_cushion(m, k, extend_segment_c(0.3, k, mt), &er,
		    err);
		break;
	}
	case EXT_AXIS_COUPLING:
		rc = extend_coupling(m, &c->conn, 1, &er, err);
		if (rc == BD_OK && !off) {
			const model_conn *cn = &m->conn[c->conn];

			/* Coupling enters the moduli at second order, so a
			 * start at zero has no gradient: start at 20 %. */
			for (i = 0; i < 9; i++) {
				int r = i / 3, col = i % 3;
				double kk, cc;

				if (r == col)
					continue;
				a = r * 3 + r;
				kk = sqrt(fabs(m->par[cn->k + a].value *
				    m->par[cn->k + col * 3 + col].value));
				cc = sqrt(fabs(m->par[cn->c + a].value *
				    m->par[cn->c + col * 3 + col].value));
				m->par[cn->k + i].value = 0.2 * x * kk;
				m->par[cn->c + i].value = 0.2 * x * cc;
			}
		}
		break;
	default:
		return bd_fail(err, BD_ERR_INVAL, "unknown extension");
	}
	if (rc != BD_OK)
		return rc;
	c->npar = 0;
	for (i = 0; i < er.npar && c->npar < 64; i++)
		c->par[c->npar++] = er.par[i];
	return BD_OK;
}

/* Keeps GA rounds for the keep candidates whose best so far, with 2 per
 * added parameter (as AIC counts), is lowest, and for every candidate
 * within DIAG_FOCUS_WINDOW of the lowest; drops the others.  Ties go to
 * the earlier candidate.  The window keeps close rivals (a segment on
 * the pelvis or on the spine) in the search until one pulls away: after
 * four rounds their order is often still that of their first starts. */
#define DIAG_FOCUS 4
#define DIAG_FOCUS_AFTER 4
#define DIAG_FOCUS_WINDOW 20.0
static void
focus(cand *cs, int nc, int keep)
{
	double lead = HUGE_VAL;
	int i, j;

	for (i = 0; i < nc; i++)
		if (cs[i].ga_starts && cs[i].seed != NULL)
			lead = fmin(lead, cs[i].s.res.best_value +
			    2.0 * cs[i].npar);
	for (i = 0; i < nc; i++) {
		double vi = cs[i].s.res.best_value + 2.0 * cs[i].npar;
		int better = 0;

		/* A mass scale is one number, and the rest of its model is
		 * the base's: it stays in the search as long as the base
		 * would, since a base that absorbed the heavier body holds
		 * its early starts far from its optimum. */
		if (cs[i].ga_starts == 0 || cs[i].seed == NULL ||
		    cs[i].kind == EXT_MASS_MISMATCH)
			continue;
		for (j = 0; j < nc; j++) {
			double vj = cs[j].s.res.best_value + 2.0 * cs[j].npar;

			if (j != i && cs[j].ga_starts && cs[j].seed != NULL &&
			    (vj < vi || (vj == vi && j < i)))
				better++;
		}
		cs[i].dropped = better >= keep &&
		    !(vi <= lead + DIAG_FOCUS_WINDOW);
	}
}

/* Orders c's grid points by the objective their fixed starts reached
 * (start k is grid point k - 1), best first; ties keep the grid order. */
static void
rank_grid(cand *c)
{
	int i, j;

	for (i = 0; i < c->ngrid; i++)
		c->order[i] = i;
	for (i = 1; i < c->ngrid; i++)
		for (j = i; j > 0; j--) {
			int a = c->order[j - 1], b = c->order[j], t;
			double va = a + 1 < c->s.res.nstarts ?
			    c->s.res.value[a + 1] : HUGE_VAL;
			double vb = b + 1 < c->s.res.nstarts ?
			    c->s.res.value[b + 1] : HUGE_VAL;

			if (!(vb < va))
				break;
			t = c->order[j - 1];
			c->order[j - 1] = c->order[j];
			c->order[j] = t;
		}
}

/* A mass scale is one number held fixed in each start; its best value
 * lies between grid points.  Refits the fitted candidate m at factors
 * around its own, fits a parabola in ln(factor) through the three best,
 * refits at its vertex and keeps whatever is best. */
static void
mass_line_search(model *m, const table *wt, const diag_options *o,
    volatile sig_atomic_t *stop)
{
	static const double step[] = { 0.94, 1.06 };
	model *t = malloc(sizeof *t), *best = malloc(sizeof *best);
	double x[3], y[3], d, v;
	diag_fit df;
	bd_error err;
	int i;

	if (t == NULL || best == NULL)
		goto out;
	memcpy(best, m, sizeof *best);
	x[1] = 0.0;
	y[1] = chi2_eval(m, wt, NULL, -1, NULL);
	for (i = 0; i < 2; i++) {
		memcpy(t, m, sizeof *t);
		if (extend_mass_similar(t, step[i], NULL, &err) != BD_OK)
			goto out;
		refit(t, wt, o->constraint, o->start_iter, stop, &df);
		x[2 * i] = log(step[i]);
		y[2 * i] = df.ok ? df.rss : HUGE_VAL;
		if (df.ok && df.rss < y[1] && df.rss < chi2_eval(best, wt, NULL,
		    -1, NULL))
			memcpy(best, t, sizeof *best);
	}
	d = (x[1] - x[0]) * (y[1] - y[2]) - (x[1] - x[2]) * (y[1] - y[0]);
	if (isfinite(y[0]) && isfinite(y[2]) && d != 0.0) {
		v = x[1] - 0.5 * ((x[1] - x[0]) * (x[1] - x[0]) * (y[1] - y[2]) -
		    (x[1] - x[2]) * (x[1] - x[2]) * (y[1] - y[0])) / d;
		v = fmin(fmax(v, 2.0 * x[0]), 2.0 * x[2]);
		memcpy(t, m, sizeof *t);
		if (extend_mass_similar(t, exp(v), NULL, &err) == BD_OK) {
			refit(t, wt, o->constraint, o->max_iter, stop, &df);
			if (df.ok && df.rss < chi2_eval(best, wt, NULL, -1, NULL))
				memcpy(best, t, sizeof *best);
		}
	}
	memcpy(m, best, sizeof *m);
out:
	free(t);
	free(best);
}

/* Sets every free K and C entry of the base's part of m to the neutral
 * start of a new model: what the base's own fit started from, before it
 * could bend around the effect sought. */
static void
neutral_base(const model *base, model *m)
{
	int i;

	for (i = 0; i < base->np; i++) {
		model_param *p = &m->par[i];

		if (p->frozen || (p->kind != PAR_K && p->kind != PAR_C))
			continue;
		p->value = p->row != p->col ? 0.0 : p->kind == PAR_K ?
		    MODEL_START_K : MODEL_START_C;
	}
}

/* The search's start function for a candidate: start 0 is the extension
 * switched off on the base optimum (a nested candidate can then never end
 * worse than the base); starts 1..ngrid its grid; later starts run the
 * GA over the whole extended model: one in four from the best of those,
 * the others fresh (the base's part neutral, the extension at the grid
 * points in the order their fixed starts ranked them). */
static int
cand_start(int k, model *m, int *ga, void *ctx)
{
	cand *c = ctx;
	bd_error err;
	int j;

	*ga = 0;
	if (k == 0)
		return build(c, -1.0, m, &err) == BD_OK ? 0 : BD_ERR_INVAL;
	if (k <= c->ngrid)
		return build(c, c->grid[k - 1], m, &err) == BD_OK ? 0 :
		    BD_ERR_INVAL;
	if (c->ga_starts == 0 || c->seed == NULL)
		return 1;
	*ga = 1;
	j = k - c->ngrid - 1;
	/* Fresh starts find what the base absorbed, which starts near the
	 * base optimum rarely leave: three of every four are fresh. */
	if (j % 4 == 3) {
		memcpy(m, c->seed, sizeof *m);
		return 0;
	}
	if (build(c, c->grid[c->order[(j - j / 4) % c->ngrid]], m, &err) !=
	    BD_OK)
		return BD_ERR_INVAL;
	neutral_base(c->base, m);
	return 0;
}

/* The base's start function: start 0 is the model as given, refined;
 * the others run the GA from it. */
static int
base_start(int k, model *m, int *ga, void *ctx)
{
	(void)m;
	(void)ctx;
	*ga = k > 0;
	return 0;
}

static int
add_freq(double *g, int n, double f, const table *t)
{
	int i;

	if (!(f >= t->freq[0] && f <= 1.2 * t->freq[t->n - 1]) || n >= 16)
		return n;
	for (i = 0; i < n; i++)
		if (fabs(g[i] / f - 1.0) < 0.08)
			return n;
	g[n] = f;
	return n + 1;
}

/* Lists the candidates of every kind asked for, with their grids. */
static int
make_cands(const model *base, const table *t, const diag_report *rep,
    const features *ft, const diag_options *o, cand *cs, int max,
    char skip[EXT_COUNT][128])
{
	static const double seg_f[] = { 5.0, 7.0, 9.5, 12.5, 16.0 };
	static const double sens_f[] = { 6.0, 9.0, 12.0, 15.0, 19.0, 30.0 };
	static const double cush_f[] = { 4.0, 6.0, 8.0, 11.0, 15.0, 30.0 };
	static const double mass_f[] = { 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3,
		1.4, 1.5, 1.65, 1.8 };
	int n = 0, att, ch, i, j, apms = 0;

	for (ch = CH_APMS_X; ch < CH_COUNT; ch++)
		apms |= rep->ch[ch].have;
#define NEW(kd) (memset(&cs[n], 0, sizeof cs[n]), cs[n].kind = (kd), \
	cs[n].attach = cs[n].channel = cs[n].conn = -1, cs[n].base = base, \
	cs[n].ga_starts = 1, &cs[n])
	if (o->kinds & KIND_BIT(EXT_MISSING_SEGMENT))
		for (att = -1; att < base->nseg && n < max; att++) {
			cand *c = NEW(EXT_MISSING_SEGMENT);

			c->attach = att < 0 ? MODEL_SEAT : att;
			for (ch = 0; ch < CH_COUNT; ch++)
				for (i = 0; i < ft->n[ch]; i++)
					c->ngrid = add_freq(c->grid, c->ngrid,
					    ft->f[ch][i], t);
			for (i = 0; i < 5; i++)
				c->ngrid = add_freq(c->grid, c->ngrid, seg_f[i],
				    t);
			n++;
		}
	if ((o->kinds & KIND_BIT(EXT_MASS_MISMATCH)) && n < max) {
		if (masses_free(base))
			snprintf(skip[EXT_MASS_MISMATCH], 128, "the base fits "
			    "its masses already");
		else if (!apms)
			/* STHT does not change when M, K and C scale
			 * together, so without APMS a mass scale only
			 * stands in for unconverged stiffnesses. */
			snprintf(skip[EXT_MASS_MISMATCH], 128, "STHT alone "
			    "cannot see a total-mass scale (no APMS data)");
		else {
			cand *c = NEW(EXT_MASS_MISMATCH);

			for (i = 0; i < 11; i++)
				c->grid[c->ngrid++] = mass_f[i];
			n++;
		}
	}
	if (o->kinds & KIND_BIT(EXT_SENSOR_RESONANCE))
		for (ch = 0; ch < CH_COUNT && n < max; ch++) {
			cand *c;

			if (!rep->ch[ch].have || base->sensor[ch].f >= 0)
				continue;
			c = NEW(EXT_SENSOR_RESONANCE);
			c->channel = ch;
			for (i = 0; i < ft->n[ch]; i++)
				c->ngrid = add_freq(c->grid, c->ngrid,
				    fmax(ft->f[ch][i], EXTEND_SENSOR_F_LO), t);
			for (i = 0; i < 6; i++)
				c->ngrid = add_freq(c->grid, c->ngrid, sens_f[i],
				    t);
			n++;
		}
	if ((o->kinds & KIND_BIT(EXT_HYSTERETIC_DAMPING)) && n < max) {
		cand *c = NEW(EXT_HYSTERETIC_DAMPING);

		c->grid[0] = 0.1;
		c->grid[1] = 0.25;
		c->grid[2] = 0.5;
		c->ngrid = 3;
		n++;
	}
	if ((o->kinds & KIND_BIT(EXT_SEAT_CUSHION)) && n < max) {
		cand *c = NEW(EXT_SEAT_CUSHION);

		for (i = 0; i < 6; i++)
			c->grid[c->ngrid++] = cush_f[i];
		n++;
	}
	if (o->kinds & KIND_BIT(EXT_AXIS_COUPLING)) {
		if (!model_is_diagonal(base))
			snprintf(skip[EXT_AXIS_COUPLING], 128, "the base has "
			    "off-diagonal entries already");
		else
			for (j = 0; j < base->nconn && n < max; j++) {
				cand *c = NEW(EXT_AXIS_COUPLING);

				/* 12 more entries on the full engine: the two
				 * signs, refined, and no GA */
				c->conn = j;
				c->grid[0] = 1.0;
				c->grid[1] = -1.0;
				c->ngrid = 2;
				c->ga_starts = 0;
				n++;
			}
	}
#undef NEW
	return n;
}

/* Fills the fit numbers of one model in noise units against wt. */
static void
score(model *m, const table *wt, int k, diag_fit *df)
{
	df->rss = chi2_eval(m, wt, NULL, -1, df->chi2);
	df->n = count_values(wt);
	df->k = k;
	df->aicc = residual_aicc(df->rss, df->n, df->k);
	df->bic = residual_bic(df->rss, df->n, df->k);
	df->ok = isfinite(df->rss);
}

/* Fills the parameters and findings of dc from its fitted model. */
static void
describe(const cand *c, diag_candidate *dc)
{
	const model *m = dc->m, *base = c->base;
	char nm[48];
	int i;

	dc->attach = MODEL_SEAT;
	dc->axis = -1;
	dc->channel = -1;
	dc->freq_hz = dc->mass_kg = NAN;
	for (i = 0; i < c->npar && dc->npar < DIAG_MAX_EXTPAR; i++) {
		snprintf(dc->parname[dc->npar], sizeof dc->parname[0], "%s",
		    model_param_name(m, c->par[i], nm, sizeof nm));
		dc->parval[dc->npar++] = m->par[c->par[i]].value;
	}
	switch (c->kind) {
	case EXT_MISSING_SEGMENT: {
		const model_conn *cn = &m->conn[m->nconn - 1];
		double mass = m->par[m->seg[m->nseg - 1].mass].value;
		double best = HUGE_VAL;
		int a, ch;

		dc->attach = c->attach;
		dc->mass_kg = mass;
		for (a = 0; a < AX_COUNT; a++) {
			double g = 0.0;

			for (ch = a; ch < CH_COUNT; ch += 3)
				g += dc->dchi2[ch];
			if (g < best) {
				best = g;
				dc->axis = a;
			}
		}
		dc->freq_hz = extend_segment_hz(m->par[cn->k + 4 *
		    dc->axis].value, mass);
		snprintf(dc->label, sizeof dc->label, "missing-segment@%s",
		    model_node_name(base, c->attach));
		break;
	}
	case EXT_MASS_MISMATCH:
		dc->mass_kg = model_total_mass(m, NULL);
		snprintf(dc->label, sizeof dc->label, "mass-mismatch");
		snprintf(dc->parname[0], sizeof dc->parname[0], "mass_factor");
		dc->parval[0] = dc->mass_kg / model_total_mass(base, NULL);
		dc->npar = 1;
		break;
	case EXT_SENSOR_RESONANCE:
		dc->channel = c->channel;
		dc->freq_hz = m->par[m->sensor[c->channel].f].value;
		snprintf(dc->label, sizeof dc->label, "sensor-resonance@%s",
		    channel_name(c->channel));
		break;
	case EXT_AXIS_COUPLING:
		snprintf(dc->label, sizeof dc->label, "axis-coupling@%d",
		    c->conn + 1);
		break;
	default:
		snprintf(dc->label, sizeof dc->label, "%s",
		    extend_kind_name(c->kind));
		break;
	}
}

/* Step 3: verdict -------------------------------------------------- */

static void
decide(diag_report *rep, const diag_options *o)
{
	int i;

	rep->verdict = rep->tie = rep->where = -1;
	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *c = &rep->cand[i];

		c->significant = c->fit.ok && c->daicc < o->aicc_max &&
		    c->dbic < o->bic_max && c->cv_gain > o->cv_min;
		if (c->significant && (rep->verdict < 0 ||
		    c->daicc < rep->cand[rep->verdict].daicc))
			rep->verdict = i;
	}
	if (rep->verdict < 0)
		return;
	for (i = 0; i < rep->ncand; i++)
		if (i != rep->verdict && rep->cand[i].fit.ok &&
		    rep->cand[i].kind == EXT_MISSING_SEGMENT &&
		    rep->cand[rep->verdict].kind == EXT_MISSING_SEGMENT &&
		    rep->cand[i].daicc < rep->cand[rep->verdict].daicc +
		    o->tie_aicc && (rep->where < 0 ||
		    rep->cand[i].daicc < rep->cand[rep->where].daicc))
			rep->where = i;
	for (i = 0; i < rep->ncand; i++)
		if (i != rep->verdict && rep->cand[i].significant &&
		    rep->cand[i].kind != rep->cand[rep->verdict].kind &&
		    rep->cand[i].daicc < rep->cand[rep->verdict].daicc +
		    o->tie_aicc && (rep->tie < 0 ||
		    rep->cand[i].daicc < rep->cand[rep->tie].daicc))
			rep->tie = i;
}

/* The driver ------------------------------------------------------- */

static int
report_progress(diag_progress_fn cb, void *ctx, const char *stage, int done,
    int total)
{
	return cb != NULL && cb(stage, done, total, ctx);
}

/* Fit options of every refit here: noise units, one thread a start. */
static fit_options
diag_fit_options(const diag_options *o, int max_iter)
{
	fit_options fo = fit_default_options();

	fo.objective = FIT_OBJ_WEIGHTED;
	fo.constraint = o->constraint;
	fo.screen_iter = o->start_iter;
	fo.refine.max_iter = max_iter;
	fo.refine.threads = 1;
	fo.ga.seed = o->seed;
	return fo;
}

static search_options
diag_search_options(int nt, int final_iter)
{
	search_options so = search_default_options();

	so.starts = SEARCH_MAX_STARTS;
	so.threads = nt;
	so.final_iter = final_iter;
	return so;
}

/* Copies into base the values that the fitted candidate m found for the
 * base's own free parameters (the extension switched off, the masses as
 * in base), so that whatever a candidate's search found for the base's
 * part serves the base too. */
static void
base_part(const model *m, model *base)
{
	int i;

	for (i = 0; i < base->np; i++)
		if (!base->par[i].frozen && base->par[i].kind != PAR_MASS)
			base->par[i].value = m->par[i].value;
}

/* A fresh search of the whole model at the mass factor of m (the
 * candidate's best, after its line search), the way `fit` searches a
 * base: its starts share one factor, so the decoupled axes' best parts
 * combine (search.h), which the candidate's own starts, spread over the
 * grid's factors, cannot.  Keeps the result in m when it is better. */
static void
mass_fresh_search(model *m, const model *base, const table *wt,
    const diag_options *o, volatile sig_atomic_t *stop)
{
	fit_options fo = diag_fit_options(o, o->max_iter);
	model *t = malloc(sizeof *t);
	fit_result r;
	bd_error err;
	double factor = model_total_mass(m, NULL) / model_total_mass(base,
	    NULL);

	if (t == NULL)
		return;
	memcpy(t, base, sizeof *t);
	fo.screen_iter = fit_default_options().screen_iter;
	fo.starts = FIT_DEFAULT_STARTS;
	fo.budget_s = fmax(5.0, 0.1 * o->budget_s);
	fo.threads = 1;
	if (extend_mass_scale(t, factor, NULL, &err) == BD_OK) {
		neutral_base(base, t);
		if (fit_run(t, wt, NULL, &fo, NULL, NULL, stop, &r, NULL,
		    &err) == BD_OK && r.final_value < chi2_eval(m, wt, NULL,
		    -1, NULL))
			memcpy(m, t, sizeof *m);
	}
	free(t);
}

int
diag_run(const model *m, const table *t, const diag_options *opt,
    diag_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    diag_report *rep, bd_error *err)
{
	diag_options o = opt ? *opt : diag_default_options();
	char skip[EXT_COUNT][128];
	cand *cs = NULL;
	features ft;
	table *wt = NULL;
	double *sigma = NULL, *cv = NULL, t0 = util_now();
	int *block_of = NULL, i, ch, rc, nt, ncv, nc = 0, round, kind;
	int interrupted = 0, u3, u5;
	double deadline, tlim;
	fit_options fo;
	search_options so;
	search_result br;
	model *trial = NULL;

	memset(rep, 0, sizeof *rep);
	memset(skip, 0, sizeof skip);
	memset(&br, 0, sizeof br);
	if (t == NULL || t->n < 2 * o.nblocks)
		return bd_fail(err, BD_ERR_NODATA, "diagnose: need data with "
		    "at least %d frequencies", 2 * o.nblocks);
	sigma = malloc(sizeof *sigma * CH_COUNT * (size_t)t->n);
	if (sigma == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	noise_sigma(t, sigma, rep->noise_c);
	rc = analyse(m, t, &o, sigma, rep, err);
	if (rc != BD_OK)
		goto fail;
	wt = noise_table(t, rep, sigma);
	block_of = malloc(sizeof *block_of * (size_t)t->n);
	rep->base_model = malloc(sizeof *rep->base_model);
	cs = calloc(DIAG_MAX_CAND, sizeof *cs);
	trial = malloc(sizeof *trial);
	if (wt == NULL || block_of == NULL || rep->base_model == NULL ||
	    cs == NULL || trial == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto fail;
	}
	residual_cv_interleaved(t->n, o.nblocks, block_of);
#ifdef _OPENMP
	nt = o.threads > 0 ? o.threads : omp_get_max_threads();
#else
	nt = 1;
#endif

	/* 1. The base: its own multi-start search in noise units, from the
	 * model as given and from GA starts. */
	report_progress(cb, ctx, "base", 0, o.base_starts);
	memcpy(rep->base_model, m, sizeof *m);
	fo = diag_fit_options(&o, o.max_iter);
	so = diag_search_options(nt, o.max_iter);
	so.starts = o.base_starts;
	rc = search_run(rep->base_model, wt, NULL, &fo, &so, base_start, NULL,
	    NULL, NULL, stop, &br, err);
	if (rc != BD_OK && rc != BD_ERR_INTERRUPTED) {
		rc = bd_prefix(err, rc, "diagnose: the base model could not "
		    "be refitted: ");
		goto fail;
	}
	interrupted |= rc == BD_ERR_INTERRUPTED;
	rep->base_starts = br.nstarts;
	rep->base_near = br.near;
	score(rep->base_model, wt, count_free(rep->base_model) + 1,
	    &rep->base);
	rep->nres = rep->base.n;
	if (!rep->base.ok) {
		rc = bd_fail(err, BD_ERR_SOLVER, "diagnose: the base model "
		    "could not be refitted");
		goto fail;
	}

	/* 2. The candidates, each with its own search from the base
	 * optimum: the extension switched off, its grid, then GA starts in
	 * rounds while the budget lasts. */
	memset(&ft, 0, sizeof ft);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (rep->ch[ch].have)
			add_features(&ft, ch, &rep->ch[ch].rep);
	refit_features(rep->base_model, wt, &ft);
	nc = make_cands(rep->base_model, t, rep, &ft, &o, cs, DIAG_MAX_CAND,
	    skip);
	fo = diag_fit_options(&o, o.max_iter);
	for (i = 0; i < nc; i++) {
		so = diag_search_options(nt, o.max_iter);
		so.starts = cs[i].ngrid + 1;	/* the fixed starts first */
		if (search_init(&cs[i].s, rep->base_model, wt, NULL, &fo, &so,
		    cand_start, &cs[i], NULL, NULL, stop) != BD_OK) {
			rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
			goto fail;
		}
		cs[i].live = 1;
	}
	if (report_progress(cb, ctx, "candidates", 0, nc))
		interrupted = 1;
	/* the fixed starts of every candidate */
	for (i = 0; i < nc && !interrupted; i++) {
		while ((rc = search_iterate(&cs[i].s)) == BD_OK)
			;
		if (rc == BD_ERR_INTERRUPTED)
			interrupted = 1;
		else if (rc < 0) {
			*err = cs[i].s.err;
			goto fail;
		}
		cs[i].fixed_done = 1;
		rank_grid(&cs[i]);
		if (cs[i].ga_starts)
			cs[i].s.so.starts = SEARCH_MAX_STARTS;
		if (cs[i].s.res.best >= 0) {
			cs[i].seed = malloc(sizeof *cs[i].seed);
			if (cs[i].seed != NULL)
				memcpy(cs[i].seed, cs[i].s.best_model,
				    sizeof *cs[i].seed);
		}
	}
	/* GA rounds: one batch of GA starts for each candidate a round,
	 * at least o.min_rounds, then while the search share of the
	 * budget lasts (o.rounds > 0: exactly that many).  After the
	 * first DIAG_FOCUS_AFTER rounds only the DIAG_FOCUS most promising candidates
	 * go on: the verdict is decided among them, and a poor candidate
	 * made good would have shown by then. */
	for (round = 0; !interrupted; round++) {
		double el = util_now() - t0;
		int any = 0;

		if (round >= DIAG_FOCUS_AFTER)
			focus(cs, nc, DIAG_FOCUS);

		if (o.rounds > 0 ? round >= o.rounds : round >= o.min_rounds &&
		    el > o.search_share * o.budget_s)
			break;
		if (round >= 1000)
			break;
		if (report_progress(cb, ctx, "round", round + 1, nc))
			interrupted = 1;
		for (i = 0; i < nc && !interrupted; i++) {
			if (cs[i].ga_starts == 0 || cs[i].seed == NULL ||
			    cs[i].dropped)
				continue;
			rc = search_iterate(&cs[i].s);
			if (rc == BD_ERR_INTERRUPTED)
				interrupted = 1;
			else if (rc < 0) {
				*err = cs[i].s.err;
				goto fail;
			}
			any |= rc == BD_OK;
		}
		rep->rounds = round + 1;
		if (!any)
			break;
	}
	rep->budget_hit = o.rounds == 0 && util_now() - t0 > o.budget_s;
	rep->rounds_end_s = util_now() - t0;

	/* Steps 3 to 5 refit each candidate (nt at a time), give the base
	 * its share of each (one at a time) and cross-validate (nt at a
	 * time).  Under a budget (o.rounds == 0) the refits of steps 4
	 * and 5 may each take what the rest leave at the rate seen so far
	 * (tail_limit): on a diagonal base that never binds, on all 108
	 * entries it keeps the diagnosis within its budget. */
	deadline = o.rounds == 0 ? t0 + o.budget_s : 0.0;
	u3 = (nc + nt - 1) / nt;
	u5 = ((nc + 1) * o.nblocks + nt - 1) / nt;

	/* 3. The full refit of each candidate's best start. */
	if (report_progress(cb, ctx, "refits", 0, nc))
		interrupted = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (i = 0; i < nc; i++) {
		cs[i].m = malloc(sizeof *cs[i].m);
		if (cs[i].m == NULL)
			continue;
		if (search_finish(&cs[i].s, cs[i].m, &cs[i].res, NULL) !=
		    BD_OK && cs[i].res.best < 0) {
			free(cs[i].m);
			cs[i].m = NULL;
		} else if (cs[i].kind == EXT_MASS_MISMATCH && !(stop && *stop)) {
			mass_line_search(cs[i].m, wt, &o, stop);
			mass_fresh_search(cs[i].m, rep->base_model, wt, &o,
			    stop);
			mass_line_search(cs[i].m, wt, &o, stop);
		}
	}

	/* 4. The base takes whatever a candidate's search found for the
	 * base's own part: switched off and refined, a candidate that only
	 * found a better base is no longer better than the base. */
	for (i = 0; i < nc && !interrupted; i++) {
		diag_fit df;

		if (cs[i].m == NULL)
			continue;
		memcpy(trial, rep->base_model, sizeof *trial);
		base_part(cs[i].m, trial);
		refit_within(trial, wt, o.constraint, o.max_iter,
		    tail_limit(deadline, nc - i + u5, (util_now() - t0 -
		    rep->rounds_end_s) / (u3 + i)), stop, &df);
		rep->tail_cut += df.cut;
		if (df.ok && df.rss < rep->base.rss * (1.0 - 1e-9)) {
			memcpy(rep->base_model, trial, sizeof *trial);
			score(rep->base_model, wt, rep->base.k, &rep->base);
			rep->base_improved++;
		}
	}

	/* The report's candidates: cand i is cs[i]; the kinds skipped
	 * follow. */
	for (i = 0; i < nc; i++) {
		diag_candidate *dc = &rep->cand[rep->ncand++];

		dc->kind = cs[i].kind;
		dc->starts = cs[i].res.nstarts;
		dc->near = cs[i].res.near;
		snprintf(dc->label, sizeof dc->label, "%s",
		    extend_kind_name(cs[i].kind));
		if (cs[i].m == NULL) {
			snprintf(dc->skip, sizeof dc->skip,
			    "no start could be fitted");
			continue;
		}
		dc->m = cs[i].m;
		cs[i].m = NULL;
		/* the scale is one fitted number, not a parameter */
		score(dc->m, wt, count_free(dc->m) + 1 +
		    (dc->kind == EXT_MASS_MISMATCH), &dc->fit);
	}
	for (kind = 0; kind < EXT_COUNT; kind++)
		if ((o.kinds & KIND_BIT(kind)) && skip[kind][0] != '\0' &&
		    rep->ncand < DIAG_MAX_CAND) {
			diag_candidate *dc = &rep->cand[rep->ncand++];

			dc->kind = kind;
			snprintf(dc->label, sizeof dc->label, "%s",
			    extend_kind_name(kind));
			memcpy(dc->skip, skip[kind], sizeof dc->skip);
		}

	/* 5. Cross-validation of the base and every candidate, block by
	 * block. */
	ncv = (rep->ncand + 1) * o.nblocks;
	cv = malloc(sizeof *cv * (size_t)ncv);
	if (cv == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto fail;
	}
	if (report_progress(cb, ctx, "cross-validation", 0, ncv))
		interrupted = 1;
	tlim = tail_limit(deadline, (ncv + nt - 1) / nt, (util_now() - t0 -
	    rep->rounds_end_s) / (u3 + nc));
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (i = 0; i < ncv; i++) {
		int j = i / o.nblocks, b = i % o.nblocks, cut = 0;
		const model *mm = j == 0 ? rep->base_model : rep->cand[j - 1].m;
		int ok = j == 0 || rep->cand[j - 1].fit.ok;

		cv[i] = HUGE_VAL;
		if (mm != NULL && ok && !(stop && *stop))
			cv[i] = cv_one(mm, wt, block_of, b, o.constraint,
			    o.max_iter, tlim, &cut, stop);
		if (cut) {
#pragma omp atomic
			rep->tail_cut++;
		}
	}
	for (i = 0; i <= rep->ncand; i++) {
		diag_fit *f = i == 0 ? &rep->base : &rep->cand[i - 1].fit;
		int b;

		f->cv_err = 0.0;
		for (b = 0; b < o.nblocks; b++)
			f->cv_err += cv[i * o.nblocks + b];
	}
	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *dc = &rep->cand[i];

		if (i >= nc || dc->m == NULL || !dc->fit.ok)
			continue;
		dc->daicc = dc->fit.aicc - rep->base.aicc;
		dc->dbic = dc->fit.bic - rep->base.bic;
		dc->cv_gain = isfinite(dc->fit.cv_err) ? 1.0 - dc->fit.cv_err /
		    rep->base.cv_err : -HUGE_VAL;
		for (ch = 0; ch < CH_COUNT; ch++)
			dc->dchi2[ch] = dc->fit.chi2[ch] - rep->base.chi2[ch];
		describe(&cs[i], dc);
	}
	decide(rep, &o);
	rep->tail_s = util_now() - t0 - rep->rounds_end_s;
	rc = stop && *stop ? BD_ERR_INTERRUPTED : BD_OK;
	if (interrupted)
		rc = BD_ERR_INTERRUPTED;
	if (rc == BD_ERR_INTERRUPTED)
		bd_fail(err, rc, "diagnose: interrupted");
	rep->time_s = util_now() - t0;
	goto done;
fail:
	diag_report_free(rep);
done:
	for (i = 0; i < nc; i++) {
		if (cs[i].live)
			search_free(&cs[i].s);
		search_result_free(&cs[i].res);
		free(cs[i].seed);
		free(cs[i].m);
	}
	search_result_free(&br);
	free(cs);
	free(trial);
	free(cv);
	free(sigma);
	free(block_of);
	table_free(wt);
	return rc;
}

void
diag_report_free(diag_report *rep)
{
	int ch, i;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (rep->ch[ch].have)
			residual_report_free(&rep->ch[ch].rep);
	for (i = 0; i < rep->ncand; i++)
		free(rep->cand[i].m);
	free(rep->base_model);
	memset(rep, 0, sizeof *rep);
}
