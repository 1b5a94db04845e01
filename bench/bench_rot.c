/* bench_rot.c - speed of the engine of models with rotations
 * (response_rot.c) on paper15 with the spine and the head pitching and
 * rolling (share/models/paper15-rot.model's layout), diagonal K and C
 * (every off-diagonal entry 0, as diagnose's base and most fits of Table
 * 1), at Table 1's 40 frequencies.
 *
 * Prints `name value unit` lines: evaluations and STHT Jacobians by
 * columns (what a fit to Table 1 asks for) per second of thread CPU
 * time, for paper15 without rotations (the decoupled-axes engine), for
 * the rotation model solved by blocks (x with the pitch angles, y with
 * the roll angles, z), and for the same solved as one LU of every
 * coordinate (RESPONSE_COUPLED); then the ratios.  Each rate is the
 * median of ROUNDS short runs, the three taking turns, so that a ratio
 * compares runs made under the same load. */
#include <stdio.h>
#include <stdlib.h>

#include "model.h"
#include "response.h"
#include "timing.h"

#define NF 40
#define ROUNDS 7
#define ROUND_S 0.15
#define STHT_ROWS (1u << CH_STHT_X | 1u << CH_STHT_Y | 1u << CH_STHT_Z)

/* Calls per second of an evaluation (jac 0) or an STHT Jacobian by
 * columns (jac 1) until secs of CPU time have passed. */
static double
rate(int jac, double secs, const model *m, const double *freq,
    double *out, response_ws *ws)
{
	const double *jc;
	double t0 = bench_now(), t;
	long n = 0, i;

	do {
		for (i = 0; i < 16; i++)
			if (jac)
				response_jacobian_cols(m, NULL, freq, NF,
				    STHT_ROWS, out, &jc, ws);
			else
				response_eval(m, NULL, freq, NF, out, ws);
		n += 16;
		t = bench_now() - t0;
	} while (t < secs);
	return n / t;
}

/* paper15's masses, diagonal K 2e4 and C 200 on every connection; with
 * rot, the spine (connection 3) and the head (6) pitch and roll, Kr
 * four times m g h. */
static void
build(model *m, int rot)
{
	int i, j;

	model_paper15(m);
	for (i = 0; i < m->nconn; i++)
		for (j = 0; j < 9; j++) {
			m->par[m->conn[i].k + j].value = j % 4 ? 0.0 : 2e4;
			m->par[m->conn[i].c + j].value = j % 4 ? 0.0 : 200.0;
		}
	if (!rot)
		return;
	for (i = 0; i < 2; i++)
		for (j = 0; j < ROT_COUNT; j++)
			model_add_rotation(m, i ? 5 : 2, j, NULL);
	for (i = 0; i < m->nrot; i++)
		m->par[m->rot[i].kr].value *= 2.0;
	m->tilt = 1;
}

int
main(void)
{
	static const char *const name[3] = { "paper15", "rot_blocks",
		"rot_one_lu" };
	static model m[3];
	double freq[NF], out[CH_COUNT * NF];
	double r[2][3][ROUNDS], med[2][3];
	response_ws *ws[3];
	int k, e, jac, q;

	for (k = 0; k < NF; k++)
		freq[k] = 0.5 * (k + 1);
	for (e = 0; e < 3; e++) {
		build(&m[e], e > 0);
		ws[e] = response_alloc(&m[e], NF);
		if (ws[e] == NULL) {
			fprintf(stderr, "bench_rot: out of memory\n");
			return 1;
		}
		if (e == 2)
			response_set_engine(ws[e], RESPONSE_COUPLED);
		if (response_eval(&m[e], NULL, freq, NF, out, ws[e]) != BD_OK) {
			fprintf(stderr, "bench_rot: the model is singular\n");
			return 1;
		}
	}
	for (q = 0; q < ROUNDS; q++)
		for (jac = 0; jac < 2; jac++)
			for (e = 0; e < 3; e++)
				r[jac][e][q] = rate(jac, ROUND_S, &m[e], freq,
				    out, ws[e]);
	for (jac = 0; jac < 2; jac++)
		for (e = 0; e < 3; e++) {
			med[jac][e] = bench_median(r[jac][e], ROUNDS);
			printf("%s_%s_us %.2f us\n", name[e], jac ?
			    "jacobian_stht" : "eval", 1e6 / med[jac][e]);
		}
	for (jac = 0; jac < 2; jac++) {
		const char *w = jac ? "jacobian_stht" : "eval";

		printf("rot_%s_blocks_speedup %.2f x\n", w,
		    med[jac][1] / med[jac][2]);
		printf("rot_%s_blocks_over_paper15 %.1f x\n", w,
		    med[jac][0] / med[jac][1]);
	}
	for (e = 0; e < 3; e++)
		response_free(ws[e]);
	return 0;
}
