/* cmd_table.c - the registry of command tables: lookup, iteration,
 * the help listing, and what a command's flags say (cmd.h). */
#include <stdio.h>
#include <string.h>

#include "cmd.h"

/* The tables commands.c registers, in the order `help` lists them. */
static const cmd *const *tables;
static int ntables;

void
cmd_set_tables(const cmd *const *t, int n)
{
	tables = t;
	ntables = n;
}

const cmd *
cmd_next(int *pos)
{
	int t = *pos >> 8, i = *pos & 0xff;

	while (t < ntables) {
		if (tables[t][i].name != NULL) {
			*pos = (t << 8) | (i + 1);
			return &tables[t][i];
		}
		t++;
		i = 0;
	}
	*pos = ntables << 8;
	return NULL;
}

void
cmd_print_table(FILE *fp)
{
	const cmd *c;
	int pos = 0;

	while ((c = cmd_next(&pos)) != NULL) {
		if (strlen(c->usage) <= 34)
			fprintf(fp, "  %-34s %s\n", c->usage, c->help);
		else
			fprintf(fp, "  %s\n  %-34s %s\n", c->usage, "", c->help);
	}
	fputs("\nOptions are key=value words.  Counts (seed=, starts=, pop=,\n"
	    "gens=, max_iter=, rounds=, threads=, points=, grid= ...) take whole\n"
	    "numbers: 2.5 is refused, not rounded; 1e3 is 1000.\n", fp);
}

const cmd *
cmd_find(const char *name)
{
	const cmd *c;
	int pos = 0;

	if (strcmp(name, "exit") == 0 || strcmp(name, "q") == 0)
		name = "quit";
	while ((c = cmd_next(&pos)) != NULL)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

/* The entry of c's subs for word w, or NULL. */
static const cmd_sub *
sub_of(const cmd *c, const char *w)
{
	const cmd_sub *u;

	for (u = c->subs; u != NULL && u->word != NULL; u++)
		if (strcmp(u->word, w) == 0)
			return u;
	return NULL;
}

unsigned
cmd_flags(const cmd *c, int n, char **w)
{
	const cmd_sub *u = n >= 2 ? sub_of(c, w[1]) : NULL;

	return c->flags | (u != NULL ? u->flags : 0);
}

enum cmd_arg
cmd_arg_kind(const cmd *c, int nw, char **w)
{
	const cmd_sub *u = nw >= 2 ? sub_of(c, w[1]) : NULL;
	enum cmd_arg k;

	if (nw == 1 && (k = CMD_ARG_KIND(c->flags, 8)) != ARG_NONE)
		return k;
	if (u != NULL && nw == 2 &&
	    (k = CMD_ARG_KIND(u->flags, 8)) != ARG_NONE)
		return k;
	if (u != NULL && (k = CMD_ARG_KIND(u->flags, 16)) != ARG_NONE)
		return k;
	if (nw == 2 && (k = CMD_ARG_KIND(c->flags, 12)) != ARG_NONE)
		return k;
	return CMD_ARG_KIND(c->flags, 16);
}
