/* diag_cand.c - the candidate causes of diagnose: their models, grids
 * and starts, which stay in the search, and what each found (see
 * diag_int.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag_int.h"
#include "response.h"

void
diag_add_features(diag_features *ft, int ch, const residual_report *r)
{
	int i;

	for (i = 0; i < r->nfeature && i < 2 && ft->n[ch] < FEAT_MAX; i++)
		ft->f[ch][ft->n[ch]++] = r->feature[i].f_hz;
}

void
diag_refit_features(const model *m, const table *wt, diag_features *ft)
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
			diag_add_features(ft, ch, &r);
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
#define ROT_OFF_HZ 2.0	/* a rotation switched off */

/* Builds the candidate's model from its base optimum into m: the
 * extension switched off (x < 0, but for axis coupling, whose grid is
 * signed, x == 0: nested, so that the base is one of its points) or at
 * grid value x.  Fills c->par once.  Returns BD_OK or the
 * extension's status. */
static int
build(diag_cand *c, double x, model *m, bd_error *err)
{
	const model *base = c->base;
	extend_result er;
	int rc, i, off = x < 0.0 && c->kind != EXT_AXIS_COUPLING;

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
		/* Coupling enters the moduli at second order, so a start
		 * at zero has no gradient: the grid is a signed fraction of
		 * the geometric mean of the two diagonal entries. */
		rc = extend_coupling_pair(m, c->conn, c->axes[0], c->axes[1],
		    off ? 0.0 : x, &er, err);
		break;
	case EXT_ROTATION:
		/* switched off: the centre of mass and the sensor at the
		 * joint, so that the angle is not excited */
		rc = extend_rotation(m, c->conn, c->axes[0], off ? ROT_OFF_HZ :
		    x, off ? 0.0 : EXTEND_ROT_H0, off ? 0.0 :
		    EXTEND_ROT_SENSOR_H0, c->tilt, &er, err);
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

void
diag_focus(diag_cand *cs, int nc, int keep)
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

void
diag_prune_coupling(diag_cand *cs, int nc, int keep)
{
	int i, j;

	for (i = 0; i < nc; i++) {
		int better = 0;

		if (cs[i].kind != EXT_AXIS_COUPLING || !cs[i].ga_starts)
			continue;
		for (j = 0; j < nc; j++)
			if (j != i && cs[j].kind == EXT_AXIS_COUPLING &&
			    (cs[j].s.res.best_value < cs[i].s.res.best_value ||
			    (cs[j].s.res.best_value == cs[i].s.res.best_value &&
			    j < i)))
				better++;
		cs[i].ga_starts = better < keep;
	}
}

void
diag_rank_grid(diag_cand *c)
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

void
diag_mass_line_search(model *m, const table *wt, const diag_options *o,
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
	y[1] = diag_chi2(m, wt, NULL, -1, NULL);
	for (i = 0; i < 2; i++) {
		memcpy(t, m, sizeof *t);
		if (extend_mass_similar(t, step[i], NULL, &err) != BD_OK)
			goto out;
		diag_refit(t, wt, o, o->start_iter, 0.0,
		    stop, &df);
		x[2 * i] = log(step[i]);
		y[2 * i] = df.ok ? df.rss : HUGE_VAL;
		if (df.ok && df.rss < y[1] && df.rss < diag_chi2(best, wt, NULL,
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
			diag_refit(t, wt, o, o->max_iter, 0.0,
		    stop, &df);
			if (df.ok && df.rss < diag_chi2(best, wt, NULL, -1, NULL))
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

		if (p->frozen || (p->kind != PAR_K && p->kind != PAR_C) ||
		    base->par[i].frozen)
			continue;
		p->value = p->row != p->col ? 0.0 : p->kind == PAR_K ?
		    MODEL_START_K : MODEL_START_C;
	}
}

/* A held start of a coupling at a grid value: the base's part refined
 * first with the extension held there, then the search's refine frees
 * all.  The base optimum can bend around the effect, so that a refine of
 * all at once from it falls back to the extension's nothing, where a
 * coupling has no gradient.  The extension's variables are those the
 * base does not have or holds frozen. */
static void
hold_refine(diag_cand *c, model *m)
{
	const model *base = c->base;
	fit_result r;
	bd_error err;
	int i, nheld = 0, held[MODEL_MAX_PARAM];

	for (i = 0; i < m->np; i++)
		if (!m->par[i].frozen && (i >= base->np ||
		    base->par[i].frozen)) {
			held[nheld++] = i;
			m->par[i].frozen = 1;
		}
	/* a refine that fails leaves m as it was: the plain grid start */
	if (nheld > 0)
		(void)fit_refine(m, c->s.t, c->s.jstar, &c->s.fo, NULL, NULL,
		    c->s.stop, &r, &err);
	for (i = 0; i < nheld; i++)
		m->par[held[i]].frozen = 0;
}

int
diag_cand_start(int k, model *m, int *ga, void *ctx)
{
	diag_cand *c = ctx;
	bd_error err;
	double x;
	int j;

	*ga = 0;
	if (k == 0)
		return build(c, c->kind == EXT_AXIS_COUPLING ? 0.0 : -1.0, m,
		    &err) == BD_OK ? 0 : BD_ERR_INVAL;
	if (k <= c->ngrid) {
		if (build(c, c->grid[k - 1], m, &err) != BD_OK)
			return BD_ERR_INVAL;
		if (k > c->ngrid - c->nheld)
			hold_refine(c, m);
		return 0;
	}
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
	x = c->grid[c->order[(j - j / 4) % c->ngrid]];
	if (build(c, x, m, &err) != BD_OK)
		return BD_ERR_INVAL;
	neutral_base(c->base, m);
	/* a coupling start is its fraction of the neutral diagonal */
	if (c->kind == EXT_AXIS_COUPLING && extend_coupling_pair(m, c->conn,
	    c->axes[0], c->axes[1], x, NULL, &err) != BD_OK)
		return BD_ERR_INVAL;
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

/* The connection whose `to` segment is seg, from a segment when one is
 * (the spine's joint on the pelvis rather than the backrest), or -1. */
static int
conn_to(const model *m, int seg)
{
	int i, any = -1;

	for (i = 0; i < m->nconn; i++)
		if (m->conn[i].to == seg) {
			if (m->conn[i].from >= 0)
				return i;
			if (any < 0)
				any = i;
		}
	return any;
}

/* Appends to cs[n..max) the rotation candidates: the head and the
 * segment it hangs from, pitching when an x channel is measured and
 * rolling when a y channel is, the head with and without its sensor's
 * tilt.  Each runs its fixed starts only (a grid over the rotational
 * mode's frequency), since every evaluation of a rotating model costs
 * some 40 to 80 of the base's.  Returns the new count; says in skip why
 * none could be tried. */
static int
rotation_cands(const model *base, const diag_report *rep,
    const diag_options *o, diag_cand *cs, int n, int max, char *skip)
{
	static const double rot_f[] = { 1.0, 1.5, 2.2, 3.2 };
	int seg[2], conn[2], ns = 0, i, j, ax, tilt, n0 = n;

	if (base->head < 0 || (conn[0] = conn_to(base, base->head)) < 0) {
		snprintf(skip, 128, "the model has no head segment on a joint");
		return n;
	}
	seg[ns++] = base->head;
	if (base->conn[conn[0]].from >= 0 &&
	    (conn[1] = conn_to(base, base->conn[conn[0]].from)) >= 0)
		seg[ns++] = base->conn[conn[0]].from;
	for (i = 0; i < ns; i++)
		for (ax = 0; ax < ROT_COUNT; ax++) {
			int a = ROT_TRANS_AXIS(ax);

			if ((!rep->ch[CH_STHT_X + a].have &&
			    !rep->ch[CH_APMS_X + a].have) ||
			    model_rot_find(base, seg[i], ax) >= 0)
				continue;
			for (tilt = 0; tilt < 2 && n < max; tilt++) {
				diag_cand *c = &cs[n];

				/* the tilt is the head's sensor's */
				if (tilt != base->tilt && seg[i] != base->head)
					continue;
				memset(c, 0, sizeof *c);
				c->kind = EXT_ROTATION;
				c->attach = seg[i];
				c->conn = conn[i];
				c->channel = -1;
				c->axes[0] = ax;
				c->tilt = tilt;
				c->base = base;
				c->constraint = o->constraint;
				for (j = 0; j < 4; j++)
					c->grid[c->ngrid++] = rot_f[j];
				n++;
			}
		}
	if (n == n0)
		snprintf(skip, 128, "no x or y channel, or the segments "
		    "rotate already");
	return n;
}

int
diag_make_cands(const model *base, const table *t, const diag_report *rep,
    const diag_features *ft, const diag_options *o, diag_cand *cs, int max,
    char skip[EXT_COUNT][128])
{
	static const double seg_f[] = { 5.0, 7.0, 9.5, 12.5, 16.0 };
	static const double sens_f[] = { 6.0, 9.0, 12.0, 15.0, 19.0, 30.0 };
	static const double cush_f[] = { 4.0, 6.0, 8.0, 11.0, 15.0, 30.0 };
	/* a coupling: signed fractions of the diagonal's geometric mean */
	static const double cpl_f[4] = { 0.35, -0.35, 0.65, -0.65 };
	static const double mass_f[] = { 0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3,
		1.4, 1.5, 1.65, 1.8 };
	int n = 0, att, ch, i, j, apms = 0;

	for (ch = CH_APMS_X; ch < CH_COUNT; ch++)
		apms |= rep->ch[ch].have;
#define NEW(kd) (memset(&cs[n], 0, sizeof cs[n]), cs[n].kind = (kd), \
	cs[n].attach = cs[n].channel = cs[n].conn = -1, cs[n].base = base, \
	cs[n].ga_starts = 1, cs[n].constraint = o->constraint, &cs[n])
	if (o->kinds & KIND_BIT(EXT_MISSING_SEGMENT))
		for (att = -1; att < base->nseg && n < max; att++) {
			diag_cand *c = NEW(EXT_MISSING_SEGMENT);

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
			diag_cand *c = NEW(EXT_MASS_MISMATCH);

			for (i = 0; i < 11; i++)
				c->grid[c->ngrid++] = mass_f[i];
			n++;
		}
	}
	if (o->kinds & KIND_BIT(EXT_SENSOR_RESONANCE))
		for (ch = 0; ch < CH_COUNT && n < max; ch++) {
			diag_cand *c;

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
		diag_cand *c = NEW(EXT_HYSTERETIC_DAMPING);

		c->grid[0] = 0.1;
		c->grid[1] = 0.25;
		c->grid[2] = 0.5;
		c->ngrid = 3;
		n++;
	}
	if ((o->kinds & KIND_BIT(EXT_SEAT_CUSHION)) && n < max) {
		diag_cand *c = NEW(EXT_SEAT_CUSHION);

		for (i = 0; i < 6; i++)
			c->grid[c->ngrid++] = cush_f[i];
		n++;
	}
	if (o->kinds & KIND_BIT(EXT_AXIS_COUPLING)) {
		if (!model_is_diagonal(base))
			snprintf(skip[EXT_AXIS_COUPLING], 128, "the base has "
			    "off-diagonal entries already");
		else if ((rep->ch[0].have || rep->ch[3].have) +
		    (rep->ch[1].have || rep->ch[4].have) +
		    (rep->ch[2].have || rep->ch[5].have) < 2)
			snprintf(skip[EXT_AXIS_COUPLING], 128, "fewer than two "
			    "axes have data");
		else
			for (j = 0; j < base->nconn; j++)
				for (i = 0; i < AX_COUNT; i++) {
					int a = i < 2 ? 0 : 1, b = i < 1 ? 1 : 2;
					diag_cand *c;

					if (n >= max || model_param_absent(base,
					    base->conn[j].k + a * 3 + b))
						continue;
					/* coupling to an axis without data
					 * adds a free resonance to the other */
					if (!(rep->ch[a].have || rep->ch[a + 3].have) ||
					    !(rep->ch[b].have || rep->ch[b + 3].have))
						continue;
					/* a symmetric pair of K and C, from
					 * both signs at two fractions of
					 * the diagonal */
					c = NEW(EXT_AXIS_COUPLING);
					c->conn = j;
					c->axes[0] = a;
					c->axes[1] = b;
					if (c->constraint == FIT_FREE)
						c->constraint = FIT_SYMMETRIC;
					/* plain, then held */
					memcpy(c->grid, cpl_f, sizeof cpl_f);
					memcpy(c->grid + 4, cpl_f, sizeof cpl_f);
					c->ngrid = 8;
					c->nheld = 4;
					n++;
				}
	}
	if (o->kinds & KIND_BIT(EXT_ROTATION))
		n = rotation_cands(base, rep, o, cs, n, max,
		    skip[EXT_ROTATION]);
#undef NEW
	return n;
}

void
diag_describe(const diag_cand *c, diag_candidate *dc)
{
	const model *m = dc->m, *base = c->base;
	char nm[48];
	int i;

	dc->attach = MODEL_SEAT;
	dc->axis = -1;
	dc->channel = dc->conn = -1;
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
	case EXT_ROTATION: {
		int r = model_rot_find(m, c->attach, c->axes[0]);

		dc->attach = c->attach;
		dc->conn = c->conn;
		dc->axis = c->axes[0];
		dc->tilt = c->tilt;
		dc->freq_hz = extend_rotation_hz(m, r);
		snprintf(dc->label, sizeof dc->label, "rotation@%s:%s%s",
		    model_node_name(base, c->attach), rot_axis_name[c->axes[0]],
		    c->tilt ? "+tilt" : "");
		break;
	}
	case EXT_AXIS_COUPLING:
		dc->conn = c->conn;
		dc->axes[0] = c->axes[0];
		dc->axes[1] = c->axes[1];
		snprintf(dc->label, sizeof dc->label, "axis-coupling@%d:%c%c",
		    c->conn + 1, axis_letter[c->axes[0]],
		    axis_letter[c->axes[1]]);
		break;
	default:
		snprintf(dc->label, sizeof dc->label, "%s",
		    extend_kind_name(c->kind));
		break;
	}
}

void
diag_base_part(const model *m, model *base)
{
	int i;

	for (i = 0; i < base->np; i++)
		if (!base->par[i].frozen && base->par[i].kind != PAR_MASS)
			base->par[i].value = m->par[i].value;
}

void
diag_rebase(model *m, const model *base, const table *wt,
    const diag_options *o, double time_s, volatile sig_atomic_t *stop)
{
	model *t = malloc(sizeof *t);
	diag_fit df;
	int i;

	if (t == NULL)
		return;
	memcpy(t, m, sizeof *t);
	for (i = 0; i < base->np; i++)
		if (!base->par[i].frozen && base->par[i].kind != PAR_MASS)
			t->par[i].value = base->par[i].value;
	diag_refit(t, wt, o, o->max_iter, time_s, stop, &df);
	if (df.ok && df.rss < diag_chi2(m, wt, NULL, -1, NULL))
		memcpy(m, t, sizeof *m);
	free(t);
}

void
diag_mass_fresh_search(model *m, const model *base, const table *wt,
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
		    &err) == BD_OK && r.final_value < diag_chi2(m, wt, NULL,
		    -1, NULL))
			memcpy(m, t, sizeof *m);
	}
	free(t);
}
