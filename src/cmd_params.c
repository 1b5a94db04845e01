/* cmd_params.c - set, freeze, thaw, bound: editing parameters by
 * selector; sensor: where the head's accelerometer sits and whether its
 * tilt is counted. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cmd_joint.h"
#include "params.h"
#include "fitprob.h"
#include "rules.h"
#include "selector.h"
#include "ties.h"
#include "util.h"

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
	int i, j, mirrored = 0, symmetric = s->constraint == FIT_SYMMETRIC ||
	    s->constraint == FIT_PSD;

	if (argc < 3)
		return cmd_usage(s, cmd_find("set"));
	if (argc == 3 && strchr(argv[1], '@') != NULL)
		return cmd_joint_set(s, argv[1], argv[2]);	/* K1[z,z]@a */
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
	int i, n, tied;

	if (argc < 2)
		return cmd_usage(s, cmd_find(argv[0]));
	n = cmd_select(s, argc - 1, argv + 1, mask);
	if (n < 0)
		return CMD_FAIL;
	for (i = 0, tied = 0; i < m->np; i++)
		if (mask[i] && !frozen && ties_find(m, i) >= 0)
			tied++;
		else if (mask[i])
			m->par[i].frozen = frozen;
	if (s->interactive)
		printf("%s %d %s\n", frozen ? "froze" : "thawed", n - tied,
		    n - tied == 1 ? "entry" : "entries");
	if (tied > 0)
		cmd_warn(s, "%d tied %s not thawed (untie to fit %s on %s own)",
		    tied, tied == 1 ? "entry" : "entries", tied == 1 ? "it" :
		    "them", tied == 1 ? "its" : "their");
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

static int
cmd_tie(session *s, int argc, char **argv)
{
	model *m = S_MODEL(s);
	bd_error err;
	char a[64], e[160];
	int n, np = m->np, t;

	if (argc < 4)
		return cmd_usage(s, cmd_find("tie"));
	if ((n = ties_parse(m, argc - 1, argv + 1, &err)) < 0)
		return cmd_error(s, "%s", err.msg);
	if (!s->interactive)
		return CMD_OK;
	if (m->np > np)
		printf("new factor %s = %.6g (free)\n", model_param_name(m, np,
		    a, sizeof a), m->par[np].value);
	t = m->ntie - 1;
	printf("tied %d %s", n, n == 1 ? "entry" : "entries");
	if (n == 1 && t >= 0)
		printf(": %s = %s", model_param_name(m, m->tie[t].target, a,
		    sizeof a), ties_expr(m, t, e, sizeof e));
	printf("\n");
	return CMD_OK;
}

static int
cmd_untie(session *s, int argc, char **argv)
{
	model *m = S_MODEL(s);
	unsigned char mask[MODEL_MAX_PARAM];
	int i, t, n = 0;

	if (argc < 2)
		return cmd_usage(s, cmd_find("untie"));
	if (cmd_select(s, argc - 1, argv + 1, mask) < 0)
		return CMD_FAIL;
	for (i = 0; i < m->np; i++)
		if (mask[i] && (t = ties_find(m, i)) >= 0) {
			ties_remove(m, t);
			n++;
		}
	if (n == 0)
		return cmd_error(s, "untie: none of the %s selected is tied",
		    "entries");
	if (s->interactive)
		printf("untied %d %s (frozen at %s value; thaw to fit)\n", n,
		    n == 1 ? "entry" : "entries", n == 1 ? "its" : "their");
	return CMD_OK;
}

/* sensor tilt on|off, sensor height H: the model-file lines of the same
 * words, on the current model. */
static int
cmd_sensor(session *s, int argc, char **argv)
{
	model *m = S_MODEL(s);
	bd_error err;
	double h;

	if (argc != 3)
		return cmd_usage(s, cmd_find("sensor"));
	if (strcmp(argv[1], "tilt") == 0) {
		if (strcmp(argv[2], "on") != 0 && strcmp(argv[2], "off") != 0)
			return cmd_error(s, "sensor tilt: '%s': expected on or "
			    "off", argv[2]);
		m->tilt = strcmp(argv[2], "on") == 0;
		if (m->tilt && model_rot_find(m, m->head, ROT_PITCH) < 0 &&
		    model_rot_find(m, m->head, ROT_ROLL) < 0)
			cmd_warn(s, "the head does not rotate: the tilt counts "
			    "once it pitches or rolls (rotation N pitch|roll in "
			    "a model file, or extend rotation)");
		return CMD_OK;
	}
	if (strcmp(argv[1], "height") != 0)
		return cmd_usage(s, cmd_find("sensor"));
	if (parse_value(s, argv[2], 0, &h) != CMD_OK)
		return CMD_FAIL;
	if (model_set_sensor_height(m, h, &err) != BD_OK)
		return cmd_error(s, "%s: '%s'", err.msg, argv[2]);
	return CMD_OK;
}

static const char *const sensor_words[] = { "tilt", "height", NULL };

const cmd cmd_table_params[] = {
	{ "set", "set SEL... VALUE", "set every entry the selector picks",
	  "Selectors: one entry K2[x,z] C4[y,y] m.pelvis m.seat eta3; a matrix\n"
	  "K3; wildcards K*[x,z] C2[*,y] m.*; groups K C diag offdiag all\n"
	  "masses free frozen.  m.seat is the seat mass (model files:\n"
	  "seatmass M); m.* and masses take it too.  Rotations: Kr6[pitch]\n"
	  "Cr6[roll] Kr6 Kr*[pitch] Kr Cr I.head[pitch] I.* h.head h.sensor\n"
	  "h.* and the group rotation.  Several words select\n"
	  "their union.  A value outside an entry's bounds is refused.  Under\n"
	  "constrain symmetric or psd an off-diagonal entry of K or C sets its\n"
	  "mirror K[c,r] too.  The editor follows the same rules.",
	  cmd_set, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "freeze", "freeze SEL...", "exclude entries from fitting", NULL,
	  cmd_freeze, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "thaw", "thaw SEL...", "include entries in fitting again", NULL,
	  cmd_thaw, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "bound", "bound SEL... MIN MAX", "bounds for fitting (-inf, inf allowed)",
	  "Values outside the new bounds are moved onto them, with a warning.",
	  cmd_bound, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "tie", "tie SEL... = [NUMBER*][FACTOR*]SOURCE",
	  "make entries follow another: K2[x,y] = 0.5*K3[x,y], C1 = alpha*K1",
	  "Each entry the selector picks follows the matching entry of SOURCE\n"
	  "(the k-th of each, when both pick as many: tie C2 = 0.5*C3), or the\n"
	  "one entry SOURCE names: target = NUMBER * FACTOR * source.  A FACTOR\n"
	  "is a fitted parameter of its own; a new name makes one, with the\n"
	  "mean ratio of the entries as its start: tie C1 = alpha*K1 is\n"
	  "Rayleigh damping with alpha fitted.  A tied entry is frozen; a fit\n"
	  "moves it with its source, with exact derivatives, and counts only\n"
	  "the source and the factor as free.  Ties do not chain.  Setting a\n"
	  "source moves its targets; setting a target is refused.  Under\n"
	  "constrain psd no K or C entry can be tied, under symmetric no\n"
	  "off-diagonal one (the constraint sets them).  show lists the ties,\n"
	  "model files and sessions keep them (tie lines).",
	  cmd_tie, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "untie", "untie SEL...", "entries no longer follow their source",
	  "They stay frozen at their values; thaw them to fit them.",
	  cmd_untie, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_SELECTOR), NULL },
	{ "sensor", "sensor tilt on|off | height H",
	  "the head accelerometer: its tilt counted, its height",
	  "sensor tilt on counts the gravity g theta that the head's\n"
	  "accelerometer reads when the head pitches or rolls by theta (default\n"
	  "off); sensor height H puts it H m above the head's joint (h.sensor,\n"
	  "frozen, >= 0).  Both are model-file lines, so save model and save\n"
	  "session keep them; undo takes them back.",
	  cmd_sensor, sensor_words, NULL, NULL, CMD_CHANGES_MODELS, NULL },
	{ NULL }
};
