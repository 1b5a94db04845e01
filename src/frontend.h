/* frontend.h - reading commands: scripts, stdin, the interactive REPL. */
#ifndef BIODYN_FRONTEND_H
#define BIODYN_FRONTEND_H

#include <stdio.h>

#include "session.h"

/* The exit status of a script stopped by SIGINT (128 + SIGINT). */
#define FRONTEND_INTERRUPTED 130

/* Runs every command of fp.  Lines ending in a backslash continue on the
 * next line.  Stops at the first failing command unless s->keep_going.
 * A SIGINT that no long run used (see session_use_interrupt) stops the
 * script once the current command has finished, with "SCRIPT:LINE:
 * interrupted" on stderr.  Returns 0 when every command succeeded,
 * FRONTEND_INTERRUPTED after such a SIGINT, 1 otherwise. */
int frontend_batch(session *s, FILE *fp);

/* The interactive loop (readline when built with it).  Returns 0. */
int frontend_repl(session *s);

/* Installs the SIGINT and SIGPIPE handling (once, at start-up). */
void frontend_signals(session *s);

#endif
