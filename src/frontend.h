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

/* Runs the n commands of lines (the -e options) as frontend_batch runs
 * a script, with the same SIGINT rule; messages say "-e:N:".  Returns
 * as frontend_batch does. */
int frontend_lines(session *s, char **lines, int n);

/* Asks a yes/no question at the terminal (repl.c, readline).  Returns 1
 * for yes, 0 for no (and at once, without asking, in batch mode), -1
 * when the input ends.  main.c lends it to the commands as
 * session.confirm. */
int frontend_confirm(session *s, const char *question);

/* The interactive loop (readline when built with it).  Returns 0. */
int frontend_repl(session *s);

/* Installs the signal handling, once, at start-up: SIGINT sets
 * session_interrupted; SIGXFSZ is ignored, so that a file size limit
 * fails the write (EFBIG) and the error path removes the temporary file;
 * every other signal that ends biodyn and can be caught (SIGTERM, SIGHUP,
 * SIGPIPE, SIGQUIT, SIGALRM, SIGUSR1, SIGUSR2, SIGXCPU, SIGVTALRM,
 * SIGPROF) first removes the temporary files of writes in progress
 * (atomic_cleanup) and then ends biodyn by that signal.  A signal ignored
 * at start-up stays ignored. */
void frontend_signals(session *s);

#endif
