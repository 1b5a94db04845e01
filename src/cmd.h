/* cmd.h - the command table.
 *
 * Each command is a descriptor: name, usage, one-line help, function.
 * Dispatch, `help`, the man page check and tab completion all read these
 * tables, so they never disagree.  Each cmd_*.c file exports one table,
 * ended by an entry with a NULL name; commands.c lists the tables. */
#ifndef BIODYN_CMD_H
#define BIODYN_CMD_H

#include <stdio.h>

#include "session.h"

typedef struct cmd {
	const char *name;
	const char *usage;	/* e.g. "load data|params|model FILE" */
	const char *help;	/* one line */
	const char *more;	/* longer text for `help NAME`, or NULL */
	int (*fn)(session *s, int argc, char **argv);
	const char *const *subwords;	/* first-argument words, or NULL */
} cmd;

/* Command results: CMD_OK, or CMD_FAIL after the command has reported
 * its error with cmd_error(). */
enum { CMD_OK = 0, CMD_FAIL = 1 };

/* Finds a command by exact name, NULL if none. */
const cmd *cmd_find(const char *name);

/* Iterates over every command: call with *pos = 0, then repeatedly;
 * returns NULL at the end. */
const cmd *cmd_next(int *pos);

/* Prints every command's usage and one-line help, as `help` and --help
 * show them. */
void cmd_print_table(FILE *fp);

/* Splits a line into words (quotes "..." keep spaces; '#' starts a
 * comment) and runs it.  Returns CMD_OK, CMD_FAIL; an empty line is OK. */
int cmd_run_line(session *s, const char *line);

/* Reports an error for the command being run: "SCRIPT:LINE: message" on
 * stderr in batch mode, "error: message" at the terminal.  Returns
 * CMD_FAIL. */
int cmd_error(session *s, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Reports a usage error for c. Returns CMD_FAIL. */
int cmd_usage(session *s, const cmd *c);

/* A warning on stderr (never fails the command). */
void cmd_warn(session *s, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Parses key=value options: for each word of argv[first..argc), finds the
 * key in keys (NULL-terminated) and stores the value string in vals[index].
 * Reports unknown keys and malformed words through cmd_error and returns
 * CMD_FAIL. */
int cmd_parse_options(session *s, int argc, char **argv, int first,
    const char *const *keys, const char **vals);

/* Resolves selector words into mask (m->np entries) for the current
 * model.  Reports the selector's error and returns -1, or returns the
 * number selected. */
int cmd_select(session *s, int nw, char **w, unsigned char *mask);

/* Stores a copy of m in the session under name (m's own name if NULL),
 * replacing a model of that name.  Returns its index, or reports the
 * error and returns -1. */
int cmd_keep_model(session *s, const model *m, const char *name);

/* Warns when the response of m at the data's frequencies is not
 * reproduced to RESPONSE_CHECK_RTOL by a long-double solve
 * (response_check.h), naming the worst frequency.  Returns 1 when it
 * warned, 0 otherwise (also without data). */
int cmd_check_accuracy(session *s, const model *m);

/* Words of the objective and constrain commands, by enum value. */
extern const char *const cmd_objective_names[];
extern const char *const cmd_constraint_names[];

/* The per-module tables. */
extern const cmd cmd_table_core[];	/* help, quit, show, models, use */
extern const cmd cmd_table_io[];	/* load, save, import, export */
extern const cmd cmd_table_params[];	/* set, freeze, thaw, bound */
extern const cmd cmd_table_eval[];	/* eval, poles */
extern const cmd cmd_table_fit[];	/* ga, refine, fit, objective, ... */
extern const cmd cmd_table_plot[];	/* plot */
extern const cmd cmd_table_diag[];	/* diagnose, extend, compare */
extern const cmd cmd_table_tui[];	/* edit, view */

#endif
