/* frontend.c - batch mode: commands from a script or a pipe. */
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd.h"
#include "frontend.h"
#include "util.h"

/* How long after a long run stopped on SIGINT further SIGINTs still
 * count as part of that interruption (a key pressed twice, a burst of
 * signals): they are dropped, not taken as a request to stop the
 * script. */
#define ABSORB_MS 1000

static struct timespec started;	/* when the handler was installed */
static volatile sig_atomic_t absorb_until_ms;	/* 0 = absorb nothing */
static pthread_t main_thread;	/* the one that reads and runs commands */

/* Milliseconds since frontend_signals; async-signal-safe. */
static long
now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (long)(ts.tv_sec - started.tv_sec) * 1000 +
	    (ts.tv_nsec - started.tv_nsec) / 1000000;
}

/* SIGINT may land on any thread, e.g. an idle OpenMP worker left from a
 * parallel run; the handler passes it on to the main thread, so that a
 * blocking read there (the script, readline) returns EINTR. */
static void
on_sigint(int sig)
{
	if (!pthread_equal(pthread_self(), main_thread)) {
		pthread_kill(main_thread, sig);
		return;
	}
	if (absorb_until_ms > 0 && now_ms() < absorb_until_ms)
		return;
	session_interrupted = 1;
}

/* Signals that end biodyn and can be caught. */
static const int fatal[] = { SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, SIGALRM,
	SIGUSR1, SIGUSR2, SIGXCPU, SIGVTALRM, SIGPROF };

/* Removes the temporary files of writes in progress, then lets the signal
 * end biodyn as it would have (SA_RESETHAND restored the default; the
 * signal is delivered again when the handler returns). */
static void
on_fatal(int sig)
{
	atomic_cleanup();
	raise(sig);
}

void
frontend_signals(session *s)
{
	struct sigaction sa;
	size_t i;

	(void)s;
	clock_gettime(CLOCK_MONOTONIC, &started);
	main_thread = pthread_self();
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_sigint;
	sigemptyset(&sa.sa_mask);
	/* No SA_RESTART: a blocking read of the script (a pipe) returns
	 * EINTR, so Ctrl-C ends a script that waits for input, and the
	 * REPL's readline sees the signal at once. */
	sigaction(SIGINT, &sa, NULL);
	signal(SIGXFSZ, SIG_IGN);
	/* Writing to a closed pipe still ends quietly (biodyn < s | head):
	 * the handler cleans up and the signal ends biodyn. */
	for (i = 0; i < sizeof fatal / sizeof fatal[0]; i++) {
		struct sigaction old;

		if (sigaction(fatal[i], NULL, &old) == 0 &&
		    old.sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_fatal;
		sigfillset(&sa.sa_mask);
		sa.sa_flags = SA_RESETHAND;
		sigaction(fatal[i], &sa, NULL);
	}
}

/* After a command: a SIGINT its long run stopped on is used up, and so
 * are those that arrive until the command returns or within ABSORB_MS
 * after.  Returns whether an unused SIGINT is pending. */
static int
sigint_pending(session *s)
{
	if (s->interrupt_used) {
		long until = now_ms() + ABSORB_MS;

		s->interrupt_used = 0;
		absorb_until_ms = until < INT_MAX ? (sig_atomic_t)until : 0;
		session_interrupted = 0;
	}
	return session_interrupted != 0;
}

/* Stops the script for a SIGINT that no long run used; line is where
 * the script stopped. */
static int
stop_interrupted(session *s, long line)
{
	s->line = line > 0 ? line : 1;
	fflush(stdout);
	fprintf(stderr, "%s:%ld: interrupted\n", s->script, s->line);
	return FRONTEND_INTERRUPTED;
}

/* Frees the two line buffers of frontend_batch; returns status. */
static int
finish(char *line, char *cmdline, int status)
{
	free(line);
	free(cmdline);
	return status;
}

/* Runs one command line and decides what comes next: returns 0 to go
 * on, 1 after a failure (the caller stops unless keep_going), or
 * FRONTEND_INTERRUPTED for a SIGINT that no long run used (reported). */
static int
run_one(session *s, const char *cmdline, long line)
{
	int rc;

	s->line = line;
	s->interrupt_used = 0;
	rc = cmd_run_line(s, cmdline);
	if (sigint_pending(s))
		return stop_interrupted(s, line);
	return rc != CMD_OK;
}

int
frontend_lines(session *s, char **lines, int n)
{
	int i, rc, status = 0;

	for (i = 0; i < n && !s->quit; i++) {
		if ((rc = run_one(s, lines[i], i + 1)) == FRONTEND_INTERRUPTED)
			return rc;
		if (rc != 0) {
			status = 1;
			if (!s->keep_going && !s->interactive)
				break;
		}
	}
	return status;
}

int
frontend_batch(session *s, FILE *fp)
{
	char *line = NULL, *cmdline = NULL;
	size_t cap = 0, len = 0, n = 0;
	long lineno = 0, start = 0;
	int status = 0, cont = 0, rc;

	for (;;) {
		size_t ln;
		char *grown;
		bd_error err;

		if ((rc = util_readline(fp, &line, &cap, &n)) ==
		    BD_ERR_INTERRUPTED) {
			/* A SIGINT during a blocking read of the script; the
			 * part of the line read so far is kept in n. */
			if (sigint_pending(s))
				return finish(line, cmdline,
				    stop_interrupted(s, lineno));
			continue;
		}
		if (rc == 0)
			break;
		if (rc < 0) {
			/* A read error or a lack of memory is not the end
			 * of the script (W1). */
			util_read_fail(&err, rc, s->script, lineno + 1);
			fflush(stdout);
			fprintf(stderr, "%s\n", err.msg);
			status = 1;
			break;
		}
		if (sigint_pending(s))
			return finish(line, cmdline,
			    stop_interrupted(s, lineno));
		lineno++;
		ln = n;
		n = 0;
		if (memchr(line, '\0', ln) != NULL) {
			s->line = lineno;
			cmd_error(s, "binary data in script");
			status = 1;
			if (!s->keep_going)
				break;
			continue;
		}
		/* A byte order mark (Notepad writes one) is not a command. */
		if (lineno == 1 && ln >= 3 && memcmp(line, "\357\273\277", 3) ==
		    0) {
			ln -= 3;
			memmove(line, line + 3, ln + 1);
		}
		while (ln > 0 && line[ln - 1] == '\r')
			line[--ln] = '\0';
		if (memchr(line, '\r', ln) != NULL) {
			/* Read as one line, an old Mac file's commands would
			 * run as the words of its first. */
			s->line = lineno;
			cmd_error(s, "CR line ends (old Mac); convert them to "
			    "LF");
			status = 1;
			break;
		}
		if (!cont) {
			start = lineno;
			len = 0;
		}
		cont = ln > 0 && line[ln - 1] == '\\';
		if (cont)
			line[--ln] = '\0';
		grown = realloc(cmdline, len + ln + 2);
		if (grown == NULL) {
			s->line = lineno;
			cmd_error(s, "out of memory");
			status = 1;
			break;
		}
		cmdline = grown;
		memcpy(cmdline + len, line, ln);
		len += ln;
		cmdline[len++] = cont ? ' ' : '\0';
		if (cont)
			continue;
		if ((rc = run_one(s, cmdline, start)) == FRONTEND_INTERRUPTED)
			return finish(line, cmdline, rc);
		if (rc != 0) {
			status = 1;
			if (!s->keep_going)
				break;
		}
		if (s->quit)
			break;
	}
	if (cont && !s->quit && (status == 0 || s->keep_going)) {
		s->line = start;
		cmd_error(s, "script ends in the middle of a command "
		    "(a line ends with a backslash)");
		status = 1;
	}
	return finish(line, cmdline, status);
}
