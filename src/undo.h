/* undo.h - what commands do to the models of a session: undo, the
 * entries a fit moved, and unsaved changes.
 *
 * The dispatcher (commands.c) calls undo_before and undo_after around
 * every command; only those of the outermost level (not the lines of a
 * sourced script, which count with it) leave snapshots.  A command that
 * changes any
 * model (fit, refine, ga, set, freeze, bound, load, import, edit, clone,
 * extend, use ...) leaves a snapshot of every model as they were before
 * it; `undo` puts the newest back, and repeating it goes further back.
 * A model is "modified" from the moment a command changes it until it
 * is loaded from or saved to a file.  This is cli state: it prints only
 * through the functions that say so. */
#ifndef BIODYN_UNDO_H
#define BIODYN_UNDO_H

#include "session.h"

/* Snapshots kept at most; older ones are dropped. */
#define UNDO_MAX 32

/* The state of the models before a command, kept by the caller of the
 * command (on its stack) between undo_before and undo_after. */
typedef struct undo_snap {
	int nmodels, cur;
	model *models;		/* nmodels copies, or NULL when out of memory */
	char what[96];		/* the command line, for messages */
	int skipped;		/* undo_before said not to run the command */
} undo_snap;

/* Takes the snapshot before running the command of words w[0..n-1].
 * For "load model FILE" over a modified model of the same name, asks at
 * a terminal whether to replace it (returns 0: do not run the command)
 * or, in batch mode and in scripts, keeps the modified model under a new
 * name and says so.  Returns 1 to run the command. */
int undo_before(session *s, undo_snap *snap, int n, char **w);

/* After the command (rc its result): a snapshot of a change becomes the
 * newest undo entry, the modified flags follow, and after fit, refine
 * and ga the entries of the current model that moved most are printed.
 * Frees what snap holds. */
void undo_after(session *s, undo_snap *snap, int n, char **w, int rc);

/* The names of the modified models, comma separated, into buf (empty
 * when none).  Returns how many there are. */
int undo_modified(const session *s, char *buf, size_t size);

/* Frees the undo state of s (at the end of a session). */
void undo_free(session *s);

/* The undo command's table (cmd_core.c lists it with the core ones). */
int cmd_undo(session *s, int argc, char **argv);

#endif
