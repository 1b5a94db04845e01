/* diag_decide.c - the verdict from a diagnosis's scored candidates
 * (diag_decide in diagnose.h): which are significant, which one is
 * named, and the near-equals said beside it. */
#include <math.h>

#include "diagnose.h"

/* Whether b is a as a cause elsewhere: the same kind on another
 * channel, or in another connection or axis pair. */
static int
elsewhere(const diag_candidate *a, const diag_candidate *b)
{
	if (a->kind != b->kind)
		return 0;
	if (a->kind == EXT_SENSOR_RESONANCE)
		return a->channel != b->channel;
	if (a->kind == EXT_AXIS_COUPLING)
		return a->conn != b->conn || a->axes[0] != b->axes[0] ||
		    a->axes[1] != b->axes[1];
	if (a->kind == EXT_ROTATION)
		return a->attach != b->attach || a->axis != b->axis ||
		    a->tilt != b->tilt;
	return 0;
}

/* The candidate of lowest dAICc among those that pass ok and lie within
 * tie of v (any, when v < 0), other than v; -1 if none. */
static int
nearest(const diag_report *rep, int v, double tie,
    int (*ok)(const diag_report *, int, int))
{
	int i, best = -1;

	for (i = 0; i < rep->ncand; i++)
		if (i != v && ok(rep, v, i) && (v < 0 ||
		    fabs(rep->cand[i].daicc - rep->cand[v].daicc) < tie) &&
		    (best < 0 || rep->cand[i].daicc < rep->cand[best].daicc))
			best = i;
	return best;
}

static int
is_significant(const diag_report *rep, int v, int i)
{
	(void)v;
	return rep->cand[i].significant;
}

static int
other_kind(const diag_report *rep, int v, int i)
{
	return rep->cand[i].significant &&
	    rep->cand[i].kind != rep->cand[v].kind;
}

static int
other_attach(const diag_report *rep, int v, int i)
{
	return rep->cand[i].fit.ok &&
	    rep->cand[i].kind == EXT_MISSING_SEGMENT &&
	    rep->cand[v].kind == EXT_MISSING_SEGMENT;
}

static int
other_place(const diag_report *rep, int v, int i)
{
	return rep->cand[i].fit.ok &&
	    elsewhere(&rep->cand[v], &rep->cand[i]);
}

/* Whether c predicts held-out frequencies well enough to be named: its
 * CV gain above cv_min, or its held-out chi2 gain (noise units) above
 * 0 and at least cv_share of its in-sample chi2 gain.  Under 5 % noise
 * a proven mass scale (dAICc -64) gains 0.065 of the base's held-out
 * chi2, since the noise's share of that chi2 grows with the noise; it
 * keeps 0.30 of its in-sample gain, which does not fall so. */
static int
cv_passes(const diag_report *rep, const diag_candidate *c,
    const diag_options *o)
{
	double in = rep->base.rss - c->fit.rss;
	double out = rep->base.cv_err - c->fit.cv_err;

	if (c->cv_gain > o->cv_min)
		return 1;
	return out > 0.0 && out >= o->cv_share * in;
}

/* Whether near-equal a beats b: of the same size, by the better
 * held-out gain; of different sizes, by the lower BIC, which for
 * near-equal AICc is the one with fewer parameters unless it fits
 * clearly worse (diagnose.h). */
static int
tie_beats(const diag_candidate *a, const diag_candidate *b)
{
	if (a->fit.k == b->fit.k)
		return a->cv_gain > b->cv_gain;
	return a->dbic < b->dbic;
}

void
diag_decide(diag_report *rep, const diag_options *o)
{
	int i, low;

	rep->verdict = rep->tie = rep->where = rep->alt = rep->over = -1;
	for (i = 0; i < rep->ncand; i++) {
		diag_candidate *c = &rep->cand[i];

		c->significant = c->fit.ok && c->daicc < o->aicc_max &&
		    c->dbic < o->bic_max && cv_passes(rep, c, o);
	}
	if ((low = nearest(rep, -1, 0.0, is_significant)) < 0)
		return;
	rep->verdict = low;
	for (i = 0; i < rep->ncand; i++)
		if (rep->cand[i].significant && rep->cand[i].daicc <
		    rep->cand[low].daicc + o->tie_aicc &&
		    tie_beats(&rep->cand[i], &rep->cand[rep->verdict]))
			rep->verdict = i;
	if (rep->verdict != low)
		rep->over = low;
	rep->where = nearest(rep, rep->verdict, o->tie_aicc, other_attach);
	rep->alt = nearest(rep, rep->verdict, o->tie_aicc, other_place);
	rep->tie = nearest(rep, rep->verdict, o->tie_aicc, other_kind);
}
