/* util.c - strict number parsing, the one read path, word splitting
 * (the one write path is util_atomic.c). */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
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

/* ---------------------------------------------------------------- reading */

int
util_readline(FILE *fp, char **line, size_t *cap, size_t *len)
{
	int c, st, e = 0;

	if (*cap < 128) {
		char *b = realloc(*line, 128);

		if (b == NULL)
			return BD_ERR_NOMEM;
		*line = b;
		*cap = 128;
	}
	flockfile(fp);
	for (;;) {
		if ((c = getc_unlocked(fp)) == EOF) {
			if (ferror_unlocked(fp)) {
				e = errno;
				if (e == EINTR)
					clearerr_unlocked(fp);
				st = e == EINTR ? BD_ERR_INTERRUPTED : BD_ERR_IO;
			} else
				st = *len > 0;
			break;
		}
		if (c == '\n') {
			st = 1;
			break;
		}
		if (*len >= (size_t)UTIL_LINE_MAX) {
			st = BD_ERR_RANGE;
			break;
		}
		if (*len + 2 > *cap) {
			size_t ncap = *cap * 2;
			char *b;

			if (ncap > (size_t)UTIL_LINE_MAX + 2)
				ncap = (size_t)UTIL_LINE_MAX + 2;
			if ((b = realloc(*line, ncap)) == NULL) {
				st = BD_ERR_NOMEM;
				break;
			}
			*line = b;
			*cap = ncap;
		}
		(*line)[(*len)++] = (char)c;
	}
	funlockfile(fp);
	(*line)[*len] = '\0';
	errno = e;
	return st;
}

int
util_read_fail(bd_error *err, int status, const char *path, long lineno)
{
	int e = errno;

	switch (status) {
	case BD_ERR_NOMEM:
		return bd_fail(err, status, "%s:%ld: out of memory", path,
		    lineno);
	case BD_ERR_RANGE:
		return bd_fail(err, status, "%s:%ld: line longer than %ld "
		    "bytes (4 MiB): not a text file of biodyn", path, lineno,
		    UTIL_LINE_MAX);
	case BD_ERR_INTERRUPTED:
		return bd_fail(err, status, "%s:%ld: interrupted while reading",
		    path, lineno);
	}
	return bd_fail(err, BD_ERR_IO, "%s:%ld: read error: %s", path, lineno,
	    strerror(e ? e : EIO));
}

/* A NUL byte makes the length differ from strlen: such a file is not
 * text, and reading on would silently drop the rest of the line. */
int
util_getline(FILE *fp, const char *path, char **line, size_t *cap,
    long *lineno, bd_error *err)
{
	size_t len = 0;
	int st = util_readline(fp, line, cap, &len);

	if (st == 0)
		return 0;
	if (st < 0 && memchr(*line, '\0', len) == NULL)
		return util_read_fail(err, st, path, *lineno + 1);
	++*lineno;
	if (memchr(*line, '\0', len) != NULL)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s:%ld: NUL byte: this is not a text file", path, *lineno);
	if (*lineno == 1 && strncmp(*line, "\xef\xbb\xbf", 3) == 0)
		memmove(*line, *line + 3, len - 2);
	util_chomp(*line);
	return 1;
}

int
util_script_quote(const char *s, char **out)
{
	const unsigned char *p;
	size_t n = 3;
	char *q;

	for (p = (const unsigned char *)s; *p; p++) {
		if (*p < 0x20 || *p == 0x7f)
			return BD_ERR_INVAL;
		n += 1 + (*p == '"' || *p == '\\');
	}
	if ((q = *out = malloc(n)) == NULL)
		return BD_ERR_NOMEM;
	*q++ = '"';
	for (p = (const unsigned char *)s; *p; p++) {
		if (*p == '"' || *p == '\\')
			*q++ = '\\';
		*q++ = (char)*p;
	}
	*q++ = '"';
	*q = '\0';
	return BD_OK;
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

double
util_wrap_angle(double x)
{
	/* remainder() is exact and lands in [-pi, pi] */
	double y = remainder(x, 2.0 * M_PI);

	return y <= -M_PI ? y + 2.0 * M_PI : y;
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

int
util_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}
