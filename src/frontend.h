/* frontend.h - reading commands: scripts, stdin, the interactive REPL. */
#ifndef BIODYN_FRONTEND_H
#define BIODYN_FRONTEND_H

#include <stdio.h>

#include "session.h"

/* Runs every command of fp.  Lines ending in a backslash continue on the
 * next line.  Stops at the first failing command unless s->keep_going.
 * Returns 0 when every command succeeded, 1 otherwise. */
int frontend_batch(session *s, FILE *fp);

/* The interactive loop (readline when built with it).  Returns 0. */
int frontend_repl(session *s);

/* Installs the SIGINT and SIGPIPE handling (once, at start-up). */
void frontend_signals(session *s);

#endif
