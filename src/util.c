/* util.c - strict number parsing, atomic writes, word splitting. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "util.h"

int
util_parse_double(const char *s, double *v)
{
	const char *p;
	char *end;
	double d;

	if (s == NULL || *s == '\0')
		return BD_ERR_PARSE;
	/* Only decimal notation: digits, sign, point, exponent. */
	for (p = s; *p; p++)
		if (!isdigit((unsigned char)*p) && strchr("+-.eE", *p) == NULL)
			return BD_ERR_PARSE;
	errno = 0;
	d = strtod(s, &end);
	if (end == s || *end != '\0')
		return BD_ERR_PARSE;
	if (errno == ERANGE && fabs(d) > 1.0)
		return BD_ERR_RANGE;
	if (!isfinite(d))
		return BD_ERR_RANGE;
	*v = d;
	return BD_OK;
}

int
util_parse_long(const char *s, long lo, long hi, long *v)
{
	char *end;
	long n;

	if (s == NULL || *s == '\0')
		return BD_ERR_PARSE;
	errno = 0;
	n = strtol(s, &end, 10);
	if (end == s || *end != '\0')
		return BD_ERR_PARSE;
	if (errno == ERANGE || n < lo || n > hi)
		return BD_ERR_RANGE;
	*v = n;
	return BD_OK;
}

/* A path that exists and is not a regular file (a device such as
 * /dev/full, a pipe, a symbolic link such as /dev/stdout) is written in
 * place: renaming over it would replace the device or the link.  af->tmp
 * stays NULL, so commit only flushes and closes. */
static int
open_direct(atomic_file *af, const char *path, bd_error *err)
{
	free(af->tmp);
	af->tmp = NULL;
	if ((af->fp = fopen(path, "w")) == NULL) {
		int e = errno;

		free(af->path);
		af->path = NULL;
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s", path,
		    strerror(e));
	}
	return BD_OK;
}

int
atomic_open(atomic_file *af, const char *path, bd_error *err)
{
	size_t n = strlen(path);
	struct stat st;
	int fd;

	af->fp = NULL;
	af->path = strdup(path);
	af->tmp = malloc(n + 16);
	if (af->path == NULL || af->tmp == NULL) {
		free(af->path);
		free(af->tmp);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	}
	if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode))
		return open_direct(af, path, err);
	/* Same directory as the target, so rename() stays atomic. */
	snprintf(af->tmp, n + 16, "%s.tmpXXXXXX", path);
	fd = mkstemp(af->tmp);
	if (fd < 0) {
		int e = errno;
		free(af->path);
		free(af->tmp);
		return bd_fail(err, BD_ERR_IO, "%s: cannot create: %s", path,
		    strerror(e));
	}
	/* mkstemp makes the file private; give it the usual mode. */
	{
		mode_t mask = umask(0);
		umask(mask);
		fchmod(fd, 0666 & ~mask);
	}
	af->fp = fdopen(fd, "w");
	if (af->fp == NULL) {
		close(fd);
		unlink(af->tmp);
		free(af->path);
		free(af->tmp);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	}
	return BD_OK;
}

int
atomic_commit(atomic_file *af, bd_error *err)
{
	int bad, e = 0;

	bad = ferror(af->fp) || fflush(af->fp) != 0;
	if (bad)
		e = errno;
	if (!bad && fsync(fileno(af->fp)) != 0 && errno != EINVAL) {
		bad = 1;
		e = errno;
	}
	if (fclose(af->fp) != 0 && !bad) {
		bad = 1;
		e = errno;
	}
	af->fp = NULL;
	if (!bad && af->tmp != NULL && rename(af->tmp, af->path) != 0) {
		bad = 1;
		e = errno;
	}
	if (bad) {
		if (af->tmp != NULL)
			unlink(af->tmp);
		bd_fail(err, BD_ERR_IO, "%s: write failed: %s", af->path,
		    e ? strerror(e) : "I/O error");
	}
	free(af->path);
	free(af->tmp);
	af->path = af->tmp = NULL;
	return bad ? BD_ERR_IO : BD_OK;
}

void
atomic_abort(atomic_file *af)
{
	if (af->fp != NULL)
		fclose(af->fp);
	if (af->tmp != NULL)
		unlink(af->tmp);
	free(af->path);
	free(af->tmp);
	af->fp = NULL;
	af->path = af->tmp = NULL;
}

int
util_split(char *line, char **words, int max, int commas)
{
	const char *sep = commas ? " \t\r\n," : " \t\r\n";
	int n = 0;
	char *p = line;

	for (;;) {
		while (*p && strchr(sep, *p) != NULL)
			p++;
		if (*p == '\0' || *p == '#')
			break;
		if (n == max)
			return -1;
		words[n++] = p;
		while (*p && *p != '#' && strchr(sep, *p) == NULL)
			p++;
		if (*p == '#') {
			*p = '\0';
			break;
		}
		if (*p)
			*p++ = '\0';
	}
	return n;
}

double
util_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void
util_chomp(char *s)
{
	size_t n = strlen(s);

	if (n > 0 && s[n - 1] == '\n')
		s[--n] = '\0';
	if (n > 0 && s[n - 1] == '\r')
		s[--n] = '\0';
}

/* A NUL byte makes getline's length differ from strlen: such a file is
 * not text, and reading on would silently drop the rest of the line. */
int
util_getline(FILE *fp, const char *path, char **line, size_t *cap,
    long *lineno, bd_error *err)
{
	ssize_t len;

	errno = 0;
	len = getline(line, cap, fp);
	if (len < 0) {
		if (ferror(fp))
			return bd_fail(err, BD_ERR_IO, "%s:%ld: read error: %s",
			    path, *lineno + 1, strerror(errno));
		return 0;
	}
	++*lineno;
	if ((size_t)len != strlen(*line))
		return bd_fail(err, BD_ERR_PARSE,
		    "%s:%ld: NUL byte: this is not a text file", path, *lineno);
	if (*lineno == 1 && strncmp(*line, "\xef\xbb\xbf", 3) == 0)
		memmove(*line, *line + 3, (size_t)len - 2);
	util_chomp(*line);
	return 1;
}

char *
util_format_exact(char *buf, size_t size, double v)
{
	int digits;

	for (digits = 15; digits < 17; digits++) {
		snprintf(buf, size, "%.*g", digits, v);
		if (strtod(buf, NULL) == v)
			return buf;
	}
	snprintf(buf, size, "%.17g", v);
	return buf;
}
