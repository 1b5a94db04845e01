/* unit_model.c - model topology and parameter names. */
#include <string.h>

#include "model.h"
#include "tap.h"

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
	return tap_done();
}
