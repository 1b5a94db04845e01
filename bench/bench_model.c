/* bench_model.c - speed of the model engine on the paper's 15-DoF model.
 *
 * Prints `name value unit` lines: single-threaded response evaluations
 * and Jacobians (all rows, and the STHT rows alone) per second of thread
 * CPU time at the 40 frequencies of Table 1 (0.5 ... 20 Hz in steps of
 * 0.5), and the time of one evaluation. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model.h"
#include "response.h"

#define NF 40

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Deterministic values: a stiff positive diagonal, small off-diagonal
 * entries of either sign, so the model is near a stable one. */
static void
fill(const model *m, double *p)
{
	unsigned long s = 2012;
	int i, j;

	model_get_values(m, p);
	for (i = 0; i < m->nconn; i++)
		for (j = 0; j < 9; j++) {
			double u;

			s = s * 6364136223846793005UL + 1442695040888963407UL;
			u = (s >> 11) * (1.0 / 9007199254740992.0);
			p[m->conn[i].k + j] = j % 4 == 0 ? 2e4 + 6e4 * u :
			    4e3 * (u - 0.5);
			p[m->conn[i].c + j] = j % 4 == 0 ? 300 + 1200 * u :
			    100 * (u - 0.5);
		}
}

/* Runs an evaluation (jac 0), a Jacobian (1) or a Jacobian of the STHT
 * rows alone (2, what a fit to Table 1 asks for) until about a second of
 * CPU time has passed; returns calls per second. */
static double
rate(int jac, const model *m, const double *p, const double *freq,
    double *out, double *jm, response_ws *ws)
{
	double t0 = now(), t;
	long n = 0, batch = 64, i;

	do {
		for (i = 0; i < batch; i++)
			if (jac == 2)
				response_jacobian_channels(m, p, freq, NF,
				    1u << CH_STHT_X | 1u << CH_STHT_Y |
				    1u << CH_STHT_Z, out, jm, ws);
			else if (jac)
				response_jacobian(m, p, freq, NF, out, jm, ws);
			else
				response_eval(m, p, freq, NF, out, ws);
		n += batch;
		t = now() - t0;
	} while (t < 1.0);
	return n / t;
}

int
main(int argc, char **argv)
{
	static model m;
	double p[MODEL_MAX_PARAM], freq[NF], out[CH_COUNT * NF], *jm, r;
	response_ws *ws;
	int k;

	(void)argc;
	(void)argv;
	model_paper15(&m);
	fill(&m, p);
	for (k = 0; k < NF; k++)
		freq[k] = 0.5 * (k + 1);
	ws = response_alloc(&m, NF);
	jm = malloc(sizeof *jm * CH_COUNT * NF * m.np);
	if (ws == NULL || jm == NULL) {
		fprintf(stderr, "bench_model: out of memory\n");
		return 1;
	}
	if (response_jacobian(&m, p, freq, NF, out, jm, ws) != BD_OK) {
		fprintf(stderr, "bench_model: the benchmark model is singular\n");
		return 1;
	}
	r = rate(0, &m, p, freq, out, jm, ws);
	printf("model_evals_per_s %.0f evals/s\n", r);
	printf("eval_us %.2f us\n", 1e6 / r);
	printf("model_jacobians_per_s %.0f jac/s\n",
	    rate(1, &m, p, freq, out, jm, ws));
	printf("model_jacobians_stht_per_s %.0f jac/s\n",
	    rate(2, &m, p, freq, out, jm, ws));
	free(jm);
	response_free(ws);
	return 0;
}
