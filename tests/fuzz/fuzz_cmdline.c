/* fuzz_cmdline.c - fuzzes whole command lines through cmd_run_line(), and
 * so the word splitter, the key=value options, selectors and numbers of
 * every command.  Each input is a script: one command a line, run on a
 * fresh session with the paper's model and Table 1 loaded, standard
 * output sent to /dev/null.  Lines that would write files, read other
 * files or start a screen are skipped; ga, refine and fit get tiny limits
 * appended (a later key=value wins), and are skipped when a quote or a
 * comment could hide them. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "fuzz.h"

static const char *const skipped[] = {
	"save", "export", "load", "import", "plot", "view", "diagnose",
	"extend", "compare", "edit", "compute", NULL
};
static const char *const limited[] = { "ga", "refine", "fit", NULL };
static const char limits[] = " gens=1 pop=4 time=0.2 max_iter=2 "
    "refine_time=0.2 threads=1";

static table *data;

static int
has_word(const char *line, const char *const *list)
{
	int i;

	for (i = 0; list[i] != NULL; i++)
		if (strstr(line, list[i]) != NULL)
			return 1;
	return 0;
}

static void
setup(void)
{
	char path[4096];
	bd_error err;
	int fd;

	if ((fd = open("/dev/null", O_WRONLY)) >= 0) {
		dup2(fd, STDOUT_FILENO);
		close(fd);
	}
	snprintf(path, sizeof path, "%s/data/mandapuram2012_table1.txt",
	    fuzz_share());
	if (table_read(path, &data, &err) != BD_OK)
		abort();
}

int
LLVMFuzzerTestOneInput(const uint8_t *in, size_t size)
{
	char *text, *line, *next, *buf;
	session s;

	if (data == NULL)
		setup();
	if (size > 4096 || (text = fuzz_string(in, size)) == NULL)
		return 0;
	if (session_init(&s) != BD_OK) {
		free(text);
		return 0;
	}
	s.data = table_copy(data);
	s.quiet = 1;
	s.keep_going = 1;
	s.script = "<fuzz>";
	for (line = text; line != NULL && !s.quit; line = next) {
		size_t n;

		if ((next = strchr(line, '\n')) != NULL)
			*next++ = '\0';
		s.line++;
		n = strlen(line);
		/* A quote or a comment could hide the appended limits. */
		if (has_word(line, skipped) || (has_word(line, limited) &&
		    (memchr(line, '"', n) != NULL || memchr(line, '#', n) != NULL)))
			continue;
		if ((buf = malloc(n + sizeof limits)) == NULL)
			break;
		memcpy(buf, line, n + 1);
		if (has_word(line, limited))
			memcpy(buf + n, limits, sizeof limits);
		session_interrupted = 0;
		(void)cmd_run_line(&s, buf);
		free(buf);
	}
	session_free(&s);
	free(text);
	return 0;
}
