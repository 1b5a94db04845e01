/* cmd_settings.c - objective and constrain: what ga, refine and fit
 * minimise, and under which physical constraint. */
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "fitprob.h"
#include "options.h"

static int
word_index(const char *const *list, const char *w)
{
	int i;

	for (i = 0; list[i] != NULL; i++)
		if (strcmp(list[i], w) == 0)
			return i;
	return -1;
}

static int
cmd_objective(session *s, int argc, char **argv)
{
	bd_error err;
	int i;

	if (argc == 1) {
		if (s->objective == FIT_OBJ_AUTO && s->data != NULL)
			printf("objective auto (%s for these data)\n",
			    cmd_objective_names[fitprob_objective_auto(
			    s->data)]);
		else
			printf("objective %s\n",
			    cmd_objective_names[s->objective]);
		return CMD_OK;
	}
	if (argc != 2 || (i = word_index(cmd_objective_names, argv[1])) < 0)
		return cmd_usage(s, cmd_find("objective"));
	/* Data loaded later are checked by the fit itself. */
	if (i == FIT_OBJ_WEIGHTED && s->data != NULL &&
	    fitprob_weighted_check(s->data, &err) != BD_OK)
		return cmd_error(s, "%s: %s (the objective stays %s)",
		    s->data->path ? s->data->path : "data", err.msg,
		    cmd_objective_names[s->objective]);
	s->objective = i;
	return CMD_OK;
}

static const char *const constrain_keys[] = { "margin", NULL };
static const char *const constrain_words[] = { "resolved", "unresolved",
	NULL };

static int
cmd_constrain(session *s, int argc, char **argv)
{
	const char *v[1] = { NULL };
	char *ov[2] = { argv[0], NULL };
	double zeta = 0.0;
	int i, j, resolved = -1;

	if (argc == 1) {
		printf("# %s\n", options_constrain_note);
		options_put_setting(stdout, s, "constrain", 6);
		return CMD_OK;
	}
	if (argc >= 2 && strcmp(argv[1], "resolved") == 0) {
		char margin[40] = "";

		/* the usage alone reads as if resolved were not a word */
		if (s->margin > 0)
			snprintf(margin, sizeof margin, " margin=%g", s->margin);
		cmd_error(s, "constrain: the constraint comes first, then "
		    "resolved ('constrain %s%s resolved' keeps the current "
		    "one)", cmd_constraint_names[s->constraint], margin);
		return cmd_usage(s, cmd_find("constrain"));
	}
	if (argc > 4 || (i = word_index(cmd_constraint_names, argv[1])) < 0)
		return cmd_usage(s, cmd_find("constrain"));
	for (j = 2; j < argc; j++) {
		if (strcmp(argv[j], "resolved") == 0 && resolved < 0)
			resolved = 1;
		else if (strcmp(argv[j], "unresolved") == 0 && resolved < 0)
			resolved = 0;
		else if (strchr(argv[j], '=') != NULL && ov[1] == NULL)
			ov[1] = argv[j];
		else
			return cmd_usage(s, cmd_find("constrain"));
	}
	/* the option, after the command's name as cmd_parse_options reads */
	if (cmd_parse_options(s, ov[1] ? 2 : 1, ov, 1, constrain_keys, v) !=
	    CMD_OK)
		return CMD_FAIL;
	if (v[0] != NULL && cmd_opt_number(s, "margin", v[0], 0, 1, &zeta) != CMD_OK)
		return CMD_FAIL;
	s->constraint = i;
	s->margin = zeta;
	/* psd, symmetric and stable keep resolved unless told; a bare
	 * none is the paper's fit, without any constraint */
	s->resolved = resolved >= 0 ? resolved : i != FIT_FREE;
	return CMD_OK;
}

const cmd cmd_table_settings[] = {
	{ "objective", "objective [auto|sum|weighted|noise|global]", "show or choose "
	  "what ga, refine and fit minimise",
	  "auto, the default: noise when the data have _sd columns or hold\n"
	  "both STHT and APMS (their units differ), else sum.\n"
	  "sum: the plain sum of J_i (eqs. 16-21).\n"
	  "weighted: squared errors weighted by 1/sd^2.  It needs an _sd\n"
	  "column for every measured channel: refused at once, naming the\n"
	  "missing columns, when the loaded data lack one (the objective\n"
	  "stays); data loaded later without them make the fit fail.\n"
	  "noise: errors in noise units: 1/sd where the data have sd, else\n"
	  "the relative noise of each channel estimated from the measured\n"
	  "values alone (their scatter about a smooth local curve).\n"
	  "global: eq. 22, sum ((J_i - J_i*)/J_i*)^2; fit computes the J_i*\n"
	  "(one fit per channel) when they are missing.\n"
	  "Phase columns add a residual a phase value, wrap(model - measured)\n"
	  "in radians, times |y| (the measured modulus) under sum; under\n"
	  "weighted and noise over the phase sd, or without one times |y|/sd\n"
	  "(the modulus's sd or noise); global uses the moduli alone.\n"
	  "The J_i printed are always the paper's, unweighted; the phase\n"
	  "errors are printed apart (J CHANNEL_phase).",
	  cmd_objective, cmd_objective_names, NULL, NULL, 0, NULL },
	{ "constrain", "constrain [none|symmetric|psd|stable] [margin=ZETA] "
	  "[resolved|unresolved]",
	  "show or choose a physical constraint for fitting",
	  "The default is 'constrain none resolved': free K and C, every mode\n"
	  "decaying at 0.01 1/s at least and every mode among the measured\n"
	  "frequencies at pi times their spacing, so fits are stable and show\n"
	  "no peak the data cannot see.  symmetric, psd and stable keep\n"
	  "resolved unless 'unresolved' follows; a bare 'constrain none' fits\n"
	  "without any constraint, as the paper did, and its model may be\n"
	  "unstable (each fit says so).\n"
	  "symmetric ties K[r,c] = K[c,r] and C likewise (the r < c entry\n"
	  "carries the pair).  psd writes each K and C as L L^T, so every fit\n"
	  "is passive and stable; a penalty keeps each diagonal entry of K and\n"
	  "C below its upper bound (1e8 N/m and 1e6 N s/m where it has none).\n"
	  "stable keeps the full, non-symmetric K and C and adds a penalty on\n"
	  "every mode that decays slower than 0.01 1/s or whose damping ratio\n"
	  "is below ZETA (default 0.001).  margin=ZETA asks the same smallest\n"
	  "damping ratio of psd, symmetric or unconstrained fits.  resolved\n"
	  "also asks every mode whose frequency lies among the measured ones\n"
	  "to decay at least at pi times their spacing there: its half-power\n"
	  "band is then as wide as that spacing, so no mode fits between two\n"
	  "measured frequencies where the data cannot see it (eval warns of\n"
	  "such peaks).  With margin= or resolved every mode must also decay\n"
	  "at 0.01 1/s, so the fit is stable.",
	  cmd_constrain, cmd_constraint_names, constrain_keys,
	  constrain_words, 0, NULL },
	{ NULL }
};
