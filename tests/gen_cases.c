/* gen_cases.c - six-channel tables with a hidden effect, drawn from truths
 * that biodyn's fits never start from, for the diagnose benchmark and
 * tests/diagnose_cases.test.
 *
 * usage: gen_cases make DIR EFFECT SEED [CONDITION]
 *        gen_cases chi2 DIR PARAMS
 *        gen_cases phase DIR SEED CHANNELS
 *
 * make: draws a passive diagonal truth for the paper's topology (every
 * diagonal K and C log-uniform within +-40 % of a physiological set, far
 * from the default start of 2e4 N/m and 200 N s/m; masses of eq. 24) and
 * one hidden effect:
 *   none
 *   segment     2-8 kg on one of the five segments, z and xy resonances
 *               drawn apart in 6-15 Hz, damping ratio 0.1-0.3
 *   mass        every mass times 1.25-1.4
 *   sensor      a resonance of 10-16 Hz (damping 0.05-0.2) on STHT x or y
 *   hysteretic  loss factors of 0.15-0.35 on every connection
 *   cushion     a cushion under the body, 6-12 Hz (damping ratio 0.3)
 *   coupling    a symmetric coupling of two axes in one connection:
 *               K[a,b] = K[b,a] and C[a,b] = C[b,a], 0.4-0.7 of the
 *               geometric mean of the two diagonal entries, either sign
 *               (refitted as a tied pair, constrain symmetric)
 *   rotation    the head or the spine pitching or rolling, its mode at
 *               1-3 Hz, with or without the head sensor's tilt
 * It evaluates the six responses at 40 frequencies from 0.5 to 20 Hz and
 * multiplies each by 1 + 0.03 N(0, 1).  Odd seeds write _sd columns (the
 * true 3 %), even seeds none.
 *
 * CONDITION (default: the above) changes the table as a lab's would be:
 * comma-separated key=value words,
 *   grid=lin|fine|third|sixth|log|wide|band25
 *               lin: the 40 above; fine: 0.25 Hz steps, 0.5-20 Hz (79);
 *               third, sixth: third- and sixth-octave centres
 *               10^(k/10) and 10^(k/20) from 0.5 to 20 Hz (17, 33); log:
 *               40 log-spaced from 0.5 to 20 Hz; wide: 0.5 Hz steps,
 *               0.5-30 Hz (60); band25: 0.5 Hz steps, 1-25 Hz (49)
 *   noise=PCT   relative noise sd in percent (0.1-20; default 3)
 *   corr=RHO    noise correlated along frequency: AR(1) with
 *               coefficient RHO in [0, 0.95] in each channel, the same
 *               marginal sd (default 0: independent)
 *   ch=all|stht|x|y|z
 *               the channels written: the six, STHT x, y, z, or STHT and
 *               APMS of one axis; the others are absent columns
 * A sensor resonance goes on STHT x or y when the table has both, else on
 * the one it has, else on STHT z; a mass case needs an APMS channel (with
 * STHT alone the base absorbs it: K and C scaled with the masses leave
 * STHT as it was).  The standard condition draws the same tables as
 * before conditions existed.
 *
 * Before it keeps an effect case it proves that the data can show the
 * effect: the base is refined from the truth without the effect, the
 * true extension is refined from the truth, both in noise units, and the
 * case is kept only when the extension wins by delta AICc and delta BIC
 * below -30.  The extension must also beat, by the same margins, the
 * base that a user's search finds from the default start (fit's
 * multi-start search, seed 1): a base refined from the truth can miss a
 * base that absorbs the effect, and no diagnosis can see an effect that
 * such a base hides.  Otherwise it draws again (the next sub-seed).  It writes
 * DIR/data.txt, DIR/truth.model and DIR/case.txt, whose lines name the
 * effect, its key values, the margins and chi2_base_truth, the chi2 in
 * noise units the base reaches when refined from the truth (and
 * chi2_base_global, what the global search of the base reached).
 *
 * chi2: prints the chi2 in noise units (true sd) of the paper's model
 * with the parameters in PARAMS against DIR's data.
 *
 * phase: draws a passive diagonal truth as make does, with no effect,
 * and writes the channels CHANNELS names (stht: STHT x, y, z; all: the
 * six) at the 40 frequencies with complex noise: each modulus times
 * 1 + 0.03 N(0, 1), each phase plus 0.03 N(0, 1) radians, so H is off
 * by some 3 % along and across.  DIR/phase.txt has the moduli and their
 * phases (<col>_phase, degrees), DIR/modulus.txt the same moduli alone,
 * DIR/truth.model the truth and DIR/mirror.model the truth with every C
 * negated: Z = K - i w C is the conjugate of the truth's, so are its
 * responses, and the mirror has the same moduli, the opposite phases and
 * every mode growing. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "extend.h"
#include "fit.h"
#include "model.h"
#include "modelfile.h"
#include "params.h"
#include "residual.h"
#include "response.h"
#include "table.h"

#define NF 40
#define NOISE 0.03
#define NF_MAX 128
#define MARGIN (-30.0)

#include "rng.h"

static double
between(double a, double b)
{
	return a + (b - a) * uniform();
}

/* The conditions of a table: its frequencies, its noise, whether the
 * noise is correlated along frequency, and its channels. */
typedef struct condition {
	char grid[8];
	double noise;		/* relative sd */
	double rho;		/* AR(1) coefficient along frequency */
	char chans[8];
	int has[CH_COUNT];	/* whether the table has channel ch */
	int n;
	double f[NF_MAX];	/* Hz */
} condition;

static condition cond;

/* Fills c->f and c->n for grid kind c->grid; returns 0, or -1 for an
 * unknown kind. */
static int
cond_grid(condition *c)
{
	int k, n = 0;

	if (strcmp(c->grid, "lin") == 0)
		for (k = 0; k < NF; k++)
			c->f[n++] = 0.5 + (20.0 - 0.5) * k / (NF - 1);
	else if (strcmp(c->grid, "fine") == 0)
		for (k = 0; k < 79; k++)
			c->f[n++] = 0.5 + 0.25 * k;
	else if (strcmp(c->grid, "third") == 0)
		for (k = -3; k <= 13; k++)
			c->f[n++] = pow(10.0, k / 10.0);
	else if (strcmp(c->grid, "sixth") == 0)
		for (k = -6; k <= 26; k++)
			c->f[n++] = pow(10.0, k / 20.0);
	else if (strcmp(c->grid, "log") == 0)
		for (k = 0; k < NF; k++)
			c->f[n++] = 0.5 * pow(40.0, k / (NF - 1.0));
	else if (strcmp(c->grid, "wide") == 0)
		for (k = 0; k < 60; k++)
			c->f[n++] = 0.5 + 0.5 * k;
	else if (strcmp(c->grid, "band25") == 0)
		for (k = 0; k < 49; k++)
			c->f[n++] = 1.0 + 0.5 * k;
	else
		return -1;
	c->n = n;
	return 0;
}

/* Fills c->has for channel set c->chans; returns 0, or -1 for an
 * unknown set. */
static int
cond_channels(condition *c)
{
	int ch, axis = -1;

	if (strlen(c->chans) == 1 && strchr("xyz", c->chans[0]) != NULL)
		axis = c->chans[0] - 'x';
	else if (strcmp(c->chans, "all") != 0 && strcmp(c->chans, "stht") != 0)
		return -1;
	for (ch = 0; ch < CH_COUNT; ch++)
		c->has[ch] = strcmp(c->chans, "all") == 0 ||
		    (strcmp(c->chans, "stht") == 0 && ch <= CH_STHT_Z) ||
		    (axis >= 0 && ch % 3 == axis);
	return 0;
}

/* Parses CONDITION s (NULL: the standard one) into c; returns 0, or -1
 * after a message on stderr. */
static int
cond_parse(const char *s, condition *c)
{
	char buf[256], *w, *save = NULL;

	memset(c, 0, sizeof *c);
	snprintf(c->grid, sizeof c->grid, "lin");
	snprintf(c->chans, sizeof c->chans, "all");
	c->noise = NOISE;
	snprintf(buf, sizeof buf, "%s", s != NULL ? s : "");
	for (w = strtok_r(buf, ",", &save); w != NULL;
	    w = strtok_r(NULL, ",", &save)) {
		char *v = strchr(w, '='), *end;
		double x;

		if (v == NULL)
			goto bad;
		*v++ = '\0';
		if (strcmp(w, "grid") == 0 && strlen(v) < sizeof c->grid)
			snprintf(c->grid, sizeof c->grid, "%s", v);
		else if (strcmp(w, "ch") == 0 && strlen(v) < sizeof c->chans)
			snprintf(c->chans, sizeof c->chans, "%s", v);
		else if (strcmp(w, "noise") == 0 || strcmp(w, "corr") == 0) {
			x = strtod(v, &end);
			if (*v == '\0' || *end != '\0')
				goto bad;
			if (w[0] == 'n' && x >= 0.1 && x <= 20.0)
				c->noise = x / 100.0;
			else if (w[0] == 'c' && x >= 0.0 && x <= 0.95)
				c->rho = x;
			else
				goto bad;
		} else
			goto bad;
	}
	if (cond_grid(c) == 0 && cond_channels(c) == 0)
		return 0;
bad:
	fprintf(stderr, "gen_cases: bad condition '%s' (grid=lin|fine|third|"
	    "sixth|log|wide|band25, noise=PCT, corr=RHO, ch=all|stht|x|y|z)\n",
	    s);
	return -1;
}

/* A table at the condition's frequencies with a value and an sd column
 * for each of its channels, or NULL. */
static table *
cond_table(const condition *c)
{
	table *t = table_alloc(c->n);
	int ch, k;

	if (t == NULL)
		return NULL;
	for (k = 0; k < c->n; k++)
		t->freq[k] = c->f[k];
	for (ch = 0; ch < CH_COUNT; ch++)
		if (c->has[ch] && table_add_column(t, ch, 1) != BD_OK) {
			table_free(t);
			return NULL;
		}
	return t;
}

/* The channel of a sensor resonance under the condition: STHT x or y
 * (drawn) when the table has both, else the one it has, else STHT z. */
static int
cond_sensor_channel(const condition *c)
{
	int ch = uniform() < 0.5 ? CH_STHT_X : CH_STHT_Y;

	if (c->has[ch])
		return ch;
	ch = ch == CH_STHT_X ? CH_STHT_Y : CH_STHT_X;
	return c->has[ch] ? ch : CH_STHT_Z;
}

/* Whether the condition's table has an APMS channel. */
static int
cond_has_apms(const condition *c)
{
	return c->has[CH_APMS_X] || c->has[CH_APMS_Y] || c->has[CH_APMS_Z];
}

/* Writes the condition's lines of case.txt. */
static void
cond_print(FILE *fp, const condition *c)
{
	fprintf(fp, "grid %s\nn_freq %d\nfreq_lo_hz %.4g\nfreq_hi_hz %.4g\n"
	    "noise_pct %.3g\ncorr %.3g\nchannels %s\n", c->grid, c->n, c->f[0],
	    c->f[c->n - 1], 100.0 * c->noise, c->rho, c->chans);
}

/* A physiological diagonal set per connection (x, y, z): stiffer along
 * z, softer towards the head, the backrest soft.  N/m and N s/m. */
static const double k_set[6][3] = {
	{ 5e4, 5e4, 1.5e5 }, { 3e4, 3e4, 8e4 }, { 4e4, 4e4, 1.2e5 },
	{ 1.5e4, 1.5e4, 3e4 }, { 2e4, 2e4, 1e4 }, { 1e4, 1e4, 4e4 }
};
static const double c_set[6][3] = {
	{ 800, 800, 1500 }, { 400, 400, 800 }, { 600, 600, 1200 },
	{ 200, 200, 300 }, { 300, 300, 200 }, { 100, 100, 200 }
};

static void
draw_base(model *m)
{
	int i, a;

	model_paper15(m);
	for (i = 0; i < m->nconn; i++)
		for (a = 0; a < 3; a++) {
			m->par[m->conn[i].k + 4 * a].value = k_set[i][a] *
			    exp(between(log(0.6), log(1.4)));
			m->par[m->conn[i].c + 4 * a].value = c_set[i][a] *
			    exp(between(log(0.6), log(1.4)));
		}
}

/* Frees the diagonal K and C of every connection of m (the base's
 * parameters) and nothing else; returns how many. */
static int
free_diagonal(model *m)
{
	int i, n = 0;

	for (i = 0; i < m->np; i++) {
		model_param *p = &m->par[i];
		int diag = (p->kind == PAR_K || p->kind == PAR_C) &&
		    p->row == p->col;

		p->frozen = !diag;
		n += diag;
	}
	return n;
}

typedef struct effect {
	char kind[16];
	char attach[16];
	double f_z, f_xy, mass, factor, zeta, eta, frac;
	int channel, conn, axes[2];
	int tilt;		/* rotation: the sensor's tilt counted */
	double h, h_sensor;	/* rotation: h.SEG and h.sensor, m */
	extend_result er;
} effect;

/* rotation: the head (connection 6) or the spine it hangs from
 * (connection 3) pitching or rolling, its mode on a fixed joint at 1-3
 * Hz, damping ratio 0.15-0.35, centre of mass 0.15-0.35 m above the
 * joint; the head's sensor 0-0.2 m above its joint, its tilt counted or
 * not. */
static int
apply_rotation(model *m, effect *e, bd_error *err)
{
	double g, in, mass;
	int rc, r, head = uniform() < 0.5;

	e->conn = head ? 5 : 2;
	e->axes[0] = uniform() < 0.5 ? ROT_PITCH : ROT_ROLL;
	e->f_z = between(1.0, 3.0);
	e->zeta = between(0.15, 0.35);
	e->h = between(0.15, 0.35);
	e->h_sensor = head ? between(0.0, 0.2) : 0.0;
	e->tilt = head && uniform() < 0.5;
	snprintf(e->attach, sizeof e->attach, "%s",
	    m->seg[m->conn[e->conn].to].name);
	rc = extend_rotation(m, e->conn, e->axes[0], e->f_z, e->h, e->h_sensor,
	    e->tilt, &e->er, err);
	if (rc != BD_OK)
		return rc;
	r = m->nrot - 1;
	mass = m->par[m->seg[m->rot[r].seg].mass].value;
	g = mass * MODEL_G * e->h;
	in = m->par[m->rot[r].inertia].value + mass * e->h * e->h;
	m->par[m->rot[r].cr].value = 2.0 * e->zeta * sqrt((m->par[
	    m->rot[r].kr].value - g) * in);
	return BD_OK;
}

/* Applies e (drawn here) to m; returns BD_OK or a status. */
static int
apply(model *m, effect *e, bd_error *err)
{
	static const char *const segs[] = { "thigh", "pelvis", "spine",
		"abdomen", "head" };
	int rc = BD_OK, seg;

	if (strcmp(e->kind, "none") == 0)
		return BD_OK;
	if (strcmp(e->kind, "segment") == 0) {
		double kz, kx;

		seg = (int)(uniform() * 5);
		snprintf(e->attach, sizeof e->attach, "%s", segs[seg]);
		e->mass = between(2.0, 8.0);
		e->f_z = between(6.0, 15.0);
		do
			e->f_xy = between(6.0, 15.0);
		while (fabs(e->f_xy - e->f_z) < 1.5);
		e->zeta = between(0.1, 0.3);
		kz = extend_segment_k(e->f_z, e->mass);
		kx = extend_segment_k(e->f_xy, e->mass);
		rc = extend_segment(m, seg, e->mass, kx, extend_segment_c(e->zeta,
		    kx, e->mass), "hidden", &e->er, err);
		if (rc == BD_OK) {
			model_conn *cn = &m->conn[e->er.conn];

			m->par[cn->k + 8].value = kz;
			m->par[cn->c + 8].value = extend_segment_c(e->zeta, kz,
			    e->mass);
		}
	} else if (strcmp(e->kind, "mass") == 0) {
		e->factor = between(1.25, 1.4);
		rc = extend_mass_scale(m, e->factor, &e->er, err);
		e->mass = model_total_mass(m, NULL);
	} else if (strcmp(e->kind, "sensor") == 0) {
		e->channel = cond_sensor_channel(&cond);
		e->f_z = between(10.0, 16.0);
		e->zeta = between(0.05, 0.2);
		rc = extend_sensor(m, e->channel, e->f_z, e->zeta, &e->er, err);
	} else if (strcmp(e->kind, "hysteretic") == 0) {
		e->eta = between(0.15, 0.35);
		rc = extend_hysteretic(m, NULL, 0, e->eta, &e->er, err);
	} else if (strcmp(e->kind, "cushion") == 0) {
		double mt = model_total_mass(m, NULL), k;

		e->f_z = between(6.0, 12.0);
		k = extend_segment_k(e->f_z, mt);
		rc = extend_cushion(m, k, extend_segment_c(0.3, k, mt), &e->er,
		    err);
	} else if (strcmp(e->kind, "coupling") == 0) {
		static const int pair[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
		int p;

		e->conn = (int)(uniform() * m->nconn);
		p = (int)(uniform() * 3);
		e->axes[0] = pair[p][0];
		e->axes[1] = pair[p][1];
		e->frac = between(0.4, 0.7) * (uniform() < 0.5 ? -1.0 : 1.0);
		rc = extend_coupling_pair(m, e->conn, e->axes[0], e->axes[1],
		    e->frac, &e->er, err);
	} else if (strcmp(e->kind, "rotation") == 0)
		rc = apply_rotation(m, e, err);
	else
		return bd_fail(err, BD_ERR_INVAL, "unknown effect %s", e->kind);
	return rc;
}

/* Refines m's free parameters against t in noise units; fills the chi2,
 * AICc and BIC (k = free + 1). */
static int
refit(model *m, const table *t, int extra, int constraint, double *chi2,
    double *aicc, double *bic)
{
	fit_options o = fit_default_options();
	fit_result r;
	bd_error err;
	int rc;

	o.objective = FIT_OBJ_WEIGHTED;
	o.constraint = constraint;
	o.refine.max_iter = 3000;
	o.refine.threads = 1;
	rc = fit_refine(m, t, NULL, &o, NULL, NULL, NULL, &r, &err);
	if (rc != BD_OK)
		return rc;
	*chi2 = r.final_value;
	*aicc = residual_aicc(r.final_value, r.nres, r.nvar + 1 + extra);
	*bic = residual_bic(r.final_value, r.nres, r.nvar + 1 + extra);
	return BD_OK;
}

/* The base as a user's fit finds it: the default diagonal start, the
 * default multi-start search (seed 1), in noise units.  Fills its chi2,
 * AICc and BIC.  A base refined from the truth can miss a better base
 * that absorbs the effect; this one is what diagnose compares with. */
static int
global_base(const table *t, double *chi2, double *aicc, double *bic)
{
	static model g;
	fit_options o = fit_default_options();
	fit_result r;
	bd_error err;
	int rc;

	model_paper15(&g);
	free_diagonal(&g);
	o.objective = FIT_OBJ_WEIGHTED;
	o.ga.seed = 1;
	rc = fit_run(&g, t, NULL, &o, NULL, NULL, NULL, &r, NULL, &err);
	if (rc != BD_OK)
		return rc;
	*chi2 = r.final_value;
	*aicc = residual_aicc(r.final_value, r.nres, r.nvar + 1);
	*bic = residual_bic(r.final_value, r.nres, r.nvar + 1);
	return BD_OK;
}

/* Evaluates m at t's frequencies and fills t's columns: each value
 * times 1 + e, e the condition's relative noise (an AR(1) sequence along
 * frequency when it is correlated), and its sd column the true sd. */
static int
fill(const model *m, table *t)
{
	static double out[CH_COUNT * NF_MAX];
	response_ws *ws = response_alloc(m, t->n);
	double rho = cond.rho, e = 0.0;
	int ch, k, rc, n = t->n;

	if (ws == NULL)
		return BD_ERR_NOMEM;
	rc = response_eval(m, NULL, t->freq, n, out, ws);
	response_free(ws);
	if (rc != BD_OK)
		return rc;
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < n && t->val[ch] != NULL; k++) {
			double y = out[ch * n + k];

			if (rho == 0.0 || k == 0)
				e = gauss();
			else
				e = rho * e + sqrt(1.0 - rho * rho) * gauss();
			t->val[ch][k] = y * (1.0 + cond.noise * e);
			t->sd[ch][k] = cond.noise * fabs(y);
		}
	return BD_OK;
}

static int
make_case(const char *dir, const char *kind, unsigned long seed)
{
	static model base, truth, b0, x0;
	table *t = cond_table(&cond), *w;
	effect e;
	bd_error err;
	double c0 = 0, a0 = 0, bb0 = 0, c1 = 0, a1 = 0, b1 = 0;
	double ct = 0, cg = HUGE_VAL, ag = 0, bg = 0;
	char path[4096];
	FILE *fp;
	int ch, tries, rc, i;

	if (t == NULL)
		return 1;
	if (strcmp(kind, "mass") == 0 && !cond_has_apms(&cond)) {
		fprintf(stderr, "gen_cases: a mass case needs an APMS channel\n");
		table_free(t);
		return 1;
	}
	for (tries = 0; tries < 50; tries++) {
		rng = (seed * 1000003ULL + (unsigned long)tries) *
		    2654435761ULL + 12345;
		for (i = 0; i < 4; i++)
			uniform();
		memset(&e, 0, sizeof e);
		snprintf(e.kind, sizeof e.kind, "%s", kind);
		e.channel = -1;
		draw_base(&base);
		memcpy(&truth, &base, sizeof truth);
		if ((rc = apply(&truth, &e, &err)) != BD_OK) {
			fprintf(stderr, "gen_cases: %s\n", err.msg);
			return 1;
		}
		if (fill(&truth, t) != BD_OK)
			continue;
		/* the base refined from the truth without the effect */
		memcpy(&b0, &base, sizeof b0);
		free_diagonal(&b0);
		if (refit(&b0, t, 0, FIT_FREE, &c0, &a0, &bb0) != BD_OK)
			continue;
		ct = c0;
		cg = HUGE_VAL;
		if (strcmp(kind, "none") == 0)
			break;
		/* the true extension refined from the truth */
		memcpy(&x0, &truth, sizeof x0);
		free_diagonal(&x0);
		for (i = 0; i < e.er.npar; i++)
			x0.par[e.er.par[i]].frozen = 0;
		/* a mass scale is one fitted number, though not a
		 * parameter */
		if (refit(&x0, t, strcmp(kind, "mass") == 0,
		    strcmp(kind, "coupling") == 0 ? FIT_SYMMETRIC : FIT_FREE,
		    &c1, &a1, &b1) != BD_OK)
			continue;
		if (!(a1 - a0 < MARGIN && b1 - bb0 < MARGIN))
			continue;
		/* and against the base a global search finds */
		if (global_base(t, &cg, &ag, &bg) != BD_OK)
			continue;
		if (cg < c0) {
			c0 = cg;
			a0 = ag;
			bb0 = bg;
		}
		if (a1 - a0 < MARGIN && b1 - bb0 < MARGIN)
			break;
	}
	if (tries == 50) {
		fprintf(stderr, "gen_cases: no detectable %s case in 50 draws\n",
		    kind);
		return 1;
	}
	/* even seeds: the table without sd columns */
	w = table_copy(t);
	if (w == NULL)
		return 1;
	if (seed % 2 == 0)
		for (ch = 0; ch < CH_COUNT; ch++) {
			free(w->sd[ch]);
			w->sd[ch] = NULL;
		}
	snprintf(path, sizeof path, "%s/data.txt", dir);
	if (table_write(path, w, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	/* the true sd, for the chi2 of a fit */
	snprintf(path, sizeof path, "%s/data_sd.txt", dir);
	if (table_write(path, t, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	snprintf(path, sizeof path, "%s/truth.model", dir);
	if (modelfile_write(&truth, path, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	snprintf(path, sizeof path, "%s/case.txt", dir);
	fp = fopen(path, "w");
	if (fp == NULL)
		return 1;
	fprintf(fp, "effect %s\nseed %lu\ndraws %d\nsd %s\n", kind, seed,
	    tries + 1, seed % 2 ? "yes" : "no");
	if (strcmp(kind, "segment") == 0)
		fprintf(fp, "attach %s\nmass_kg %.4g\nfreq_z_hz %.4g\n"
		    "freq_xy_hz %.4g\nzeta %.3g\n", e.attach, e.mass, e.f_z,
		    e.f_xy, e.zeta);
	else if (strcmp(kind, "mass") == 0)
		fprintf(fp, "factor %.4g\nmass_kg %.4g\n", e.factor, e.mass);
	else if (strcmp(kind, "sensor") == 0)
		fprintf(fp, "channel %s\nfreq_hz %.4g\nzeta %.3g\n",
		    channel_name(e.channel), e.f_z, e.zeta);
	else if (strcmp(kind, "hysteretic") == 0)
		fprintf(fp, "eta %.3g\n", e.eta);
	else if (strcmp(kind, "cushion") == 0)
		fprintf(fp, "freq_hz %.4g\n", e.f_z);
	else if (strcmp(kind, "coupling") == 0)
		fprintf(fp, "conn %d\naxes %c%c\nfrac %.3g\n", e.conn + 1,
		    axis_letter[e.axes[0]], axis_letter[e.axes[1]], e.frac);
	else if (strcmp(kind, "rotation") == 0)
		fprintf(fp, "segment %s\naxis %s\nfreq_hz %.4g\ntilt %s\n"
		    "conn %d\nzeta %.3g\nh %.3g\nh_sensor %.3g\n", e.attach,
		    rot_axis_name[e.axes[0]], e.f_z, e.tilt ? "yes" : "no",
		    e.conn + 1, e.zeta, e.h, e.h_sensor);
	cond_print(fp, &cond);
	fprintf(fp, "chi2_base_truth %.6g\n", ct);
	if (isfinite(cg))
		fprintf(fp, "chi2_base_global %.6g\n", cg);
	if (strcmp(kind, "none") != 0)
		fprintf(fp, "chi2_ext_truth %.6g\nmargin_aicc %.2f\n"
		    "margin_bic %.2f\n", c1, a1 - a0, b1 - bb0);
	fclose(fp);
	printf("%s seed %lu: chi2 base %.1f", kind, seed, c0);
	if (strcmp(kind, "none") != 0)
		printf(", extension %.1f, dAICc %.1f, dBIC %.1f", c1, a1 - a0,
		    b1 - bb0);
	printf("\n");
	table_free(t);
	table_free(w);
	return 0;
}

static int
chi2_of(const char *dir, const char *params)
{
	static model m;
	static double out[CH_COUNT * NF_MAX];
	table *t;
	response_ws *ws;
	bd_error err;
	char path[4096];
	double c2 = 0.0;
	int ch, k;

	snprintf(path, sizeof path, "%s/data_sd.txt", dir);
	if (table_read(path, &t, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	if (t->n > NF_MAX) {
		fprintf(stderr, "%s: more than %d rows\n", path, NF_MAX);
		return 1;
	}
	model_paper15(&m);
	if (params_read(&m, params, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	ws = response_alloc(&m, t->n);
	if (ws == NULL || response_eval(&m, NULL, t->freq, t->n, out, ws) !=
	    BD_OK) {
		fprintf(stderr, "gen_cases: cannot evaluate %s\n", params);
		return 1;
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < t->n && t->val[ch] != NULL; k++) {
			double z = (t->val[ch][k] - out[ch * t->n + k]) /
			    t->sd[ch][k];
			c2 += z * z;
		}
	printf("%.6g\n", c2);
	response_free(ws);
	table_free(t);
	return 0;
}

static int
phase_case(const char *dir, unsigned long seed, const char *channels)
{
	static model truth;
	static double out[CH_COUNT * NF], ph[CH_COUNT * NF];
	table *t = table_alloc(NF);
	response_ws *ws;
	bd_error err;
	double f[NF];
	char path[4096];
	int k, ch, rc, nch = strcmp(channels, "all") == 0 ? CH_COUNT : 3;

	if (t == NULL || (nch == 3 && strcmp(channels, "stht") != 0)) {
		fprintf(stderr, "gen_cases: channels are stht or all\n");
		table_free(t);
		return 2;
	}
	rng = seed * 0x9e3779b97f4a7c15ULL + 7;
	draw_base(&truth);
	for (k = 0; k < NF; k++)
		t->freq[k] = f[k] = 0.5 + (20.0 - 0.5) * k / (NF - 1);
	ws = response_alloc(&truth, NF);
	rc = ws ? response_phase(&truth, NULL, f, NF, out, ph, ws) :
	    BD_ERR_NOMEM;
	response_free(ws);
	for (ch = 0; ch < nch && rc == BD_OK; ch++) {
		table_add_column(t, ch, 0);
		table_add_phase(t, ch, 0);
		for (k = 0; k < NF; k++) {
			t->val[ch][k] = out[ch * NF + k] * (1.0 + NOISE * gauss());
			t->ph[ch][k] = (ph[ch * NF + k] + NOISE * gauss()) *
			    180.0 / M_PI;
		}
	}
	snprintf(path, sizeof path, "%s/phase.txt", dir);
	if (rc == BD_OK)
		rc = table_write(path, t, &err);
	for (ch = 0; ch < nch && rc == BD_OK; ch++) {
		free(t->ph[ch]);
		t->ph[ch] = NULL;
	}
	snprintf(path, sizeof path, "%s/modulus.txt", dir);
	if (rc == BD_OK)
		rc = table_write(path, t, &err);
	snprintf(path, sizeof path, "%s/truth.model", dir);
	if (rc == BD_OK)
		rc = modelfile_write(&truth, path, &err);
	for (k = 0; k < truth.np; k++)
		if (truth.par[k].kind == PAR_C) {
			/* 0 - x: no -0 in the file */
			truth.par[k].value = 0.0 - truth.par[k].value;
			truth.par[k].lo = -truth.par[k].hi;
		}
	snprintf(path, sizeof path, "%s/mirror.model", dir);
	if (rc == BD_OK)
		rc = modelfile_write(&truth, path, &err);
	table_free(t);
	if (rc != BD_OK)
		fprintf(stderr, "gen_cases: %s\n", err.msg);
	return rc == BD_OK ? 0 : 1;
}

int
main(int argc, char **argv)
{
	if ((argc == 5 || argc == 6) && strcmp(argv[1], "make") == 0) {
		if (cond_parse(argc == 6 ? argv[5] : NULL, &cond) != 0)
			return 2;
		return make_case(argv[2], argv[3], strtoul(argv[4], NULL, 10));
	}
	if (argc == 4 && strcmp(argv[1], "chi2") == 0)
		return chi2_of(argv[2], argv[3]);
	if (argc == 5 && strcmp(argv[1], "phase") == 0)
		return phase_case(argv[2], strtoul(argv[3], NULL, 10), argv[4]);
	fprintf(stderr, "usage: gen_cases make DIR EFFECT SEED [CONDITION]\n"
	    "       gen_cases chi2 DIR PARAMS\n"
	    "       gen_cases phase DIR SEED CHANNELS\n");
	return 2;
}
