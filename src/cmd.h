/* cmd.h - the command table, the dispatcher, and the error and option
 * helpers every command uses.
 *
 * Each command is a descriptor: name, usage, one-line help, function,
 * and flags that say what the dispatcher does around it (undo
 * snapshots, "moved most", --results rows, saved marks) and what its
 * words are (for completion).  Dispatch, `help`, the man page check,
 * undo, results and tab completion all read these tables, so they
 * never disagree.  Each cmd_*.c file exports one table, ended by an
 * entry with a NULL name; commands.c lists the tables.
 *
 * Layers, from the bottom: session.c, interrupt.c and undo.c (state);
 * cmd_table.c and cmd_report.c (the registry of tables, errors,
 * options); cli_report.c (what command modules share, cli_report.h);
 * the command modules cmd_*.c; commands.c (the dispatcher) with
 * cmd_undo.c and results.c; frontend.c and repl.c; main.c.  Arrows
 * point down, with one exception: source and load session run a
 * script through session.run_script, which main.c sets to
 * frontend_batch at start-up (session.h). */
#ifndef BIODYN_CMD_H
#define BIODYN_CMD_H

#include <stdio.h>

#include "session.h"

/* Flags of a command (cmd.flags) or of one of its first words
 * (cmd_sub.flags, added when that word is given). */
enum {
	/* May change the models: undo takes a snapshot before it, and the
	 * models it changes are marked modified.  Every command that can
	 * change a model has it, except undo, which keeps its own. */
	CMD_CHANGES_MODELS = 1u << 0,
	/* Prints the entries of the current model that moved most. */
	CMD_SHOWS_MOVED = 1u << 1,
	/* Gets a --results row when it succeeds (results.h). */
	CMD_LOGS_RESULT = 1u << 2,
	/* When it succeeds, the current model is as in a file (not
	 * modified). */
	CMD_MARKS_SAVED = 1u << 3,
	/* When it succeeds, every model is as in a file. */
	CMD_MARKS_ALL_SAVED = 1u << 4,
	/* Reads the model file named by its second word over a model of
	 * the same name (load model FILE): a modified one is kept. */
	CMD_REPLACES_MODEL = 1u << 5,
	/* Reads the current data set: with more than one loaded, the
	 * dispatcher names it first ("data set NAME"). */
	CMD_READS_DATA = 1u << 6
};

/* Kinds of words, for completion. */
enum cmd_arg {
	ARG_NONE, ARG_FILE, ARG_SELECTOR, ARG_MODEL, ARG_CHANNEL, ARG_COMMAND
};
/* The kind of the first word after the command's name (in a cmd_sub:
 * of the word after the sub-word), of the second word whatever the
 * first, and of every word after the name (after the sub-word). */
#define CMD_ARG1(k) ((unsigned)(k) << 8)
#define CMD_ARG2(k) ((unsigned)(k) << 12)
#define CMD_ARGS(k) ((unsigned)(k) << 16)
#define CMD_ARG_KIND(flags, shift) ((enum cmd_arg)((flags) >> (shift) & 15u))

/* Flags that a first word adds: "load model FILE" reads a model, "load
 * data FILE" does not. */
typedef struct cmd_sub {
	const char *word;
	unsigned flags;
} cmd_sub;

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
	unsigned flags;		/* CMD_* and CMD_ARG*(ARG_*) */
	const cmd_sub *subs;	/* ended by a NULL word, or NULL */
} cmd;

/* Command results: CMD_OK, or CMD_FAIL after the command has reported
 * its error with cmd_error(). */
enum { CMD_OK = 0, CMD_FAIL = 1 };

/* What a command ran with, handed back through session.outcome (when
 * not NULL) for its --results row: the seed of ga, fit and diagnose,
 * the cause diagnose named ("none" for none), and named values (the
 * verdict's attach=, freq_hz= ...) for the row's columns of those
 * names. */
#define CMD_OUTCOME_KEYS 24
typedef struct cmd_outcome {
	int seeded;
	unsigned long seed;
	const char *verdict;	/* static text, or NULL */
	int nkeys;
	struct cmd_outcome_key {
		char key[24];
		char text[48];
	} keys[CMD_OUTCOME_KEYS];
} cmd_outcome;

/* Sets s->outcome->seed (no effect without an outcome). */
void cmd_outcome_seed(session *s, unsigned long seed);
/* Sets s->outcome->verdict to v, a string that outlives the command. */
void cmd_outcome_verdict(session *s, const char *v);
/* Records text (copied, cut to fit) under key, replacing an earlier
 * value; a number is recorded with %.6g, NAN as nothing.  No effect
 * without an outcome, or past CMD_OUTCOME_KEYS keys. */
void cmd_outcome_key(session *s, const char *key, const char *text);
void cmd_outcome_num(session *s, const char *key, double v);
/* The text recorded under key, or NULL. */
const char *cmd_outcome_get(const cmd_outcome *o, const char *key);

/* ------------------------------------------------ the table (cmd_table.c) */

/* Registers the tables the functions below read (commands.c does, at
 * start-up and before the first command). */
void cmd_set_tables(const cmd *const *tables, int n);

/* Finds a command by exact name, NULL if none.  "exit" and "q" find
 * quit. */
const cmd *cmd_find(const char *name);

/* Iterates over every command: call with *pos = 0, then repeatedly;
 * returns NULL at the end. */
const cmd *cmd_next(int *pos);

/* Prints every command's usage and one-line help, as `help` and --help
 * show them. */
void cmd_print_table(FILE *fp);

/* The flags of c run with words w[0..n-1]: its own and those of the
 * sub-word w[1]. */
unsigned cmd_flags(const cmd *c, int n, char **w);

/* The kind of the word after w[0..nw-1] (w[0] names c), for
 * completion: ARG_NONE when the table says nothing. */
enum cmd_arg cmd_arg_kind(const cmd *c, int nw, char **w);

/* ------------------------------------------------------- the dispatcher */

/* Registers the command tables (commands.c); cmd_run_line does it too. */
void cmd_init(void);

/* Splits a line into words (quotes "..." keep spaces; '#' starts a
 * comment) and runs it.  Returns CMD_OK, CMD_FAIL; an empty line is OK. */
int cmd_run_line(session *s, const char *line);

/* ---------------------------------------- errors, options (cmd_report.c) */

/* The word of list (NULL-terminated) nearest to w within edit distance
 * 2, or NULL: for "did you mean". */
const char *cmd_nearest(const char *w, const char *const *list);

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

/* Parses "A:B" (two finite numbers, A < B, within plot.h's range
 * limits) of option key (xrange, yrange) into *lo, *hi (cmd_plot.c).
 * Returns CMD_OK, or reports and returns CMD_FAIL. */
int cmd_parse_range(session *s, const char *key, const char *v, double *lo,
    double *hi);

/* The value v of option key as a number in [lo, hi] (cmd_opt_number) or
 * as a whole number in [lo, hi] (cmd_opt_whole: 2.5 is refused, not
 * rounded; 1e3 is 1000).  Stores it in *out and returns CMD_OK, or
 * reports "key=v: expected ..." and returns CMD_FAIL with *out as it
 * was.  Every command's numeric key=value options go through these. */
int cmd_opt_number(session *s, const char *key, const char *v, double lo,
    double hi, double *out);
int cmd_opt_whole(session *s, const char *key, const char *v, double lo,
    double hi, double *out);

/* Warns when path names the file the session's data were loaded from:
 * the write about to happen replaces it (N-W8). */
void cmd_warn_replaces_data(session *s, const char *path);

/* v as a whole number in [lo, hi], as cmd_opt_whole reads it, into *out:
 * BD_OK, or BD_ERR_RANGE with *out as it was and nothing reported. */
int cmd_whole(const char *v, double lo, double hi, double *out);

/* How deep the running command is: 1 for a command of the session or
 * its script, more for one that another command runs (source). */
int cmd_nesting(void);
/* The dispatcher's count of it: around each command line it runs. */
void cmd_nesting_enter(void);
void cmd_nesting_leave(void);

/* Takes a trailing "to FILE" off the words of a command: sets *to to
 * FILE (or NULL when there is none) and shortens *argc by two.  Reports
 * a "to" without a FILE and returns CMD_FAIL. */
int cmd_take_to(session *s, int *argc, char **argv, const char **to);

/* The unit of a parameter or fit variable, from its name: "N/m" for K
 * entries, "N s/m" for C, "kg" for masses, "Hz" for a sensor's
 * frequency, "-" for loss factors and damping ratios, and the square
 * roots of the first two for the entries of L in K = L L^T. */
const char *cmd_unit_of(const char *name);

/* Stores a copy of m in the session under name (m's own name if NULL),
 * replacing a model of that name.  Returns its index, or reports the
 * error and returns -1. */
int cmd_keep_model(session *s, const model *m, const char *name);

/* { "to", NULL }: the words of a command that writes "to FILE". */
extern const char *const cmd_to_word[];

/* The per-module tables. */
extern const cmd cmd_table_core[];	/* help, quit, show, models, use */
extern const cmd cmd_table_io[];	/* load, save, import */
extern const cmd cmd_table_data[];	/* data, mask, unmask, range */
extern const cmd cmd_table_params[];	/* set, freeze, thaw, bound */
extern const cmd cmd_table_eval[];	/* eval, poles, export */
extern const cmd cmd_table_settings[];	/* objective, constrain */
extern const cmd cmd_table_fit[];	/* jstar, seed, ga, refine, fit, ... */
extern const cmd cmd_table_plot[];	/* plot */
extern const cmd cmd_table_diag[];	/* diagnose, extend, compare */
extern const cmd cmd_table_tui[];	/* edit, view */
extern const cmd cmd_table_fits[];	/* fits, diff */
extern const cmd cmd_table_joint[];	/* per, unper */
extern const cmd cmd_table_differ[];	/* differ */

#endif
