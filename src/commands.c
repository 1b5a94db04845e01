/* commands.c - the command dispatcher: the list of tables, word
 * splitting, and what the flags of a command ask around it (undo,
 * results). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_undo.h"
#include "results.h"

/* Every table of commands, in the order `help` lists them. */
static const cmd *const tables[] = {
	cmd_table_core, cmd_table_io, cmd_table_data, cmd_table_params,
	cmd_table_eval, cmd_table_settings, cmd_table_fit, cmd_table_joint,
	cmd_table_differ,
	cmd_table_fits, cmd_table_plot,
	cmd_table_diag, cmd_table_tui
};
#define NTABLES (sizeof tables / sizeof tables[0])

void
cmd_init(void)
{
	cmd_set_tables(tables, (int)NTABLES);
}

/* The nearest command name to w, or NULL. */
static const char *
nearest_command(const char *w)
{
	const char *names[128];
	const cmd *c;
	int pos = 0, n = 0;

	while ((c = cmd_next(&pos)) != NULL && n < 127)
		names[n++] = c->name;
	names[n] = NULL;
	return cmd_nearest(w, names);
}

#define MAX_WORDS 256

/* Splits line into words in buf.  Double quotes group words; a backslash
 * inside quotes escapes the next character.  Returns the word count, or
 * -1 (unterminated quote) or -2 (too many words). */
static int
split_words(char *buf, char **words)
{
	char *r = buf, *w = buf;
	int n = 0;

	for (;;) {
		while (*r == ' ' || *r == '\t' || *r == '\r' || *r == '\n')
			r++;
		if (*r == '\0' || *r == '#')
			return n;
		if (n == MAX_WORDS)
			return -2;
		words[n++] = w;
		while (*r && *r != ' ' && *r != '\t' && *r != '\r' &&
		    *r != '\n') {
			if (*r == '"') {
				r++;
				while (*r && *r != '"') {
					if (*r == '\\' && r[1])
						r++;
					*w++ = *r++;
				}
				if (*r != '"')
					return -1;
				r++;
			} else
				*w++ = *r++;
		}
		if (*r)
			r++;
		*w++ = '\0';
	}
}

/* Runs the command of words w[0..n-1], with what its flags ask around
 * it: undo (cmd_undo.h) and the --results row (results.h). */
static int
run_words(session *s, int n, char **words)
{
	const cmd *c = cmd_find(words[0]);
	cmd_outcome out = { 0 }, *outer = s->outcome;
	undo_snap snap;
	unsigned flags;
	int rc = CMD_OK, run;

	if (c == NULL) {
		const char *near = nearest_command(words[0]);

		if (near != NULL)
			return cmd_error(s, "unknown command '%s' (did you mean "
			    "'%s'? try 'help')", words[0], near);
		return cmd_error(s, "unknown command '%s' (try 'help')",
		    words[0]);
	}
	flags = cmd_flags(c, n, words);
	if ((run = cmd_undo_before(s, &snap, flags, n, words)) > 0) {
		if ((flags & CMD_READS_DATA) && s->nsets > 1)
			printf("data set %s\n", session_data_name(s));
		s->outcome = &out;
		rc = c->fn(s, n, words);
		s->outcome = outer;
	} else if (run < 0)
		rc = CMD_FAIL;
	cmd_undo_after(s, &snap, flags, words[0], rc);
	if ((flags & CMD_LOGS_RESULT) &&
	    results_after(s, n, words, &out, rc) != CMD_OK)
		rc = CMD_FAIL;
	return rc;
}

int
cmd_run_line(session *s, const char *line)
{
	char *buf, *words[MAX_WORDS];
	int n, rc;

	cmd_init();
	cmd_nesting_enter();
	buf = strdup(line);
	if (buf == NULL)
		rc = cmd_error(s, "out of memory");
	else if ((n = split_words(buf, words)) < 0)
		rc = cmd_error(s, n == -1 ? "unterminated quote" :
		    "too many words on one line");
	else
		rc = n == 0 ? CMD_OK : run_words(s, n, words);
	free(buf);
	cmd_nesting_leave();
	return rc;
}

