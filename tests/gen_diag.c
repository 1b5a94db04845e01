/* gen_diag.c - test data with a hidden effect, for tests/diagnose.test.
 *
 * usage: gen_diag DIR EFFECT SEED [full]
 * Builds a diagonal base model (the paper's topology, masses of eq. 24,
 * distinct diagonal K and C), writes it to DIR/base.model, applies EFFECT
 * (none, segment, mass, sensor, hysteretic, cushion) with the extend_*
 * functions, evaluates all six channels at 40 frequencies from 0.5 to 20
 * Hz, multiplies each value by 1 + 0.03 N(0, 1) (seeded) and writes
 * DIR/data.txt, and the true model to DIR/truth.model.  With "full" the base also has small off-diagonal
 * entries.  Prints the largest effect on any channel in noise units. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "extend.h"
#include "model.h"
#include "modelfile.h"
#include "response.h"
#include "table.h"

#define NF 40
#define NOISE 0.03

#include "rng.h"

static void
base_model(model *m, int full)
{
	int i, a, b;

	model_paper15(m);
	for (i = 0; i < m->nconn; i++)
		for (a = 0; a < 3; a++) {
			double k = 2e4 * (1.0 + 0.3 * i) * (a == AX_Z ? 3.0 : 1.0);

			m->par[m->conn[i].k + 4 * a].value = k;
			m->par[m->conn[i].c + 4 * a].value = 150.0 + 40.0 * i;
			for (b = 0; b < 3; b++)
				if (b != a)
					m->par[m->conn[i].k + 3 * a + b].value =
					    full ? 0.1 * 2e4 : 0.0;
		}
	for (i = 0; i < m->nseg; i++)
		m->par[m->seg[i].mass].frozen = 1;
}

int
main(int argc, char **argv)
{
	static model m, b;
	static table *t;
	bd_error err;
	extend_result er;
	response_ws *ws;
	double f[NF], out[CH_COUNT * NF], ob[CH_COUNT * NF], big = 0.0;
	char path[4096];
	int k, ch, rc = BD_OK;

	if (argc < 4) {
		fprintf(stderr, "usage: gen_diag DIR EFFECT SEED [full]\n");
		return 2;
	}
	rng = strtoull(argv[3], NULL, 10) * 2654435761ULL + 12345;
	base_model(&b, argc > 4 && strcmp(argv[4], "full") == 0);
	snprintf(path, sizeof path, "%s/base.model", argv[1]);
	if (modelfile_write(&b, path, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	memcpy(&m, &b, sizeof m);
	if (strcmp(argv[2], "segment") == 0) {
		/* 4 kg on the pelvis, 9 Hz along z, soft sideways. */
		double kz = extend_segment_k(9.0, 4.0);
		double ks = extend_segment_k(0.2, 4.0);

		rc = extend_segment(&m, 1, 4.0, ks, extend_segment_c(0.2, ks,
		    4.0), "hidden", &er, &err);
		if (rc == BD_OK) {
			m.par[m.conn[er.conn].k + 8].value = kz;
			m.par[m.conn[er.conn].c + 8].value =
			    extend_segment_c(0.15, kz, 4.0);
		}
	} else if (strcmp(argv[2], "mass") == 0)
		rc = extend_mass_scale(&m, 1.25, &er, &err);
	else if (strcmp(argv[2], "sensor") == 0)
		rc = extend_sensor(&m, CH_STHT_Z, 14.0, 0.15, &er, &err);
	else if (strcmp(argv[2], "hysteretic") == 0)
		rc = extend_hysteretic(&m, NULL, 0, 0.25, &er, &err);
	else if (strcmp(argv[2], "cushion") == 0) {
		double kc = extend_segment_k(8.0, model_total_mass(&m, NULL));

		rc = extend_cushion(&m, kc, extend_segment_c(0.3, kc,
		    model_total_mass(&m, NULL)), &er, &err);
	} else if (strcmp(argv[2], "none") != 0) {
		fprintf(stderr, "unknown effect %s\n", argv[2]);
		return 2;
	}
	if (rc != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	for (k = 0; k < NF; k++)
		f[k] = 0.5 + (20.0 - 0.5) * k / (NF - 1);
	ws = response_alloc(&m, NF);
	t = table_alloc(NF);
	if (ws == NULL || t == NULL ||
	    response_eval(&m, NULL, f, NF, out, ws) != BD_OK ||
	    response_eval(&b, NULL, f, NF, ob, ws) != BD_OK) {
		fprintf(stderr, "cannot evaluate the model\n");
		return 1;
	}
	memcpy(t->freq, f, sizeof f);
	for (ch = 0; ch < CH_COUNT; ch++) {
		table_add_column(t, ch, 0);
		for (k = 0; k < NF; k++) {
			double y = out[ch * NF + k];
			double e = fabs(y - ob[ch * NF + k]) / (NOISE * fabs(y));

			t->val[ch][k] = y * (1.0 + NOISE * gauss());
			if (e > big)
				big = e;
		}
	}
	snprintf(path, sizeof path, "%s/truth.model", argv[1]);
	if (modelfile_write(&m, path, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	snprintf(path, sizeof path, "%s/data.txt", argv[1]);
	if (table_write(path, t, &err) != BD_OK) {
		fprintf(stderr, "%s\n", err.msg);
		return 1;
	}
	printf("effect %s: largest change %.1f noise units\n", argv[2], big);
	response_free(ws);
	table_free(t);
	return 0;
}
