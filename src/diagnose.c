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
	o.max_iter = 300;
	o.start_iter = 60;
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

/* Squared residuals in noise units of m against wt, per channel, over the
 * rows whose block is b (all rows when b < 0).  Returns their sum, or
 * HUGE_VAL when the model cannot be evaluated. */
static double
chi2_eval(const model *m, const table *wt, const int *block_of, int b,
    double *chi2)
{
	response_ws *ws = response_alloc(m, wt->n);
	double *out = malloc(sizeof *out * CH_COUNT * (size_t)wt->n);
	double sum = HUGE_VAL;
	int ch, k;

	if (ws != NULL && out != NULL &&
	    response_eval(m, NULL, wt->freq, wt->n, out, ws) == BD_OK) {
		sum = 0.0;
		for (ch = 0; ch < CH_COUNT; ch++) {
			double c2 = 0.0;

			for (k = 0; wt->val[ch] != NULL && k < wt->n; k++) {
				double y = wt->val[ch][k], sd = wt->sd[ch][k];
				double z = (y - out[ch * wt->n + k]) / sd;

				if (isnan(y) || !(sd > 0.0) ||
				    (b >= 0 && block_of[k] != b))
					continue;
				c2 += z * z;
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
refit(model *m, const table *wt, int constraint, int max_iter,
    volatile sig_atomic_t *stop, diag_fit *df)
{
	fit_options fo = fit_default_options();
	fit_result res;
	bd_error err;
	int rc = BD_OK, ch, k, nvar = 0;

	fo.objective = FIT_OBJ_WEIGHTED;
	fo.constraint = constraint;
	fo.refine.max_iter = max_iter;
	fo.refine.threads = 1;
	if (max_iter > 0 && count_free(m) > 0) {
		rc = fit_refine(m, wt, NULL, &fo, NULL, NULL, stop, &res, &err);
		nvar = res.nvar;
		if (rc == BD_ERR_INTERRUPTED)
			rc = BD_OK;
	}
	df->rss = chi2_eval(m, wt, NULL, -1, df->chi2);
	df->n = 0;
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; wt->val[ch] != NULL && k < wt->n; k++)
			df->n += !isnan(wt->val[ch][k]) && wt->sd[ch][k] > 0.0;
	if (nvar == 0)
		nvar = count_free(m);
	df->k = nvar + 1;
	df->aicc = residual_aicc(df->rss, df->n, df->k);
	df->bic = residual_bic(df->rss, df->n, df->k);
	df->ok = rc == BD_OK && isfinite(df->rss);
	return rc;
}

/* Refits only the parameters listed in par (the others held), then
 * restores m's freeze flags.  Returns the chi2 reached. */
static double
refit_only(model *m, const table *wt, int constraint, const int *par,
    int npar, int max_iter, volatile sig_atomic_t *stop)
{
	unsigned char *was = malloc((size_t)m->np);
	diag_fit df;
	int i;

	if (was == NULL)
		return HUGE_VAL;
	for (i = 0; i < m->np; i++) {
		was[i] = (unsigned char)m->par[i].frozen;
		m->par[i].frozen = 1;
	}
	for (i = 0; i < npar; i++)
		m->par[par[i]].frozen = 0;
	refit(m, wt, constraint, max_iter, stop, &df);
	for (i = 0; i < m->np; i++)
		m->par[i].frozen = was[i];
	free(was);
	return df.ok ? df.rss : HUGE_VAL;
}

/* Held-out squared error of the model fitted as m: for each frequency
 * block, refits a copy to the other blocks and sums its squared error in
 * noise units on the block.  The refit starts from m (fitted to all the
 * data), which leaks a little; the block itself pulls nothing. */
static double
cv_one(const model *m, const table *wt, const int *block_of, int b,
    int constraint, int max_iter, volatile sig_atomic_t *stop)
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
		if (refit(c, tr, constraint, max_iter, stop, &df) == BD_OK)
			e = chi2_eval(c, wt, block_of, b, NULL);
	}
	table_free(tr);
	free(c);
	return e;
}

/* The weighted table ---------------------------------------------- */

/* A copy of t whose sd columns hold the noise used: t's own sd where
 * present, else the estimate of the channel's residual analysis. */
static table *
noise_table(const table *t, const diag_report *rep)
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
			w->sd[ch][k] = rep->ch[ch].rep.sigma[k];
	}
	return w;
}

/* Step 1: residuals and physical checks ---------------------------- */

static int
analyse(const model *m, const table *t, const diag_options *o,
    diag_report *rep, bd_error *err)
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
		    t->sd[ch], t->n, NULL, &dc->rep, &e2) != BD_OK)
			continue;
		dc->have = any = 1;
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

/* Step 2: candidates and their starts ------------------------------ */

/* One start of one candidate: the extension and its initial values. */
typedef struct start {
	int kind;
	int attach, axis, channel, conn;
	int given;		/* built on the model as given, not the base
				 * refitted: the refit may have bent the base
				 * around the very effect sought */
	double f_hz, x;		/* frequency; eta, zeta, factor or sign */
	double chi2;		/* after the start's refit */
	model *m;		/* the extended model after that refit */
	int npar;
	int par[64];		/* the new parameters */
} start;

typedef struct startlist {
	int n, cap;
	start *s;
} startlist;

static int
push(startlist *l, start s)
{
	if (l->n == l->cap) {
		int cap = l->cap ? 2 * l->cap : 64;
		start *ns = realloc(l->s, sizeof *ns * (size_t)cap);

		if (ns == NULL)
			return BD_ERR_NOMEM;
		l->s = ns;
		l->cap = cap;
	}
	s.chi2 = HUGE_VAL;
	s.m = NULL;
	s.npar = 0;
	l->s[l->n++] = s;
	return BD_OK;
}

static start
start_of(int kind)
{
	start s;

	memset(&s, 0, sizeof s);
	s.kind = kind;
	s.attach = MODEL_SEAT;
	s.axis = s.channel = s.conn = -1;
	return s;
}

/* Feature frequencies per channel that guide the starts: the two largest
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

/* Frequencies to try on one axis: the residual features of its channels,
 * then a coarse grid over the data range. */
static int
axis_freqs(const features *ft, const table *t, int axis, double *f,
    int max)
{
	static const double grid[] = { 2.0, 4.0, 7.0, 12.0 };
	int n = 0, ch, i;

	for (ch = axis; ch < CH_COUNT; ch += 3)
		for (i = 0; i < ft->n[ch] && n < max; i++)
			f[n++] = ft->f[ch][i];
	for (i = 0; i < 4 && n < max; i++)
		if (grid[i] >= t->freq[0] && grid[i] <= t->freq[t->n - 1])
			f[n++] = grid[i];
	return n;
}

static int
axis_has_data(const diag_report *rep, int axis)
{
	return rep->ch[axis].have || rep->ch[3 + axis].have;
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

/* 1 when every off-diagonal K and C entry is frozen at zero. */
static int
is_diagonal(const model *m)
{
	int i;

	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if ((p->kind == PAR_K || p->kind == PAR_C) && p->row != p->col &&
		    (!p->frozen || p->value != 0.0))
			return 0;
	}
	return 1;
}

#define SEG_MASS0 3.0	/* kg, start of an added segment */
#define SEG_ZETA0 0.2
#define SEG_SOFT_HZ 0.2	/* the other axes start this soft */

static const double mass_grid[] = { 0.6, 0.7, 0.8, 0.9, 1.1, 1.25, 1.4,
	1.6, 1.8 };
#define NMASS_GRID (int)(sizeof mass_grid / sizeof mass_grid[0])

/* Lists the starts of every kind asked for; records skipped kinds. */
static int
make_starts(const model *base, const table *t, const diag_report *rep,
    const features *ft, const diag_options *o, startlist *l,
    char skip[EXT_COUNT][128])
{
	double f[16];
	int a, i, nf, att, ch, rc = BD_OK;

	if (o->kinds & KIND_BIT(EXT_MISSING_SEGMENT))
		for (att = -1; att < base->nseg; att++)
			for (a = 0; a < AX_COUNT; a++) {
				if (!axis_has_data(rep, a))
					continue;
				nf = axis_freqs(ft, t, a, f, 16);
				for (i = 0; i < nf && rc == BD_OK; i++) {
					start s = start_of(EXT_MISSING_SEGMENT);

					s.attach = att < 0 ? MODEL_SEAT : att;
					s.axis = a;
					s.f_hz = f[i];
					rc = push(l, s);
				}
			}
	if (o->kinds & KIND_BIT(EXT_MASS_MISMATCH)) {
		if (masses_free(base))
			snprintf(skip[EXT_MASS_MISMATCH], 128, "the base fits "
			    "its masses already");
		else if (!rep->ch[CH_APMS_X].have && !rep->ch[CH_APMS_Y].have &&
		    !rep->ch[CH_APMS_Z].have)
			/* STHT does not change when M, K and C scale
			 * together, so without APMS a mass scale only
			 * stands in for unconverged stiffnesses. */
			snprintf(skip[EXT_MASS_MISMATCH], 128, "STHT alone "
			    "cannot see a total-mass scale (no APMS data)");
		else
			for (i = 0; i < NMASS_GRID && rc == BD_OK; i++) {
				start s = start_of(EXT_MASS_MISMATCH);

				s.x = mass_grid[i];
				rc = push(l, s);
			}
	}
	if (o->kinds & KIND_BIT(EXT_SENSOR_RESONANCE))
		for (ch = 0; ch < CH_COUNT; ch++) {
			if (!rep->ch[ch].have || base->sensor[ch].f >= 0)
				continue;
			nf = 0;
			for (i = 0; i < ft->n[ch]; i++)
				f[nf++] = ft->f[ch][i];
			f[nf++] = 6.0;
			f[nf++] = 12.0;
			f[nf++] = 20.0;
			f[nf++] = 35.0;
			for (i = 0; i < nf && rc == BD_OK; i++) {
				start s = start_of(EXT_SENSOR_RESONANCE);

				s.channel = ch;
				s.f_hz = fmax(f[i], EXTEND_SENSOR_F_LO);
				s.x = 0.15;
				rc = push(l, s);
			}
		}
	if (o->kinds & KIND_BIT(EXT_HYSTERETIC_DAMPING))
		for (i = 0; i < 3 && rc == BD_OK; i++) {
			start s = start_of(EXT_HYSTERETIC_DAMPING);

			s.x = i == 0 ? 0.05 : i == 1 ? 0.2 : 0.5;
			rc = push(l, s);
		}
	if (o->kinds & KIND_BIT(EXT_SEAT_CUSHION)) {
		static const double fc[] = { 4.0, 8.0, 15.0, 30.0, 60.0 };

		for (i = 0; i < 5 && rc == BD_OK; i++) {
			start s = start_of(EXT_SEAT_CUSHION);

			s.f_hz = fc[i];
			rc = push(l, s);
		}
	}
	if (o->kinds & KIND_BIT(EXT_AXIS_COUPLING)) {
		if (!is_diagonal(base))
			snprintf(skip[EXT_AXIS_COUPLING], 128, "the base has "
			    "off-diagonal entries already");
		else
			for (i = 0; i < 2 * base->nconn && rc == BD_OK; i++) {
				start s = start_of(EXT_AXIS_COUPLING);

				s.conn = i / 2;
				s.x = i % 2 ? -1.0 : 1.0;
				rc = push(l, s);
			}
	}
	return rc;
}

/* Builds the extended model of s from base into m, with its new
 * parameters in s->par.  Returns BD_OK or the extension's status. */
static int
build(const model *base, start *s, model *m, bd_error *err)
{
	extend_result er;
	int rc, i, a;

	memcpy(m, base, sizeof *m);
	switch (s->kind) {
	case EXT_MISSING_SEGMENT: {
		double k = extend_segment_k(s->f_hz, SEG_MASS0);
		double c = extend_segment_c(SEG_ZETA0, k, SEG_MASS0);
		double ks = extend_segment_k(SEG_SOFT_HZ, SEG_MASS0);
		double cs = extend_segment_c(SEG_ZETA0, ks, SEG_MASS0);

		rc = extend_segment(m, s->attach, SEG_MASS0, ks, cs, NULL, &er,
		    err);
		if (rc == BD_OK) {
			model_conn *cn = &m->conn[er.conn];

			m->par[cn->k + 4 * s->axis].value = k;
			m->par[cn->c + 4 * s->axis].value = c;
		}
		break;
	}
	case EXT_MASS_MISMATCH:
		rc = extend_mass_scale(m, s->x, &er, err);
		break;
	case EXT_SENSOR_RESONANCE:
		rc = extend_sensor(m, s->channel, s->f_hz, s->x, &er, err);
		break;
	case EXT_HYSTERETIC_DAMPING:
		rc = extend_hysteretic(m, NULL, 0, s->x, &er, err);
		break;
	case EXT_SEAT_CUSHION: {
		double mt = model_total_mass(base, NULL);
		double k = extend_segment_k(s->f_hz, mt);

		rc = extend_cushion(m, k, extend_segment_c(0.3, k, mt), &er,
		    err);
		break;
	}
	case EXT_AXIS_COUPLING:
		rc = extend_coupling(m, &s->conn, 1, &er, err);
		if (rc == BD_OK) {
			const model_conn *cn = &m->conn[s->conn];

			/* Coupling enters the moduli at second order, so a
			 * start at zero has no gradient: start at 20 %. */
			for (i = 0; i < 9; i++) {
				int r = i / 3, c = i % 3;
				double kk, cc;

				if (r == c)
					continue;
				a = r * 3 + r;
				kk = sqrt(fabs(m->par[cn->k + a].value *
				    m->par[cn->k + c * 3 + c].value));
				cc = sqrt(fabs(m->par[cn->c + a].value *
				    m->par[cn->c + c * 3 + c].value));
				m->par[cn->k + i].value = 0.2 * s->x * kk;
				m->par[cn->c + i].value = 0.2 * s->x * cc;
			}
		}
		break;
	default:
		return bd_fail(err, BD_ERR_INVAL, "unknown extension");
	}
	if (rc != BD_OK)
		return rc;
	s->npar = 0;
	for (i = 0; i < er.npar && s->npar < 64; i++)
		s->par[s->npar++] = er.par[i];
	return BD_OK;
}

/* Free parameters of the base that are not frozen in the extension. */
static int
base_free_list(const model *base, int *par, int max)
{
	int i, n = 0;

	for (i = 0; i < base->np && n < max; i++)
		if (!base->par[i].frozen)
			par[n++] = i;
	return n;
}

/* Runs one start's refit: the new parameters alone, or for a mass scale
 * (no new parameter) the base's own free parameters at that scale. */
static void
run_start(const model *base, const table *wt, const diag_options *o,
    start *s, volatile sig_atomic_t *stop)
{
	bd_error err;
	model *m = malloc(sizeof *m);

	if (m == NULL)
		return;
	if (build(base, s, m, &err) != BD_OK) {
		free(m);
		return;
	}
	if (s->kind == EXT_MASS_MISMATCH) {
		int *par = malloc(sizeof *par * MODEL_MAX_PARAM);
		int n = par ? base_free_list(base, par, MODEL_MAX_PARAM) : 0;

		s->chi2 = par ? refit_only(m, wt, o->constraint, par, n,
		    o->start_iter, stop) : HUGE_VAL;
		free(par);
	} else
		s->chi2 = refit_only(m, wt, o->constraint, s->par, s->npar,
		    o->start_iter, stop);
	s->m = m;
}

/* The mass factor at the minimum of a parabola in ln(factor) through the
 * best grid point and its neighbours. */
static double
mass_factor(const startlist *l, int best)
{
	int i, j = -1, k = -1;
	double x0, x1, x2, y0, y1, y2, d;

	for (i = 0; i < l->n; i++) {
		if (l->s[i].kind != EXT_MASS_MISMATCH)
			continue;
		if (&l->s[i] == &l->s[best] || l->s[i].given != l->s[best].given)
			continue;
		if (l->s[i].x < l->s[best].x &&
		    (j < 0 || l->s[i].x > l->s[j].x))
			j = i;
		if (l->s[i].x > l->s[best].x &&
		    (k < 0 || l->s[i].x < l->s[k].x))
			k = i;
	}
	if (j < 0 || k < 0 || !isfinite(l->s[j].chi2) ||
	    !isfinite(l->s[k].chi2))
		return l->s[best].x;
	x0 = log(l->s[j].x), x1 = log(l->s[best].x), x2 = log(l->s[k].x);
	y0 = l->s[j].chi2, y1 = l->s[best].chi2, y2 = l->s[k].chi2;
	d = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
	if (d == 0.0)
		return l->s[best].x;
	x1 = x1 - 0.5 * ((x1 - x0) * (x1 - x0) * (y1 - y2) -
	    (x1 - x2) * (x1 - x2) * (y1 - y0)) / d;
	return exp(fmin(fmax(x1, x0), x2));
}

/* Fills the parameters and findings of c from its fitted model. */
static void
describe(const model *base, const start *s, diag_candidate *c)
{
	const model *m = c->m;
	char nm[48];
	int i;

	c->attach = MODEL_SEAT;
	c->axis = -1;
	c->channel = -1;
	c->freq_hz = c->mass_kg = NAN;
	for (i = 0; i < s->npar && c->npar < DIAG_MAX_EXTPAR; i++) {
		snprintf(c->parname[c->npar], sizeof c->parname[0], "%s",
		    model_param_name(m, s->par[i], nm, sizeof nm));
		c->parval[c->npar++] = m->par[s->par[i]].value;
	}
	switch (s->kind) {
	case EXT_MISSING_SEGMENT: {
		const model_conn *cn = &m->conn[m->nconn - 1];
		double mass = m->par[m->seg[m->nseg - 1].mass].value;
		double best = HUGE_VAL;
		int a, ch;

		c->attach = s->attach;
		c->mass_kg = mass;
		for (a = 0; a < AX_COUNT; a++) {
			double g = 0.0;

			for (ch = a; ch < CH_COUNT; ch += 3)
				g += c->dchi2[ch];
			if (g < best) {
				best = g;
				c->axis = a;
			}
		}
		c->freq_hz = extend_segment_hz(m->par[cn->k + 4 * c->axis].value,
		    mass);
		snprintf(c->label, sizeof c->label, "missing-segment@%s",
		    model_node_name(base, s->attach));
		break;
	}
	case EXT_MASS_MISMATCH:
		c->mass_kg = model_total_mass(m, NULL);
		snprintf(c->label, sizeof c->label, "mass-mismatch");
		snprintf(c->parname[0], sizeof c->parname[0], "mass_factor");
		c->parval[0] = c->mass_kg / model_total_mass(base, NULL);
		c->npar = 1;
		break;
	case EXT_SENSOR_RESONANCE:
		c->channel = s->channel;
		c->freq_hz = m->par[m->sensor[s->channel].f].value;
		snprintf(c->label, sizeof c->label, "sensor-resonance@%s",
		    channel_name(s->channel));
		break;
	case EXT_AXIS_COUPLING:
		snprintf(c->label, sizeof c->label, "axis-coupling@%d",
		    s->conn + 1);
		break;
	default:
		snprintf(c->label, sizeof c->label, "%s",
		    extend_kind_name(s->kind));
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

int
diag_run(const model *m, const table *t, const diag_options *opt,
    diag_progress_fn cb, void *ctx, volatile sig_atomic_t *stop,
    diag_report *rep, bd_error *err)
{
	diag_options o = opt ? *opt : diag_default_options();
	char skip[EXT_COUNT][128];
	startlist l = { 0, 0, NULL };
	features ft;
	table *wt = NULL;
	int *block_of = NULL, kind, i, rc, nt, ncv, nt0;
	double t0 = util_now(), *cv = NULL;
	int interrupted = 0;

	memset(rep, 0, sizeof *rep);
	memset(skip, 0, sizeof skip);
	if (t == NULL || t->n < 2 * o.nblocks)
		return bd_fail(err, BD_ERR_NODATA, "diagnose: need data with "
		    "at least %d frequencies", 2 * o.nblocks);
	rc = analyse(m, t, &o, rep, err);
	if (rc != BD_OK)
		goto fail;
	wt = noise_table(t, rep);
	block_of = malloc(sizeof *block_of * (size_t)t->n);
	rep->base_model = malloc(sizeof *rep->base_model);
	if (wt == NULL || block_of == NULL || rep->base_model == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto fail;
	}
	residual_cv_blocks(t->n, o.nblocks, block_of);
#ifdef _OPENMP
	nt = o.threads > 0 ? o.threads : omp_get_max_threads();
#else
	nt = 1;
#endif
	(void)nt;

	/* The base, refitted in noise units like every candidate. */
	report_progress(cb, ctx, "base", 0, 1);
	memcpy(rep->base_model, m, sizeof *m);
	/* Every candidate starts from this point and gets start_iter +
	 * max_iter more iterations; so that it cannot win by convergence
	 * alone, the base gets several times that. */
	refit(rep->base_model, wt, o.constraint, 4 * (o.max_iter +
	    o.start_iter), stop, &rep->base);
	rep->nres = rep->base.n;
	if (!rep->base.ok) {
		rc = bd_fail(err, BD_ERR_SOLVER, "diagnose: the base model "
		    "could not be refitted");
		goto fail;
	}

	/* Every start, refitting its new parameters alone. */
	memset(&ft, 0, sizeof ft);
	for (i = 0; i < CH_COUNT; i++)
		if (rep->ch[i].have)
			add_features(&ft, i, &rep->ch[i].rep);
	refit_features(rep->base_model, wt, &ft);
	rc = make_starts(rep->base_model, t, rep, &ft, &o, &l, skip);
	for (i = 0, nt0 = l.n; i < nt0 && rc == BD_OK; i++) {
		start s = l.s[i];

		s.given = 1;
		rc = push(&l, s);
	}
	if (rc != BD_OK) {
		rc = bd_fail(err, rc, "out of memory");
		goto fail;
	}
	if (report_progress(cb, ctx, "starts", 0, l.n))
		interrupted = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (i = 0; i < l.n; i++)
		if (!(stop && *stop))
			run_start(l.s[i].given ? m : rep->base_model, wt, &o,
			    &l.s[i], stop);

	/* The best start of each kind becomes its candidate; a missing
	 * segment gets one candidate per attachment point, so that its
	 * location is decided by full refits too. */
	for (kind = 0; kind < EXT_COUNT; kind++) {
		int att, natt = kind == EXT_MISSING_SEGMENT ?
		    rep->base_model->nseg + 1 : 1;

		if (!(o.kinds & KIND_BIT(kind)))
			continue;
		for (att = 0; att < natt && rep->ncand < DIAG_MAX_CAND; att++) {
			diag_candidate *c = &rep->cand[rep->ncand];
			int b = -1, want = att == 0 ? MODEL_SEAT : att - 1;

			for (i = 0; i < l.n; i++)
				if (l.s[i].kind == kind && l.s[i].m != NULL &&
				    (natt == 1 || l.s[i].attach == want) &&
				    (b < 0 || l.s[i].chi2 < l.s[b].chi2))
					b = i;
			if (natt > 1 && b < 0)
				continue;
			rep->ncand++;
			c->kind = kind;
			c->start = b;
			snprintf(c->label, sizeof c->label, "%s",
			    extend_kind_name(kind));
			memcpy(c->skip, skip[kind], sizeof c->skip);
			if (b < 0) {
				if (c->skip[0] == '\0')
					snprintf(c->skip, sizeof c->skip,
					    "no start could be fitted");
				continue;
			}
			for (i = 0; i < l.n; i++)
				c->starts += l.s[i].kind == kind &&
				    (natt == 1 || l.s[i].attach == want);
			c->m = malloc(sizeof *c->m);
			if (c->m == NULL) {
				rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
				goto fail;
			}
			if (kind == EXT_MASS_MISMATCH) {
				start s = l.s[b];

				s.x = mass_factor(&l, b);
				build(s.given ? m : rep->base_model, &s, c->m,
				    err);
			} else
				memcpy(c->m, l.s[b].m, sizeof *c->m);
		}
	}

	/* Full refits of the candidates. */
	if (report_progress(cb, ctx, "refits", 0, rep->ncand))
		interrupted = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *c = &rep->cand[i];

		if (c->m == NULL || (stop && *stop))
			continue;
		refit(c->m, wt, o.constraint, o.max_iter, stop, &c->fit);
		if (c->kind == EXT_MASS_MISMATCH) {
			/* The scale is one fitted number. */
			c->fit.k += 1;
			c->fit.aicc = residual_aicc(c->fit.rss, c->fit.n,
			    c->fit.k);
			c->fit.bic = residual_bic(c->fit.rss, c->fit.n,
			    c->fit.k);
		}
	}

	/* Cross-validation of the base and every candidate, block by block. */
	ncv = (rep->ncand + 1) * o.nblocks;
	cv = malloc(sizeof *cv * (size_t)ncv);
	if (cv == NULL) {
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
		goto fail;
	}
	if (report_progress(cb, ctx, "cross-validation", 0, ncv))
		interrupted = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
	for (i = 0; i < ncv; i++) {
		int j = i / o.nblocks, b = i % o.nblocks;
		const model *mm = j == 0 ? rep->base_model : rep->cand[j - 1].m;
		int ok = j == 0 || rep->cand[j - 1].fit.ok;

		cv[i] = HUGE_VAL;
		if (mm != NULL && ok && !(stop && *stop))
			cv[i] = cv_one(mm, wt, block_of, b, o.constraint,
			    o.max_iter, stop);
	}
	for (i = 0; i <= rep->ncand; i++) {
		diag_fit *f = i == 0 ? &rep->base : &rep->cand[i - 1].fit;
		int b;

		f->cv_err = 0.0;
		for (b = 0; b < o.nblocks; b++)
			f->cv_err += cv[i * o.nblocks + b];
	}
	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *c = &rep->cand[i];
		int ch;

		if (!c->fit.ok)
			continue;
		c->daicc = c->fit.aicc - rep->base.aicc;
		c->dbic = c->fit.bic - rep->base.bic;
		c->cv_gain = isfinite(c->fit.cv_err) ? 1.0 - c->fit.cv_err /
		    rep->base.cv_err : -HUGE_VAL;
		for (ch = 0; ch < CH_COUNT; ch++)
			c->dchi2[ch] = c->fit.chi2[ch] - rep->base.chi2[ch];
		describe(rep->base_model, &l.s[c->start], c);
	}
	decide(rep, &o);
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
	for (i = 0; i < l.n; i++)
		free(l.s[i].m);
	free(l.s);
	free(cv);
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
