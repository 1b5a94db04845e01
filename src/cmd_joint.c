/* cmd_joint.c - several data sets fitted at once: per, unper, fit (ga,
 * refine) sets=A,B|all, report sets= (joint.h); differ is in cmd_differ.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cmd.h"
#include "cmd_joint.h"
#include "cmd_joint_int.h"
#include "dataset.h"
#include "diagnose.h"
#include "fit.h"
#include "fitlog.h"
#include "joint.h"
#include "options.h"
#include "rules.h"
#include "selector.h"
#include "util.h"

static joint_state *
state(session *s)
{
	if (s->joint == NULL)
		s->joint = calloc(1, sizeof *s->joint);
	return s->joint;
}

void
jcmd_setup_free(jsetup *j)
{
	int i;

	for (i = 0; i < j->n; i++) {
		table_free(j->view[i]);
		free(j->m[i]);
	}
	j->n = 0;
}

/* The sets named by v ("all" or NAME,NAME,...) into j->idx. */
static int
parse_sets(session *s, const char *v, jsetup *j)
{
	char buf[1024], *w, *save = NULL;
	int i;

	j->n = 0;
	if (strcmp(v, "all") == 0) {
		for (i = 0; i < s->nsets && i < JOINT_MAX_SETS; i++)
			j->idx[j->n++] = i;
	} else {
		snprintf(buf, sizeof buf, "%s", v);
		for (w = strtok_r(buf, ",", &save); w != NULL;
		    w = strtok_r(NULL, ",", &save)) {
			int k;

			if ((i = session_find_data(s, w)) < 0)
				return cmd_error(s, "sets=%s: no data set named "
				    "'%s' (see 'data')", v, w);
			for (k = 0; k < j->n; k++)
				if (j->idx[k] == i)
					return cmd_error(s, "sets=%s: %s is named "
					    "twice", v, w);
			if (j->n == JOINT_MAX_SETS)
				return cmd_error(s, "sets=%s: at most %d sets",
				    v, JOINT_MAX_SETS);
			j->idx[j->n++] = i;
		}
	}
	if (j->n < 2)
		return cmd_error(s, "sets=%s: a joint fit needs two data sets "
		    "or more (%d loaded)", v, s->nsets);
	return CMD_OK;
}

/* Builds each set's view and model: the current model with the values
 * stored for that set of its per-set entries. */
int
jcmd_setup_open(session *s, const char *v, jsetup *j)
{
	const model *base = S_MODEL(s);
	char name[64];
	bd_error err;
	int i, p, n;

	if (parse_sets(s, v, j) != CMD_OK)
		return CMD_FAIL;
	n = j->n;
	j->n = 0;
	for (i = 0; i < n; i++) {
		const dataset *d = s->sets[j->idx[i]];
		double x;

		if ((j->m[i] = malloc(sizeof *j->m[i])) == NULL) {
			jcmd_setup_free(j);
			return cmd_error(s, "out of memory");
		}
		if (dataset_view(d, &j->view[i], &err) != BD_OK) {
			free(j->m[i]);
			jcmd_setup_free(j);
			return cmd_error(s, "data set %s: %s", d->name, err.msg);
		}
		j->n = i + 1;
		memcpy(j->m[i], base, sizeof *base);
		for (p = 0; p < base->np; p++) {
			model_param_name(base, p, name, sizeof name);
			if (joint_state_is_per(s->joint, name) &&
			    joint_state_get(s->joint, d->name, name, &x))
				j->m[i]->par[p].value = x;
		}
	}
	return CMD_OK;
}

/* per[p] = 1 for each entry of the current model marked per set. */
int
jcmd_per_mask(session *s, unsigned char *per)
{
	const model *m = S_MODEL(s);
	char name[64];
	int p, n = 0;

	for (p = 0; p < m->np; p++) {
		model_param_name(m, p, name, sizeof name);
		per[p] = (unsigned char)joint_state_is_per(s->joint, name);
		n += per[p];
	}
	return n;
}

/* The objective of joint fits: noise units (noise, or weighted). */
int
jcmd_objective(session *s, fit_options *o)
{
	if (o->objective == FIT_OBJ_AUTO)
		o->objective = FIT_OBJ_NOISE;
	if (o->objective != FIT_OBJ_NOISE && o->objective != FIT_OBJ_WEIGHTED)
		return cmd_error(s, "a joint fit sums the sets in noise units: "
		    "use 'objective noise' (or auto, or weighted)");
	return CMD_OK;
}

/* Keeps the joint fit's result: the per-set values by set name, and in
 * the current model the shared values with the per-set ones of the
 * current set (of the first set when the current one is not fitted). */
static int
keep(session *s, const jsetup *j, const unsigned char *per)
{
	model *cur = S_MODEL(s);
	char name[64];
	int i, p, from = 0;

	for (i = 0; i < j->n; i++) {
		if (j->idx[i] == s->curset)
			from = i;
		for (p = 0; p < cur->np; p++) {
			if (!per[p])
				continue;
			model_param_name(cur, p, name, sizeof name);
			if (joint_state_put(state(s), s->sets[j->idx[i]]->name,
			    name, j->m[i]->par[p].value) != BD_OK)
				return cmd_error(s, "out of memory");
		}
	}
	for (p = 0; p < cur->np; p++)
		cur->par[p].value = j->m[from]->par[p].value;
	return CMD_OK;
}

/* Runs one joint fit of j's models under per and o; fills ic and, when
 * interrupted is not NULL, sets it when SIGINT stopped the fit (its best
 * point kept).  Without interrupted an interrupt is an error (differ). */
int
jcmd_run(session *s, jsetup *j, const unsigned char *per,
    const fit_options *o, int do_ga, int do_refine, joint *jp,
    joint_result *res, residual_ic *ic, int *interrupted)
{
	bd_error err;
	int rc;

	rc = joint_init(jp, j->m, (const table *const *)j->view, j->n, per, o,
	    &err);
	if (rc != BD_OK)
		return cmd_error(s, "%s", err.msg);
	rc = do_ga && do_refine ? joint_fit_starts(jp, per, o,
	    &session_interrupted, res, &err) : joint_fit(jp, o, do_ga,
	    do_refine, &session_interrupted, res, &err);
	if (rc == BD_ERR_INTERRUPTED) {
		session_use_interrupt(s);
		if (interrupted == NULL) {
			joint_free(jp);
			return cmd_error(s, "interrupted; the model is as it was");
		}
		*interrupted = 1;
	} else if (rc != BD_OK) {
		joint_free(jp);
		return cmd_error(s, "%s", err.msg);
	}
	if (joint_criteria(jp, ic, &err) != BD_OK) {
		joint_free(jp);
		return cmd_error(s, "%s", err.msg);
	}
	return CMD_OK;
}

void
jcmd_print_ic(const residual_ic *ic)
{
	printf("chi2 %.6g  n %d  k %d  aicc %.6g  bic %.6g\n", ic->chi2, ic->n,
	    ic->k, ic->aicc, ic->bic);
}

/* The free entries after a joint fit: "NAME value" shared, "NAME@SET
 * value" per set. */
static void
print_vars(session *s, const jsetup *j, const unsigned char *per)
{
	const model *m = j->m[0];
	char name[64];
	int i, p;

	for (p = 0; p < m->np; p++) {
		if (m->par[p].frozen)
			continue;
		model_param_name(m, p, name, sizeof name);
		if (!per[p]) {
			printf("  %-24s %.6g\n", name, m->par[p].value);
			continue;
		}
		for (i = 0; i < j->n; i++)
			printf("  %s@%-*s %.6g\n", name, (int)(23 - strlen(name)),
			    s->sets[j->idx[i]]->name, j->m[i]->par[p].value);
	}
}

/* Logs the joint fit (fitlog.h), or warns that it cannot. */
static void
log_fit(session *s, const char *kind, const jsetup *j, const joint *jp,
    const unsigned char *per, const fit_options *o, const joint_result *res)
{
	const char *names[JOINT_MAX_SETS];
	bd_error err;
	int i;

	for (i = 0; i < j->n; i++)
		names[i] = s->sets[j->idx[i]]->name;
	if (fitlog_add_joint(s->fits, kind, S_MODEL(s), o, jp, names, per,
	    res, res->nstarts, &err) != BD_OK)
		cmd_warn(s, "%s; this fit is not logged", err.msg);
}

int
cmd_joint_stage(session *s, int argc, char **argv, int do_ga, int do_refine)
{
	char **av = malloc(sizeof *av * (size_t)argc), setsv[1024];
	unsigned char per[MODEL_MAX_PARAM];
	fit_options o;
	jsetup j = { 0 };
	joint jp;
	joint_result res;
	residual_ic ic;
	int i, n = 0, rc, cut = 0;

	if (av == NULL)
		return cmd_error(s, "out of memory");
	setsv[0] = '\0';
	for (i = 0; i < argc; i++)
		if (strncmp(argv[i], "sets=", 5) == 0)
			snprintf(setsv, sizeof setsv, "%s", argv[i] + 5);
		else
			av[n++] = argv[i];
	rc = options_fit_read(s, n, av, &o);
	free(av);
	if (rc != CMD_OK || jcmd_objective(s, &o) != CMD_OK ||
	    jcmd_setup_open(s, setsv, &j) != CMD_OK)
		return CMD_FAIL;
	jcmd_per_mask(s, per);
	if (do_ga)
		cmd_outcome_seed(s, (unsigned long)o.ga.seed);
	rc = jcmd_run(s, &j, per, &o, do_ga, do_refine, &jp, &res, &ic, &cut);
	if (rc == CMD_OK) {
		printf("joint %s of %d data sets: %d variables, %d shared, "
		    "%d per set; objective %s\n", argv[0], j.n, jp.n,
		    jp.nshared, jp.n - jp.nshared, o.objective ==
		    FIT_OBJ_WEIGHTED ? "weighted" : "noise");
		printf("value %.6g -> %.6g (%s; ", res.start_value,
		    res.final_value, res.message);
		if (res.nstarts > 0)
			printf("%d start%s%s, ", res.nstarts, res.nstarts == 1 ?
			    "" : "s", res.budget_hit ? " (the budget's)" : "");
		printf("%d generations, %d iterations, %.3f s)\n", res.ga_gens,
		    res.iterations, res.time_s);
		jcmd_print_ic(&ic);
		print_vars(s, &j, per);
		rc = keep(s, &j, per);
		if (rc == CMD_OK)
			log_fit(s, argv[0], &j, &jp, per, &o, &res);
		joint_free(&jp);
		if (cut)
			cmd_warn(s, "interrupted; the best parameters found "
			    "are kept");
	}
	jcmd_setup_free(&j);
	return rc;
}

/* The name of joint variable i: "K1[z,z]" shared, "K1[z,z]@a" per set. */
static void
var_name(session *s, const joint *jp, const jsetup *j, int i, char *buf,
    size_t size)
{
	char name[64];
	int sv = jp->owner[i] < 0 ? 0 : jp->owner[i];

	fitprob_var_name(&jp->set[sv].fp, jp->src[i], name, sizeof name);
	if (jp->owner[i] < 0)
		snprintf(buf, size, "%s", name);
	else
		snprintf(buf, size, "%s@%s", name, s->sets[j->idx[sv]]->name);
}

int
cmd_joint_report(session *s, int argc, char **argv)
{
	unsigned char per[MODEL_MAX_PARAM];
	char name[96];
	const char *setsv = NULL;
	double *x = NULL, *se = NULL;
	fit_options o;
	jsetup j = { 0 };
	joint jp;
	residual_ic ic;
	bd_error err;
	int i, rc = CMD_FAIL;

	for (i = 1; i < argc; i++)
		if (strncmp(argv[i], "sets=", 5) == 0 && setsv == NULL)
			setsv = argv[i] + 5;
		else
			return cmd_error(s, "usage: report sets=A,B,...|all");
	if (options_fit_read(s, 1, argv, &o) != CMD_OK ||
	    jcmd_objective(s, &o) != CMD_OK ||
	    jcmd_setup_open(s, setsv, &j) != CMD_OK)
		return CMD_FAIL;
	jcmd_per_mask(s, per);
	if (joint_init(&jp, j.m, (const table *const *)j.view, j.n, per, &o,
	    &err) != BD_OK) {
		jcmd_setup_free(&j);
		return cmd_error(s, "%s", err.msg);
	}
	x = malloc(sizeof *x * (size_t)jp.n);
	se = malloc(sizeof *se * (size_t)jp.n);
	if (x == NULL || se == NULL)
		cmd_error(s, "out of memory");
	else if (joint_criteria(&jp, &ic, &err) != BD_OK ||
	    joint_std_errors(&jp, &ic, se, &err) != BD_OK)
		cmd_error(s, "%s", err.msg);
	else {
		printf("joint report of %d data sets: %d variables, %d shared, "
		    "%d per set\n", j.n, jp.n, jp.nshared, jp.n - jp.nshared);
		jcmd_print_ic(&ic);
		joint_start(&jp, x);
		printf("%-26s %14s %14s\n", "variable", "value", "std_error");
		for (i = 0; i < jp.n; i++) {
			var_name(s, &jp, &j, i, name, sizeof name);
			printf("%-26s %14.6g %14.3g\n", name, x[i], se[i]);
		}
		rc = CMD_OK;
	}
	free(x);
	free(se);
	joint_free(&jp);
	jcmd_setup_free(&j);
	return rc;
}

/* per SEL... marks entries per set; per alone lists them. */
static int
cmd_per(session *s, int argc, char **argv)
{
	unsigned char mask[MODEL_MAX_PARAM];
	const model *m = S_MODEL(s);
	joint_state *js = state(s);
	char name[64];
	int p, i, on = strcmp(argv[0], "per") == 0;

	if (js == NULL)
		return cmd_error(s, "out of memory");
	if (argc == 1 && on) {
		for (i = 0; i < js->nper; i++)
			printf("per %s\n", js->per[i]);
		for (i = 0; i < js->nval; i++)
			if (joint_state_is_per(js, js->val[i].par))
				printf("  %s@%s %.6g\n", js->val[i].par,
				    js->val[i].set, js->val[i].v);
		if (js->nper == 0)
			printf("no entry is per set: every entry is shared\n");
		return CMD_OK;
	}
	if (argc == 2 && !on && strcmp(argv[1], "all") == 0) {
		js->nper = 0;
		return CMD_OK;
	}
	if (argc == 1)
		return cmd_error(s, "usage: unper SEL...|all");
	if (cmd_select(s, argc - 1, argv + 1, mask) < 0)
		return CMD_FAIL;
	for (p = 0; p < m->np; p++)
		if (mask[p] && joint_state_mark(js, model_param_name(m, p, name,
		    sizeof name), on) != BD_OK)
			return cmd_error(s, "out of memory");
	return CMD_OK;
}

const cmd cmd_table_joint[] = {
	{ "per", "per [SEL...]", "mark entries as per data set in joint fits "
	  "(fit sets=); list them and their values",
	  "A joint fit (fit, ga or refine with sets=A,B,...|all) fits the\n"
	  "current model to several data sets at once.  Each entry is shared\n"
	  "(one value for every set) unless 'per SEL' marks it per set: each\n"
	  "set then has its own copy, named ENTRY@SET (K1[z,z]@a), with the\n"
	  "entry's flags and bounds, which 'per' lists, 'show K1[z,z]@a'\n"
	  "shows and 'set K1[z,z]@a 50000' sets (within the entry's bounds,\n"
	  "as set checks it); save session keeps them, and undo takes back\n"
	  "per, unper and set ENTRY@SET.\n"
	  "After a joint fit the model holds the shared values and the\n"
	  "current set's per-set ones (the first set's when the current one\n"
	  "was not fitted).  The objective sums every set's residuals in its\n"
	  "own noise units (objective noise, or weighted), so a set with more\n"
	  "points or less noise weighs more; the Jacobian stays analytic.\n"
	  "fit sets= runs fit's starts (starts=, screen_iter=, budget=) in\n"
	  "parallel on threads=, each a GA of its own seed and a short\n"
	  "refine, and refines the best in full; the same seed gives the same\n"
	  "fit whatever the thread count.\n"
	  "Under psd an entry L(K)[a,b] is per set when K[a,b] is.  The marks\n"
	  "are kept by name across models.",
	  cmd_per, NULL, NULL, NULL, CMD_CHANGES_MODELS |
	  CMD_ARGS(ARG_SELECTOR), NULL },
	{ "unper", "unper SEL...|all", "share entries between the data sets "
	  "again", NULL, cmd_per, NULL, NULL, NULL, CMD_CHANGES_MODELS |
	  CMD_ARGS(ARG_SELECTOR), NULL },
	{ NULL }
};

int
cmd_joint_wanted(int argc, char **argv)
{
	int i;

	for (i = 1; i < argc; i++)
		if (strncmp(argv[i], "sets=", 5) == 0)
			return 1;
	return 0;
}

/* Splits NAME@SET into the entry p of the current model and the set;
 * CMD_FAIL after an error naming word. */
static int
split_at(session *s, const char *word, int *p, const char **set)
{
	const char *at = strrchr(word, '@');
	char name[64];

	if (at == NULL || at == word || at[1] == '\0' ||
	    (size_t)(at - word) >= sizeof name)
		return cmd_error(s, "%s: expected ENTRY@SET (K1[z,z]@a)", word);
	snprintf(name, sizeof name, "%.*s", (int)(at - word), word);
	if ((*p = model_param_find(S_MODEL(s), name)) < 0)
		return cmd_error(s, "%s: model %s has no entry %s", word,
		    S_MODEL(s)->name, name);
	if (session_find_data(s, at + 1) < 0)
		return cmd_error(s, "%s: no data set named '%s' (see 'data')",
		    word, at + 1);
	*set = at + 1;
	return CMD_OK;
}

int
cmd_joint_set(session *s, const char *word, const char *value)
{
	model *m = S_MODEL(s);
	const char *set;
	char name[64];
	bd_error err;
	double v;
	int p, rc;

	if (split_at(s, word, &p, &set) != CMD_OK)
		return CMD_FAIL;
	if ((rc = util_parse_double(value, &v)) != BD_OK)
		return cmd_error(s, "'%s': %s", value, rc == BD_ERR_RANGE ?
		    "number out of range" : "not a number");
	model_param_name(m, p, name, sizeof name);
	/* set's own check, the message naming ENTRY@SET for ENTRY */
	if (rules_check(m, p, v, 0, &err) != BD_OK) {
		size_t len = strlen(name);

		if (strncmp(err.msg, name, len) == 0 && err.msg[len] == ':')
			return cmd_error(s, "%s%s", word, err.msg + len);
		return cmd_error(s, "%s: %s", word, err.msg);
	}
	if (state(s) == NULL || joint_state_put(s->joint, set, name, v) !=
	    BD_OK)
		return cmd_error(s, "out of memory");
	if (joint_state_is_per(s->joint, name) &&
	    strcmp(set, session_data_name(s)) == 0)
		m->par[p].value = v;
	return CMD_OK;
}

int
cmd_joint_show(session *s, const char *word)
{
	const char *set;
	char name[64];
	double v;
	int p;

	if (split_at(s, word, &p, &set) != CMD_OK)
		return CMD_FAIL;
	model_param_name(S_MODEL(s), p, name, sizeof name);
	if (!joint_state_get(s->joint, set, name, &v))
		return cmd_error(s, "%s: no value for data set %s yet (a joint "
		    "fit with 'per %s' stores one)", word, set, name);
	printf("%-26s %.6g%s\n", word, v, joint_state_is_per(s->joint, name) ?
	    "" : "  (not per set: 'per' marks it)");
	return CMD_OK;
}

void
cmd_joint_put(session *s, FILE *fp)
{
	const joint_state *js = s->joint;
	int i;

	if (js == NULL)
		return;
	for (i = 0; i < js->nper; i++)
		fprintf(fp, "per %s\n", js->per[i]);
	for (i = 0; i < js->nval; i++)
		if (session_find_data(s, js->val[i].set) >= 0 &&
		    model_param_find(S_MODEL(s), js->val[i].par) >= 0)
			fprintf(fp, "set %s@%s %.17g\n", js->val[i].par,
			    js->val[i].set, js->val[i].v);
}
