/* cmd_undo.h - undo at the command line, over undo.h's state.
 *
 * The dispatcher calls cmd_undo_before and cmd_undo_after around every
 * command with its flags (cmd.h): CMD_CHANGES_MODELS takes a snapshot,
 * CMD_REPLACES_MODEL guards a modified model against load model,
 * CMD_SHOWS_MOVED prints the entries of the current model that moved
 * most, CMD_MARKS_SAVED and CMD_MARKS_ALL_SAVED clear the modified
 * marks. */
#ifndef BIODYN_CMD_UNDO_H
#define BIODYN_CMD_UNDO_H

#include "cmd.h"
#include "undo.h"

/* Before the command of words w[0..n-1] with flags: takes the snapshot
 * the flags ask for.  For load model FILE over a modified model of the
 * same name, asks at a terminal whether to replace it (returns 0: do
 * not run the command) or, in batch mode and in scripts, keeps the
 * modified model under a new name and says so, or, with no room for
 * both, reports the error (returns -1: the command fails, nothing is
 * renamed).  Returns 1 to run the command. */
int cmd_undo_before(session *s, undo_snap *snap, unsigned flags, int n,
    char **w);

/* After the command (why its name, rc its result): the modified marks
 * follow, a snapshot of a change becomes the newest undo entry (at the
 * outermost level), and with CMD_SHOWS_MOVED the entries that moved
 * most are printed.  Frees what snap holds. */
void cmd_undo_after(session *s, undo_snap *snap, unsigned flags,
    const char *why, int rc);

/* Whether to end the session now (quit, q, exit, Ctrl-D): at a
 * terminal, with models whose changes are not saved, asks once; after
 * that, and in batch mode and scripts, it leaves.  at_eof: the cursor
 * is still on the prompt's line (Ctrl-D), so a newline comes first.
 * An end of input at the question leaves. */
int cmd_undo_may_quit(session *s, int at_eof);

/* The undo command (cmd_core.c lists it with the core ones). */
int cmd_undo(session *s, int argc, char **argv);

#endif
