/* cmd_differ.c - differ: which entries differ between data sets, by
 * joint fits with each entry shared and per set (cmd_joint_int.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cmd.h"
#include "cmd_joint_int.h"
#include "dataset.h"
#include "options.h"
#include "selector.h"
#include "util.h"

/* differ: an entry differs between the sets when letting it do lowers
 * AICc and BIC both by more than this (diagnose's threshold). */
#define DIFFER_DELTA 10.0

/* Words of differ: the selector words, the sets= value, and the rest
 * (options) from av[1] on. */
static int
differ_words(session *s, int argc, char **argv, char **sel, int *nsel,
    char **av, int *nav, const char **setsv)
{
	int i;

	*nsel = 0;
	*nav = 1;
	av[0] = argv[0];
	*setsv = "all";
	for (i = 1; i < argc; i++)
		if (strncmp(argv[i], "sets=", 5) == 0)
			*setsv = argv[i] + 5;
		else if (strchr(argv[i], '=') != NULL)
			av[(*nav)++] = argv[i];
		else
			sel[(*nsel)++] = argv[i];
	if (*nsel == 0)
		return cmd_error(s, "usage: differ SEL... [sets=A,B,...|all]");
	return CMD_OK;
}

/* The models of a differ run, one a set. */
typedef model *dmodels[JOINT_MAX_SETS];

static int
dmodels_alloc(dmodels d, int n)
{
	int i;

	for (i = 0; i < n; i++)
		if ((d[i] = malloc(sizeof *d[i])) == NULL)
			return BD_ERR_NOMEM;
	return BD_OK;
}

static void
dmodels_copy(dmodels to, model *const *from, int n)
{
	int i;

	for (i = 0; i < n; i++)
		memcpy(to[i], from[i], sizeof *to[i]);
}

/* A refine of j's sets under per, from the models from; j->m holds its
 * result and ic its criteria. */
static int
trial(session *s, jsetup *j, model *const *from, const unsigned char *per,
    const fit_options *o, residual_ic *ic)
{
	joint jp;
	joint_result res;

	dmodels_copy(j->m, from, j->n);
	if (jcmd_run(s, j, per, o, 0, 1, &jp, &res, ic, NULL) != CMD_OK)
		return CMD_FAIL;
	joint_free(&jp);
	return CMD_OK;
}

static int
passes(double da, double db)
{
	return da < -DIFFER_DELTA && db < -DIFFER_DELTA;
}

/* Forward selection: while letting one more selected entry be per set
 * passes, the one that lowers AICc most becomes per set.  best holds
 * the chosen fit's models and ic0 its criteria; da, db each entry's
 * last change (per minus shared) among those left shared. */
static int
differ_forward(session *s, jsetup *j, const unsigned char *want,
    unsigned char *per, const fit_options *o, dmodels best, dmodels cand,
    residual_ic *ic0, double *da, double *db)
{
	residual_ic ic, icb;
	int p, pick;

	for (;;) {
		pick = -1;
		for (p = 0; p < j->m[0]->np; p++) {
			if (!want[p] || per[p] || best[0]->par[p].frozen)
				continue;
			per[p] = 1;
			if (trial(s, j, best, per, o, &ic) != CMD_OK)
				return CMD_FAIL;
			per[p] = 0;
			da[p] = ic.aicc - ic0->aicc;
			db[p] = ic.bic - ic0->bic;
			if (passes(da[p], db[p]) && (pick < 0 || da[p] < da[pick])) {
				pick = p;
				icb = ic;
				dmodels_copy(cand, j->m, j->n);
			}
		}
		if (pick < 0)
			return CMD_OK;
		per[pick] = 1;
		*ic0 = icb;
		dmodels_copy(best, cand, j->n);
	}
}

/* The CV error of j's sets under per from the models from (joint_cv
 * with diagnose's folds). */
static int
cv_of(session *s, jsetup *j, model *const *from, const unsigned char *per,
    const fit_options *o, double *e)
{
	bd_error err;

	if (joint_cv(from, (const table *const *)j->view, j->n, per, o,
	    diag_default_options().nblocks, &session_interrupted, e, &err) !=
	    BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

/* Prints each selected entry's verdict: one chosen per set against it
 * shared again, one left shared by its last trial; beside dAICc and
 * dBIC the CV gain of per set over shared (1 - its held-out error over
 * the shared one's), which must pass diagnose's cv (0.1) too; its
 * cv_share rule, for a gain that the noise makes small, is not applied
 * here. */
static int
differ_print(session *s, jsetup *j, const unsigned char *want,
    unsigned char *per, const fit_options *o, dmodels best,
    const residual_ic *ic0, double *da, double *db)
{
	const double cv_min = diag_default_options().cv_min;
	residual_ic ic;
	char name[64];
	double cv0, cv, gain;
	int p, i, ic_ok, cv_ok;

	if (cv_of(s, j, best, per, o, &cv0) != CMD_OK)
		return CMD_FAIL;
	for (p = 0; p < best[0]->np; p++) {
		if (!want[p] || best[0]->par[p].frozen)
			continue;
		model_param_name(best[0], p, name, sizeof name);
		per[p] = !per[p];
		if (cv_of(s, j, best, per, o, &cv) != CMD_OK)
			return CMD_FAIL;
		per[p] = !per[p];
		gain = per[p] ? 1.0 - cv0 / cv : 1.0 - cv / cv0;
		if (per[p]) {
			per[p] = 0;
			if (trial(s, j, best, per, o, &ic) != CMD_OK)
				return CMD_FAIL;
			per[p] = 1;
			da[p] = ic0->aicc - ic.aicc;
			db[p] = ic0->bic - ic.bic;
		}
		ic_ok = per[p] != 0;
		cv_ok = gain > cv_min;
		printf("%s %s between the sets (dAICc %.1f, dBIC %.1f, CV gain "
		    "%.2f)", name, ic_ok && cv_ok ? "differs" : "does not differ",
		    da[p], db[p], gain);
		if (ic_ok && !cv_ok)
			printf(": AICc and BIC say it differs, cross-validation "
			    "does not");
		else if (!ic_ok && cv_ok)
			printf(": cross-validation says it differs, AICc and BIC "
			    "do not");
		for (i = 0; ic_ok && cv_ok && i < j->n; i++)
			printf("%s %s %.6g", i ? "" : ":", s->sets[j->idx[i]]->name,
			    best[i]->par[p].value);
		printf("\n");
	}
	return CMD_OK;
}

static int
cmd_differ(session *s, int argc, char **argv)
{
	char **sel = malloc(sizeof *sel * (size_t)argc);
	char **av = malloc(sizeof *av * (size_t)argc);
	unsigned char per[MODEL_MAX_PARAM], want[MODEL_MAX_PARAM];
	double da[MODEL_MAX_PARAM], db[MODEL_MAX_PARAM];
	dmodels best = { NULL }, cand = { NULL };
	const char *setsv;
	fit_options o;
	jsetup j = { 0 };
	residual_ic ic0;
	int nsel, nav, p, i, rc = CMD_FAIL;

	if (sel == NULL || av == NULL)
		goto out;
	if (differ_words(s, argc, argv, sel, &nsel, av, &nav, &setsv) !=
	    CMD_OK || cmd_select(s, nsel, sel, want) < 0 ||
	    options_fit_read(s, nav, av, &o) != CMD_OK ||
	    jcmd_objective(s, &o) != CMD_OK ||
	    jcmd_setup_open(s, setsv, &j) != CMD_OK)
		goto out;
	if (dmodels_alloc(best, j.n) != BD_OK ||
	    dmodels_alloc(cand, j.n) != BD_OK) {
		cmd_error(s, "out of memory");
		goto out;
	}
	jcmd_per_mask(s, per);
	for (p = 0; p < S_MODEL(s)->np; p++)
		if (want[p])
			per[p] = 0;
	dmodels_copy(best, j.m, j.n);
	if (trial(s, &j, best, per, &o, &ic0) != CMD_OK)
		goto out;
	dmodels_copy(best, j.m, j.n);
	printf("all shared: ");
	jcmd_print_ic(&ic0);
	if (differ_forward(s, &j, want, per, &o, best, cand, &ic0, da, db) ==
	    CMD_OK)
		rc = differ_print(s, &j, want, per, &o, best, &ic0, da, db);
out:
	for (i = 0; i < JOINT_MAX_SETS; i++) {
		free(best[i]);
		free(cand[i]);
	}
	jcmd_setup_free(&j);
	free(sel);
	free(av);
	return rc;
}

const cmd cmd_table_differ[] = {
	{ "differ", "differ SEL... [sets=A,B,...|all]", "say which entries "
	  "differ between data sets (joint fits, AICc, BIC and CV)",
	  "Refines the joint fit of the sets (all by default) with every\n"
	  "entry SEL selects shared (and the entries 'per' marks per set),\n"
	  "then, from there, each selected free entry per set in turn, and\n"
	  "compares the two by AICc and BIC (n every set's measured values, k\n"
	  "the joint variables + 1): an entry differs when both fall by more\n"
	  "than 10, one entry at a time, the best first (forward selection).\n"
	  "Beside them it gives the CV gain of per set over shared, as\n"
	  "diagnose does: 1 - the held-out error over the shared one's, on 5\n"
	  "interleaved folds of every set's frequencies, each refitted\n"
	  "without its fold; an entry differs only when the gain is above\n"
	  "0.1 too, and where AICc and CV disagree the line says so.  It\n"
	  "prints 'K1[z,z] differs between the sets (dAICc -1101.2, dBIC\n"
	  "-1093.5, CV gain 0.96): a 32439.3 b 45715.6 c 62547.8' and\n"
	  "'C1[z,z] does not differ ...', and leaves the model as it was.\n"
	  "Start from a joint fit (fit sets=...), since differ refines.",
	  cmd_differ, NULL, NULL, NULL, CMD_ARGS(ARG_SELECTOR), NULL },
	{ NULL }
};
