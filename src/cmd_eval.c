/* cmd_eval.c - eval and poles: how good and how physical a model is. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "objective.h"
#include "poles.h"
#include "response_check.h"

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


int
cmd_check_accuracy(session *s, const model *m)
{
	response_accuracy acc;
	response_ws *ws;
	unsigned mask = 0;
	int ch, rc;

	if (s->data == NULL)
		return 0;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(s->data, ch) > 0)
			mask |= 1u << ch;
	ws = response_alloc(m, s->data->n);
	if (ws == NULL)
		return 0;
	rc = response_check(m, NULL, s->data->freq, s->data->n, mask, ws,
	    &acc);
	response_free(ws);
	if (rc != BD_OK || acc.nbad == 0)
		return 0;
	cmd_warn(s, "the response solve keeps too few digits at %d "
	    "frequencies: %s at %g Hz is off by %.2g relative to a "
	    "long-double solve, so J is not reliable; stiffnesses that span "
	    "many decades cause this (see 'show params', 'bound')", acc.nbad,
	    channel_name(acc.worst_ch), acc.worst_freq, acc.worst_rel);
	return 1;
}

/* eval check: J of the long-double reference solve, and how far the
 * engine's moduli are from it. */
static int
eval_reference(session *s)
{
	const table *t = s->data;
	const model *m = S_MODEL(s);
	double *out = malloc(sizeof *out * (size_t)(CH_COUNT * t->n + 1));
	double total = 0.0;
	response_accuracy acc;
	response_ws *ws = response_alloc(m, t->n);
	unsigned mask = 0;
	int ch, k, rc;

	if (out == NULL || ws == NULL) {
		free(out);
		response_free(ws);
		return cmd_error(s, "out of memory");
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0)
			mask |= 1u << ch;
	rc = response_reference(m, NULL, t->freq, t->n, out);
	if (rc == BD_OK)
		rc = response_check(m, NULL, t->freq, t->n, mask, ws, &acc);
	response_free(ws);
	if (rc != BD_OK) {
		free(out);
		return cmd_error(s, "eval check: %s", bd_strerror(rc));
	}
	for (ch = 0; ch < CH_COUNT; ch++) {
		double J = 0.0;

		if (!(mask & 1u << ch))
			continue;
		for (k = 0; k < t->n; k++)
			if (!isnan(t->val[ch][k]))
				J += (out[ch * t->n + k] - t->val[ch][k]) *
				    (out[ch * t->n + k] - t->val[ch][k]);
		printf("reference J %s %.10g\n", channel_name(ch), J);
		total += J;
	}
	printf("reference J total %.10g\n", total);
	printf("accuracy: worst relative difference %.3g (%s at %g Hz), "
	    "%d of %d frequencies above %g\n", acc.worst_rel,
	    channel_name(acc.worst_ch), acc.worst_freq, acc.nbad, t->n,
	    RESPONSE_CHECK_RTOL);
	free(out);
	return CMD_OK;
}

static int
cmd_eval(session *s, int argc, char **argv)
{
	objective_result r;
	int ch, check = argc == 2 && strcmp(argv[1], "check") == 0;

	if (argc != 1 && !check)
		return cmd_usage(s, cmd_find("eval"));
	if (cmd_objective(s, &r) != CMD_OK)
		return CMD_FAIL;
	if (!check)
		cmd_check_accuracy(s, S_MODEL(s));
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch])
			printf("J %s %.10g\n", channel_name(ch), r.J[ch]);
	printf("J total %.10g\n", r.total);
	if (!isnan(r.global))
		printf("J global %.10g\n", r.global);
	return check ? eval_reference(s) : CMD_OK;
}

static const char *const eval_words[] = { "check", NULL };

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
	printf("%-24s %10s %8s\n", "eigenvalue (rad/s)", "f (Hz)", "zeta");
	for (i = 0; i < r->n; i++) {
		double re = r->re[i], im = r->im[i];
		double w = hypot(re, im);

		/* Conjugate pairs: show the one with im > 0 unless asked.
		 * zeta is 0.0 - re / w so that a pole on the axis shows 0,
		 * not -0. */
		if (!all && im < 0.0)
			continue;
		printf("%11.4g %+11.4gi %10.4g %8.3g%s\n", re, im,
		    fabs(im) / (2 * M_PI), w > 0 ? 0.0 - re / w : 0.0,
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
	printf("passive: %s\n", r->passive ? "yes" : "no");
	/* The verdict stands alone on the last line (the scripting
	 * contract); its reasons come on the line before. */
	if (r->stable && r->certified && r->nmarginal)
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
	{ "eval", "eval [check]", "errors J_i of the current model against "
	  "the data",
	  "Prints 'J CHANNEL VALUE' for each measured channel (eqs. 16-21),\n"
	  "'J total VALUE' (their sum) and, when the J_i* are known,\n"
	  "'J global VALUE' (eq. 22).  Warns when a dense long-double solve\n"
	  "of the same equations disagrees with the response by more than\n"
	  "1e-6 relative (the solve has lost its digits).  check: also prints\n"
	  "'reference J ...' from that solve and the worst difference.",
	  cmd_eval, eval_words },
	{ "poles", "poles [all]", "eigenvalues of the state matrix, stability, "
	  "passivity",
	  "Lists one eigenvalue of each conjugate pair (all: both) with its\n"
	  "frequency and damping ratio, flags each K and C that is asymmetric\n"
	  "or not positive semidefinite, and ends with 'passive: yes|no' and\n"
	  "'stable: yes|no'.", cmd_poles, poles_words },
	{ NULL }
};
