/* util.h - small helpers: strict number parsing, atomic file writes. */
#ifndef BIODYN_UTIL_H
#define BIODYN_UTIL_H

#include <stdio.h>

#include "status.h"

/* Parses a whole string as a finite decimal double.  Rejects empty
 * strings, trailing text, hexadecimal, nan, inf and values that overflow
 * (1e999).  Returns BD_OK or BD_ERR_PARSE / BD_ERR_RANGE; *v is set only
 * on success. */
int util_parse_double(const char *s, double *v);

/* Parses a whole string as a decimal integer in [lo, hi]. */
int util_parse_long(const char *s, long lo, long hi, long *v);

/* An output file that appears under its final name only when complete.
 * atomic_open creates a temporary file in the directory of path;
 * atomic_commit flushes, syncs, closes and renames it over path;
 * atomic_abort closes and removes it.  Both free the handle.  A path that
 * exists and is not a regular file (a device such as /dev/full, a pipe,
 * a symbolic link such as /dev/stdout) is written directly, without the
 * rename; write errors still show at commit. */
typedef struct atomic_file {
	FILE *fp;
	char *path;
	char *tmp;
} atomic_file;

int atomic_open(atomic_file *af, const char *path, bd_error *err);
int atomic_commit(atomic_file *af, bd_error *err);
void atomic_abort(atomic_file *af);

/* Splits line into whitespace-separated words in place (tabs, spaces;
 * commas too when commas is non-zero).  Stops at '#'.  Stores at most max
 * pointers; returns the number of words, or -1 when there are more. */
int util_split(char *line, char **words, int max, int commas);

/* Seconds on a monotonic clock, for timing runs. */
double util_now(void);

/* Removes a trailing "\n" or "\r\n" in place. */
void util_chomp(char *s);

/* Writes v into buf with the fewest significant digits (15 to 17) that
 * read back to exactly v; returns buf.  Infinities are "inf" / "-inf". */
char *util_format_exact(char *buf, size_t size, double v);

/* Reads the next line of fp with getline into *line (growing *cap),
 * counts it in *lineno, strips a UTF-8 byte order mark on line 1 and the
 * line end.  Returns 1, 0 at the end of the file, or a negative status
 * with "PATH:LINE: message" for a NUL byte or a read error. */
int util_getline(FILE *fp, const char *path, char **line, size_t *cap,
    long *lineno, bd_error *err);

#endif
