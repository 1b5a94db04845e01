/* cmd_params.c - set, freeze, thaw, bound: editing parameters by selector. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "params.h"
#include "fitprob.h"
#include "rules.h"
#include "selector.h"
#include "util.h"

/* For a selector that matched nothing: the parameter, matrix or group
 * name nearest to the first word that fails alone (edit distance <= 2),
 * or NULL.  The name is in a static buffer. */
static const char *
nearest_selector(const model *m, int nw, char **w)
{
	static const char *const groups[] = { "K", "C", "diag", "offdiag",
	    "all", "masses", "free", "frozen" };
	static char names[MODEL_MAX_PARAM + 2 * MODEL_MAX_CONN + 8][48];
	static char found[48];
	const char *list[MODEL_MAX_PARAM + 2 * MODEL_MAX_CONN + 9], *near;
	unsigned char mask[MODEL_MAX_PARAM];
	bd_error err;
	int i, k, n = 0;

	for (k = 0; k < 8; k++)
		snprintf(names[n++], sizeof names[0], "%s", groups[k]);
	for (i = 0; i < m->nconn; i++) {
		snprintf(names[n++], sizeof names[0], "K%d", i + 1);
		snprintf(names[n++], sizeof names[0], "C%d", i + 1);
	}
	for (i = 0; i < m->np; i++)
		model_param_name(m, i, names[n++], sizeof names[0]);
	for (i = 0; i < n; i++)
		list[i] = names[i];
	list[n] = NULL;
	for (k = 0; k < nw; k++)
		if (selector_match(m, 1, &w[k], mask, &err) < 0) {
			if ((near = cmd_nearest(w[k], list)) == NULL)
				return NULL;
			snprintf(found, sizeof found, "%s", near);
			return found;
		}
	return NULL;
}

/* Resolves the selector words argv[first..last) into mask.  Reports the
 * selector's error and returns -1, or returns the count. */
int
cmd_select(session *s, int nw, char **w, unsigned char *mask)
{
	bd_error err;
	int n;

	if (nw <= 0)
		return cmd_error(s, "no parameters selected"), -1;
	n = selector_match(S_MODEL(s), nw, w, mask, &err);
	if (n < 0) {
		const char *near = nearest_selector(S_MODEL(s), nw, w);

		if (near != NULL)
			return cmd_error(s, "%s (did you mean '%s'?)", err.msg,
			    near), -1;
		return cmd_error(s, "%s", err.msg), -1;
	}
	return n;
}

/* A number for set or bound: decimal, or -inf/inf where allowed. */
static int
parse_value(session *s, const char *word, int allow_inf, double *v)
{
	int rc;

	if (allow_inf && (strcmp(word, "inf") == 0 || strcmp(word, "+inf") == 0)) {
		*v = HUGE_VAL;
		return CMD_OK;
	}
	if (allow_inf && strcmp(word, "-inf") == 0) {
		*v = -HUGE_VAL;
		return CMD_OK;
	}
	rc = util_parse_double(word, v);
	if (rc == BD_ERR_RANGE)
		return cmd_error(s, "'%s': number out of range", word);
	if (rc != BD_OK)
		return cmd_error(s, "'%s': not a number", word);
	return CMD_OK;
}

static int
cmd_set(session *s, int argc, char **argv)
{
	model *m = S_MODEL(s);
	unsigned char mask[MODEL_MAX_PARAM];
	bd_error err;
	double v;
	int i, j, mirrored = 0, symmetric = s->constraint != FIT_FREE;

	if (argc < 3)
		return cmd_usage(s, cmd_find("set"));
	if (parse_value(s, argv[argc - 1], 0, &v) != CMD_OK)
		return CMD_FAIL;
	if (cmd_select(s, argc - 2, argv + 1, mask) < 0)
		return CMD_FAIL;
	/* Check everything before changing anything (rules.h: the editor
	 * follows the same rules). */
	for (i = 0; i < m->np; i++)
		if (mask[i] && rules_check(m, i, v, symmetric, &err) != BD_OK)
			return cmd_error(s, "%s", err.msg);
	for (i = 0; i < m->np; i++)
		if (mask[i]) {
			j = rules_mirror(m, i, symmetric);
			if (j >= 0 && !mask[j])
				mirrored++;
			rules_set(m, i, v, symmetric, &err);
		}
	if (mirrored > 0 && s->interactive)
		printf("set %d mirrored %s too (constrain %s keeps K and C "
		    "symmetric)\n", mirrored, mirrored == 1 ? "entry" :
		    "entries", cmd_constraint_names[s->constraint]);
	return CMD_OK;
}

static int
set_frozen(session *s, int argc, char **argv, int frozen)
{
	model *m = S_MODEL(s);
	unsigned char mask[MODEL_MAX_PARAM];
	int i, n;

	if (argc < 2)
		return cmd_usage(s, cmd_find(argv[0]));
	n = cmd_select(s, argc - 1, argv + 1, mask);
	if (n < 0)
		return CMD_FAIL;
	for (i = 0; i < m->np; i++)
		if (mask[i])
			m->par[i].frozen = frozen;
	if (s->interactive)
		printf("%s %d %s\n", frozen ? "froze" : "thawed", n,
		    n == 1 ? "entry" : "entries");
	return CMD_OK;
}

static int
cmd_freeze(session *s, int argc, char **argv)
{
	return set_frozen(s, argc, argv, 1);
}

static int
cmd_thaw(session *s, int argc, char **argv)
{
	return set_frozen(s, argc, argv, 0);
}

static int
cmd_bound(session *s, int argc, char **argv)
{
	model *m = S_MODEL(s);
	unsigned char mask[MODEL_MAX_PARAM];
	bd_error err;
	double lo, hi;
	int i, moved = 0;

	if (argc < 4)
		return cmd_usage(s, cmd_find("bound"));
	if (parse_value(s, argv[argc - 2], 1, &lo) != CMD_OK ||
	    parse_value(s, argv[argc - 1], 1, &hi) != CMD_OK)
		return CMD_FAIL;
	if (lo > hi)
		return cmd_error(s, "MIN %g is larger than MAX %g", lo, hi);
	if (cmd_select(s, argc - 3, argv + 1, mask) < 0)
		return CMD_FAIL;
	/* The values as the new bounds leave them must be ones the
	 * parameters can hold (W2: bound masses -100 100 let a fit end at a
	 * negative mass). */
	for (i = 0; i < m->np; i++) {
		double v = m->par[i].value;

		if (mask[i] && params_check(m, i, v < lo ? lo : v > hi ? hi : v,
		    lo, hi, &err) != BD_OK)
			return cmd_error(s, "%s", err.msg);
	}
	for (i = 0; i < m->np; i++) {
		model_param *p = &m->par[i];

		if (!mask[i])
			continue;
		p->lo = lo;
		p->hi = hi;
		if (p->value < lo || p->value > hi) {
			p->value = p->value < lo ? lo : hi;
			moved++;
		}
	}
	if (moved)
		cmd_warn(s, "%d %s moved into the new bounds", moved,
		    moved == 1 ? "value" : "values");
	return CMD_OK;
}

const cmd cmd_table_params[] = {
	{ "set", "set SEL... VALUE", "set every entry the selector picks",
	  "Selectors: one entry K2[x,z] C4[y,y] m.pelvis m.seat eta3; a matrix\n"
	  "K3; wildcards K*[x,z] C2[*,y] m.*; groups K C diag offdiag all\n"
	  "masses free frozen.  m.seat is the seat mass (model files:\n"
	  "seatmass M); m.* and masses take it too.  Several words select\n"
	  "their union.  A value outside an entry's bounds is refused.  Under\n"
	  "constrain symmetric or psd an off-diagonal entry of K or C sets its\n"
	  "mirror K[c,r] too.  The editor follows the same rules.",
	  cmd_set, NULL, NULL, NULL },
	{ "freeze", "freeze SEL...", "exclude entries from fitting", NULL,
	  cmd_freeze, NULL, NULL, NULL },
	{ "thaw", "thaw SEL...", "include entries in fitting again", NULL,
	  cmd_thaw, NULL, NULL, NULL },
	{ "bound", "bound SEL... MIN MAX", "bounds for fitting (-inf, inf allowed)",
	  "Values outside the new bounds are moved onto them, with a warning.",
	  cmd_bound, NULL, NULL, NULL },
	{ NULL }
};
