/* unit_diagnose.c - diagnosis on a small table built here: the paper's
 * topology with distinct diagonal K and C, a 14 Hz sensor resonance
 * hidden on stht_z, 3 % seeded noise on two channels. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "diagnose.h"
#include "extend.h"
#include "model.h"
#include "response.h"
#include "table.h"
#include "tap.h"

#define NF 30
#define NOISE 0.03

#include "rng.h"

/* The base: diagonal K and C, masses frozen, the diagonals of the first
 * and last connections free. */
static void
base_model(model *m)
{
	int i, a, j;

	model_paper15(m);
	for (j = 0; j < m->np; j++)
		m->par[j].frozen = 1;
	for (i = 0; i < m->nconn; i++)
		for (a = 0; a < 3; a++) {
			model_param *k = &m->par[m->conn[i].k + 4 * a];
			model_param *c = &m->par[m->conn[i].c + 4 * a];

			k->value = 2e4 * (1.0 + 0.3 * i) * (a == AX_Z ? 3.0 :
			    1.0);
			c->value = 150.0 + 40.0 * i;
			k->frozen = c->frozen = i != 0 && i != m->nconn - 1;
		}
}

/* stht_z and apms_z of the base with a sensor resonance on stht_z, times
 * 1 + 0.03 N(0, 1). */
static table *
hidden_table(const model *base)
{
	static const int chans[] = { CH_STHT_Z, CH_APMS_Z };
	static model m;
	double f[NF], out[CH_COUNT * NF];
	extend_result er;
	bd_error err;
	response_ws *ws;
	table *t;
	int i, k;

	memcpy(&m, base, sizeof m);
	if (extend_sensor(&m, CH_STHT_Z, 14.0, 0.15, &er, &err) != BD_OK)
		return NULL;
	for (k = 0; k < NF; k++)
		f[k] = 0.5 + (20.0 - 0.5) * k / (NF - 1);
	ws = response_alloc(&m, NF);
	t = table_alloc(NF);
	if (ws == NULL || t == NULL ||
	    response_eval(&m, NULL, f, NF, out, ws) != BD_OK) {
		response_free(ws);
		table_free(t);
		return NULL;
	}
	memcpy(t->freq, f, sizeof f);
	rng = 3;
	for (i = 0; i < 2; i++) {
		table_add_column(t, chans[i], 0);
		for (k = 0; k < NF; k++)
			t->val[chans[i]][k] = out[chans[i] * NF + k] *
			    (1.0 + NOISE * gauss());
	}
	response_free(ws);
	return t;
}

/* Quick options: a fixed number of rounds, few starts, short refits. */
static diag_options
quick_options(void)
{
	diag_options o = diag_default_options();

	o.kinds = 1u << EXT_SENSOR_RESONANCE;
	o.rounds = 1;
	o.base_starts = 2;
	o.max_iter = 100;
	o.start_iter = 40;
	o.threads = 2;
	return o;
}

/* A base with nothing free cannot be refitted: the message says so and
 * carries the refit's own reason after it, whole. */
static void
test_base_error(const model *base, const table *t)
{
	static model m;
	diag_options o = quick_options();
	diag_report rep;
	bd_error err;
	int i, rc;

	memcpy(&m, base, sizeof m);
	for (i = 0; i < m.np; i++)
		m.par[i].frozen = 1;
	rc = diag_run(&m, t, &o, NULL, NULL, NULL, &rep, &err);
	tap_ok(rc == BD_ERR_INVAL, "nothing free: diag_run fails (%d)", rc);
	tap_ok(strcmp(err.msg, "diagnose: the base model could not be "
	    "refitted: no free parameters (see 'thaw')") == 0,
	    "nothing free: the whole message (%s)", err.msg);
	tap_ok(rep.base_model == NULL && rep.ncand == 0,
	    "nothing free: the report holds nothing");
}

/* The stages one by one, with the rounds fixed so that nothing depends
 * on the machine's speed. */
static void
test_stages(const model *base, const table *t)
{
	diag_options o = quick_options();
	diag_work *w = diag_alloc(&o);
	const diag_report *p;
	diag_report rep, again;
	bd_error err;
	double before[DIAG_MAX_CAND];
	int i, n, rc, kept = 1, ran = 1;

	if (!tap_ok(w != NULL, "diag_alloc"))
		return;
	rc = diag_init(w, base, t, &err);
	p = diag_partial(w);
	n = diag_ncand(w);
	tap_ok(rc == BD_OK, "init: BD_OK (%d)", rc);
	tap_ok(p->ch[CH_STHT_Z].have && p->ch[CH_APMS_Z].have &&
	    !p->ch[CH_STHT_X].have, "init: the two measured channels analysed");
	tap_ok(p->noise_c[CH_STHT_Z] > 0.01 && p->noise_c[CH_STHT_Z] < 0.06 &&
	    p->noise_c[CH_APMS_Z] > 0.01 && p->noise_c[CH_APMS_Z] < 0.06,
	    "init: the noise estimated, 1 to 6 %% (%.3g, %.3g)",
	    p->noise_c[CH_STHT_Z], p->noise_c[CH_APMS_Z]);
	tap_ok(p->base.ok && p->base.n == 2 * NF && p->base.k == 13,
	    "init: the base refitted (n %d, k %d)", p->base.n, p->base.k);
	tap_ok(n == 2, "init: a sensor candidate for each channel (%d)", n);
	for (i = 0; i < n; i++) {
		before[i] = diag_cand_best(w, i);
		ran &= isfinite(before[i]);
	}
	tap_ok(n > 0 && ran, "init: every candidate's fixed starts ran");

	rc = diag_iterate(w, &err);
	tap_ok(rc == BD_OK && p->rounds == 1, "iterate: a round ran (%d)", rc);
	for (i = 0; i < n; i++)
		kept &= diag_cand_best(w, i) <= before[i];
	tap_ok(kept, "iterate: each candidate improved or kept its best");
	rc = diag_iterate(w, &err);
	tap_ok(rc == DIAG_DONE && p->rounds == 1,
	    "iterate: done after rounds=1 (%d)", rc);

	rc = diag_finish(w, &rep, &err);
	tap_ok(rc == BD_OK, "finish: BD_OK (%d)", rc);
	tap_ok(rep.ncand == 2 && rep.base_model != NULL,
	    "finish: the report holds the base and both candidates");
	if (tap_ok(rep.verdict >= 0, "finish: a verdict")) {
		const diag_candidate *c = &rep.cand[rep.verdict];

		tap_ok(c->kind == EXT_SENSOR_RESONANCE &&
		    c->channel == CH_STHT_Z, "finish: the sensor on stht_z "
		    "(%s)", c->label);
		tap_ok(fabs(c->freq_hz - 14.0) < 1.5, "finish: at 14 Hz (%.3g)",
		    c->freq_hz);
		tap_ok(c->daicc < o.aicc_max && c->daicc == c->fit.aicc -
		    rep.base.aicc, "finish: its dAICc %.2f, candidate minus "
		    "base", c->daicc);
	}
	diag_report_free(&rep);
	tap_ok(diag_iterate(w, &err) == BD_ERR_INVAL &&
	    diag_finish(w, &again, &err) == BD_ERR_INVAL &&
	    again.base_model == NULL && again.ncand == 0,
	    "after finish: nothing more to run, nothing in a second report");
	diag_free(w);
}

/* Sets candidate i of rep to made-up scores. */
static void
score(diag_report *rep, int i, int kind, int where, double daicc,
    double cv_gain)
{
	diag_candidate *c = &rep->cand[i];

	memset(c, 0, sizeof *c);
	c->kind = kind;
	c->channel = c->conn = c->attach = -1;
	if (kind == EXT_SENSOR_RESONANCE)
		c->channel = where;
	else if (kind == EXT_AXIS_COUPLING) {
		c->conn = where;
		c->axes[0] = AX_X;
		c->axes[1] = AX_Z;
	} else if (kind == EXT_MISSING_SEGMENT)
		c->attach = where;
	c->fit.ok = 1;
	c->daicc = daicc;
	c->dbic = daicc + 5.0;
	c->cv_gain = cv_gain;
	if (i >= rep->ncand)
		rep->ncand = i + 1;
}

/* A held-out gain that the noise makes small: bench-diagnose's mass 1
 * under 5 % noise (base chi2 283 and held-out chi2 317.1; the scale
 * gains 68.6 fitted and 20.6 held out, a CV gain of 0.065).  It is
 * named by the share it keeps, not by its CV gain; one that keeps a
 * tenth of its gain is not. */
static void
test_decide_share(void)
{
	static diag_report r;
	diag_report *rep = &r;
	diag_options o = diag_default_options();
	diag_candidate *c;

	memset(rep, 0, sizeof *rep);
	rep->base.rss = 283.0;
	rep->base.cv_err = 317.1;
	score(rep, 0, EXT_MASS_MISMATCH, -1, -63.85, 0.0);
	c = &rep->cand[0];
	c->dbic = -61.19;
	c->fit.rss = 283.0 - 68.55;
	c->fit.cv_err = 317.1 - 20.6;
	c->cv_gain = 1.0 - c->fit.cv_err / rep->base.cv_err;
	diag_decide(rep, &o);
	tap_ok(rep->verdict == 0 && c->significant, "a CV gain of %.3f that "
	    "keeps 0.30 of the fitted gain: named", c->cv_gain);
	o.cv_share = 0.5;
	diag_decide(rep, &o);
	tap_ok(rep->verdict < 0 && !c->significant, "cv_share=0.5: not "
	    "named (verdict %d)", rep->verdict);
	o.cv_share = 0.25;
	c->fit.cv_err = 317.1 - 6.9;
	c->cv_gain = 1.0 - c->fit.cv_err / rep->base.cv_err;
	diag_decide(rep, &o);
	tap_ok(rep->verdict < 0 && !c->significant, "a tenth of the fitted "
	    "gain held out: not named (verdict %d)", rep->verdict);
	c->fit.cv_err = HUGE_VAL;
	c->cv_gain = -HUGE_VAL;
	diag_decide(rep, &o);
	tap_ok(rep->verdict < 0, "a held-out refit that failed: not named");
}

/* The decision on made-up scores: near-equals in AICc are said and told
 * apart by their held-out gain. */
static void
test_decide(void)
{
	static diag_report rep;
	diag_options o = diag_default_options();

	/* the case: a sensor on apms_z 0.7 units ahead of the true
	 * one on stht_z, whose held-out gain is better */
	memset(&rep, 0, sizeof rep);
	score(&rep, 0, EXT_SENSOR_RESONANCE, CH_APMS_Z, -97.41, 0.137);
	score(&rep, 1, EXT_SENSOR_RESONANCE, CH_STHT_Z, -96.68, 0.155);
	score(&rep, 2, EXT_MISSING_SEGMENT, 0, -40.0, 0.2);
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 1 && rep.over == 0 && rep.alt == 0 &&
	    rep.tie < 0, "a near tie between channels: the better held-out "
	    "gain wins, and the other channel is said (verdict %d, alt %d)",
	    rep.verdict, rep.alt);
	/* far apart: the lowest dAICc wins, no rival said */
	rep.cand[1].daicc = -80.0;
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 0 && rep.over < 0 && rep.alt < 0 &&
	    rep.tie < 0, "17 units apart: the lowest dAICc, no rival said");
	/* a coupling in another connection, and another kind, near */
	memset(&rep, 0, sizeof rep);
	score(&rep, 0, EXT_AXIS_COUPLING, 5, -120.0, 0.30);
	score(&rep, 1, EXT_AXIS_COUPLING, 3, -118.5, 0.25);
	score(&rep, 2, EXT_MISSING_SEGMENT, 3, -117.0, 0.28);
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 0 && rep.alt == 1 && rep.tie == 2 &&
	    rep.over < 0, "another connection and another kind, both near, "
	    "both said (alt %d, tie %d)", rep.alt, rep.tie);
	/* an insignificant rival (its held-out gain below cv) never wins */
	rep.cand[1].cv_gain = 0.05;
	rep.cand[1].daicc = -121.0;
	rep.cand[2].cv_gain = 0.9;
	rep.cand[2].dbic = -5.0;
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 0 && rep.tie < 0,
	    "a rival that is not significant is not chosen (verdict %d)",
	    rep.verdict);
	/* near-equals of different sizes (bench-diagnose's mass:1): a mass
	 * scale (1 parameter) and a segment (7) with a better held-out
	 * gain; the lower BIC, the scale's, wins either way round */
	memset(&rep, 0, sizeof rep);
	score(&rep, 0, EXT_MISSING_SEGMENT, 0, -157.47, 0.354);
	rep.cand[0].dbic = -139.50;
	rep.cand[0].fit.k = 44;
	score(&rep, 1, EXT_MASS_MISMATCH, -1, -159.80, 0.317);
	rep.cand[1].dbic = -157.14;
	rep.cand[1].fit.k = 38;
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 1 && rep.over < 0 && rep.tie == 0,
	    "a mass scale beside a segment that fits as well: the scale, the "
	    "segment said (verdict %d, tie %d)", rep.verdict, rep.tie);
	rep.cand[0].daicc = -160.5;
	rep.cand[0].dbic = -142.5;
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 1 && rep.over == 0 && rep.tie == 0,
	    "... also when the segment's AICc is 0.7 lower (verdict %d, over "
	    "%d)", rep.verdict, rep.over);
	/* of different sizes, far apart: the lower AICc */
	rep.cand[0].daicc = -170.0;
	diag_decide(&rep, &o);
	tap_ok(rep.verdict == 0 && rep.over < 0, "10 units apart: the "
	    "segment (verdict %d)", rep.verdict);
}

int
main(void)
{
	static model base;
	table *t;

	base_model(&base);
	t = hidden_table(&base);
	if (!tap_ok(t != NULL, "the table is built"))
		return tap_done();
	test_decide();
	test_decide_share();
	test_base_error(&base, t);
	test_stages(&base, t);
	table_free(t);
	return tap_done();
}
