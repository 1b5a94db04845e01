/* cmd_data.c - data sets by name: load data NAME=FILE, data, use data,
 * show data, mask, unmask and range. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_data.h"
#include "dataset.h"

/* The current set, or NULL. */
static dataset *
current(session *s)
{
	return s->nsets > 0 ? s->sets[s->curset] : NULL;
}

/* The columns of t, as " stht_z(+sd) apms_z(+phase)". */
static void
describe_table(const table *t, char *buf, size_t size)
{
	int ch;

	buf[0] = '\0';
	for (ch = 0; ch < CH_COUNT; ch++)
		if (t->val[ch] != NULL) {
			strncat(buf, " ", size - strlen(buf) - 1);
			strncat(buf, channel_name(ch), size - strlen(buf) - 1);
			if (t->sd[ch] != NULL)
				strncat(buf, "(+sd)", size - strlen(buf) - 1);
			if (t->ph[ch] != NULL)
				strncat(buf, t->ph_sd[ch] != NULL ?
				    "(+phase+sd)" : "(+phase)",
				    size - strlen(buf) - 1);
		}
}

/* Prints what d leaves out: "; range 0.5 to 10 Hz; 2 points masked". */
static void
print_trim(const dataset *d)
{
	int n = dataset_mask_count(d);

	if (d->hi < INFINITY)
		printf("; range %g to %g Hz", d->lo, d->hi);
	else if (d->lo > 0.0)
		printf("; range from %g Hz", d->lo);
	if (n > 0)
		printf("; %d point%s masked", n, n == 1 ? "" : "s");
}

int
cmd_data_load(session *s, const char *arg)
{
	const char *eq = strchr(arg, '='), *path = arg;
	char name[DATASET_NAME_MAX], chans[256];
	table *t = NULL;
	dataset *d;
	bd_error err;
	int slot, named = 0, i;

	if (eq != NULL && memchr(arg, '/', (size_t)(eq - arg)) == NULL) {
		size_t n = (size_t)(eq - arg);

		if (n >= sizeof name || (memcpy(name, arg, n), name[n] = '\0',
		    !dataset_name_ok(name)))
			return cmd_error(s, "load data: '%.*s' is not a data set "
			    "name (1 to %d letters, digits, _ and -, starting "
			    "with a letter)", (int)n, arg,
			    DATASET_NAME_MAX - 1);
		path = eq + 1;
		named = 1;
	} else
		dataset_name_from_path(path, name, sizeof name);
	i = session_find_data(s, name);
	slot = named || s->nsets == 0 ? s->nsets : s->curset;
	if (i >= 0 && i != slot)
		return cmd_error(s, "load data: a data set '%s' is loaded "
		    "already (from %s); name this one with 'load data "
		    "NAME=%s'", name, s->sets[i]->raw->path, path);
	if (table_read(path, &t, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	if ((d = dataset_alloc(name, t)) == NULL) {
		table_free(t);
		return cmd_error(s, "out of memory");
	}
	if (session_put_data(s, slot, d, &err) != BD_OK) {
		dataset_free(d);
		return cmd_error(s, "load data: %s", err.msg);
	}
	describe_table(t, chans, sizeof chans);
	if (!s->quiet)
		printf("data%s%s: %s: %d frequencies, %g to %g Hz;%s\n",
		    named ? " " : "", named ? name : "", path, t->n,
		    t->freq[0], t->freq[t->n - 1], chans);
	return CMD_OK;
}

int
cmd_data_use(session *s, const char *name)
{
	bd_error err;
	int i = session_find_data(s, name);

	if (i < 0)
		return cmd_error(s, "no data set '%s' (see 'data')", name);
	if (session_use_data(s, i, &err) != BD_OK)
		return cmd_error(s, "use data: %s", err.msg);
	return CMD_OK;
}

/* data drop NAME|all */
static int
drop(session *s, const char *name)
{
	bd_error err;
	int i = strcmp(name, "all") == 0 ? s->nsets - 1 :
	    session_find_data(s, name);

	if (i < 0 && strcmp(name, "all") != 0)
		return cmd_error(s, "no data set '%s' (see 'data')", name);
	for (; i >= 0; i--)
		if (session_drop_data(s, i, &err) != BD_OK)
			return cmd_error(s, "data drop: %s", err.msg);
		else if (strcmp(name, "all") != 0)
			break;
	return CMD_OK;
}

/* data [drop NAME|all]: one line a set, the current one starred. */
static int
cmd_data(session *s, int argc, char **argv)
{
	char chans[256];
	int i, w = 4;

	if (argc == 3 && strcmp(argv[1], "drop") == 0)
		return drop(s, argv[2]);
	if (argc != 1)
		return cmd_usage(s, cmd_find("data"));
	if (s->nsets == 0) {
		printf("no data loaded\n");
		return CMD_OK;
	}
	for (i = 0; i < s->nsets; i++)
		if ((int)strlen(s->sets[i]->name) > w)
			w = (int)strlen(s->sets[i]->name);
	for (i = 0; i < s->nsets; i++) {
		const dataset *d = s->sets[i];
		const table *t = d->raw;

		describe_table(t, chans, sizeof chans);
		printf("%c %-*s %s: %d frequencies, %g to %g Hz;%s",
		    i == s->curset ? '*' : ' ', w, d->name,
		    t->path != NULL ? t->path : "", t->n, t->freq[0],
		    t->freq[t->n - 1], chans);
		print_trim(d);
		printf("\n");
	}
	return CMD_OK;
}

int
cmd_data_show(session *s)
{
	const dataset *d = current(s);
	const table *t;
	int ch, k, trim;

	if (d == NULL)
		return cmd_error(s, "no data loaded");
	t = d->raw;
	trim = dataset_trimmed(d);
	printf("# %s\n", t->path ? t->path : "data");
	if (trim) {
		printf("# data set %s", d->name);
		print_trim(d);
		printf("\n");
	}
	printf("%-10s", "freq_hz");
	for (ch = 0; ch < CH_COUNT; ch++)
		if (t->val[ch])
			printf(" %10s", channel_name(ch));
	for (ch = 0; ch < CH_COUNT; ch++)
		if (t->ph[ch])
			printf(" %10s_phase", channel_name(ch));
	printf("\n");
	for (k = 0; k < t->n; k++) {
		printf("%-10g", t->freq[k]);
		for (ch = 0; ch < CH_COUNT; ch++)
			if (t->val[ch])
				printf(" %10.5g", t->val[ch][k]);
		for (ch = 0; ch < CH_COUNT; ch++)
			if (t->ph[ch])
				printf(" %16.5g", t->ph[ch][k]);
		if (!dataset_in_range(d, k))
			printf("  # outside the range");
		else
			for (ch = 0, trim = 0; ch < CH_COUNT; ch++)
				if (dataset_masked(d, k, ch))
					printf("%s%s", trim++ ? " " :
					    "  # masked: ", channel_name(ch));
		printf("\n");
	}
	return CMD_OK;
}

/* The frequency word w of mask or unmask as a row of d, or -1 after
 * reporting. */
static int
row_of(session *s, const dataset *d, const char *w)
{
	char *end;
	double f = strtod(w, &end);
	int k;

	if (end == w || *end != '\0' || !(f > 0.0) || !isfinite(f)) {
		cmd_error(s, "'%s': expected a frequency in Hz", w);
		return -1;
	}
	if ((k = dataset_find_row(d, f)) < 0)
		cmd_error(s, "data set %s has no frequency %g Hz (see 'show "
		    "data')", d->name, f);
	return k;
}

/* Lists the masked points of d, one a line: "12.5 stht_z". */
static void
list_masked(const dataset *d)
{
	int ch, k;

	for (k = 0; k < d->raw->n; k++)
		for (ch = 0; ch < CH_COUNT; ch++)
			if (dataset_masked(d, k, ch))
				printf("%.17g %s\n", d->raw->freq[k],
				    channel_name(ch));
}

/* mask [F [CHANNEL]] and unmask [F [CHANNEL]]. */
static int
mask_command(session *s, int argc, char **argv, int on)
{
	dataset *d = current(s);
	unsigned char *before[CH_COUNT];
	bd_error err;
	int ch = -1, k, c, rc;

	if (argc > 3)
		return cmd_usage(s, cmd_find(argv[0]));
	if (d == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	if (argc == 1 && on) {
		list_masked(d);
		return CMD_OK;
	}
	if (argc == 3 && (ch = channel_find(argv[2])) < 0)
		return cmd_error(s, "%s: '%s' is not a channel (stht_x ... "
		    "apms_z)", argv[0], argv[2]);
	k = argc > 1 ? row_of(s, d, argv[1]) : 0;
	if (k < 0)
		return CMD_FAIL;
	/* a copy of the mask, to put back if nothing would be left */
	for (c = 0; c < CH_COUNT; c++) {
		before[c] = NULL;
		if (d->mask[c] != NULL && (before[c] = malloc((size_t)
		    d->raw->n)) != NULL)
			memcpy(before[c], d->mask[c], (size_t)d->raw->n);
		else if (d->mask[c] != NULL) {
			while (c-- > 0)
				free(before[c]);
			return cmd_error(s, "out of memory");
		}
	}
	if (argc == 1)
		dataset_unmask_all(d);
	else if ((rc = dataset_mask(d, k, ch, on, &err)) != BD_OK) {
		for (c = 0; c < CH_COUNT; c++)
			free(before[c]);
		return cmd_error(s, "%s: %s", argv[0], err.msg);
	}
	if (session_refresh_data(s, &err) != BD_OK) {
		for (c = 0; c < CH_COUNT; c++) {
			free(d->mask[c]);
			d->mask[c] = before[c];
		}
		return cmd_error(s, "%s: %s; nothing changed", argv[0],
		    err.msg);
	}
	for (c = 0; c < CH_COUNT; c++)
		free(before[c]);
	return CMD_OK;
}

static int
cmd_mask(session *s, int argc, char **argv)
{
	return mask_command(s, argc, argv, 1);
}

static int
cmd_unmask(session *s, int argc, char **argv)
{
	return mask_command(s, argc, argv, 0);
}

/* Reads "LO:HI" (either may be empty: no bound) or "all" into lo, hi. */
static int
parse_range(const char *w, double *lo, double *hi)
{
	const char *colon = strchr(w, ':');
	char *end;

	*lo = 0.0;
	*hi = INFINITY;
	if (strcmp(w, "all") == 0)
		return BD_OK;
	if (colon == NULL)
		return BD_ERR_PARSE;
	if (colon != w && ((*lo = strtod(w, &end)), end != colon))
		return BD_ERR_PARSE;
	if (colon[1] != '\0' && ((*hi = strtod(colon + 1, &end)), *end != '\0'))
		return BD_ERR_PARSE;
	return isfinite(*lo) && *lo >= 0.0 && !isnan(*hi) && *hi > *lo ?
	    BD_OK : BD_ERR_RANGE;
}

/* Sets the current set's range from the word w ("LO:HI" or "all"). */
static int
set_range(session *s, const char *what, const char *w)
{
	dataset *d = current(s);
	double lo, hi, lo0, hi0;
	bd_error err;

	if (d == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	if (parse_range(w, &lo, &hi) != BD_OK)
		return cmd_error(s, "%s'%s': expected LO:HI in Hz with 0 <= "
		    "LO < HI (either may be left out), or all", what, w);
	lo0 = d->lo;
	hi0 = d->hi;
	d->lo = lo;
	d->hi = hi;
	if (session_refresh_data(s, &err) != BD_OK) {
		d->lo = lo0;
		d->hi = hi0;
		return cmd_error(s, "%s%s: %s; nothing changed", what, w,
		    err.msg);
	}
	if (!s->quiet)
		printf("range: %g to %g Hz of data set %s: %d of %d "
		    "frequencies\n", s->data->freq[0],
		    s->data->freq[s->data->n - 1], d->name, s->data->n,
		    d->raw->n);
	return CMD_OK;
}

/* range [LO:HI|all] */
static int
cmd_range(session *s, int argc, char **argv)
{
	const dataset *d = current(s);

	if (argc > 2)
		return cmd_usage(s, cmd_find("range"));
	if (argc == 2)
		return set_range(s, "range ", argv[1]);
	if (d == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	if (d->lo > 0.0 || d->hi < INFINITY)
		printf("range %g:%g\n", d->lo, d->hi);
	else
		printf("range all\n");
	return CMD_OK;
}

char **
cmd_data_take_range(session *s, int *argc, char **argv,
    cmd_data_saved *was)
{
	const dataset *d = current(s);
	char **av;
	int i, k;

	was->set = 0;
	for (i = 1; i < *argc; i++)
		if (strncmp(argv[i], "range=", 6) == 0)
			break;
	if (i == *argc)
		return argv;
	if ((av = malloc((size_t)*argc * sizeof *av)) == NULL) {
		cmd_error(s, "out of memory");
		return NULL;
	}
	if (d != NULL) {
		was->lo = d->lo;
		was->hi = d->hi;
		memcpy(was->jstar, s->jstar, sizeof was->jstar);
	}
	if (set_range(s, "range=", argv[i] + 6) != CMD_OK) {
		free(av);
		return NULL;
	}
	was->set = 1;
	for (k = 0; k < *argc; k++)
		if (k != i)
			av[k - (k > i)] = argv[k];
	av[--*argc] = NULL;
	return av;
}

static const char *const data_words[] = { "drop", NULL };

void
cmd_data_restore(session *s, const cmd_data_saved *was)
{
	dataset *d = current(s);
	bd_error err;

	if (!was->set || d == NULL)
		return;
	d->lo = was->lo;
	d->hi = was->hi;
	/* the view it had fitted in before: a refresh cannot lack rows */
	if (session_refresh_data(s, &err) == BD_OK)
		memcpy(s->jstar, was->jstar, sizeof s->jstar);
}

const cmd cmd_table_data[] = {
	{ "data", "data [drop NAME|all]", "list the data sets (name, file, "
	  "frequencies, channels; * marks the current one), or drop one",
	  "load data NAME=FILE adds a data set and makes it current; load\n"
	  "data FILE replaces the current one and names it after the file.\n"
	  "'use data NAME' picks the current set, the one every command that\n"
	  "reads data works on; with more than one set loaded, each of them\n"
	  "names it on a line 'data set NAME' first.  Each set keeps its own\n"
	  "J_i*, mask and range.  data drop NAME forgets one, data drop all\n"
	  "every one.",
	  cmd_data, data_words, NULL, NULL, 0, NULL },
	{ "mask", "mask [F [CHANNEL]]", "leave the point of CHANNEL at F Hz "
	  "(every channel's without CHANNEL) out of fits; list them",
	  "A masked point (its value, sd and phase) is left out of every J,\n"
	  "chi2, AICc and n: of fit, eval, report, compare and diagnose.  A\n"
	  "frequency masked in every channel leaves the data, so the resolved\n"
	  "constraint's spacing widens there; one masked in some channels\n"
	  "keeps it.  'show data' marks them.  Without F, mask lists them.",
	  cmd_mask, NULL, NULL, NULL, CMD_ARG2(ARG_CHANNEL), NULL },
	{ "unmask", "unmask [F [CHANNEL]]", "put masked points back (all of "
	  "them without F)", NULL, cmd_unmask, NULL, NULL, NULL, CMD_ARG2(ARG_CHANNEL), NULL },
	{ "range", "range [LO:HI|all]", "show or set the frequencies fitted "
	  "(of the current data set)",
	  "Only the rows with LO <= f <= HI are fitted and counted, by every\n"
	  "command that reads data; either bound may be left out (range 0.5:).\n"
	  "fit, ga and refine take range=LO:HI, which sets it the same way.\n"
	  "Setting it, or a mask, forgets the J_i*.",
	  cmd_range, NULL, NULL, NULL, 0, NULL },
	{ NULL }
};
