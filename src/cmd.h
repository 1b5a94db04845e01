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
	/* For completion and "did you mean": the keys of its key=value
	 * options (as cmd_parse_options takes them), and other words it
	 * takes after the first ("to", "keep"); NULL for none. */
	const char *const *options;
	const char *const *words;
} cmd;

/* Command results: CMD_OK, or CMD_FAIL after the command has reported
 * its error with cmd_error(). */
enum { CMD_OK = 0, CMD_FAIL = 1 };

/* Finds a command by exact name, NULL if none.  "exit" and "q" find
 * quit. */
const cmd *cmd_find(const char *name);

/* The word of list (NULL-terminated) nearest to w within edit distance
 * 2, or NULL: for "did you mean". */
const char *cmd_nearest(const char *w, const char *const *list);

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

/* The value v of option key as a number in [lo, hi] (cmd_opt_number) or
 * as a whole number in [lo, hi] (cmd_opt_whole: 2.5 is refused, not
 * rounded; 1e3 is 1000).  Stores it in *out and returns CMD_OK, or
 * reports "key=v: expected ..." and returns CMD_FAIL with *out as it
 * was.  Every command's numeric key=value options go through these. */
int cmd_opt_number(session *s, const char *key, const char *v, double lo,
    double hi, double *out);
int cmd_opt_whole(session *s, const char *key, const char *v, double lo,
    double hi, double *out);

/* Runs the commands of the script at path in s, as batch mode does
 * (cmd_core.c).  Returns CMD_OK, or CMD_FAIL after the error that
 * stopped it. */
int cmd_source(session *s, const char *path);

/* How deep the running command is: 1 for a command of the session or
 * its script, more for one that another command runs (source). */
int cmd_nesting(void);

/* Asks a yes/no question at the terminal (repl.c).  Returns 1 for yes,
 * 0 for no (and at once, without asking, in batch mode), -1 when the
 * input ends. */
int cmd_confirm(session *s, const char *question);

/* Takes a trailing "to FILE" off the words of a command: sets *to to
 * FILE (or NULL when there is none) and shortens *argc by two.  Reports
 * a "to" without a FILE and returns CMD_FAIL. */
int cmd_take_to(session *s, int *argc, char **argv, const char **to);

/* The unit of a parameter or fit variable, from its name: "N/m" for K
 * entries, "N s/m" for C, "kg" for masses, "Hz" for a sensor's
 * frequency, "-" for loss factors and damping ratios, and the square
 * roots of the first two for the entries of L in K = L L^T. */
const char *cmd_unit_of(const char *name);

struct objective_result;
/* The J lines of r (cmd_eval.c): 'J CHANNEL' of each measured channel
 * (eqs. 16-21), 'J CHANNEL_phase' of each with phase (rad^2), 'J total'
 * (the sum of the J_i) and 'J global' (eq. 22) when known. */
void cmd_print_J(const struct objective_result *r);

/* Tables for R and pandas that report and compare write with "to FILE"
 * (cmd_eval.c; export.h has the format). */
struct fit_uncertainty;
struct objective_result;
struct export_table;
struct table;
/* report to FILE: quantity, unit, value, std_error: the fit's summary
 * (residuals, free variables, rank, condition, rss, aicc, bic), then one
 * row a variable (std_error empty where the data cannot determine it).
 * Prints "report: wrote FILE".  Returns CMD_OK or reports. */
int cmd_write_report(session *s, const struct fit_uncertainty *u,
    const char *path);
/* compare to FILE: opens the table and writes its header (model, J of
 * each measured channel of t, rss, aicc, bic, free). */
int cmd_compare_open(session *s, struct export_table *x, const char *path);
/* One model's row; r NULL for a model that cannot be evaluated (empty
 * numbers). */
void cmd_compare_row(struct export_table *x, const struct table *t,
    const char *name, const struct objective_result *r, double rss,
    double aicc, double bic, int nfree);
/* Commits the table and prints "compare: wrote FILE". */
int cmd_compare_commit(session *s, struct export_table *x, const char *path);

/* Resolves selector words into mask (m->np entries) for the current
 * model.  Reports the selector's error and returns -1, or returns the
 * number selected. */
int cmd_select(session *s, int nw, char **w, unsigned char *mask);

/* Stores a copy of m in the session under name (m's own name if NULL),
 * replacing a model of that name.  Returns its index, or reports the
 * error and returns -1. */
int cmd_keep_model(session *s, const model *m, const char *name);

/* Prints one line naming the coordinates of m that no connection reaches,
 * which r (poles.h) leaves out of its verdict: an axis when every
 * segment is free along it, SEGMENT.AXIS otherwise.  Prints nothing when
 * there are none. */
struct poles_report;
void cmd_print_unconstrained(const model *m, const struct poles_report *r);
/* { "to", NULL }: the words of a command that writes "to FILE". */
extern const char *const cmd_to_word[];

/* Warns when the response of m at the data's frequencies is not
 * reproduced to RESPONSE_CHECK_RTOL by a long-double solve
 * (response_check.h), naming the worst frequency.  Returns 1 when it
 * warned, 0 otherwise (also without data). */
int cmd_check_accuracy(session *s, const model *m);
/* Warns when the model peaks between the data's measured frequencies
 * (response_peaks_check); returns 1 when it warned. */
int cmd_check_peaks(session *s, const model *m);

/* Words of the objective and constrain commands, by enum value. */
extern const char *const cmd_objective_names[];
extern const char *const cmd_constraint_names[];

/* The per-module tables. */
extern const cmd cmd_table_core[];	/* help, quit, show, models, use */
extern const cmd cmd_table_io[];	/* load, save, import */
extern const cmd cmd_table_params[];	/* set, freeze, thaw, bound */
extern const cmd cmd_table_eval[];	/* eval, poles, export */
extern const cmd cmd_table_fit[];	/* ga, refine, fit, objective, ... */
extern const cmd cmd_table_plot[];	/* plot */
extern const cmd cmd_table_diag[];	/* diagnose, extend, compare */
extern const cmd cmd_table_tui[];	/* edit, view */

#endif
