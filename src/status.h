/* status.h - status codes and error messages shared by every module.
 *
 * Library calls return BD_OK (0) or one of the negative codes below.  Where
 * a caller needs to know what went wrong in words (a file, a line, a
 * column), the call also fills a bd_error.  Filling a buffer is the most the
 * numerical core ever does: it never prints. */
#ifndef BIODYN_STATUS_H
#define BIODYN_STATUS_H

enum bd_status {
	BD_OK = 0,
	BD_ERR_NOMEM = -1,	/* out of memory */
	BD_ERR_IO = -2,		/* a file could not be read or written */
	BD_ERR_PARSE = -3,	/* malformed input */
	BD_ERR_INVAL = -4,	/* an argument is not acceptable */
	BD_ERR_RANGE = -5,	/* a value or an index is out of range */
	BD_ERR_SINGULAR = -6,	/* the system matrix is singular */
	BD_ERR_NOMATCH = -7,	/* a selector matched nothing */
	BD_ERR_INTERRUPTED = -8,	/* stopped on request; best result kept */
	BD_ERR_SOLVER = -9,	/* a solver failed */
	BD_ERR_NODATA = -10,	/* no data to work on */
	BD_ERR_UNSUPPORTED = -11	/* not possible in this build or model */
};

#define BD_ERROR_MAX 2048

/* What stands for the middle of a message too long for BD_ERROR_MAX
 * bytes (a deep path): its start and its end, where the reason is, are
 * kept. */
#define BD_ERROR_CUT "[...]"

/* A message for the user, filled by the call that failed. */
typedef struct bd_error {
	char msg[BD_ERROR_MAX];
} bd_error;

/* Returns a short constant description of a status code. */
const char *bd_strerror(int status);

/* Formats a message into e (if e is not NULL) and returns status, so that
 * callers can write `return bd_fail(err, BD_ERR_PARSE, "...", ...);`.
 * A message over BD_ERROR_MAX - 1 bytes loses its middle, marked by
 * BD_ERROR_CUT. */
int bd_fail(bd_error *e, int status, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Puts the formatted text before the message e holds already (which may
 * be e's own words from a call that failed beneath), cut in the middle
 * as bd_fail cuts, and returns status: `bd_prefix(err, rc, "load: ")`.
 * Does nothing to a NULL e. */
int bd_prefix(bd_error *e, int status, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

#endif
