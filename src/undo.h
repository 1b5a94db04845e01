/* undo.h - what commands do to the models of a session: undo
 * snapshots and unsaved changes.
 *
 * The dispatcher (commands.c, through cmd_undo.c) calls undo_before and
 * undo_after around every command; only those of the outermost level
 * (not the lines of a sourced script, which count with it) keep their
 * snapshots (undo_keep).  A command that changes any model leaves a
 * snapshot of every model as they were before it; undo_pop puts the
 * newest back, and repeating it goes further back.  The snapshot holds
 * the per-set marks and values of joint fits (joint.h) too, so that
 * undo after per, unper, set ENTRY@SET or a joint fit brings them back.  A model is
 * "modified" from the moment a command changes it until it is loaded
 * from or saved to a file.  This is state alone: it never prints,
 * prompts or reads files, and reports through return values. */
#ifndef BIODYN_UNDO_H
#define BIODYN_UNDO_H

#include "session.h"

/* Snapshots kept at most; older ones are dropped. */
#define UNDO_MAX 32

/* The state of the models before a command, kept by the caller of the
 * command (on its stack) between undo_before and undo_after. */
typedef struct undo_snap {
	int nmodels, cur;
	model *models;		/* nmodels copies, or NULL: none taken or
				 * out of memory */
	struct joint_state *joint;	/* a copy of the session's, or NULL */
	char what[96];		/* the command line, for messages */
	int skipped;		/* the command was not run */
} undo_snap;

/* What a command that succeeded leaves as in a file (undo_after). */
enum { UNDO_SAVED_CURRENT = 1, UNDO_SAVED_ALL = 2 };

/* Before the command of words w[0..n-1]: takes the snapshot of every
 * model and of the per-set state when take is set, else (or out of
 * memory) leaves snap empty. */
void undo_before(session *s, undo_snap *snap, int take, int n, char **w);

/* After the command (rc its result, 0 for success): the models it
 * changed or added are modified, marked with why (its name); then, when
 * it succeeded, saved (UNDO_SAVED_*) clears the marks it says.  Returns
 * 1 when snap holds a snapshot and the models or the per-set state
 * differ from it, else 0.
 * snap is left as it is (undo_keep or undo_snap_free it). */
int undo_after(session *s, undo_snap *snap, const char *why, unsigned saved,
    int rc);

/* Makes snap the newest undo entry (dropping the oldest beyond
 * UNDO_MAX); the state takes what it holds.  Frees it instead when it
 * holds no snapshot or the state cannot be made. */
void undo_keep(session *s, undo_snap *snap);

/* Frees what snap holds. */
void undo_snap_free(undo_snap *snap);

/* The model of snap named name, or NULL. */
const model *undo_snap_find(const undo_snap *snap, const char *name);

/* Whether a and b are the same model: topology, names and every
 * parameter with its bounds and flag. */
int undo_model_same(const model *a, const model *b);

/* Puts the models and the per-set state back as in the newest snapshot,
 * which is dropped; the
 * models that changes are modified afterwards.  Copies its command line
 * into what (size bytes) and the number of snapshots left into *left.
 * Returns BD_OK, BD_ERR_RANGE when there is nothing to undo, or
 * BD_ERR_NOMEM (the session then holds the models copied so far). */
int undo_pop(session *s, char *what, size_t size, int *left);

/* Whether the session's model named name is modified; *why (when not
 * NULL) is the command that last changed it. */
int undo_is_modified(session *s, const char *name, const char **why);

/* The session's model from is renamed to: its marks follow it. */
void undo_renamed(session *s, const char *from, const char *to);

/* The names of the modified models, comma separated, into buf (empty
 * when none).  Returns how many there are. */
int undo_modified(const session *s, char *buf, size_t size);

#endif
