/* options.c - the tables of settings and options (see options.h). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli_report.h"
#include "fit.h"
#include "options.h"
#include "util.h"

/* How the field T.M is stored, decided by its type. */
#define STORE(T, M) _Generic(((T *)0)->M, int: OPT_INT, double: OPT_DOUBLE, \
	unsigned long: OPT_ULONG, unsigned long long: OPT_ULLONG)

static const char *const loss_names[] = { "none", "huber", "cauchy", NULL };
static const char *const from_names[] = { "start", "current", NULL };

/* The options of ga, refine and fit, once: X(key, type, min, max,
 * choices, field of fit_options, text).  The keys and the entries are
 * both made from this list, so they agree by construction.  fit's help
 * text gives some defaults; tests/unit_options holds it to
 * fit_default_options. */
#define FIT_OPTIONS(X) \
	X("pop", WHOLE, 4, 100000, NULL, ga.pop, G, "GA population size") \
	X("gens", WHOLE, 0, 1e7, NULL, ga.gens, G, "GA generations") \
	X("seed", WHOLE, 0, 4294967295.0, NULL, ga.seed, G, \
	    "GA seed; fit derives each start's from it") \
	X("threads", WHOLE, 0, 256, NULL, threads, G, \
	    "threads of the GA and parallel starts of fit; 0 = all cores") \
	X("time", NUMBER, 0, 1e6, NULL, ga.time_limit_s, G, \
	    "GA time limit in seconds; 0 = none") \
	X("target", NUMBER, -1e300, 1e300, NULL, ga.target, G, \
	    "the GA stops at this objective") \
	X("pc", NUMBER, 0, 1, NULL, ga.crossover_rate, G, "crossover rate") \
	X("pm", NUMBER, 0, 1, NULL, ga.mutation_rate, G, "mutation rate") \
	X("elite", WHOLE, 0, 1000, NULL, ga.elite, G, \
	    "best individuals kept unchanged; below pop") \
	X("max_iter", WHOLE, 0, 1e7, NULL, refine.max_iter, R, \
	    "refine iterations (fit: of the full refine)") \
	X("refine_time", NUMBER, 0, 1e6, NULL, refine.time_limit_s, R, \
	    "refine time limit in seconds") \
	X("loss", CHOICE, 0, 0, loss_names, refine.loss, R, \
	    "the robust loss") \
	X("loss_scale", NUMBER, 1e-300, 1e300, NULL, refine.loss_scale, R, \
	    "the loss's scale") \
	X("ftol", NUMBER, 0, 1, NULL, refine.function_tol, R, \
	    "refine's function tolerance") \
	X("gtol", NUMBER, 0, 1, NULL, refine.gradient_tol, R, \
	    "refine's gradient tolerance") \
	X("ptol", NUMBER, 0, 1, NULL, refine.parameter_tol, R, \
	    "refine's parameter tolerance") \
	X("starts", WHOLE, 1, 1000, NULL, starts, F, \
	    "fit's independent GA runs") \
	X("screen_iter", WHOLE, 0, 1e7, NULL, screen_iter, F, \
	    "fit's refine iterations for each start") \
	X("budget", NUMBER, 0.01, 1e6, NULL, budget_s, F, \
	    "fit's seconds for launching starts") \
	X("from", CHOICE, 0, 0, from_names, from, F, \
	    "fit's start: the model file's values or the current ones")

#define FIT_KEY(key, type, lo, hi, ch, field, who, text) key,
#define FIT_ENTRY(key, type, lo, hi, ch, field, who, text) \
	{ key, OPT_##type, lo, hi, ch, offsetof(fit_options, field), \
	  STORE(fit_options, field), NULL, 0, text },
/* The keys of one command: who pasted onto GA_ or REFINE_ keeps the key
 * or drops it. */
#define GA_KEY(key, type, lo, hi, ch, field, who, text) GA_##who(key)
#define GA_G(key) key,
#define GA_R(key)
#define GA_F(key)
#define REFINE_KEY(key, type, lo, hi, ch, field, who, text) REFINE_##who(key)
#define REFINE_G(key)
#define REFINE_R(key) key,
#define REFINE_F(key)

const char *const options_fit_keys[] = { FIT_OPTIONS(FIT_KEY) NULL };
const char *const options_ga_keys[] = { FIT_OPTIONS(GA_KEY) NULL };
const char *const options_refine_keys[] = { FIT_OPTIONS(REFINE_KEY) NULL };
const opt_entry options_fit[] = { FIT_OPTIONS(FIT_ENTRY) { NULL } };

#define SETTING(key, type, lo, hi, ch, field, line, sparse, text) \
	{ key, OPT_##type, lo, hi, ch, offsetof(session, field), \
	  STORE(session, field), line, sparse, text }

const opt_entry options_session[] = {
	SETTING("objective", CHOICE, 0, 0, cmd_objective_names, objective,
	    NULL, 0, "what ga, refine and fit minimise"),
	SETTING("constrain", CHOICE, 0, 0, cmd_constraint_names, constraint,
	    NULL, 0, "the physical constraint of fits"),
	SETTING("margin", NUMBER, 0, 1, NULL, margin, "constrain", 1,
	    "the smallest damping ratio asked of fits"),
	SETTING("resolved", FLAG, 0, 1, NULL, resolved, "constrain", 1,
	    "modes in the data's band as wide as its spacing"),
	SETTING("seed", WHOLE, 0, 4294967295.0, NULL, seed, NULL, 0,
	    "the default seed of ga and fit"),
	SETTING("threads", WHOLE, 0, 256, NULL, threads, NULL, 1,
	    "the default threads of ga, fit and diagnose; 0 = all cores"),
	{ NULL }
};

const opt_entry *
options_find(const opt_entry *tab, const char *name)
{
	for (; tab->name != NULL; tab++)
		if (strcmp(tab->name, name) == 0)
			return tab;
	return NULL;
}

static void *
field(const opt_entry *e, void *base)
{
	return (char *)base + e->offset;
}

double
options_value(const opt_entry *e, const void *base)
{
	const char *p = (const char *)base + e->offset;

	switch (e->store) {
	case OPT_INT:
		return *(const int *)p;
	case OPT_ULONG:
		return (double)*(const unsigned long *)p;
	case OPT_ULLONG:
		return (double)*(const unsigned long long *)p;
	default:
		return *(const double *)p;
	}
}

static void
set_value(const opt_entry *e, void *base, double d)
{
	void *p = field(e, base);

	switch (e->store) {
	case OPT_INT:
		*(int *)p = (int)d;
		break;
	case OPT_ULONG:
		*(unsigned long *)p = (unsigned long)d;
		break;
	case OPT_ULLONG:
		*(unsigned long long *)p = (unsigned long long)d;
		break;
	default:
		*(double *)p = d;
	}
}

/* Sets e from the text v: "KEY=V: expected ..." when it is not one. */
static int
parse_one(session *s, const opt_entry *e, const char *v, void *base)
{
	char words[256] = "";
	double d = 0.0;
	int i, n;

	switch (e->type) {
	case OPT_NUMBER:
		if (cmd_opt_number(s, e->name, v, e->min, e->max, &d) != CMD_OK)
			return CMD_FAIL;
		break;
	case OPT_WHOLE:
		if (cmd_opt_whole(s, e->name, v, e->min, e->max, &d) != CMD_OK)
			return CMD_FAIL;
		break;
	case OPT_CHOICE:
		for (n = 0; e->choices[n] != NULL; n++)
			if (strcmp(e->choices[n], v) == 0)
				break;
		if (e->choices[n] == NULL) {
			for (i = 0; i < n; i++)
				snprintf(words + strlen(words), sizeof words -
				    strlen(words), "%s%s", i == 0 ? "" : i ==
				    n - 1 ? " or " : ", ", e->choices[i]);
			return cmd_error(s, "%s=%s: expected %s", e->name, v,
			    words);
		}
		d = n;
		break;
	case OPT_FLAG:
		return cmd_error(s, "%s=%s: %s takes no value", e->name, v,
		    e->name);
	}
	set_value(e, base, d);
	return CMD_OK;
}

int
options_parse(session *s, int argc, char **argv, int first,
    const opt_entry *tab, const char *const *keys, void *base,
    const char **vals)
{
	int i;

	for (i = 0; tab[i].name != NULL; i++)
		vals[i] = NULL;
	if (cmd_parse_options(s, argc, argv, first, keys, vals) != CMD_OK)
		return CMD_FAIL;
	for (i = 0; tab[i].name != NULL; i++)
		if (vals[i] != NULL &&
		    parse_one(s, &tab[i], vals[i], base) != CMD_OK)
			return CMD_FAIL;
	return CMD_OK;
}

int
options_given(const opt_entry *tab, const char **vals, const char *name)
{
	const opt_entry *e = options_find(tab, name);

	return e != NULL && vals[e - tab] != NULL;
}

void
options_text(const opt_entry *e, const void *base, int digits, char *buf,
    size_t size)
{
	const void *p = (const char *)base + e->offset;

	if (e->type == OPT_CHOICE)
		snprintf(buf, size, "%s", e->choices[*(const int *)p]);
	else if (e->store == OPT_INT)
		snprintf(buf, size, "%d", *(const int *)p);
	else if (e->store == OPT_ULONG)
		snprintf(buf, size, "%lu", *(const unsigned long *)p);
	else if (e->store == OPT_ULLONG)
		snprintf(buf, size, "%llu", *(const unsigned long long *)p);
	else
		snprintf(buf, size, "%.*g", digits, *(const double *)p);
}

static void
put_value(FILE *fp, const opt_entry *e, const session *s, int digits)
{
	char buf[64];

	options_text(e, s, digits, buf, sizeof buf);
	fputs(buf, fp);
}

void
options_put_setting(FILE *fp, const session *s, const char *name,
    int digits)
{
	const opt_entry *e = options_find(options_session, name), *f;

	if (e == NULL || (e->sparse && options_value(e, s) == 0.0))
		return;
	fprintf(fp, "%s ", e->name);
	put_value(fp, e, s, digits);
	for (f = options_session; f->name != NULL; f++) {
		if (f->line == NULL || strcmp(f->line, name) != 0 ||
		    (f->sparse && options_value(f, s) == 0.0))
			continue;
		fprintf(fp, " %s", f->name);
		if (f->type != OPT_FLAG) {
			fputc('=', fp);
			put_value(fp, f, s, digits);
		}
	}
	/* constrain psd, symmetric and stable imply resolved (cmd_fit.c) */
	if (strcmp(name, "constrain") == 0 && s->constraint != FIT_FREE &&
	    !s->resolved)
		fputs(" unresolved", fp);
	fputc('\n', fp);
}

const char options_constrain_note[] = "the default 'constrain none "
    "resolved' keeps every mode decaying and, among the measured "
    "frequencies, as wide as their spacing; a bare 'constrain none' is the "
    "paper's unconstrained fit";

void
options_put_settings(FILE *fp, const session *s, const char *skip)
{
	const opt_entry *e;

	for (e = options_session; e->name != NULL; e++)
		if (e->line == NULL && (skip == NULL || strcmp(e->name, skip))) {
			options_put_setting(fp, s, e->name, 17);
			if (strcmp(e->name, "constrain") == 0)
				fprintf(fp, "# %s\n", options_constrain_note);
		}
}

int
options_setting_cmd(session *s, int argc, char **argv)
{
	const opt_entry *e = options_find(options_session, argv[0]);
	double n;

	if (e == NULL || e->type != OPT_WHOLE || e->line != NULL)
		return cmd_error(s, "%s: not a setting", argv[0]);
	if (argc == 1) {
		/* shown even at 0, unlike in a saved session */
		printf("%s ", e->name);
		put_value(stdout, e, s, 17);
		putchar('\n');
		return CMD_OK;
	}
	if (argc != 2)
		return cmd_usage(s, cmd_find(argv[0]));
	/* as the options of a command read it: 1e3 is 1000 */
	if (cmd_whole(argv[1], e->min, e->max, &n) != BD_OK)
		return cmd_error(s, "%s %s: expected a whole number in [%.0f, "
		    "%.0f]", e->name, argv[1], e->min, e->max);
	set_value(e, s, n);
	return CMD_OK;
}

/* Refuses an option of options_fit given (vals as options_parse fills
 * them) that command name does not use: ga takes options_ga_keys,
 * refine options_refine_keys, fit and the others all. */
static int
check_own_keys(session *s, const char *name, const char **vals)
{
	const char *const *own = strcmp(name, "ga") == 0 ? options_ga_keys :
	    strcmp(name, "refine") == 0 ? options_refine_keys : NULL;
	char list[512];
	int i, k, n = 0;

	for (i = 0; own != NULL && options_fit[i].name != NULL; i++) {
		if (vals[i] == NULL)
			continue;
		for (k = 0; own[k] != NULL; k++)
			if (strcmp(own[k], options_fit[i].name) == 0)
				break;
		if (own[k] != NULL)
			continue;
		for (k = 0; own[k] != NULL; k++)
			n += snprintf(list + n, sizeof list - (size_t)n, " %s=",
			    own[k]);
		return cmd_error(s, "%s: %s= is not an option of %s, which "
		    "ignores it (it takes%s)", name, options_fit[i].name, name,
		    list);
	}
	return CMD_OK;
}

/* Fills o from the session's settings, then the key=value words of
 * options_fit: budget= alone leaves the starts to the budget and grows
 * the full refine; elite must stay below pop. */
int
options_fit_read(session *s, int argc, char **argv, fit_options *o)
{
	const char *v[OPTIONS_MAX];

	*o = fit_constraint_options(s->constraint);
	o->margin = s->margin;
	o->resolved = s->resolved;
	o->objective = s->objective;
	o->ga.seed = s->seed;
	o->threads = s->threads;
	if (options_parse(s, argc, argv, 1, options_fit, options_fit_keys, o,
	    v) != CMD_OK)
		return CMD_FAIL;
	o->ga.threads = o->threads;	/* threads= is one knob for both */
	if (options_given(options_fit, v, "from") && strcmp(argv[0], "fit"))
		return cmd_error(s, "%s: from= is fit's option; %s starts "
		    "from the current values", argv[0], argv[0]);
	if (check_own_keys(s, argv[0], v) != CMD_OK)
		return CMD_FAIL;
	if (options_given(options_fit, v, "budget")) {
		if (!options_given(options_fit, v, "starts"))
			o->starts = 0;	/* as many as the budget allows */
		fit_scale_final(o, o->budget_s, options_given(options_fit, v,
		    "max_iter"), options_given(options_fit, v, "refine_time"));
	}
	if (o->ga.elite >= o->ga.pop)
		return cmd_error(s, "elite=%d must be smaller than pop=%d",
		    o->ga.elite, o->ga.pop);
	return CMD_OK;
}
