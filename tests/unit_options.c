/* unit_options.c - the tables of options.h: the keys agree with the
 * entries, the defaults fit's help text names are fit_default_options',
 * options parse into the fields the table names, and the settings lines
 * are the ones save session has always written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fit.h"
#include "options.h"
#include "tap.h"
#include "util.h"

static int
count(const opt_entry *tab)
{
	int n = 0;

	while (tab[n].name != NULL)
		n++;
	return n;
}

/* Every "default N" of a command's help text that follows a key of
 * options_fit (the first "default" after the key's first "KEY=") is the
 * key's value in fit_default_options.  Returns how many it checked. */
static int
check_defaults(const char *cname)
{
	const cmd *c = cmd_find(cname);
	fit_options def = fit_default_options();
	const opt_entry *e;
	int n = 0;

	for (e = options_fit; e->name != NULL; e++) {
		char key[64];
		const char *p, *d;
		double want = options_value(e, &def), got;

		snprintf(key, sizeof key, "%s=", e->name);
		if ((p = strstr(c->more, key)) == NULL ||
		    (d = strstr(p, "default")) == NULL)
			continue;
		got = strtod(d + strlen("default"), NULL);
		tap_ok(got == want, "%s: %s default %g, as fit_default_options "
		    "(%g)", cname, e->name, got, want);
		n++;
	}
	return n;
}

/* Whether key is in the NULL-ended list keys. */
static int
has_key(const char *const *keys, const char *key)
{
	int i;

	for (i = 0; keys[i] != NULL; i++)
		if (strcmp(keys[i], key) == 0)
			return 1;
	return 0;
}

/* Whether every key of keys is one of options_fit_keys. */
static int
is_part(const char *const *keys)
{
	int i;

	for (i = 0; keys[i] != NULL; i++)
		if (!has_key(options_fit_keys, keys[i]))
			return 0;
	return i > 0;
}

static void
test_tables(void)
{
	int i, n = count(options_fit);

	tap_ok(n < OPTIONS_MAX && count(options_session) < OPTIONS_MAX,
	    "the tables fit options_parse's OPTIONS_MAX");
	for (i = 0; i < n && strcmp(options_fit_keys[i],
	    options_fit[i].name) == 0; i++)
		;
	tap_ok(i == n && options_fit_keys[n] == NULL,
	    "options_fit_keys are the entries' names, in order");
	tap_ok(cmd_find("fit")->options == options_fit_keys &&
	    cmd_find("ga")->options == options_ga_keys &&
	    cmd_find("refine")->options == options_refine_keys,
	    "fit completes the table's keys, ga and refine their own");
	tap_ok(is_part(options_ga_keys) && is_part(options_refine_keys) &&
	    options_find(options_fit, "pop") != NULL &&
	    !has_key(options_refine_keys, "pop") &&
	    !has_key(options_ga_keys, "max_iter"),
	    "ga's and refine's keys are table keys, pop= not refine's, "
	    "max_iter= not ga's");
	tap_ok(check_defaults("fit") >= 4, "fit's help names 4 defaults");
}

static void
test_parse(void)
{
	session s;
	fit_options o = fit_default_options();
	char *ok[] = { "fit", "pop=12", "seed=4294967295", "loss=cauchy",
	    "budget=5", "ftol=1e-9", NULL };
	char *bad[] = { "fit", "loss=l2", NULL };
	const char *v[OPTIONS_MAX];

	session_init(&s);
	s.script = "unit_options";
	tap_ok(options_parse(&s, 6, ok, 1, options_fit, options_fit_keys, &o,
	    v) == CMD_OK && o.ga.pop == 12 && o.ga.seed == 4294967295u &&
	    o.refine.loss == 2 && o.budget_s == 5.0 &&
	    o.refine.function_tol == 1e-9, "options land in their fields");
	tap_ok(options_given(options_fit, v, "budget") &&
	    !options_given(options_fit, v, "starts"), "options_given");
	tap_ok(options_parse(&s, 2, bad, 1, options_fit, options_fit_keys, &o,
	    v) == CMD_FAIL && o.refine.loss == 2,
	    "a word not among the choices is refused");
	session_free(&s);
}

static void
test_settings(void)
{
	session s;
	char *buf = NULL, want[512];
	size_t len = 0;
	FILE *fp;

	session_init(&s);
	fp = open_memstream(&buf, &len);
	options_put_settings(fp, &s, NULL);
	fclose(fp);
	snprintf(want, sizeof want, "objective auto\nconstrain none resolved\n"
	    "# %s\nseed 1\n", options_constrain_note);
	if (!tap_ok(strcmp(buf, want) == 0, "a new session's settings lines"))
		printf("# got:\n%s", buf);
	free(buf);
	s.constraint = FIT_PSD;
	s.margin = 0.05;
	s.resolved = 1;
	s.seed = 42;
	s.threads = 3;
	fp = open_memstream(&buf, &len);
	options_put_settings(fp, &s, "objective");
	fclose(fp);
	snprintf(want, sizeof want, "constrain psd margin=%.17g resolved\n"
	    "# %s\nseed 42\nthreads 3\n", 0.05, options_constrain_note);
	if (!tap_ok(strcmp(buf, want) == 0, "margin, resolved and threads"))
		printf("# got:\n%s", buf);
	free(buf);
	session_free(&s);
}

int
main(void)
{
	cmd_init();
	test_tables();
	test_parse();
	test_settings();
	return tap_done();
}
