/* repl.c - the interactive loop, over GNU readline. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "cmd.h"
#include "frontend.h"

int
frontend_repl(session *s)
{
	char *line;

	printf("biodyn: type 'help' for commands, Ctrl-D to quit.\n");
	while (!s->quit && (line = readline("biodyn> ")) != NULL) {
		if (*line)
			add_history(line);
		s->line++;
		session_interrupted = 0;
		cmd_run_line(s, line);
		free(line);
	}
	if (!s->quit)
		putchar('\n');
	return 0;
}
