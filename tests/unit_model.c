/* unit_model.c - model topology, parameter names and the layout key. */
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "response.h"
#include "tap.h"

#define NF 9
static const double freqs[NF] = { 0.5, 1.1, 2.3, 3.7, 5.2, 7.9, 11.0, 15.5,
    20.0 };

/* The paper's model with every kind of parameter the engine reads: a
 * loss factor, sensors on two channels and a seat mass. */
static void
layout_base(model *m)
{
	model_paper15(m);
	model_add_loss_factor(m, 0, NULL);
	m->par[m->conn[0].eta].value = 0.1;
	model_add_sensor(m, CH_STHT_Z, 12.0, 0.1, NULL);
	model_add_sensor(m, CH_APMS_Z, 15.0, 0.2, NULL);
	model_add_seat_mass(m, 2.0, NULL);
}

/* Changes of one field each that decides which Jacobian columns an
 * engine writes.  Each leaves a column written before unwritten, which
 * a workspace that missed the change would keep as it was. */
static void
np_more(model *m)
{
	m->par[m->np] = m->par[m->np - 1];
	m->np++;
}

static void
nseg_more(model *m)
{
	model_add_segment(m, "extra", 1.5, NULL);
}

static void
nconn_less(model *m)
{
	m->nconn--;
}

static void
seat_gone(model *m)
{
	m->seatmass = -1;
}

static void
k_moved(model *m)
{
	m->conn[2].k = m->conn[3].k;
}

static void
c_moved(model *m)
{
	m->conn[2].c = m->conn[3].c;
}

static void
eta_gone(model *m)
{
	m->conn[0].eta = -1;
}

static void
mass_moved(model *m)
{
	m->seg[0].mass = m->seg[1].mass;
}

static void
sensor_f_gone(model *m)
{
	m->sensor[CH_STHT_Z].f = -1;
}

static void
sensor_zeta_moved(model *m)
{
	m->sensor[CH_STHT_Z].zeta = m->sensor[CH_APMS_Z].zeta;
}

static const struct layout_change {
	void (*change)(model *);
	const char *what;
} layout_changes[] = {
	{ np_more, "one parameter more" },
	{ nseg_more, "one segment more" },
	{ nconn_less, "one connection less" },
	{ seat_gone, "no seat mass" },
	{ k_moved, "K3 at K4's index" },
	{ c_moved, "C3 at C4's index" },
	{ eta_gone, "no loss factor" },
	{ mass_moved, "segment 1's mass at segment 2's index" },
	{ sensor_f_gone, "no STHT z sensor frequency" },
	{ sensor_zeta_moved, "STHT z sensor damping at APMS z's index" },
};

/* The moduli and the Jacobian by columns of m through ws, into out and
 * jac (CH_COUNT * m->np * NF).  Returns the status. */
static int
layout_cols(const model *m, response_ws *ws, double *out, double *jac)
{
	const double *jc;
	int st;

	st = response_jacobian_cols(m, NULL, freqs, NF, (1u << CH_COUNT) - 1,
	    out, &jc, ws);
	if (st == BD_OK)
		memcpy(jac, jc, sizeof *jac * CH_COUNT * m->np * NF);
	return st;
}

/* For each change and both engines: the key changes, and a workspace
 * used for the model before gives, after the change, the moduli and
 * Jacobian columns of a fresh one, to the bit. */
static void
test_layout_key(void)
{
	static model m0, m1;
	int k0[MODEL_LAYOUT_KEY_MAX], k1[MODEL_LAYOUT_KEY_MAX], n0, n1;
	size_t q, size = sizeof(double) * CH_COUNT * MODEL_MAX_PARAM * NF;
	double *jac[2] = { malloc(size), malloc(size) };
	double out[2][CH_COUNT * NF];
	int e;

	layout_base(&m0);
	n0 = model_layout_key(&m0, k0);
	for (q = 0; q < sizeof layout_changes / sizeof *layout_changes; q++) {
		const struct layout_change *lc = &layout_changes[q];

		m1 = m0;
		lc->change(&m1);
		n1 = model_layout_key(&m1, k1);
		tap_ok(n1 != n0 || memcmp(k0, k1, n0 * sizeof *k0) != 0,
		    "layout key: %s changes it", lc->what);
		for (e = 0; e < 2; e++) {
			int engine = e ? RESPONSE_COUPLED : RESPONSE_AUTO;
			response_ws *used = response_alloc(m1.nseg > m0.nseg ?
			    &m1 : &m0, NF), *fresh = response_alloc(&m1, NF);
			int ok;

			response_set_engine(used, engine);
			response_set_engine(fresh, engine);
			ok = layout_cols(&m0, used, out[0], jac[0]) == BD_OK &&
			    layout_cols(&m0, used, out[0], jac[0]) == BD_OK &&
			    layout_cols(&m1, used, out[0], jac[0]) == BD_OK &&
			    layout_cols(&m1, fresh, out[1], jac[1]) == BD_OK &&
			    response_engine_used(used) ==
			    response_engine_used(fresh) && (e ||
			    response_engine_used(fresh) == RESPONSE_AXES);
			ok = ok && memcmp(out[0], out[1], sizeof out[0]) == 0 &&
			    memcmp(jac[0], jac[1], sizeof *jac[0] * CH_COUNT *
			    m1.np * NF) == 0;
			tap_ok(ok, "layout key: %s, %s engine: a used workspace "
			    "gives what a fresh one does", lc->what,
			    e ? "coupled" : "decoupled");
			response_free(used);
			response_free(fresh);
		}
	}
	free(jac[0]);
	free(jac[1]);
}

int
main(void)
{
	static model m;
	char buf[64];
	int i, ok;

	model_paper15(&m);
	tap_ok(m.nseg == 5 && m.nconn == 6, "paper model: 5 segments, 6 connections");
	tap_ok(m.np == 5 + 6 * 18, "paper model: 108 K/C entries plus 5 masses");
	tap_close(model_total_mass(&m, NULL), 55.564, 1e-12, "eq. 23 total mass");
	tap_ok(strcmp(model_param_name(&m, m.conn[1].k + 1, buf, sizeof buf),
	    "K2[x,y]") == 0, "K2[x,y] follows K2[x,x]");
	tap_ok(strcmp(model_param_name(&m, m.conn[3].c + 8, buf, sizeof buf),
	    "C4[z,z]") == 0, "C4[z,z] is the ninth C entry");
	tap_ok(strcmp(model_param_name(&m, m.seg[1].mass, buf, sizeof buf),
	    "m.pelvis") == 0, "mass names");
	ok = 1;
	for (i = 0; i < m.np; i++)
		if (model_param_find(&m, model_param_name(&m, i, buf,
		    sizeof buf)) != i)
			ok = 0;
	tap_ok(ok, "every name finds its own parameter");
	tap_ok(model_param_find(&m, "K7[x,x]") == -1, "K7 does not exist");
	tap_ok(m.conn[4].from == MODEL_BACKREST && m.conn[4].to == 2,
	    "connection 5 joins backrest to spine");
	tap_ok(model_add_segment(&m, "head", 1.0, NULL) < 0,
	    "duplicate segment refused");
	tap_ok(model_add_segment(&m, "seat", 1.0, NULL) < 0,
	    "base name refused as a segment");
	tap_ok(model_add_sensor(&m, CH_STHT_Z, 12.0, 0.1, NULL) == BD_OK &&
	    model_param_find(&m, "sensor.stht_z.f") >= 0, "sensor parameters");
	i = model_add_connection(&m, MODEL_SEAT, 4, NULL);
	m.par[m.conn[i].k].value = 7.0;
	tap_ok(model_conn_set_axes(&m, i, 1u << AX_Z, NULL) == BD_OK &&
	    model_param_absent(&m, m.conn[i].k + 3 * AX_X + AX_Z) &&
	    model_param_absent(&m, m.conn[i].c + 3 * AX_Y + AX_Y) &&
	    !model_param_absent(&m, m.conn[i].k + 3 * AX_Z + AX_Z) &&
	    !model_param_absent(&m, m.seg[0].mass),
	    "a connection along z alone: its z,z entries only");
	tap_ok(m.par[m.conn[i].k].value == 0.0 && m.par[m.conn[i].k].frozen &&
	    m.par[m.conn[i].k].lo == 0.0 && m.par[m.conn[i].k].hi == 0.0,
	    "absent entries are zero, frozen and bounded to [0, 0]");
	tap_ok(model_param_count(&m) == m.np - 16,
	    "absent entries are not counted (%d of %d)", model_param_count(&m),
	    m.np);
	tap_ok(model_conn_set_axes(&m, i, 0, NULL) < 0 &&
	    model_conn_set_axes(&m, i, 8, NULL) < 0 &&
	    model_conn_set_axes(&m, 99, 1, NULL) < 0, "bad axes refused");
	tap_ok(channel_paper_j(CH_STHT_Z) == 2 && channel_paper_j(CH_APMS_Y) == 6,
	    "paper J numbering (eqs. 16-21)");
	tap_ok(model_name_ok("paper15+axis-coupling") && model_name_ok("m_2.b"),
	    "model names with + - _ . are fine");
	tap_ok(!model_name_ok("") && !model_name_ok("../x") &&
	    !model_name_ok("a\"b") && !model_name_ok("a b") &&
	    !model_name_ok("-x") && !model_name_ok(".x") &&
	    !model_name_ok("abcdefghijklmnopqrstuvwxyz0123456"),
	    "model names that would break a path or a script are refused");
	test_layout_key();
	return tap_done();
}
