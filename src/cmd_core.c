/* cmd_core.c - help, quit. */
#include <stdio.h>
#include <string.h>

#include "cmd.h"

static int
cmd_help(session *s, int argc, char **argv)
{
	const cmd *c;
	int pos = 0;

	if (argc > 2)
		return cmd_usage(s, cmd_find("help"));
	if (argc == 2) {
		c = cmd_find(argv[1]);
		if (c == NULL)
			return cmd_error(s, "no command '%s' (try 'help')",
			    argv[1]);
		printf("usage: %s\n%s\n", c->usage, c->help);
		if (c->more)
			printf("\n%s\n", c->more);
		return CMD_OK;
	}
	while ((c = cmd_next(&pos)) != NULL)
		printf("  %-34s %s\n", c->usage, c->help);
	return CMD_OK;
}

static int
cmd_quit(session *s, int argc, char **argv)
{
	if (argc != 1)
		return cmd_usage(s, cmd_find("quit"));
	s->quit = 1;
	return CMD_OK;
}

const cmd cmd_table_core[] = {
	{ "help", "help [COMMAND]", "list the commands, or explain one",
	  NULL, cmd_help, NULL },
	{ "quit", "quit", "end the session (Ctrl-D does the same)",
	  NULL, cmd_quit, NULL },
	{ NULL }
};
