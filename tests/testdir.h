/* testdir.h - a temporary folder of small files for the unit tests. */
#ifndef BIODYN_TESTDIR_H
#define BIODYN_TESTDIR_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char testdir[] = "/tmp/biodyn-unit-XXXXXX";

/* Creates the folder or bails out. */
static void
testdir_make(void)
{
	if (mkdtemp(testdir) == NULL) {
		printf("Bail out! cannot create %s\n", testdir);
		exit(1);
	}
}

/* Path of name in the folder (static storage, one of four in turn). */
static const char *
testdir_path(const char *name)
{
	static char path[4][256];
	static int k;

	k = (k + 1) % 4;
	snprintf(path[k], sizeof path[k], "%s/%s", testdir, name);
	return path[k];
}

/* Writes len bytes of s to name in the folder; returns its path. */
static const char *
testdir_put(const char *name, const char *s, size_t len)
{
	const char *path = testdir_path(name);
	FILE *fp = fopen(path, "wb");

	if (fp == NULL || fwrite(s, 1, len, fp) != len || fclose(fp) != 0) {
		printf("Bail out! cannot write %s\n", path);
		exit(1);
	}
	return path;
}

/* Removes the folder and everything in it. */
static void
testdir_remove(void)
{
	char cmd[64];

	snprintf(cmd, sizeof cmd, "rm -rf '%s'", testdir);
	if (system(cmd) != 0)
		printf("# could not remove %s\n", testdir);
}

#endif
