/* fuzz_util.c - the temporary file and string helpers of fuzz.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz.h"

static char tmp_path[64];

static void
remove_tmp(void)
{
	if (tmp_path[0] != '\0')
		unlink(tmp_path);
}

const char *
fuzz_tempfile(const uint8_t *data, size_t size)
{
	FILE *fp;

	if (tmp_path[0] == '\0') {
		int fd;

		snprintf(tmp_path, sizeof tmp_path, "/tmp/biodyn-fuzz-XXXXXX");
		if ((fd = mkstemp(tmp_path)) < 0) {
			tmp_path[0] = '\0';
			return NULL;
		}
		close(fd);
		atexit(remove_tmp);
	}
	if ((fp = fopen(tmp_path, "wb")) == NULL)
		return NULL;
	if (size > 0 && fwrite(data, 1, size, fp) != size) {
		fclose(fp);
		return NULL;
	}
	if (fclose(fp) != 0)
		return NULL;
	return tmp_path;
}

char *
fuzz_string(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1);

	if (s == NULL)
		return NULL;
	memcpy(s, data, size);
	s[size] = '\0';
	return s;
}

const char *
fuzz_share(void)
{
	const char *s = getenv("BIODYN_SHARE");

	return s != NULL && *s != '\0' ? s : FUZZ_SRCDIR "/share";
}
