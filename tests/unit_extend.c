/* unit_extend.c - model extensions on the paper's 15-DoF model. */
#include <math.h>
#include <string.h>

#include "extend.h"
#include "model.h"
#include "response.h"
#include "tap.h"

static model m, before;
static extend_result res;

static void
fresh(void)
{
	model_paper15(&m);
}

/* Takes a byte copy of m to compare with after a failing call. */
static void
snap(void)
{
	memcpy(&before, &m, sizeof m);
}

static int
unchanged(void)
{
	return memcmp(&before, &m, sizeof m) == 0;
}

static const char *
name(int p)
{
	static char buf[64];

	return model_param_name(&m, p, buf, sizeof buf);
}

/* 1 when the result lists exactly the parameters named in names. */
static int
lists(const char *const *names, int n)
{
	int i, j, ok = res.npar == n;

	for (i = 0; ok && i < n; i++) {
		int p = model_param_find(&m, names[i]);
		for (j = 0; j < res.npar && res.par[j] != p; j++)
			;
		ok = p >= 0 && j < res.npar;
	}
	for (i = 1; ok && i < res.npar; i++)
		ok = res.par[i - 1] < res.par[i];
	return ok;
}

static const model_param *
par(const char *pname)
{
	int p = model_param_find(&m, pname);

	return p >= 0 ? &m.par[p] : NULL;
}

/* 1 when parameter pname exists, is free, and has this value and bounds. */
static int
free_at(const char *pname, double value, double lo, double hi)
{
	const model_param *q = par(pname);

	return q && !q->frozen && q->value == value && q->lo == lo &&
	    q->hi == hi;
}

static void
test_segment(void)
{
	static const char *const added[7] = {
		"m.arms", "K7[x,x]", "K7[y,y]", "K7[z,z]",
		"C7[x,x]", "C7[y,y]", "C7[z,z]"
	};
	double k = extend_segment_k(8.0, 3.0), c = extend_segment_c(0.2, k, 3.0);
	const model_param *q;
	int np;

	/* 1 kg at 1 Hz: k = (2 pi)^2 = 39.47841760435743 N/m */
	tap_close(extend_segment_k(1.0, 1.0), 39.47841760435743, 1e-12,
	    "k of 1 kg at 1 Hz is 4 pi^2");
	tap_close(extend_segment_hz(39.47841760435743 * 4.0, 1.0), 2.0, 1e-12,
	    "four times the stiffness doubles the frequency");
	tap_close(extend_segment_hz(k, 3.0), 8.0, 1e-12, "frequency round trip");
	tap_close(extend_segment_c(0.5, 4.0, 1.0), 2.0, 1e-12,
	    "c = 2 zeta sqrt(k m)");
	tap_close(extend_segment_hz(0.0, 2.0), 0.0, 0.0, "a mass on no spring "
	    "resonates at 0 Hz, not nan");
	tap_ok(isnan(extend_segment_hz(-1.0, 1.0)), "negative k has no "
	    "frequency");

	fresh();
	np = m.np;
	tap_ok(extend_segment(&m, 2, 3.0, k, c, "arms", &res, NULL) == BD_OK,
	    "segment on the spine");
	tap_ok(m.nseg == 6 && m.nconn == 7 && m.np == np + 19,
	    "one segment, one connection, 19 parameters more");
	tap_ok(m.conn[6].from == 2 && m.conn[6].to == 5 && res.conn == 6 &&
	    res.segment == 5, "new connection joins spine to the new segment");
	tap_ok(lists(added, 7), "result lists the mass and six diagonals");
	tap_ok(free_at("K7[y,y]", k, 0.0, MODEL_K_MAX),
	    "K diagonal free at k, non-negative, within the default bound");
	q = par("C7[z,z]");
	tap_ok(q && q->value == c && !q->frozen, "C diagonal free at c");
	q = par("K7[x,z]");
	tap_ok(q && q->value == 0.0 && q->frozen, "K off-diagonal frozen at 0");
	q = par("C7[y,x]");
	tap_ok(q && q->value == 0.0 && q->frozen, "C off-diagonal frozen at 0");
	q = par("m.arms");
	tap_ok(q && q->value == 3.0 && !q->frozen && fabs(q->lo - 0.9) < 1e-12 &&
	    fabs(q->hi - 9.0) < 1e-12, "mass free in [0.3 m, 3 m]");
	tap_close(res.total_mass, 55.564 + 3.0, 1e-12, "total mass reported");
	tap_ok(m.nforce == 1, "a segment on the spine adds no force path");

	fresh();
	tap_ok(extend_segment(&m, MODEL_SEAT, 2.0, k, c, NULL, &res, NULL) ==
	    BD_OK && strcmp(m.seg[5].name, "extra6") == 0,
	    "unnamed segment on the seat is extra6");
	tap_ok(m.nforce == 2 && m.force[1] == 6,
	    "a seat-pan connection is a force path");

	fresh();
	snap();
	tap_ok(extend_segment(&m, 7, 3.0, k, c, "arms", &res, NULL) < 0 &&
	    unchanged(), "unknown attach node refused, model unchanged");
	tap_ok(extend_segment(&m, -5, 3.0, k, c, "arms", &res, NULL) < 0 &&
	    unchanged(), "bad base node refused, model unchanged");
	tap_ok(extend_segment(&m, 2, 3.0, k, c, "head", &res, NULL) < 0 &&
	    unchanged(), "duplicate name refused, model unchanged");
	tap_ok(extend_segment(&m, 2, 3.0, -k, c, "arms", &res, NULL) < 0 &&
	    unchanged(), "negative stiffness refused, model unchanged");
	tap_ok(extend_segment(&m, 2, 0.0, k, c, "arms", &res, NULL) < 0 &&
	    unchanged(), "zero mass refused, model unchanged");
}

static void
test_masses(void)
{
	static const char *const masses[5] = {
		"m.thigh", "m.pelvis", "m.spine", "m.abdomen", "m.head"
	};
	static const double mass[5] = { 13.416, 8.66, 19.971, 8.28, 5.237 };
	int i, ok = 1, np;

	fresh();
	np = m.np;
	tap_ok(extend_mass_scale(&m, 1.12, &res, NULL) == BD_OK && res.npar == 0
	    && m.np == np, "mass scale adds no parameter");
	for (i = 0; i < 5; i++)
		ok &= fabs(par(masses[i])->value - 1.12 * mass[i]) < 1e-12;
	tap_ok(ok, "every mass times 1.12");
	tap_close(res.total_mass, 1.12 * 55.564, 1e-12, "total mass scaled");
	snap();
	tap_ok(extend_mass_scale(&m, 0.0, &res, NULL) < 0 && unchanged(),
	    "zero factor refused, model unchanged");

	/* the similar scale: STHT as it was, APMS times the factor */
	{
		static double y0[CH_COUNT * 8], y1[CH_COUNT * 8];
		double f[8];
		response_ws *ws;
		int k, ch, same = 1, scaled = 1;

		fresh();
		for (i = 0; i < m.np; i++)
			if (m.par[i].kind == PAR_K || m.par[i].kind == PAR_C)
				m.par[i].value *= 1.0 + 0.1 * (i % 7);
		for (k = 0; k < 8; k++)
			f[k] = 0.5 + 2.5 * k;
		ws = response_alloc(&m, 8);
		tap_ok(ws && response_eval(&m, NULL, f, 8, y0, ws) == BD_OK &&
		    extend_mass_similar(&m, 1.3, &res, NULL) == BD_OK &&
		    response_eval(&m, NULL, f, 8, y1, ws) == BD_OK,
		    "similar mass scale evaluates");
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; k < 8; k++) {
				double a = y0[ch * 8 + k], b = y1[ch * 8 + k];

				if (ch < CH_APMS_X)
					same &= fabs(b / a - 1.0) < 1e-12;
				else
					scaled &= fabs(b / (1.3 * a) - 1.0) < 1e-12;
			}
		tap_ok(same, "similar mass scale leaves every STHT as it was");
		tap_ok(scaled, "similar mass scale multiplies every APMS by 1.3");
		tap_close(res.total_mass, 1.3 * 55.564, 1e-12,
		    "similar mass scale: total mass scaled");
		m.par[m.conn[2].k].frozen = 1;
		m.par[m.conn[2].c + 8].frozen = 1;
		snap();
		extend_mass_similar(&m, 1.1, &res, NULL);
		tap_ok(m.par[m.conn[2].k].value == before.par[m.conn[2].k].value
		    && m.par[m.conn[2].c + 8].value ==
		    before.par[m.conn[2].c + 8].value &&
		    fabs(m.par[m.conn[2].k + 4].value / (1.1 *
		    before.par[m.conn[2].k + 4].value) - 1.0) < 1e-12,
		    "similar mass scale leaves frozen entries as they were");
		response_free(ws);
	}

	fresh();
	for (i = 0; i < 5; i++)
		m.par[m.seg[i].mass].frozen = 1;
	tap_ok(extend_free_masses(&m, &res, NULL) == BD_OK && lists(masses, 5),
	    "free masses lists the five masses");
	ok = 1;
	for (i = 0; i < 5; i++) {
		const model_param *q = par(masses[i]);
		ok &= !q->frozen && fabs(q->lo - 0.3 * mass[i]) < 1e-12 &&
		    fabs(q->hi - 3.0 * mass[i]) < 1e-12;
	}
	tap_ok(ok, "masses thawed with bounds [0.3 m, 3 m]");
	tap_close(res.total_mass, 55.564, 1e-12, "total mass unchanged");
}

static void
test_sensor(void)
{
	static const char *const added[2] = {
		"sensor.stht_z.f", "sensor.stht_z.zeta"
	};
	int np;

	fresh();
	np = m.np;
	tap_ok(extend_sensor(&m, CH_STHT_Z, 12.0, 0.1, &res, NULL) == BD_OK &&
	    m.np == np + 2 && lists(added, 2), "sensor on stht_z: two "
	    "parameters");
	tap_ok(free_at("sensor.stht_z.f", 12.0, 1.0, 100.0),
	    "sensor frequency free in [1, 100] Hz");
	tap_ok(free_at("sensor.stht_z.zeta", 0.1, 0.01, 1.0),
	    "sensor damping free in [0.01, 1]");
	snap();
	tap_ok(extend_sensor(&m, CH_STHT_Z, 20.0, 0.2, &res, NULL) < 0 &&
	    unchanged(), "a second sensor on a channel refused, model "
	    "unchanged");
	tap_ok(extend_sensor(&m, CH_APMS_X, 200.0, 0.2, &res, NULL) < 0 &&
	    unchanged(), "sensor above 100 Hz refused, model unchanged");
	tap_ok(extend_sensor(&m, CH_COUNT, 20.0, 0.2, &res, NULL) < 0 &&
	    unchanged(), "unknown channel refused, model unchanged");
}

static void
test_hysteretic(void)
{
	static const char *const added[2] = { "eta1", "eta4" };
	static const int conns[2] = { 0, 3 }, again[2] = { 1, 3 }, bad[1] = { 6 };
	int np;

	fresh();
	np = m.np;
	tap_ok(extend_hysteretic(&m, conns, 2, 0.1, &res, NULL) == BD_OK &&
	    m.np == np + 2 && lists(added, 2), "loss factors on connections "
	    "1 and 4");
	tap_ok(free_at("eta4", 0.1, 0.0, 2.0), "eta free in [0, 2]");
	snap();
	tap_ok(extend_hysteretic(&m, again, 2, 0.1, &res, NULL) < 0 &&
	    unchanged() && m.conn[1].eta == -1, "second loss factor on "
	    "connection 4 refused, connection 2 not touched");
	tap_ok(extend_hysteretic(&m, bad, 1, 0.1, &res, NULL) < 0 &&
	    unchanged(), "connection 7 does not exist");
	fresh();
	tap_ok(extend_hysteretic(&m, NULL, 0, 0.0, &res, NULL) == BD_OK &&
	    res.npar == 6 && par("eta6") != NULL, "NULL means every connection");
}

static void
test_cushion(void)
{
	static const char *const added[6] = {
		"K7[x,x]", "K7[y,y]", "K7[z,z]", "C7[x,x]", "C7[y,y]", "C7[z,z]"
	};
	const model_param *q;
	int np;

	fresh();
	np = m.np;
	tap_ok(extend_cushion(&m, 5e4, 500.0, &res, NULL) == BD_OK,
	    "cushion inserted");
	tap_ok(m.nseg == 6 && strcmp(m.seg[5].name, "cushion") == 0 &&
	    m.nconn == 7 && m.np == np + 19, "one segment, one connection");
	tap_ok(m.conn[0].from == 5 && m.conn[0].to == 0,
	    "connection 1 now joins the cushion to the thigh");
	tap_ok(m.conn[6].from == MODEL_SEAT && m.conn[6].to == 5,
	    "connection 7 joins the seat pan to the cushion");
	tap_ok(m.nforce == 1 && m.force[0] == 6,
	    "the measured force moved to connection 7");
	tap_ok(lists(added, 6), "result lists the new diagonals");
	q = par("m.cushion");
	tap_ok(q && q->value == 1.0 && q->frozen, "cushion mass 1 kg, frozen");
	q = par("K7[z,z]");
	tap_ok(q && q->value == 5e4 && !q->frozen, "cushion stiffness free");
	q = par("C7[x,y]");
	tap_ok(q && q->value == 0.0 && q->frozen, "cushion off-diagonal frozen");
	tap_close(res.total_mass, 56.564, 1e-12, "total mass includes it");
	tap_ok(m.conn[4].from == MODEL_BACKREST, "backrest untouched");
	snap();
	tap_ok(extend_cushion(&m, 5e4, 500.0, &res, NULL) < 0 && unchanged(),
	    "a second cushion refused, model unchanged");

	fresh();
	m.force[m.nforce++] = 4;
	tap_ok(extend_cushion(&m, 5e4, 500.0, &res, NULL) == BD_OK &&
	    m.nforce == 2 && m.force[0] == 6 && m.force[1] == 4,
	    "a backrest force path stays as it is");

	fresh();
	m.nforce = 0;
	snap();
	tap_ok(extend_cushion(&m, 5e4, 500.0, &res, NULL) < 0 && unchanged(),
	    "no seat force path: refused, model unchanged");
}

static void
test_coupling(void)
{
	static const int one[1] = { 2 }, bad[1] = { -1 };
	int i, e, ok = 1;

	fresh();
	for (i = 0; i < m.np; i++)
		if ((m.par[i].kind == PAR_K || m.par[i].kind == PAR_C) &&
		    m.par[i].row != m.par[i].col)
			m.par[i].frozen = 1;
	tap_ok(extend_coupling(&m, one, 1, &res, NULL) == BD_OK &&
	    res.npar == 12, "coupling on connection 3: 12 entries");
	for (i = 0; i < m.np; i++) {
		const model_param *q = &m.par[i];
		int off = (q->kind == PAR_K || q->kind == PAR_C) &&
		    q->row != q->col;
		if (off)
			ok &= q->frozen == (q->owner != 2);
	}
	tap_ok(ok, "only connection 3's off-diagonals thawed");
	ok = 1;
	for (e = 0; e < res.npar; e++) {
		const char *s = name(res.par[e]);
		ok &= (s[0] == 'K' || s[0] == 'C') && s[1] == '3' &&
		    s[3] != s[5];
	}
	tap_ok(ok, "the result names K3 and C3 off-diagonal entries");
	tap_ok(!par("K3[x,x]")->frozen && par("K3[x,y]")->value == 0.0,
	    "values kept");
	tap_ok(extend_coupling(&m, NULL, 0, &res, NULL) == BD_OK &&
	    res.npar == 72, "NULL: all six connections, 72 entries");
	snap();
	tap_ok(extend_coupling(&m, bad, 1, &res, NULL) < 0 && unchanged(),
	    "bad connection refused, model unchanged");

	/* one symmetric pair, away from zero */
	fresh();
	for (i = 0; i < m.np; i++)
		if ((m.par[i].kind == PAR_K || m.par[i].kind == PAR_C) &&
		    m.par[i].row != m.par[i].col) {
			m.par[i].value = 0.0;
			m.par[i].frozen = 1;
		}
	tap_ok(extend_coupling_pair(&m, 5, AX_X, AX_Z, -0.5, &res, NULL) ==
	    BD_OK && res.npar == 4, "pair x-z of connection 6: 4 entries");
	tap_ok(par("K6[x,z]")->value == par("K6[z,x]")->value &&
	    fabs(par("K6[x,z]")->value + 0.5 * sqrt(par("K6[x,x]")->value *
	    par("K6[z,z]")->value)) < 1e-9 * par("K6[z,z]")->value &&
	    par("C6[x,z]")->value == par("C6[z,x]")->value &&
	    par("C6[x,z]")->value < 0.0,
	    "K and C pairs equal, at -0.5 of the geometric mean");
	tap_ok(!par("K6[x,z]")->frozen && !par("C6[z,x]")->frozen &&
	    par("K6[x,y]")->frozen && par("K5[x,z]")->frozen,
	    "only the pair thawed");
	snap();
	tap_ok(extend_coupling_pair(&m, 5, AX_Z, AX_X, 0.5, &res, NULL) < 0 &&
	    extend_coupling_pair(&m, 5, AX_X, AX_Y, 1.0, &res, NULL) < 0 &&
	    extend_coupling_pair(&m, 6, AX_X, AX_Y, 0.5, &res, NULL) < 0 &&
	    unchanged(), "a reversed pair, |frac| >= 1 or a bad connection "
	    "refused, model unchanged");
}

/* STHT of m at f (CH_COUNT values). */
static void
responses(const model *mm, double f, double *out)
{
	response_ws *ws = response_alloc(mm, 1);

	if (ws == NULL || response_eval(mm, NULL, &f, 1, out, ws) != BD_OK)
		out[0] = NAN;
	response_free(ws);
}

static void
test_rotation(void)
{
	static const char *const head[4] = {
		"Kr6[pitch]", "Cr6[pitch]", "h.head", "h.sensor"
	};
	static const char *const spine[3] = {
		"Kr3[roll]", "Cr3[roll]", "h.spine"
	};
	double a[CH_COUNT], b[CH_COUNT], lo = 5.237 * MODEL_G * 0.4, d = 0;
	int ch;

	fresh();
	tap_ok(extend_rotation(&m, 5, ROT_PITCH, 1.5, 0.25, 0.1, 1, &res,
	    NULL) == BD_OK && lists(head, 4) && m.tilt == 1 && m.nrot == 1,
	    "head pitch with tilt: Kr, Cr, h.head, h.sensor free");
	tap_ok(fabs(extend_rotation_hz(&m, 0) - 1.5) < 1e-12,
	    "its mode on a fixed joint is the one asked for");
	tap_ok(par("Kr6[pitch]")->lo == lo && free_at("h.head", 0.25, 0.0,
	    0.4) && free_at("h.sensor", 0.1, 0.0, 0.4), "Kr at least m g "
	    "0.4, the heights within [0, 0.4]");
	fresh();
	tap_ok(extend_rotation(&m, 2, ROT_ROLL, 2.0, 0.2, 0.3, 1, &res,
	    NULL) == BD_OK && lists(spine, 3) && m.tilt == 0,
	    "spine roll: no sensor height, no tilt");
	snap();
	tap_ok(extend_rotation(&m, 2, ROT_ROLL, 2.0, 0.2, 0.0, 0, &res,
	    NULL) < 0 && extend_rotation(&m, 2, ROT_PITCH, 2.0, 0.5, 0.0, 0,
	    &res, NULL) < 0 && extend_rotation(&m, 6, ROT_PITCH, 2.0, 0.2,
	    0.0, 0, &res, NULL) < 0 && extend_rotation(&m, 2, ROT_PITCH, 0.0,
	    0.2, 0.0, 0, &res, NULL) < 0 && unchanged(), "a second roll, a "
	    "height over 0.4 m, no connection 7 or no frequency refused, "
	    "model unchanged");
	/* centre of mass and sensor at the joint: the base's responses */
	fresh();
	responses(&m, 1.3, a);
	tap_ok(extend_rotation(&m, 5, ROT_ROLL, 2.0, 0.0, 0.0, 1, &res,
	    NULL) == BD_OK, "head roll at the joint");
	responses(&m, 1.3, b);
	for (ch = 0; ch < CH_COUNT; ch++)
		d = fmax(d, fabs(a[ch] - b[ch]) / fabs(a[ch]));
	tap_ok(d < 1e-12, "with h = h.sensor = 0 the responses are the "
	    "base's (%.1e)", d);
}

static void
test_kinds(void)
{
	static const char *const names[EXT_COUNT] = {
		"missing-segment", "mass-mismatch", "sensor-resonance",
		"hysteretic-damping", "seat-cushion", "axis-coupling",
		"rotation"
	};
	int k, ok = 1;

	for (k = 0; k < EXT_COUNT; k++)
		ok &= strcmp(extend_kind_name(k), names[k]) == 0 &&
		    extend_kind_find(names[k]) == k &&
		    strcmp(extend_describe(k), "?") != 0;
	tap_ok(ok, "kind names round trip, each described");
	tap_ok(extend_kind_find("noise") == -1 &&
	    strcmp(extend_kind_name(EXT_COUNT), "?") == 0, "unknown kinds");
}

int
main(void)
{
	test_segment();
	test_masses();
	test_sensor();
	test_hysteretic();
	test_cushion();
	test_coupling();
	test_rotation();
	test_kinds();
	return tap_done();
}
