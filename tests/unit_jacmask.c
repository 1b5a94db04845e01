/* unit_jacmask.c - response_jacobian_channels fills exactly the rows of
 * the channels asked for, equal to those of response_jacobian, on a tree
 * and on a model with a cycle. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model.h"
#include "response.h"
#include "tap.h"

#define NF 9
#define SENTINEL 12345.0

/* Full random K and C from a fixed LCG, diagonal dominant. */
static void
randomise(model *m)
{
	unsigned long s = 99;
	int i, j;

	for (i = 0; i < m->nconn; i++)
		for (j = 0; j < 9; j++) {
			double u;

			s = s * 6364136223846793005UL + 1442695040888963407UL;
			u = (s >> 11) * (1.0 / 9007199254740992.0);
			m->par[m->conn[i].k + j].value = j % 4 == 0 ?
			    1e4 + 5e4 * u : 3e3 * (u - 0.5);
			m->par[m->conn[i].c + j].value = j % 4 == 0 ?
			    200 + 900 * u : 80 * (u - 0.5);
		}
}

static void
check(const model *m, unsigned mask, const char *what)
{
	double freq[NF], out[CH_COUNT * NF], out2[CH_COUNT * NF];
	size_t n = (size_t)CH_COUNT * NF * m->np, i;
	double *ref = malloc(n * sizeof *ref), *jac = malloc(n * sizeof *jac);
	response_ws *ws = response_alloc(m, NF);
	int k, same = 1, kept = 1, st1, st2;
	double dout = 0.0;
	char name[128];

	for (k = 0; k < NF; k++)
		freq[k] = 0.7 + 2.3 * k;
	for (i = 0; i < n; i++)
		jac[i] = SENTINEL;
	st1 = response_jacobian(m, NULL, freq, NF, out, ref, ws);
	st2 = response_jacobian_channels(m, NULL, freq, NF, mask, out2, jac,
	    ws);
	for (i = 0; i < n; i++) {
		int ch = (int)(i / ((size_t)NF * m->np));

		if (mask >> ch & 1)
			same = same && jac[i] == ref[i];
		else
			kept = kept && jac[i] == SENTINEL;
	}
	for (k = 0; k < CH_COUNT * NF; k++)
		dout = fmax(dout, fabs(out[k] - out2[k]));
	tap_ok(st1 == BD_OK && st2 == BD_OK, "%s: both succeed", what);
	tap_ok(same, "%s: rows asked for equal response_jacobian's", what);
	tap_ok(kept, "%s: other rows untouched", what);
	snprintf(name, sizeof name, "%s: all outputs filled alike", what);
	tap_close(dout, 0.0, 0.0, name);
	response_free(ws);
	free(ref);
	free(jac);
}

int
main(void)
{
	static model m;
	unsigned stht = 1u << CH_STHT_X | 1u << CH_STHT_Y | 1u << CH_STHT_Z;

	model_paper15(&m);
	randomise(&m);
	check(&m, stht, "tree, STHT rows");
	check(&m, 1u << CH_APMS_Y | 1u << CH_STHT_Z, "tree, APMS y and STHT z");
	model_add_connection(&m, 0, 3, NULL);
	randomise(&m);
	check(&m, stht, "cycle, STHT rows");
	check(&m, 1u << CH_APMS_X, "cycle, APMS x");
	return tap_done();
}
