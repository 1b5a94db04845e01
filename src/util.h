/* util.h - small helpers: strict number parsing, atomic file writes. */
#ifndef BIODYN_UTIL_H
#define BIODYN_UTIL_H

#include <math.h>
#include <stdio.h>

#include "status.h"

/* Parses a whole string as a finite decimal double.  Rejects empty
 * strings, trailing text, hexadecimal, nan, inf and values that overflow
 * (1e999).  Returns BD_OK or BD_ERR_PARSE / BD_ERR_RANGE; *v is set only
 * on success. */
int util_parse_double(const char *s, double *v);

/* Parses a whole string as a decimal integer in [lo, hi]. */
int util_parse_long(const char *s, long lo, long hi, long *v);

/* ---------------------------------------------------------------- writing
 *
 * One write path for every file biodyn writes.  atomic_open checks the
 * target and creates a temporary file beside it; the caller writes to
 * af->fp, which keeps the text in memory; atomic_commit writes the text to
 * the temporary file, syncs it, renames it over the target and syncs the
 * directory.  The target is then either the old file, untouched, or the
 * whole new one; on any failure the temporary file is removed and err
 * names the file as the caller gave it.
 *
 * The target:
 * - a symbolic link is followed: the file it names is replaced, beside
 *   itself, and the link stays;
 * - an existing regular file is replaced only when the user may write it,
 *   it has a write permission bit (a read-only file is refused, even for
 *   root) and it has a single link (a rename would split hard links); the
 *   new file keeps the old one's mode, and its owner and group where the
 *   user may set them;
 * - a device or a pipe is written in place at commit (a rename would
 *   replace the device); a pipe that no process reads is refused, not
 *   waited on; the same goes for a regular file that is biodyn's own
 *   standard output or error (/dev/stdout when it is redirected);
 * - a directory or a socket is refused.
 * - with ATOMIC_NEW, any existing name is refused, a dangling symbolic
 *   link too: a file that must be new is created where its name is.
 * The temporary file is TARGET.tmpXXXXXX; until it is renamed its name is
 * on a list that atomic_cleanup removes when a fatal signal arrives.
 *
 * The rule of this write path: a file that a committed rename made
 * reachable is never removed by anything, neither by atomic_cleanup on a
 * signal nor by the failure of a later step.  A rename is committed once
 * it has returned; the folder's sync that follows it is not part of the
 * commit.  Only temporary files, and files linked by a group whose
 * renames have not begun, are ever removed. */
enum {
	ATOMIC_REGULAR = 1,	/* refuse a device or pipe: a regular or new file */
	ATOMIC_NEW = 2,		/* the target must not exist; never replaced */
	ATOMIC_EXTERNAL = 4	/* another program writes af->tmp; no af->fp */
};

typedef struct atomic_file {
	FILE *fp;	/* write here; NULL with ATOMIC_EXTERNAL */
	char *path;	/* the name the caller gave, for messages */
	char *target;	/* the file written: links resolved */
	char *tmp;	/* the temporary file; NULL when written in place */
	int flags;
	int in_place;	/* a device, a pipe or a standard stream */
	int stream_fd;	/* 1 or 2 when target is that stream, else -1 */
	int fd;		/* open on tmp until it is written, else -1 */
	int slot;	/* on the list atomic_cleanup removes, or -1 */
	int written;	/* the temporary file is complete and synced */
	int linked;	/* ATOMIC_NEW: target created by this commit */
	char *buf;	/* the text behind fp */
	size_t len;
} atomic_file;

/* Writes len bytes of buf to fd, whatever the partial writes and
 * interruptions.  Returns 0, or -1 with errno set (EIO for a write
 * that took nothing). */
int util_write_all(int fd, const char *buf, size_t len);

/* atomic_open with flags 0. */
int atomic_open(atomic_file *af, const char *path, bd_error *err);

/* Checks path and creates the temporary file (with extension ext when not
 * NULL, so that a program can tell the format from the name).  Returns
 * BD_OK with af ready, or a negative status with err filled and nothing
 * left behind; af then holds nothing to free. */
int atomic_open_flags(atomic_file *af, const char *path, int flags,
    const char *ext, bd_error *err);

/* Writes af, replacing its target, and frees it (also on failure). */
int atomic_commit(atomic_file *af, bd_error *err);

/* Commits n files together: every temporary file is written and synced
 * first, and only when all are complete are they renamed, in order.
 * Files with ATOMIC_NEW are created (linked), not replaced; each rename
 * of a file without it commits the files linked before it, which from
 * then on stay (they may be what it names).  A failure removes every
 * file this call created that no rename has committed, so when every
 * file but the last has ATOMIC_NEW the group is all or nothing: the last
 * rename is the one moment the old state becomes the new.  Frees every
 * af. */
int atomic_commit_all(atomic_file *af, int n, bd_error *err);

/* Removes the temporary file and frees af. */
void atomic_abort(atomic_file *af);

/* Removes every temporary file still open (and every file of a group
 * being committed).  Safe to call from a signal handler. */
void atomic_cleanup(void);

/* ---------------------------------------------------------------- reading */

/* The longest line any reader takes: 4 MiB.  Text files of biodyn have
 * short lines; a longer one is an error, not a reason to grow without
 * limit. */
#define UTIL_LINE_MAX (4L << 20)

/* Reads one line of fp into *line (growing *cap), appending to the *len
 * bytes already there: set *len to 0 for a new line; keep it only to go
 * on after BD_ERR_INTERRUPTED.  The line end is not stored; *line ends in
 * a NUL and *len counts the bytes read (NUL bytes included).  Returns 1,
 * 0 at the end of the file with nothing read, or a negative status that
 * is never taken for the end: BD_ERR_IO (errno says why), BD_ERR_NOMEM,
 * BD_ERR_RANGE for a line longer than UTIL_LINE_MAX, BD_ERR_INTERRUPTED
 * when a signal interrupted a read (the error flag of fp is cleared). */
int util_readline(FILE *fp, char **line, size_t *cap, size_t *len);

/* Reads the next line of fp with util_readline, counts it in *lineno,
 * strips a UTF-8 byte order mark on line 1 and the line end ("\n" or
 * "\r\n").  Returns 1, 0 at the end of the file, or a negative status
 * with "PATH:LINE: message" for a NUL byte, a line that is too long, a
 * read error, an interruption or a lack of memory. */
int util_getline(FILE *fp, const char *path, char **line, size_t *cap,
    long *lineno, bd_error *err);

/* The message for a negative status of util_readline at line lineno
 * of path (errno as util_readline left it); returns status. */
int util_read_fail(bd_error *err, int status, const char *path,
    long lineno);

/* Quotes s as one word of a biodyn script: in double quotes, with \ and
 * " escaped.  Stores a new string in *out.  Returns BD_OK, BD_ERR_INVAL
 * when s holds a control character (a newline would end the command
 * and start another) or BD_ERR_NOMEM. */
int util_script_quote(const char *s, char **out);

/* Splits line into whitespace-separated words in place (tabs, spaces;
 * commas too when commas is non-zero).  Stops at '#'.  Stores at most max
 * pointers; returns the number of words, or -1 when there are more. */
int util_split(char *line, char **words, int max, int commas);

/* Seconds on a monotonic clock, for timing runs. */
double util_now(void);

/* x (radians) wrapped to (-pi, pi]: the nearest equivalent angle. */
double util_wrap_angle(double x);

/* The same for an x within (-3 pi, 3 pi], such as a sum or difference
 * of two wrapped angles, without remainder()'s cost. */
static inline double
util_wrap_near(double x)
{
	const double tau = 2.0 * M_PI;

	return x > M_PI ? x - tau : x <= -M_PI ? x + tau : x;
}

/* qsort's comparison of two doubles, ascending (NANs unordered). */
int util_cmp_double(const void *a, const void *b);

/* Removes a trailing "\n" or "\r\n" in place. */
void util_chomp(char *s);

/* Writes v into buf with the fewest significant digits (15 to 17) that
 * read back to exactly v; returns buf.  Infinities are "inf" / "-inf". */
char *util_format_exact(char *buf, size_t size, double v);

#endif
