/* options.h - typed tables of the session's settings and of the
 * key=value options of ga, refine, fit and jstar compute.
 *
 * One entry a name: its type, its range, its words, where it lives in
 * the struct the table describes (offsetof) and a line of text.  The
 * parsing of the options, the keys offered for completion, the lines
 * `save session` writes and the `seed` and `threads` commands all read
 * these tables, so a setting added here is parsed, completed and saved
 * with no other change.  Defaults are not in the tables: they are the
 * default struct's (fit_default_options, session_init), read through
 * the same offsets (options_value), so they are written in one place. */
#ifndef BIODYN_OPTIONS_H
#define BIODYN_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

#include "session.h"

enum opt_type {
	OPT_NUMBER,		/* a number in [min, max] */
	OPT_WHOLE,		/* a whole number in [min, max] */
	OPT_CHOICE,		/* one of choices, stored as its index */
	OPT_FLAG		/* a word that is there (1) or not (0) */
};

/* How the field at offset is stored. */
enum opt_store { OPT_INT, OPT_DOUBLE, OPT_ULONG, OPT_ULLONG };

typedef struct opt_entry {
	const char *name;	/* the key, or the setting's command */
	enum opt_type type;
	double min, max;	/* OPT_NUMBER, OPT_WHOLE */
	const char *const *choices;	/* OPT_CHOICE: by value, NULL-ended */
	size_t offset;		/* of the field in the struct */
	enum opt_store store;
	/* Settings only: the command whose line holds this one as
	 * " name=VALUE" or " name" (constrain's margin and resolved), or
	 * NULL for a setting that is its own command "name VALUE". */
	const char *line;
	int sparse;		/* settings: saved only when not 0 */
	const char *text;	/* one line, for the reader of the table */
} opt_entry;

/* The most entries a table has: the size of options_parse's vals. */
#define OPTIONS_MAX 32

/* The options of ga, refine, fit and jstar compute, into fit_options,
 * ended by an entry with a NULL name; and their keys in the same order,
 * NULL-ended, for cmd_parse_options and completion (struct cmd's
 * options). */
extern const opt_entry options_fit[];
extern const char *const options_fit_keys[];
/* The keys ga and refine take, each a part of options_fit_keys (fit
 * takes them all). */
extern const char *const options_ga_keys[];
extern const char *const options_refine_keys[];

/* The session's settings, into session, in the order `save session`
 * writes them. */
extern const opt_entry options_session[];

/* The entry of tab called name, or NULL. */
const opt_entry *options_find(const opt_entry *tab, const char *name);

/* The value of e's field in the struct at base, as a double (a choice
 * or flag as its index). */
double options_value(const opt_entry *e, const void *base);

/* e's value in the struct at base as text in buf (size bytes): a
 * choice's word, a whole number exactly, a number with digits
 * significant digits (%.*g). */
void options_text(const opt_entry *e, const void *base, int digits,
    char *buf, size_t size);

/* Parses the key=value words argv[first..argc) against tab into the
 * struct at base: numbers through cmd_opt_number and cmd_opt_whole,
 * choices by their words, in the table's order; keys are tab's names
 * (options_fit_keys for options_fit).  vals (OPTIONS_MAX entries, one
 * per entry of tab) receives each given value's text, NULL for the
 * others.  Reports an unknown key or a bad value through cmd_error and
 * returns CMD_FAIL; the fields before the bad one in the table's order
 * are then set. */
int options_parse(session *s, int argc, char **argv, int first,
    const opt_entry *tab, const char *const *keys, void *base,
    const char **vals);

/* Whether the key name of tab was given: vals as options_parse filled
 * it. */
int options_given(const opt_entry *tab, const char **vals,
    const char *name);

/* Writes the line of the setting name of options_session, with the
 * settings its line holds: "constrain psd margin=0.05 resolved".
 * Numbers take digits significant digits (%.*g), whole numbers are
 * exact.  Writes nothing for a sparse setting at 0. */
void options_put_setting(FILE *fp, const session *s, const char *name,
    int digits);

/* One line on the default constraint, for show, constrain and a saved
 * session (a comment there). */
extern const char options_constrain_note[];

/* Writes the line of every setting of options_session but skip (a name,
 * or NULL), exactly, for a script that replays them; the constrain line
 * is followed by options_constrain_note as a comment. */
void options_put_settings(FILE *fp, const session *s, const char *skip);

/* The command of a whole-number setting (seed, threads): "NAME" shows
 * it, "NAME N" sets it.  Returns CMD_OK or reports. */
int options_setting_cmd(session *s, int argc, char **argv);

/* Fills o from the session's settings (constraint, margin, resolved,
 * objective, seed, threads), then the key=value words of options_fit in
 * argv[1..]: what ga, refine, fit and differ take.  CMD_OK, or CMD_FAIL
 * after an error. */
struct fit_options;
int options_fit_read(session *s, int argc, char **argv,
    struct fit_options *o);

#endif
