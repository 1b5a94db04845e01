/* cmd_report.c - what every command uses: errors, warnings, usage,
 * key=value options, "did you mean", the nesting of scripts (cmd.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "dataset.h"
#include "util.h"

/* Commands running: 1 inside a command typed or read from the script,
 * more inside one that runs others (source). */
static int depth;

const char *const cmd_to_word[] = { "to", NULL };

/* The edit distance of a and b (insertions, deletions, substitutions,
 * and swaps of neighbours), or 3 when it is more than 2. */
static int
distance(const char *a, const char *b)
{
	int la = (int)strlen(a), lb = (int)strlen(b), i, j;
	int d[34][34];

	if (la > 32 || lb > 32 || abs(la - lb) > 2)
		return 3;
	for (i = 0; i <= la; i++)
		d[i][0] = i;
	for (j = 0; j <= lb; j++)
		d[0][j] = j;
	for (i = 1; i <= la; i++)
		for (j = 1; j <= lb; j++) {
			int v = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);

			if (d[i - 1][j] + 1 < v)
				v = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < v)
				v = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] &&
			    a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < v)
				v = d[i - 2][j - 2] + 1;
			d[i][j] = v;
		}
	return d[la][lb] > 2 ? 3 : d[la][lb];
}

const char *
cmd_nearest(const char *w, const char *const *list)
{
	const char *best = NULL;
	int bd = 3, k;

	for (; list != NULL && *list != NULL; list++)
		if ((k = distance(w, *list)) < bd && k > 0) {
			bd = k;
			best = *list;
		}
	return best;
}

static void
vreport(session *s, const char *kind, const char *fmt, va_list ap)
{
	fflush(stdout);
	/* At the terminal, but not for the lines of a sourced script. */
	if (s->interactive && depth <= 1)
		fprintf(stderr, "%s: ", kind);
	else
		fprintf(stderr, "%s:%ld: %s%s", s->script ? s->script : "<stdin>",
		    s->line, strcmp(kind, "error") == 0 ? "" : kind,
		    strcmp(kind, "error") == 0 ? "" : ": ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
}

int
cmd_error(session *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport(s, "error", fmt, ap);
	va_end(ap);
	return CMD_FAIL;
}

void
cmd_warn(session *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vreport(s, "warning", fmt, ap);
	va_end(ap);
}

int
cmd_usage(session *s, const cmd *c)
{
	return cmd_error(s, "usage: %s", c->usage);
}

int
cmd_keep_model(session *s, const model *m, const char *name)
{
	model *c = malloc(sizeof *c);
	int i;

	if (c == NULL)
		return cmd_error(s, "out of memory"), -1;
	memcpy(c, m, sizeof *c);
	if (name != NULL)
		snprintf(c->name, sizeof c->name, "%s", name);
	i = session_put_model(s, c);
	free(c);
	if (i < 0)
		cmd_error(s, "too many models in the session (%d)",
		    SESSION_MAX_MODELS);
	return i;
}

int
cmd_parse_options(session *s, int argc, char **argv, int first,
    const char *const *keys, const char **vals)
{
	int i, j, k;

	for (i = first; i < argc; i++) {
		const char *eq = strchr(argv[i], '=');
		size_t n;

		if (eq == NULL || eq == argv[i] || eq[1] == '\0')
			return cmd_error(s, "'%s': expected key=value", argv[i]);
		n = (size_t)(eq - argv[i]);
		for (k = 0; keys[k] != NULL; k++)
			if (strlen(keys[k]) == n &&
			    strncmp(keys[k], argv[i], n) == 0)
				break;
		if (keys[k] == NULL) {
			char known[256] = "";

			for (j = 0; keys[j] != NULL; j++) {
				strncat(known, j ? ", " : "", sizeof known -
				    strlen(known) - 1);
				strncat(known, keys[j], sizeof known -
				    strlen(known) - 1);
			}
			{
				char key[64];
				const char *near;

				snprintf(key, sizeof key, "%.*s", (int)n, argv[i]);
				if ((near = cmd_nearest(key, keys)) != NULL)
					return cmd_error(s, "unknown option '%s' "
					    "(did you mean '%s='? known: %s)", key,
					    near, known);
			}
			return cmd_error(s, "unknown option '%.*s' (known: %s)",
			    (int)n, argv[i], known);
		}
		/* The last of two values would win unseen (ga pop=8 pop=9). */
		for (j = first; j < i; j++)
			if (strncmp(argv[j], argv[i], n + 1) == 0)
				return cmd_error(s, "%.*s= given twice (%s and "
				    "%s)", (int)n, argv[i], argv[j], argv[i]);
		vals[k] = eq + 1;
	}
	return CMD_OK;
}

int
cmd_opt_number(session *s, const char *key, const char *v, double lo,
    double hi, double *out)
{
	double d;

	if (util_parse_double(v, &d) != BD_OK || d < lo || d > hi)
		return cmd_error(s, "%s=%s: expected a number in [%g, %g]", key,
		    v, lo, hi);
	*out = d;
	return CMD_OK;
}

int
cmd_whole(const char *v, double lo, double hi, double *out)
{
	double d;

	if (util_parse_double(v, &d) != BD_OK || d < lo || d > hi ||
	    d != floor(d))
		return BD_ERR_RANGE;
	*out = d;
	return BD_OK;
}

int
cmd_opt_whole(session *s, const char *key, const char *v, double lo,
    double hi, double *out)
{
	if (cmd_whole(v, lo, hi, out) != BD_OK)
		return cmd_error(s, "%s=%s: expected a whole number in "
		    "[%.0f, %.0f]", key, v, lo, hi);
	return CMD_OK;
}

int
cmd_nesting(void)
{
	return depth;
}

void
cmd_nesting_enter(void)
{
	depth++;
}

void
cmd_nesting_leave(void)
{
	depth--;
}

void
cmd_outcome_seed(session *s, unsigned long seed)
{
	if (s->outcome != NULL) {
		s->outcome->seeded = 1;
		s->outcome->seed = seed;
	}
}

void
cmd_outcome_verdict(session *s, const char *v)
{
	if (s->outcome != NULL)
		s->outcome->verdict = v;
}

/* The index of key in o, or -1. */
static int
outcome_find(const cmd_outcome *o, const char *key)
{
	int i;

	for (i = 0; o != NULL && i < o->nkeys; i++)
		if (strcmp(o->keys[i].key, key) == 0)
			return i;
	return -1;
}

const char *
cmd_outcome_get(const cmd_outcome *o, const char *key)
{
	int i = outcome_find(o, key);

	return i < 0 ? NULL : o->keys[i].text;
}

void
cmd_outcome_key(session *s, const char *key, const char *text)
{
	cmd_outcome *o = s->outcome;
	int i = outcome_find(o, key);

	if (o == NULL || (i < 0 && o->nkeys == CMD_OUTCOME_KEYS))
		return;
	if (i < 0) {
		i = o->nkeys++;
		snprintf(o->keys[i].key, sizeof o->keys[i].key, "%s", key);
	}
	snprintf(o->keys[i].text, sizeof o->keys[i].text, "%s", text);
}

void
cmd_outcome_num(session *s, const char *key, double v)
{
	char text[32];

	if (isnan(v))
		return;
	snprintf(text, sizeof text, "%.6g", v);
	cmd_outcome_key(s, key, text);
}

void
cmd_warn_replaces_data(session *s, const char *path)
{
	char *a = realpath(path, NULL), *b;
	int i;

	/* every data set's file, not only the current one's */
	for (i = 0; a != NULL && i < s->nsets; i++) {
		const char *dp = s->sets[i]->raw->path;

		b = dp != NULL ? realpath(dp, NULL) : NULL;
		if (b != NULL && strcmp(a, b) == 0) {
			cmd_warn(s, "%s: this replaces the loaded data file (the "
			    "data in the session stay as loaded; a saved "
			    "session replays the new file)", path);
			i = s->nsets;
		}
		free(b);
	}
	free(a);
}

int
cmd_take_to(session *s, int *argc, char **argv, const char **to)
{
	int i;

	*to = NULL;
	for (i = 1; i < *argc; i++)
		if (strcmp(argv[i], "to") == 0) {
			if (i != *argc - 2)
				return cmd_error(s, "%s: 'to' takes one FILE, at "
				    "the end", argv[0]);
			*to = argv[i + 1];
			*argc -= 2;
			cmd_warn_replaces_data(s, *to);
			return CMD_OK;
		}
	return CMD_OK;
}

const char *
cmd_unit_of(const char *name)
{
	size_t n = strlen(name);

	if (strncmp(name, "L(K", 3) == 0)
		return "sqrt(N/m)";
	if (strncmp(name, "L(C", 3) == 0)
		return "sqrt(N s/m)";
	if (name[0] == 'K' && name[1] >= '0' && name[1] <= '9')
		return "N/m";
	if (name[0] == 'C' && name[1] >= '0' && name[1] <= '9')
		return "N s/m";
	if (strncmp(name, "m.", 2) == 0)
		return "kg";
	if (strncmp(name, "sensor.", 7) == 0 && n > 2 &&
	    strcmp(name + n - 2, ".f") == 0)
		return "Hz";
	return "-";
}
