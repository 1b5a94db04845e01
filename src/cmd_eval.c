/* cmd_eval.c - eval and poles: how good and how physical a model is. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "objective.h"
#include "poles.h"

/* Evaluates the current model against the data into r.  Reports errors
 * and returns CMD_FAIL; a singular system is reported as a warning. */
int
cmd_objective(session *s, objective_result *r)
{
	response_ws *ws;
	int rc;

	if (s->data == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	ws = response_alloc(S_MODEL(s), s->data->n);
	if (ws == NULL)
		return cmd_error(s, "out of memory");
	rc = objective_eval(S_MODEL(s), NULL, s->data, s->jstar, r, ws);
	response_free(ws);
	if (rc == BD_ERR_SINGULAR) {
		cmd_warn(s, "the system is singular at a data frequency");
		return CMD_OK;
	}
	if (rc != BD_OK)
		return cmd_error(s, "eval: %s", bd_strerror(rc));
	return CMD_OK;
}

static int
cmd_eval(session *s, int argc, char **argv)
{
	objective_result r;
	int ch;

	if (argc != 1)
		return cmd_usage(s, cmd_find("eval"));
	if (cmd_objective(s, &r) != CMD_OK)
		return CMD_FAIL;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch])
			printf("J %s %.10g\n", channel_name(ch), r.J[ch]);
	printf("J total %.10g\n", r.total);
	if (!isnan(r.global))
		printf("J global %.10g\n", r.global);
	/* An infinite J (an overflow, a singular system, a subnormal J_i*)
	 * is no result: the command fails, after showing which J (W5). */
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch] && !isfinite(r.J[ch]))
			return cmd_error(s, "eval: J %s is %g: no finite "
			    "objective", channel_name(ch), r.J[ch]);
	if (!isfinite(r.total) || (!isnan(r.global) && !isfinite(r.global)))
		return cmd_error(s, "eval: J %s is %g: no finite objective",
		    isfinite(r.total) ? "global" : "total",
		    isfinite(r.total) ? r.global : r.total);
	return CMD_OK;
}

void
cmd_print_unconstrained(const model *m, const poles_report *r)
{
	int count[AX_COUNT] = { 0 }, i, q;

	if (r->nunconstrained == 0)
		return;
	for (i = 0; i < r->nunconstrained; i++)
		count[r->unconstrained[i] % 3]++;
	printf("unconstrained:");
	for (q = 0; q < AX_COUNT; q++)
		if (count[q] == m->nseg)
			printf(" %c", axis_letter[q]);
	for (i = 0; i < r->nunconstrained; i++) {
		q = r->unconstrained[i];
		if (count[q % 3] != m->nseg)
			printf(" %s.%c", m->seg[q / 3].name, axis_letter[q % 3]);
	}
	printf(" (no connection reaches %s; left out of the stability "
	    "verdict)\n", r->nunconstrained == 1 ? "it" : "them");
}

static int
cmd_poles(session *s, int argc, char **argv)
{
	const model *m = S_MODEL(s);
	poles_report *r;
	bd_error err;
	int i, all = 0;

	if (argc > 2 || (argc == 2 && strcmp(argv[1], "all") != 0))
		return cmd_usage(s, cmd_find("poles"));
	all = argc == 2;
	r = malloc(sizeof *r);
	if (r == NULL)
		return cmd_error(s, "out of memory");
	if (poles_compute(m, NULL, r, &err) != BD_OK) {
		free(r);
		return cmd_error(s, "%s", err.msg);
	}
	/* fn = |lambda| / 2 pi is the undamped natural frequency papers
	 * quote; fd = |im| / 2 pi the damped one. */
	printf("%-24s %10s %8s %10s\n", "eigenvalue (rad/s)", "fn (Hz)",
	    "zeta", "fd (Hz)");
	for (i = 0; i < r->n; i++) {
		double re = r->re[i], im = r->im[i];
		double w = hypot(re, im);

		/* Conjugate pairs: show the one with im > 0 unless asked.
		 * zeta is 0.0 - re / w so that a pole on the axis shows 0,
		 * not -0. */
		if (!all && im < 0.0)
			continue;
		printf("%11.4g %+11.4gi %10.4g %8.3g %10.4g%s\n", re, im,
		    w / (2 * M_PI), w > 0 ? 0.0 - re / w : 0.0,
		    fabs(im) / (2 * M_PI),
		    re > 0.0 ? "  unstable" : re == 0.0 ? "  marginal" : "");
	}
	for (i = 0; i < m->nconn; i++)
		if (!r->k_symmetric[i] || !r->k_psd[i] || !r->c_symmetric[i] ||
		    !r->c_psd[i])
			printf("connection %d (%s->%s):%s%s%s%s\n", i + 1,
			    model_node_name(m, m->conn[i].from),
			    model_node_name(m, m->conn[i].to),
			    r->k_symmetric[i] ? "" : " K asymmetric",
			    r->k_psd[i] ? "" : " K not PSD",
			    r->c_symmetric[i] ? "" : " C asymmetric",
			    r->c_psd[i] ? "" : " C not PSD");
	cmd_print_unconstrained(m, r);
	printf("passive: %s\n", r->passive ? "yes" : "no");
	/* The verdict stands alone on the last line (the scripting
	 * contract); its reasons come on the line before. */
	if (r->n == 0)
		printf("(no connection reaches any degree of freedom)\n");
	else if (r->stable && r->certified && r->nmarginal)
		printf("(passive, K and C positive definite: stable by theorem; "
		    "%d slow modes are below the solver's resolution)\n",
		    r->nmarginal);
	else if (!r->stable)
		printf("(%d unstable, %d marginal eigenvalues)\n", r->nunstable,
		    r->nmarginal);
	printf("stable: %s\n", r->stable ? "yes" : "no");
	free(r);
	return CMD_OK;
}

static const char *const poles_words[] = { "all", NULL };

const cmd cmd_table_eval[] = {
	{ "eval", "eval", "errors J_i of the current model against the data",
	  "Prints 'J CHANNEL VALUE' for each measured channel (eqs. 16-21),\n"
	  "'J total VALUE' (their sum) and, when the J_i* are known,\n"
	  "'J global VALUE' (eq. 22).", cmd_eval, NULL },
	{ "poles", "poles [all]", "eigenvalues of the state matrix: fn, zeta, "
	  "fd; stability, passivity",
	  "Lists one eigenvalue of each conjugate pair (all: both) with its\n"
	  "undamped natural frequency fn = |lambda|/2pi, damping ratio zeta =\n"
	  "-re/|lambda| and damped frequency fd = |im|/2pi; flags each K and C\n"
	  "that is asymmetric or not positive semidefinite; names the\n"
	  "unconstrained axes (no connection reaches them: x and y of a\n"
	  "vertical-only model), which the verdict leaves out; and ends with\n"
	  "'passive: yes|no' and 'stable: yes|no'.", cmd_poles, poles_words },
	{ NULL }
};
