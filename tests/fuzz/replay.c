/* replay.c - runs a fuzz harness on saved inputs, for `make check`.
 *
 * With arguments, each is a file or a folder of files.  Without, it
 * replays $top_srcdir/tests/fuzz/FUZZ_NAME/ and its regressions/ folder.
 * Prints TAP: one line per input, "ok" when the harness returned (a crash
 * ends the program and fails the test). */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fuzz.h"

static FILE *tap;
static int count;

static int
replay_file(const char *path)
{
	FILE *fp = fopen(path, "rb");
	unsigned char *buf = NULL;
	size_t n = 0, cap = 0;

	if (fp == NULL) {
		fprintf(tap, "not ok %d - %s: %s\n", ++count, path,
		    strerror(errno));
		return 1;
	}
	for (;;) {
		size_t got;

		if (n == cap) {
			unsigned char *g = realloc(buf, cap = cap * 2 + 4096);

			if (g == NULL)
				abort();
			buf = g;
		}
		if ((got = fread(buf + n, 1, cap - n, fp)) == 0)
			break;
		n += got;
	}
	fclose(fp);
	fprintf(tap, "# %s\n", path);
	fflush(tap);
	LLVMFuzzerTestOneInput(buf, n);
	free(buf);
	fprintf(tap, "ok %d - %s\n", ++count, path);
	fflush(tap);
	return 0;
}

static int
cmp_names(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Replays every regular file of dir in name order; a missing folder is
 * empty. */
static int
replay_dir(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char **names = NULL;
	size_t n = 0, i;
	int bad = 0;

	if (d == NULL)
		return 0;
	while ((e = readdir(d)) != NULL) {
		char **g;

		if (e->d_name[0] == '.' || strcmp(e->d_name, "README") == 0)
			continue;
		if ((g = realloc(names, (n + 1) * sizeof *names)) == NULL)
			abort();
		names = g;
		if ((names[n] = malloc(strlen(dir) + strlen(e->d_name) + 2)) ==
		    NULL)
			abort();
		sprintf(names[n++], "%s/%s", dir, e->d_name);
	}
	closedir(d);
	if (n > 1)
		qsort(names, n, sizeof *names, cmp_names);
	for (i = 0; i < n; i++) {
		struct stat st;

		if (stat(names[i], &st) == 0 && S_ISREG(st.st_mode))
			bad |= replay_file(names[i]);
		free(names[i]);
	}
	free(names);
	return bad;
}

static int
replay_path(const char *path)
{
	struct stat st;

	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return replay_dir(path);
	return replay_file(path);
}

int
main(int argc, char **argv)
{
	int fd = dup(STDOUT_FILENO), bad = 0, i;

	/* The harness may send standard output elsewhere; TAP keeps its own
	 * copy. */
	if (fd < 0 || (tap = fdopen(fd, "w")) == NULL)
		return 99;
	if (argc > 1) {
		for (i = 1; i < argc; i++)
			bad |= replay_path(argv[i]);
	} else {
		const char *top = getenv("top_srcdir");
		char dir[4096];

		if (top == NULL)
			top = FUZZ_SRCDIR;
		snprintf(dir, sizeof dir, "%s/tests/fuzz/%s", top, FUZZ_NAME);
		bad |= replay_dir(dir);
		snprintf(dir, sizeof dir, "%s/tests/fuzz/%s/regressions", top,
		    FUZZ_NAME);
		bad |= replay_dir(dir);
	}
	if (count == 0)
		fprintf(tap, "1..0 # SKIP no inputs\n");
	else
		fprintf(tap, "1..%d\n", count);
	fclose(tap);
	return bad;
}
