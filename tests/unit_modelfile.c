/* unit_modelfile.c - model files: the shipped model, round trips,
 * refusals. */
#include <stdlib.h>
#include <string.h>

#include "modelfile.h"
#include "tap.h"
#include "testdir.h"

/* Compares two models field by field; says where they differ. */
static int
same_model(const model *a, const model *b)
{
	int i;

	if (strcmp(a->name, b->name) != 0 || a->nseg != b->nseg ||
	    a->nconn != b->nconn || a->head != b->head ||
	    a->nforce != b->nforce || a->np != b->np) {
		printf("# topology differs\n");
		return 0;
	}
	for (i = 0; i < a->nseg; i++)
		if (strcmp(a->seg[i].name, b->seg[i].name) != 0 ||
		    a->seg[i].mass != b->seg[i].mass)
			return printf("# segment %d differs\n", i), 0;
	for (i = 0; i < a->nconn; i++)
		if (a->conn[i].from != b->conn[i].from ||
		    a->conn[i].to != b->conn[i].to ||
		    a->conn[i].k != b->conn[i].k ||
		    a->conn[i].c != b->conn[i].c ||
		    a->conn[i].eta != b->conn[i].eta ||
		    a->conn[i].off_axes != b->conn[i].off_axes)
			return printf("# connection %d differs\n", i + 1), 0;
	for (i = 0; i < a->nforce; i++)
		if (a->force[i] != b->force[i])
			return printf("# force differs\n"), 0;
	for (i = 0; i < CH_COUNT; i++)
		if (a->sensor[i].f != b->sensor[i].f ||
		    a->sensor[i].zeta != b->sensor[i].zeta)
			return printf("# sensor %d differs\n", i), 0;
	if (a->seatmass != b->seatmass)
		return printf("# seat mass differs\n"), 0;
	for (i = 0; i < a->np; i++) {
		const model_param *p = &a->par[i], *q = &b->par[i];

		if (memcmp(&p->value, &q->value, sizeof p->value) != 0 ||
		    memcmp(&p->lo, &q->lo, sizeof p->lo) != 0 ||
		    memcmp(&p->hi, &q->hi, sizeof p->hi) != 0 ||
		    p->frozen != q->frozen || p->kind != q->kind ||
		    p->owner != q->owner || p->row != q->row ||
		    p->col != q->col)
			return printf("# parameter %d differs\n", i), 0;
	}
	return 1;
}

static void
shipped(void)
{
	static model m, want;
	const char *share = getenv("BIODYN_SHARE");
	char path[1024];
	bd_error err = { "" };

	if (share == NULL) {
		tap_ok(1, "# SKIP BIODYN_SHARE is not set");
		return;
	}
	snprintf(path, sizeof path, "%s/models/paper15.model", share);
	if (modelfile_read(&m, path, &err) != BD_OK)
		printf("# %s\n", err.msg);
	model_paper15(&want);
	tap_ok(same_model(&m, &want),
	    "share/models/paper15.model reads to model_paper15()");
}

static void
round_trip(void)
{
	static model m, r;
	const char *path = testdir_path("ext.model");
	bd_error err = { "" };
	int i, st;

	/* the paper's model, extended the way a diagnosis would */
	model_paper15(&m);
	snprintf(m.name, sizeof m.name, "paper15-ext");
	model_add_sensor(&m, CH_STHT_Z, 12.25, 0.2, NULL);
	i = model_add_segment(&m, "cushion", 1.0 / 3.0, NULL);
	model_add_connection(&m, MODEL_SEAT, i, NULL);
	model_add_connection(&m, i, 0, NULL);
	model_add_loss_factor(&m, 2, NULL);
	model_add_seat_mass(&m, 4.0 / 3.0, NULL);
	model_conn_set_axes(&m, 7, 1u << AX_X | 1u << AX_Z, NULL);
	m.par[m.seatmass].frozen = 1;
	m.par[m.seatmass].hi = 10.0;
	m.force[m.nforce++] = 4;	/* backrest */
	for (i = 0; i < m.np; i++)
		if ((m.par[i].kind == PAR_K || m.par[i].kind == PAR_C) &&
		    !model_param_absent(&m, i)) {
			/* unbounded, so that negative diagonals may stand */
			m.par[i].lo = -HUGE_VAL;
			m.par[i].hi = HUGE_VAL;
			m.par[i].value = (i % 3 - 1) * 1e4 / (i + 7.0);
		}
	m.par[m.conn[6].k + 8].frozen = 1;
	m.par[m.conn[6].k + 8].lo = 0;
	m.par[m.conn[2].eta].value = 0.125;

	st = modelfile_write(&m, path, &err);
	tap_ok(st == BD_OK, "modelfile_write");
	r.np = -1;
	if (modelfile_read(&r, path, &err) != BD_OK)
		printf("# %s\n", err.msg);
	tap_ok(same_model(&m, &r), "an extended model round-trips exactly");
}

/* Expects content to be refused with status want and "PATH:LINE: "
 * and frag in the message, leaving the model as it was. */
static void
refuse(const char *what, const char *content, int want, int line,
    const char *frag)
{
	static model m, before;
	char prefix[300];
	const char *path = testdir_put("bad.model", content, strlen(content));
	bd_error err = { "" };
	int st, ok;

	model_paper15(&m);
	before = m;
	st = modelfile_read(&m, path, &err);
	snprintf(prefix, sizeof prefix, "%s:%d: ", path, line);
	ok = st == want && strncmp(err.msg, prefix, strlen(prefix)) == 0 &&
	    strstr(err.msg, frag) != NULL && memcmp(&m, &before, sizeof m) == 0;
	if (!ok)
		printf("# status %d (want %d), message '%s' (want '%s...%s')\n",
		    st, want, err.msg, prefix, frag);
	tap_ok(ok, "refuse %s", what);
}

#define TOP "segment a 1\nsegment b 2\nconnection seat a\nconnection a b\n"

static void
files(void)
{
	static model m;
	const char *path, *text = "# two masses\n"
	    "K1[z,z] 5e4 free 0 1e6   # before the topology is fine\n"
	    TOP "connection backrest b\nhead b\n";
	bd_error err = { "" };

	path = testdir_put("small.model", text, strlen(text));
	tap_ok(modelfile_read(&m, path, &err) == BD_OK && m.nseg == 2 &&
	    m.nconn == 3 && m.head == 1, "a small model reads");
	tap_ok(strcmp(m.name, "small") == 0, "unnamed model: named after file");
	tap_ok(m.nforce == 1 && m.force[0] == 0,
	    "no force line: the connections from the seat");
	tap_ok(m.par[m.conn[0].k + 8].value == 5e4 &&
	    m.par[m.conn[0].k + 8].hi == 1e6, "parameter lines apply");
	tap_ok(m.seatmass == -1, "no seatmass line: no seat mass");
	tap_ok(m.conn[0].off_axes == 0 && model_param_count(&m) == m.np,
	    "a connection without axes acts along all three");
	text = "segment a 2\nconnection seat a z\nhead a\nK1[z,z] 3e4\n";
	path = testdir_put("vert.model", text, strlen(text));
	tap_ok(modelfile_read(&m, path, &err) == BD_OK &&
	    m.conn[0].off_axes == (1u << AX_X | 1u << AX_Y) &&
	    model_param_count(&m) == 3 &&
	    m.par[m.conn[0].k + 8].value == 3e4 &&
	    !m.par[m.conn[0].k + 8].frozen && m.par[m.conn[0].k].frozen &&
	    m.par[m.conn[0].c + 4].hi == 0.0,
	    "connection seat a z: K1[z,z] and C1[z,z] alone, the rest "
	    "absent (frozen at 0)");
	text = "segment a 2\nconnection seat a zx\nhead a\n";
	path = testdir_put("xz.model", text, strlen(text));
	tap_ok(modelfile_read(&m, path, &err) == BD_OK &&
	    m.conn[0].off_axes == 1u << AX_Y && model_param_count(&m) == 9 &&
	    !model_param_absent(&m, m.conn[0].k + 3 * AX_Z + AX_X) &&
	    model_param_absent(&m, m.conn[0].c + 3 * AX_Z + AX_Y),
	    "connection seat a zx: the x-z block of K and C");
	text = TOP "head b\nm.seat 6.5 frozen 1 8\nseatmass 5\n";
	path = testdir_put("seat.model", text, strlen(text));
	tap_ok(modelfile_read(&m, path, &err) == BD_OK && m.seatmass >= 0 &&
	    m.par[m.seatmass].value == 6.5 && m.par[m.seatmass].frozen &&
	    m.par[m.seatmass].lo == 1 && m.par[m.seatmass].hi == 8,
	    "seatmass M gives m.seat; a parameter line sets it");

	refuse("an empty file", "# nothing\n", BD_ERR_INVAL, 1, "no segment");
	refuse("no head", TOP, BD_ERR_INVAL, 4, "no head");
	refuse("no base connection", "segment a 1\nsegment b 1\n"
	    "connection a b\nhead b\n", BD_ERR_INVAL, 4, "no connection from "
	    "the seat");
	refuse("force from a segment", TOP "head b\nforce 1 2\n",
	    BD_ERR_INVAL, 6, "connection 2 starts at a");
	refuse("force out of range", TOP "head b\nforce 3\n", BD_ERR_RANGE, 6,
	    "no connection 3");
	refuse("force listed twice", TOP "head b\nforce 1 1\n", BD_ERR_INVAL,
	    6, "listed twice");
	refuse("unknown node", TOP "connection seat c\n", BD_ERR_INVAL, 5,
	    "unknown node 'c'");
	refuse("a connection ending at the base", TOP "connection a seat\n",
	    BD_ERR_INVAL, 5, "ends at a segment");
	refuse("a bad mass", "segment a heavy\n", BD_ERR_PARSE, 1,
	    "bad mass 'heavy'");
	refuse("a negative mass", "segment a -1\n", BD_ERR_RANGE, 1,
	    "positive");
	refuse("a duplicate segment", "segment a 1\nsegment a 2\n",
	    BD_ERR_INVAL, 2, "twice");
	refuse("a bad head", TOP "head c\n", BD_ERR_INVAL, 5, "no segment 'c'");
	refuse("two heads", TOP "head a\nhead b\n", BD_ERR_INVAL, 6, "twice");
	refuse("a bad loss line", TOP "loss 9\nhead b\n", BD_ERR_RANGE, 5,
	    "no connection 9");
	refuse("a bad sensor", TOP "sensor stht_q 1 1\nhead b\n",
	    BD_ERR_INVAL, 5, "unknown channel");
	refuse("a keyword with wrong arguments", TOP "connection seat\n",
	    BD_ERR_PARSE, 5, "usage: connection FROM TO [AXES]");
	refuse("a bad parameter line", TOP "head b\nK3[x,x] 1\n",
	    BD_ERR_RANGE, 6, "K3[x,x]: no connection 3 (the model has 2)");
	refuse("a parameter given twice", TOP "head b\nm.a 3\nm.a 4\n",
	    BD_ERR_INVAL, 7, "m.a given twice (first at line 6)");
	refuse("a negative seat mass", TOP "seatmass -2\nhead b\n",
	    BD_ERR_RANGE, 5, "zero or positive");
	refuse("two seat masses", TOP "seatmass 2\nhead b\nseatmass 3\n",
	    BD_ERR_INVAL, 7, "already has a seat mass");
	refuse("a seatmass without its mass", TOP "seatmass\nhead b\n",
	    BD_ERR_PARSE, 5, "usage: seatmass MASS");
	refuse("m.seat without a seatmass line", TOP "head b\nm.seat 3\n",
	    BD_ERR_RANGE, 6, "no seat mass");
	refuse("a connection with bad axes", TOP "connection seat b zq\n",
	    BD_ERR_PARSE, 5, "axes 'zq'");
	refuse("a connection with an axis twice", TOP "connection seat b zz\n",
	    BD_ERR_PARSE, 5, "distinct letters");
	refuse("an absent entry named", "segment a 1\nconnection seat a z\n"
	    "head a\nK1[x,z] 5\n", BD_ERR_RANGE, 4, "K1[x,z]: connection 1 "
	    "acts along z alone");
	refuse("a name too long", "name abcdefghijabcdefghijabcdefghijabcdefghij\n",
	    BD_ERR_RANGE, 1, "name longer");

	model_paper15(&m);
	path = testdir_path("none.model");
	tap_ok(modelfile_read(&m, path, &err) == BD_ERR_IO &&
	    strncmp(err.msg, path, strlen(path)) == 0, "a missing file");
}

int
main(void)
{
	testdir_make();
	shipped();
	round_trip();
	files();
	testdir_remove();
	return tap_done();
}
