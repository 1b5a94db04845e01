/* bench_model.c - speed of the model engine on the paper's 15-DoF model.
 *
 * Prints `name value unit` lines: single-threaded response evaluations
 * and Jacobians per second of thread CPU time at the 40 frequencies of
 * Table 1 (0.5 ... 20 Hz in steps of 0.5), the time of one evaluation,
 * and the same rates for a diagonal model (every off-diagonal K and C
 * entry 0, as diagnose's base) with their ratios to the full model's.
 * The Jacobians are those a fit asks for, by columns in the workspace
 * (response_jacobian_cols): all six channels, and the STHT ones alone;
 * and all six by rows into the caller's array (response_jacobian), which
 * must write every zero of a diagonal model's.  Then the STHT Jacobian
 * with the rows of the phases (a fit of data with phase columns), with
 * its ratio to the STHT Jacobian alone, and an evaluation with the STHT
 * phases, with its ratio to one without.
 *
 * The machine may be shared: each rate is the median of ROUNDS short
 * runs, the full and the diagonal model taking turns, so that a ratio
 * compares runs made under the same load. */
#include <stdio.h>
#include <stdlib.h>

#include "model.h"
#include "response.h"
#include "timing.h"

#define NF 40
#define ROUNDS 7
#define ROUND_S 0.15

/* Deterministic values: a stiff positive diagonal, small off-diagonal
 * entries of either sign (none when diag), so the model is near a
 * stable one. */
static void
fill(const model *m, double *p, int diag)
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
			    diag ? 0.0 : 4e3 * (u - 0.5);
			p[m->conn[i].c + j] = j % 4 == 0 ? 300 + 1200 * u :
			    diag ? 0.0 : 100 * (u - 0.5);
		}
}

enum { RUN_EVAL, RUN_JAC, RUN_JAC_STHT, RUN_JAC_ROWS, RUN_JAC_PHASE,
	RUN_EVAL_PHASE, RUN_KINDS };

#define STHT_ROWS (1u << CH_STHT_X | 1u << CH_STHT_Y | 1u << CH_STHT_Z)

/* Phases and their rows for RUN_JAC_PHASE. */
static double ph[CH_COUNT * NF], *jph;

/* Runs an evaluation, a Jacobian by columns (of all channels, or of the
 * STHT ones alone, what a fit to Table 1 asks for), a Jacobian by rows,
 * the STHT Jacobian with its phase rows or an evaluation with the STHT
 * phases until secs of CPU time have passed; returns calls per second. */
static double
rate(int kind, double secs, const model *m, const double *p,
    const double *freq, double *out, double *jm, response_ws *ws)
{
	const double *jc;
	double t0 = bench_now(), t;
	long n = 0, batch = 32, i;

	do {
		for (i = 0; i < batch; i++)
			if (kind == RUN_JAC_STHT || kind == RUN_JAC)
				response_jacobian_cols(m, p, freq, NF,
				    kind == RUN_JAC ? (1u << CH_COUNT) - 1 :
				    STHT_ROWS, out, &jc, ws);
			else if (kind == RUN_JAC_PHASE)
				response_jacobian_cols_phase(m, p, freq, NF,
				    STHT_ROWS, STHT_ROWS, out, &jc, ph, jph, ws);
			else if (kind == RUN_EVAL_PHASE)
				response_jacobian_phase(m, p, freq, NF,
				    STHT_ROWS, STHT_ROWS, out, NULL, ph, NULL,
				    ws);
			else if (kind == RUN_JAC_ROWS)
				response_jacobian(m, p, freq, NF, out, jm, ws);
			else
				response_eval(m, p, freq, NF, out, ws);
		n += batch;
		t = bench_now() - t0;
	} while (t < secs);
	return n / t;
}

int
main(int argc, char **argv)
{
	static const char *const name[RUN_KINDS] = {
		"model_evals_per_s", "model_jacobians_per_s",
		"model_jacobians_stht_per_s", "model_jacobians_rows_per_s",
		"model_jacobians_stht_phase_per_s",
		"model_evals_stht_phase_per_s"
	};
	static const char *const unit[RUN_KINDS] = {
		"evals/s", "jac/s", "jac/s", "jac/s", "jac/s", "evals/s"
	};
	/* name: med[a][da] / med[b][db] (d 1: the diagonal model) */
	static const struct {
		const char *name;
		int a, da, b, db;
	} ratios[] = {
		{ "model_evals_diag_ratio", RUN_EVAL, 1, RUN_EVAL, 0 },
		{ "model_jacobians_diag_ratio", RUN_JAC, 1, RUN_JAC, 0 },
		{ "model_jacobians_stht_diag_ratio", RUN_JAC_STHT, 1,
		  RUN_JAC_STHT, 0 },
		{ "model_jacobians_rows_diag_ratio", RUN_JAC_ROWS, 1,
		  RUN_JAC_ROWS, 0 },
		{ "model_jacobians_stht_phase_ratio", RUN_JAC_PHASE, 0,
		  RUN_JAC_STHT, 0 },
		{ "model_jacobians_stht_phase_ratio_diag", RUN_JAC_PHASE, 1,
		  RUN_JAC_STHT, 1 },
		{ "model_evals_stht_phase_ratio", RUN_EVAL_PHASE, 0, RUN_EVAL,
		  0 },
		{ "model_evals_stht_phase_ratio_diag", RUN_EVAL_PHASE, 1,
		  RUN_EVAL, 1 },
	};
	static model m;
	static double p[2][MODEL_MAX_PARAM];
	double freq[NF], out[CH_COUNT * NF], *jm;
	double r[RUN_KINDS][2][ROUNDS], med[RUN_KINDS][2];
	response_ws *ws;
	int k, d, q;

	(void)argc;
	(void)argv;
	model_paper15(&m);
	for (d = 0; d < 2; d++)
		fill(&m, p[d], d);
	for (k = 0; k < NF; k++)
		freq[k] = 0.5 * (k + 1);
	ws = response_alloc(&m, NF);
	jm = malloc(sizeof *jm * CH_COUNT * NF * m.np);
	jph = malloc(sizeof *jph * CH_COUNT * NF * m.np);
	if (ws == NULL || jm == NULL || jph == NULL) {
		fprintf(stderr, "bench_model: out of memory\n");
		return 1;
	}
	for (d = 0; d < 2; d++)
		if (response_jacobian(&m, p[d], freq, NF, out, jm, ws) !=
		    BD_OK) {
			fprintf(stderr, "bench_model: the benchmark model is "
			    "singular\n");
			return 1;
		}
	for (q = 0; q < ROUNDS; q++)
		for (k = 0; k < RUN_KINDS; k++)
			for (d = 0; d < 2; d++)
				r[k][d][q] = rate(k, ROUND_S, &m, p[d], freq,
				    out, jm, ws);
	for (k = 0; k < RUN_KINDS; k++)
		for (d = 0; d < 2; d++)
			med[k][d] = bench_median(r[k][d], ROUNDS);
	for (k = 0; k < RUN_KINDS; k++) {
		printf("%s %.0f %s\n", name[k], med[k][0], unit[k]);
		if (k == RUN_EVAL)
			printf("eval_us %.2f us\n", 1e6 / med[k][0]);
	}
	for (k = 0; k < RUN_KINDS; k++)
		printf("%s_diag %.0f %s\n", name[k], med[k][1], unit[k]);
	for (k = 0; k < (int)(sizeof ratios / sizeof ratios[0]); k++)
		printf("%s %.2f x\n", ratios[k].name,
		    med[ratios[k].a][ratios[k].da] /
		    med[ratios[k].b][ratios[k].db]);
	free(jm);
	free(jph);
	response_free(ws);
	return 0;
}
