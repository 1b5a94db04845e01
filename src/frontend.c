/* frontend.c - batch mode: commands from a script or a pipe. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "frontend.h"
#include "util.h"

static void
on_sigint(int sig)
{
	(void)sig;
	session_interrupted = 1;
}

void
frontend_signals(session *s)
{
	struct sigaction sa;

	(void)s;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_sigint;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	/* Writing to a closed pipe ends quietly (biodyn < s | head). */
	signal(SIGPIPE, SIG_DFL);
}

int
frontend_batch(session *s, FILE *fp)
{
	char *line = NULL, *cmdline = NULL;
	size_t cap = 0, len = 0;
	ssize_t n;
	long lineno = 0, start = 0;
	int status = 0, cont = 0;

	while ((n = getline(&line, &cap, fp)) >= 0) {
		size_t ln;
		char *grown;

		lineno++;
		if (memchr(line, '\0', (size_t)n) != NULL) {
			s->line = lineno;
			cmd_error(s, "binary data in script");
			status = 1;
			if (!s->keep_going)
				break;
			continue;
		}
		util_chomp(line);
		ln = strlen(line);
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
		s->line = start;
		session_interrupted = 0;
		if (cmd_run_line(s, cmdline) != CMD_OK) {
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
	free(line);
	free(cmdline);
	return status;
}
